//! `WindSample`: the wind at the pad.

use serde::{Deserialize, Serialize};

use crate::Time;
use crate::error::{Result, check_len, check_range};

/// Largest wind or gust speed accepted (m/s); anything above is a sensor fault.
pub const MAX_WIND_SPEED_MPS: f64 = 75.0;
/// Longest `source` accepted (bytes).
pub const MAX_SOURCE_LEN: usize = 128;

/// Wind at the pad, as an anemometer reports it. Field order as in `WindSample.msg`.
///
/// JSON example: `{"speed_mps": 4.2, "direction_from_deg": 270, "gust_mps": 6.0}`; `stamp`,
/// `gust_mps` and `source` may be left out.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindSample {
    /// When measured; zero means unstamped (the node then uses its receive time).
    #[serde(default)]
    pub stamp: Time,
    /// Mean wind speed (m/s), `0 ..= 75`.
    pub speed_mps: f64,
    /// Where the wind blows **from**, degrees clockwise from true north, `0 ..= 360`.
    pub direction_from_deg: f64,
    /// Gust (peak) speed (m/s), `0 ..= 75`, when the anemometer reports one.
    #[serde(default, with = "crate::optional")]
    pub gust_mps: Option<f64>,
    /// Who measured it, e.g. `anemometer-1`.
    #[serde(default)]
    pub source: String,
}

impl WindSample {
    /// A sample without stamp, gust or source.
    pub fn new(speed_mps: f64, direction_from_deg: f64) -> Self {
        Self {
            speed_mps,
            direction_from_deg,
            ..Self::default()
        }
    }

    /// The larger of the gust (when given) and the mean speed (m/s).
    pub fn peak_mps(&self) -> f64 {
        self.gust_mps
            .map_or(self.speed_mps, |g| g.max(self.speed_mps))
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        self.stamp.validate("stamp")?;
        check_range("speed_mps", self.speed_mps, 0.0, MAX_WIND_SPEED_MPS, "m/s")?;
        check_range(
            "direction_from_deg",
            self.direction_from_deg,
            0.0,
            360.0,
            "deg",
        )?;
        if let Some(g) = self.gust_mps {
            check_range("gust_mps", g, 0.0, MAX_WIND_SPEED_MPS, "m/s")?;
        }
        check_len("source", &self.source, MAX_SOURCE_LEN)
    }
}
