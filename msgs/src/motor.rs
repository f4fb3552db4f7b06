//! `MotorSelection`: the motor chosen for the next flight.

use serde::{Deserialize, Serialize};

use crate::Time;
use crate::error::{Error, Result, check_len};

/// Longest motor or manufacturer name accepted (bytes).
pub const MAX_NAME_LEN: usize = 64;
/// Longest `source` accepted (bytes), as for wind.
pub const MAX_SOURCE_LEN: usize = crate::wind::MAX_SOURCE_LEN;

fn one() -> u8 {
    1
}

/// The motor the range officer selects. Field order as in `MotorSelection.msg`.
///
/// JSON example: `{"motor": "C6-5"}` or `{"motor": "C6", "manufacturer": "Estes", "count": 1}`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorSelection {
    /// When selected; zero means unstamped.
    #[serde(default)]
    pub stamp: Time,
    /// Common name as in the catalog, e.g. `C6` (a delay suffix such as `C6-5` is the catalog's
    /// business to accept or not).
    pub motor: String,
    /// Manufacturer, to pick one of several motors of the same name.
    #[serde(default, with = "crate::optional")]
    pub manufacturer: Option<String>,
    /// Motors in the cluster, `>= 1`.
    #[serde(default = "one")]
    pub count: u8,
    /// Who selected it, e.g. `range-safety`; a node with `[motor_selection] allowed_sources`
    /// accepts a selection only from one of those (empty: unnamed).
    #[serde(default)]
    pub source: String,
}

impl MotorSelection {
    /// One motor of any manufacturer.
    pub fn new(motor: impl Into<String>) -> Self {
        Self {
            stamp: Time::ZERO,
            motor: motor.into(),
            manufacturer: None,
            count: 1,
            source: String::new(),
        }
    }

    /// The same selection, signed by `source`.
    pub fn from_source(self, source: impl Into<String>) -> Self {
        Self {
            source: source.into(),
            ..self
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        self.stamp.validate("stamp")?;
        if self.motor.trim().is_empty() {
            return Err(Error::invalid(
                "motor",
                "must not be empty",
                format!("{:?}", self.motor),
            ));
        }
        check_len("motor", &self.motor, MAX_NAME_LEN)?;
        if let Some(m) = &self.manufacturer {
            if m.trim().is_empty() {
                return Err(Error::invalid(
                    "manufacturer",
                    "must not be empty when given",
                    format!("{m:?}"),
                ));
            }
            check_len("manufacturer", m, MAX_NAME_LEN)?;
        }
        if self.count == 0 {
            return Err(Error::invalid("count", "must be >= 1", self.count));
        }
        check_len("source", &self.source, MAX_SOURCE_LEN)
    }
}
