//! Stamps, laid out as ROS 2 `builtin_interfaces/Time` so CDR payloads match it.

use serde::{Deserialize, Serialize};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use crate::error::{Error, Result};

/// A point in time since the Unix epoch (UTC), as ROS 2 `builtin_interfaces/Time`:
/// whole seconds and nanoseconds `0 <= nanosec < 1e9`. The zero stamp means "unstamped".
#[derive(
    Serialize, Deserialize, Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash,
)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Seconds since the epoch.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Time {
    /// The zero ("unstamped") time.
    pub const ZERO: Time = Time { sec: 0, nanosec: 0 };

    /// From seconds since the epoch; saturates outside the `i32` range, NaN gives zero.
    pub fn from_secs_f64(secs: f64) -> Self {
        if !secs.is_finite() {
            return Self::ZERO;
        }
        let whole = secs.floor();
        let sec = whole.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32;
        let nanosec = (((secs - whole) * 1e9).round() as u32).min(999_999_999);
        Self { sec, nanosec }
    }

    /// From a system time (times before the epoch give zero).
    pub fn from_system(t: SystemTime) -> Self {
        let d = t.duration_since(UNIX_EPOCH).unwrap_or(Duration::ZERO);
        Self {
            sec: i32::try_from(d.as_secs()).unwrap_or(i32::MAX),
            nanosec: d.subsec_nanos(),
        }
    }

    /// Seconds since the epoch.
    pub fn as_secs_f64(self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }

    /// `true` for the zero stamp.
    pub fn is_zero(self) -> bool {
        self == Self::ZERO
    }

    /// `self − earlier` in seconds (negative when `earlier` is later). Defined for any two
    /// stamps, including the extremes a record file or a peer may carry: the whole seconds are
    /// subtracted in `i64`, where the difference of two `i32` cannot overflow (up to ±2³² s,
    /// exact in `f64`).
    pub fn seconds_since(self, earlier: Time) -> f64 {
        let whole_s = i64::from(self.sec) - i64::from(earlier.sec);
        whole_s as f64 + (f64::from(self.nanosec) - f64::from(earlier.nanosec)) * 1e-9
    }

    /// `self + secs`.
    pub fn add_secs_f64(self, secs: f64) -> Self {
        Self::from_secs_f64(self.as_secs_f64() + secs)
    }

    /// Checks `nanosec < 1e9`.
    pub fn validate(&self, field: &'static str) -> Result<()> {
        if self.nanosec >= 1_000_000_000 {
            Err(Error::invalid(
                field,
                "nanosec must be < 1000000000",
                self.nanosec,
            ))
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: Time = Time {
        sec: i32::MIN,
        nanosec: 0,
    };
    const MAX: Time = Time {
        sec: i32::MAX,
        nanosec: 999_999_999,
    };

    #[test]
    fn seconds_since_extreme_stamps_does_not_overflow() {
        // i32::MAX − i32::MIN overflowed i32 (a panic in debug, a wrap to −1 in release).
        let span_s = 2f64.powi(32) - 1.0 + 0.999_999_999;
        assert_eq!(MAX.seconds_since(MIN), span_s);
        assert_eq!(MIN.seconds_since(MAX), -span_s);
        assert_eq!(MAX.seconds_since(MAX), 0.0);
        assert_eq!(MIN.seconds_since(Time::ZERO), -(2f64.powi(31)));
    }

    #[test]
    fn seconds_since_ordinary_stamps() {
        let a = Time {
            sec: 1_700_000_000,
            nanosec: 250_000_000,
        };
        let b = Time {
            sec: 1_700_000_002,
            nanosec: 0,
        };
        assert_eq!(b.seconds_since(a), 1.75);
        assert_eq!(a.seconds_since(b), -1.75);
    }

    #[test]
    fn from_secs_f64_saturates_and_nan_is_zero() {
        assert_eq!(Time::from_secs_f64(f64::NAN), Time::ZERO);
        assert_eq!(Time::from_secs_f64(1e300).sec, i32::MAX);
        assert_eq!(Time::from_secs_f64(-1e300).sec, i32::MIN);
        assert_eq!(MAX.add_secs_f64(1e12).sec, i32::MAX);
    }
}
