//! The node library's one error type.

use std::path::PathBuf;

/// Errors of the node: config, files, transport, and the estimator's and messages' own.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A config file that does not parse or validate.
    #[error("{file}: {message}")]
    Config {
        /// The config file.
        file: String,
        /// Every problem found, `; `-separated.
        message: String,
    },
    /// A file that cannot be read.
    #[error("cannot read {}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        message: String,
    },
    /// Zenoh refused something (open, declare, put).
    #[error("zenoh: {0}")]
    Zenoh(String),
    /// A certificate could not be made (`tipoff certs`), or a name or date for one is bad.
    #[error("certs: {0}")]
    Certs(String),
    /// ROS 2 (DDS) refused something, or a ROS 2 setting or argument is bad.
    #[error("ros2: {0}")]
    Ros2(String),
    /// An anemometer setting or input that cannot be used (a bad device spec, a port taken).
    #[error("anemometer: {0}")]
    Anemometer(String),
    /// A bad sensor mounting.
    #[error(transparent)]
    Sensors(#[from] tipoff_sensors::Error),
    /// The estimator refused an input.
    #[error(transparent)]
    Estimator(#[from] tipoff_estimator::Error),
    /// A message failed to encode, decode or validate.
    #[error(transparent)]
    Msg(#[from] tipoff_msgs::Error),
}

/// Result alias of the node library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Wraps a zenoh error with what was being done.
    pub fn zenoh(doing: &str, e: impl std::fmt::Display) -> Self {
        Error::Zenoh(format!("{doing}: {e}"))
    }
}
