//! The crate's one error type (settings only: decoders return counted [`Reject`](crate::Reject)s).

/// Errors of `tipoff-sensors`: a bad setting, naming the field and its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A setting outside its valid range.
    #[error("{field} {requirement}, got {value}")]
    Invalid {
        /// The setting, e.g. `north_offset_deg`.
        field: &'static str,
        /// What it must satisfy.
        requirement: &'static str,
        /// The offending value, printed.
        value: String,
    },
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
