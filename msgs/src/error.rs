//! The crate's one error type. Every message names the bad field and its value.

/// Errors of `tipoff-msgs`: a bad field, a payload that does not decode, a bad key chunk.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A field outside its valid range, e.g. `speed_mps must be finite and >= 0, got NaN`.
    #[error("{field} {requirement}, got {value}")]
    Invalid {
        /// Field name as in the `.msg` file, e.g. `speed_mps`.
        field: &'static str,
        /// What it must satisfy, e.g. `must be finite and >= 0`.
        requirement: String,
        /// The offending value, printed.
        value: String,
    },
    /// A payload that could not be decoded.
    #[error("cannot decode {type_name} from {encoding}: {message}")]
    Decode {
        /// ROS type name of the message, e.g. `tipoff_msgs/msg/WindSample`.
        type_name: &'static str,
        /// `application/json` or `application/cdr`.
        encoding: &'static str,
        /// What the decoder said.
        message: String,
    },
    /// A message that could not be encoded (a CDR string too long, say).
    #[error("cannot encode {type_name} as {encoding}: {message}")]
    Encode {
        /// ROS type name of the message.
        type_name: &'static str,
        /// `application/json` or `application/cdr`.
        encoding: &'static str,
        /// What the encoder said.
        message: String,
    },
    /// An encoding name that is neither JSON nor CDR.
    #[error("encoding {0:?} is not supported (expected application/json or application/cdr)")]
    UnknownEncoding(String),
    /// A `.msg` definition or type name the type-description hash cannot use.
    #[error("type description of {type_name}: {reason}")]
    TypeDescription {
        /// The type, e.g. `tipoff_msgs/msg/WindSample`.
        type_name: String,
        /// What is wrong, naming the line or field.
        reason: String,
    },
    /// A site or pad name that cannot be one chunk of a key expression.
    #[error("{field} {value:?} {reason}")]
    KeyChunk {
        /// `site` or `pad`.
        field: &'static str,
        /// The offending name.
        value: String,
        /// Why it is refused.
        reason: &'static str,
    },
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// A field outside its range.
    pub fn invalid(
        field: &'static str,
        requirement: impl Into<String>,
        value: impl std::fmt::Display,
    ) -> Self {
        Self::Invalid {
            field,
            requirement: requirement.into(),
            value: value.to_string(),
        }
    }
}

/// Checks `lo <= value <= hi` and finite; below `lo` or not finite reads "must be finite and >= lo",
/// above `hi` reads "must be <= hi unit".
pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<()> {
    if !value.is_finite() || value < lo {
        return Err(Error::invalid(
            field,
            format!("must be finite and >= {lo}"),
            value,
        ));
    }
    if value > hi {
        return Err(Error::invalid(
            field,
            format!("must be <= {hi} {unit}").trim_end().to_string(),
            value,
        ));
    }
    Ok(())
}

/// Checks that `value` is finite.
pub(crate) fn check_finite(field: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(field, "must be finite", value))
    }
}

/// Checks that a string is not longer than `max` bytes.
pub(crate) fn check_len(field: &'static str, value: &str, max: usize) -> Result<()> {
    if value.len() > max {
        Err(Error::invalid(
            field,
            format!("must be at most {max} bytes long"),
            format!("{} bytes", value.len()),
        ))
    } else {
        Ok(())
    }
}
