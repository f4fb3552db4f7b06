//! # tipoff-sensors
//!
//! Drivers for the wind sensors a field really has. A driver turns bytes into [`Reading`]s and
//! counted rejects ([`Event`]); a [`Mounting`] turns a reading into a
//! [`WindSample`](tipoff_msgs::WindSample). Nothing here does I/O, keeps a clock or knows
//! Zenoh: the node reads the device and publishes (Signal K's "provider" shape).
//!
//! # Layout
//! - [`nmea`]: NMEA 0183 `MWV` and `MWD` from a byte stream (serial, TCP, UDP).
//! - [`gill`]: Gill WindSonic polar continuous (`STX Q,229,002.74,M,00, ETX 16`).
//! - [`tempest`]: WeatherFlow Tempest local UDP broadcast (`rapid_wind`, `obs_st`).
//! - [`ecowitt`]: Ecowitt/Ambient "custom server" HTTP POST bodies.
//! - [`mounting`]: north offset, magnetic declination and height of the sensor.
//! - [`stats`]: per-source counters (samples, bad checksums, invalid, ignored, rate, age).
//!
//! # Conventions
//! - Speeds in m/s once decoded (`speed_mps`); every unit conversion is in [`units`].
//! - Directions are where the wind blows **from**, degrees clockwise, relative to the reference
//!   named by [`Reference`]; [`Mounting::apply`] makes them true (from true north).
//! - Decoders never panic and never allocate beyond a fixed bound per input: every line, frame,
//!   datagram and body is length-limited, and anything they cannot use is an [`Event::Reject`]
//!   with a [`RejectKind`] to count and a reason to log.

pub mod ecowitt;
pub mod error;
pub mod gill;
pub mod mounting;
pub mod nmea;
pub mod stats;
pub mod tempest;
pub mod units;

pub use error::{Error, Result};
pub use mounting::Mounting;
pub use stats::{SourceStats, StatsSnapshot};

/// What a decoded direction is measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// The sensor's own north mark (NMEA MWV `R` and `T` on a fixed mast, Gill, Tempest,
    /// Ecowitt): [`Mounting::north_offset_deg`] turns it into true.
    Sensor,
    /// True north already (NMEA MWD's true field).
    True,
    /// Magnetic north (NMEA MWD's magnetic field): [`Mounting::declination_deg`] turns it
    /// into true.
    Magnetic,
}

/// One wind reading as the sensor sent it, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// Mean (or instantaneous) wind speed (m/s), finite and `>= 0`.
    pub speed_mps: f64,
    /// Where the wind blows from (degrees clockwise from [`Reading::reference`], `0 ..< 360`);
    /// `None` when calm and the sensor sends no direction (Gill below 0.05 m/s).
    pub direction_deg: Option<f64>,
    /// What the direction is measured from.
    pub reference: Reference,
    /// The sensor's own gust (m/s), when it reports one (Tempest `obs_st`, Ecowitt).
    pub gust_mps: Option<f64>,
    /// The sensor's timestamp (seconds since the Unix epoch, UTC), when it sends one.
    pub epoch_s: Option<f64>,
}

impl Reading {
    /// A reading with no gust and no timestamp.
    pub fn new(speed_mps: f64, direction_deg: Option<f64>, reference: Reference) -> Self {
        Self {
            speed_mps,
            direction_deg,
            reference,
            gust_mps: None,
            epoch_s: None,
        }
    }
}

/// Why an input was not a sample; each kind has its own counter in [`SourceStats`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RejectKind {
    /// A checksum that does not match, is malformed, or is missing where one is required.
    BadChecksum,
    /// Well framed but unusable: status V, an empty or out-of-range field, binary noise, an
    /// over-long line, a sensor error code.
    Invalid,
    /// Not wind: other and proprietary sentences, other packet types, duplicates, banners.
    Ignored,
}

impl RejectKind {
    /// `bad_checksum`, `invalid` or `ignored`.
    pub fn as_str(self) -> &'static str {
        match self {
            RejectKind::BadChecksum => "bad_checksum",
            RejectKind::Invalid => "invalid",
            RejectKind::Ignored => "ignored",
        }
    }
}

