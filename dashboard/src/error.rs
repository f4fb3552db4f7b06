//! The dashboard's errors, each naming what was wrong.

/// What can go wrong in the dashboard.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A message failed to decode or validate.
    #[error(transparent)]
    Msg(#[from] tipoff_msgs::Error),
    /// A key that is not a pad topic of the site.
    #[error("key {0:?} is not tipoff/<site>/<pad>/{{advice,status,preview,wind}} of this site")]
    Key(String),
    /// A message naming another site or pad than its key.
    #[error("{field} {got:?} does not match the key {key:?}")]
    Mismatch {
        /// `site` or `pad`.
        field: &'static str,
        /// What the message says.
        got: String,
        /// The key it came on.
        key: String,
    },
    /// A payload larger than the bound for its type.
    #[error("{type_name} payload of {len} bytes exceeds the {max} byte limit")]
    TooLarge {
        /// The message type.
        type_name: &'static str,
        /// Its size.
        len: usize,
        /// The bound.
        max: usize,
    },
    /// A limit out of range.
    #[error("{field} must be {expected}, got {value}")]
    Setting {
        /// Which setting.
        field: &'static str,
        /// What it must be.
        expected: &'static str,
        /// What it was.
        value: String,
    },
    /// Zenoh failed.
    #[error("zenoh: {what}: {message}")]
    Zenoh {
        /// What was being done.
        what: String,
        /// Zenoh's message.
        message: String,
    },
    /// A socket failed.
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The error.
        source: std::io::Error,
    },
}

/// The dashboard's result.
pub type Result<T, E = Error> = std::result::Result<T, E>;
