//! The wind's change with height above the pad, for the 3DOF.
//!
//! The anemometer measures the wind at `reference_height_m` above the pad; the profile gives
//! the wind at height `h` as that reading times [`WindProfile::factor`]:
//!
//! - **Power law** (Hellmann): `w(h) = w_ref·(h/h_ref)^p`, `p = 1/7` by default, the
//!   neutral-stability open-terrain value of the wind-engineering literature.
//! - **Log law** (neutral surface layer): `w(h) = w_ref·ln(h/z0)/ln(h_ref/z0)` with the
//!   roughness length `z0` (0.03 m: open flat terrain, grass; Davenport/WMO classes).
//! - **Uniform**: `w(h) = w_ref` at every height, the report's Appendix A (its 3DOF and its
//!   closed-form estimate both take one constant wind).
//!
//! Below `z0` (log law) the wind is zero; both laws are capped at [`MAX_PROFILE_FACTOR`] times
//! the reading, so a profile extrapolated far above the surface layer (a high-power flight)
//! does not grow without bound.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, require_positive};

/// Default exponent of the power law.
pub const DEFAULT_POWER_EXPONENT: f64 = 1.0 / 7.0;
/// Default anemometer height above the pad (m): a pole at the pad, a little above head height.
pub const DEFAULT_ANEMOMETER_HEIGHT_M: f64 = 3.0;
/// Default roughness length of the log law (m): open flat terrain with grass.
pub const DEFAULT_ROUGHNESS_M: f64 = 0.03;
/// Largest multiple of the reading either law gives (above ≈ 1.5 km for the power law from
/// 3 m; the surface layer ends well below).
pub const MAX_PROFILE_FACTOR: f64 = 2.5;

/// How the wind changes with height above the pad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum WindProfile {
    /// The reading at every height (the report's).
    Uniform,
    /// `w(h) = w_ref·(h/h_ref)^exponent`.
    Power {
        /// Exponent (1/7 by default).
        #[serde(default = "default_exponent")]
        exponent: f64,
        /// Anemometer height above the pad (m).
        #[serde(default = "default_height")]
        reference_height_m: f64,
    },
    /// `w(h) = w_ref·ln(h/z0)/ln(h_ref/z0)`.
    Log {
        /// Roughness length z0 (m).
        #[serde(default = "default_roughness")]
        roughness_m: f64,
        /// Anemometer height above the pad (m).
        #[serde(default = "default_height")]
        reference_height_m: f64,
    },
}

fn default_exponent() -> f64 {
    DEFAULT_POWER_EXPONENT
}
fn default_height() -> f64 {
    DEFAULT_ANEMOMETER_HEIGHT_M
}
fn default_roughness() -> f64 {
    DEFAULT_ROUGHNESS_M
}

impl Default for WindProfile {
    /// The power law with exponent 1/7 from an anemometer 3 m above the pad.
    fn default() -> Self {
        WindProfile::Power {
            exponent: DEFAULT_POWER_EXPONENT,
            reference_height_m: DEFAULT_ANEMOMETER_HEIGHT_M,
        }
    }
}