/// An input that is not a sample: its kind and a reason for the log (never the raw bytes, which
/// may hold anything; at most a short, escaped excerpt).
#[derive(Clone, Debug, PartialEq)]
pub struct Reject {
    /// Which counter it goes to.
    pub kind: RejectKind,
    /// What was wrong, naming the field and value.
    pub reason: String,
}

impl Reject {
    /// A bad checksum.
    pub fn bad_checksum(reason: impl Into<String>) -> Self {
        Self {
            kind: RejectKind::BadChecksum,
            reason: reason.into(),
        }
    }
    /// Invalid data.
    pub fn invalid(reason: impl Into<String>) -> Self {
        Self {
            kind: RejectKind::Invalid,
            reason: reason.into(),
        }
    }
    /// Not wind, or already seen.
    pub fn ignored(reason: impl Into<String>) -> Self {
        Self {
            kind: RejectKind::Ignored,
            reason: reason.into(),
        }
    }
}

impl std::fmt::Display for Reject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.kind.as_str(), self.reason)
    }
}

/// What a decoder makes of its input.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A wind reading.
    Reading(Reading),
    /// Something counted and dropped.
    Reject(Reject),
}

/// The wire formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// NMEA 0183.
    Nmea,
    /// Gill polar continuous.
    Gill,
    /// WeatherFlow Tempest UDP.
    Tempest,
    /// Ecowitt custom server.
    Ecowitt,
}

impl Format {
    /// `nmea`, `gill`, `tempest` or `ecowitt`.
    pub fn as_str(self) -> &'static str {
        match self {
            Format::Nmea => "nmea",
            Format::Gill => "gill",
            Format::Tempest => "tempest",
            Format::Ecowitt => "ecowitt",
        }
    }
}

/// A short excerpt of untrusted bytes for a log line: at most 24 characters, anything but
/// printable ASCII escaped.
pub fn excerpt(bytes: &[u8]) -> String {
    const MAX: usize = 24;
    let mut s: String = bytes
        .iter()
        .take(MAX)
        .flat_map(|b| std::ascii::escape_default(*b))
        .map(char::from)
        .collect();
    if bytes.len() > MAX {
        s.push('…');
    }
    s
}

/// Parses a decimal number field: finite, plain digits with an optional sign and point (no
/// exponents, `inf` or `nan`, which `f64::from_str` would take).
pub(crate) fn parse_number(field: &str) -> Option<f64> {
    let digits = field.strip_prefix(['-', '+']).unwrap_or(field);
    if digits.is_empty()
        || digits.len() > 16
        || !digits.bytes().all(|b| b.is_ascii_digit() || b == b'.')
        || digits.bytes().filter(|&b| b == b'.').count() > 1
        || !digits.bytes().any(|b| b.is_ascii_digit())
    {
        return None;
    }
    field.parse().ok().filter(|v: &f64| v.is_finite())
}

/// A direction field checked to `0 ..= 360` and wrapped to `0 ..< 360`.
pub(crate) fn check_direction(field: &str, value: f64) -> std::result::Result<f64, Reject> {
    if (0.0..=360.0).contains(&value) {
        Ok(value % 360.0)
    } else {
        Err(Reject::invalid(format!(
            "{field} must be within 0 ..= 360 deg, got {value}"
        )))
    }
}

/// A speed checked to `0 ..= MAX_WIND_SPEED_MPS`.
pub(crate) fn check_speed(field: &str, value_mps: f64) -> std::result::Result<f64, Reject> {
    let max = tipoff_msgs::wind::MAX_WIND_SPEED_MPS;
    if (0.0..=max).contains(&value_mps) {
        Ok(value_mps)
    } else {
        Err(Reject::invalid(format!(
            "{field} must be within 0 ..= {max} m/s, got {value_mps} m/s"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_number_plain_decimals_only() {
        assert_eq!(parse_number("002.74"), Some(2.74));
        assert_eq!(parse_number("-1.5"), Some(-1.5));
        assert_eq!(parse_number("39"), Some(39.0));
        for bad in ["", ".", "1e3", "inf", "NaN", "1.2.3", "+", " 1", "0x10"] {
            assert_eq!(parse_number(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn excerpt_escapes_and_bounds() {
        assert_eq!(excerpt(b"ab\x00\xff"), "ab\\x00\\xff");
        assert_eq!(excerpt(&[b'a'; 30]).chars().count(), 25);
    }
}