impl WindProfile {
    /// The profile called `name` (`uniform`, `power`, `log`) with the given parameters or the
    /// defaults. `parameter` is the exponent (power) or the roughness length in m (log).
    pub fn from_name(
        name: &str,
        reference_height_m: Option<f64>,
        parameter: Option<f64>,
    ) -> Result<WindProfile> {
        let h = reference_height_m.unwrap_or(DEFAULT_ANEMOMETER_HEIGHT_M);
        let p = match name.trim().to_ascii_lowercase().as_str() {
            "uniform" => WindProfile::Uniform,
            "power" => WindProfile::Power {
                exponent: parameter.unwrap_or(DEFAULT_POWER_EXPONENT),
                reference_height_m: h,
            },
            "log" => WindProfile::Log {
                roughness_m: parameter.unwrap_or(DEFAULT_ROUGHNESS_M),
                reference_height_m: h,
            },
            other => {
                return Err(Error::invalid(
                    "wind_profile",
                    format!("unknown wind profile '{other}' (uniform, power or log)"),
                ));
            }
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the parameters, naming the bad one.
    pub fn validate(&self) -> Result<()> {
        match *self {
            WindProfile::Uniform => Ok(()),
            WindProfile::Power {
                exponent,
                reference_height_m,
            } => {
                require_positive("wind_profile.reference_height_m", "m", reference_height_m)?;
                if !(0.0..=1.0).contains(&exponent) {
                    return Err(Error::out_of_range(
                        "wind_profile.exponent",
                        "must be within 0–1",
                        exponent,
                    ));
                }
                Ok(())
            }
            WindProfile::Log {
                roughness_m,
                reference_height_m,
            } => {
                require_positive("wind_profile.reference_height_m", "m", reference_height_m)?;
                require_positive("wind_profile.roughness_m", "m", roughness_m)?;
                if roughness_m >= reference_height_m {
                    return Err(Error::out_of_range(
                        "wind_profile.roughness_m",
                        format!("must be below the anemometer height {reference_height_m} m"),
                        roughness_m,
                    ));
                }
                Ok(())
            }
        }
    }

    /// Short description for reports.
    pub fn describe(&self) -> String {
        match *self {
            WindProfile::Uniform => "uniform (the report's constant wind)".to_string(),
            WindProfile::Power {
                exponent,
                reference_height_m,
            } => format!("power law, exponent {exponent:.3}, from {reference_height_m} m"),
            WindProfile::Log {
                roughness_m,
                reference_height_m,
            } => format!("log law, roughness {roughness_m} m, from {reference_height_m} m"),
        }
    }

    /// The wind at `h_m` above the pad as a multiple of the anemometer's reading.
    #[inline]
    pub fn factor(&self, h_m: f64) -> f64 {
        match *self {
            WindProfile::Uniform => 1.0,
            WindProfile::Power {
                exponent,
                reference_height_m,
            } => {
                if h_m <= 0.0 {
                    0.0
                } else {
                    (h_m / reference_height_m)
                        .powf(exponent)
                        .min(MAX_PROFILE_FACTOR)
                }
            }
            WindProfile::Log {
                roughness_m,
                reference_height_m,
            } => {
                if h_m <= roughness_m {
                    0.0
                } else {
                    ((h_m / roughness_m).ln() / (reference_height_m / roughness_m).ln())
                        .min(MAX_PROFILE_FACTOR)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_are_one_at_the_anemometer_and_grow_with_height() {
        for p in [
            WindProfile::default(),
            WindProfile::from_name("log", Some(2.0), Some(0.1)).expect("log"),
        ] {
            let h = match p {
                WindProfile::Power {
                    reference_height_m, ..
                }
                | WindProfile::Log {
                    reference_height_m, ..
                } => reference_height_m,
                WindProfile::Uniform => unreachable!(),
            };
            assert!((p.factor(h) - 1.0).abs() < 1e-12, "{p:?}");
            assert!(p.factor(10.0 * h) > p.factor(h));
            assert!(p.factor(0.5 * h) < 1.0);
            assert_eq!(p.factor(0.0), 0.0);
            assert!(p.factor(1e7) <= MAX_PROFILE_FACTOR);
        }
        // 1/7 power law: 3 m → 300 m multiplies by 100^(1/7) = 1.931.
        let p = WindProfile::default();
        assert!((p.factor(300.0) - 100f64.powf(1.0 / 7.0)).abs() < 1e-12);
        assert_eq!(WindProfile::Uniform.factor(1234.0), 1.0);
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = WindProfile::from_name("log", Some(1.0), Some(2.0)).expect_err("z0 > h");
        assert!(e.to_string().contains("wind_profile.roughness_m"), "{e}");
        let e = WindProfile::from_name("power", Some(0.0), None).expect_err("h = 0");
        assert!(e.to_string().contains("reference_height_m"), "{e}");
        let e = WindProfile::from_name("cubic", None, None).expect_err("name");
        assert!(e.to_string().contains("cubic"), "{e}");
    }
}
