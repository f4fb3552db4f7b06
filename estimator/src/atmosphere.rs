//! The 1976 U.S. Standard Atmosphere and the launch site.
//!
//! The report computes air density "on a 1976 standard atmosphere" (Appendix A notes). This
//! module implements the standard's lower seven layers (0 to 86 km geometric, plus the standard's
//! extension of the troposphere down to −5 km) from its defining constants, and [`Site`], which
//! places the launch pad at an elevation and optionally offsets the profile to a measured ground
//! temperature and pressure.
//!
//! # Model
//! - Geometric altitude `Z` is converted to geopotential altitude `H = r0·Z / (r0 + Z)` with the
//!   standard's `r0 = 6356.766 km`.
//! - Temperature is linear in `H` within each layer (lapse rates −6.5, 0, +1.0, +2.8, 0, −2.8,
//!   −2.0 K/km from bases at 0, 11, 20, 32, 47, 51, 71 km geopotential).
//! - Pressure follows the hydrostatic equation integrated exactly per layer, from the standard's
//!   tabulated base pressures (its Table 4).
//! - Density from the ideal gas law `ρ = p / (R·T)` with `R = R*/M0 = 8314.32/28.9644 J/(kg·K)`,
//!   speed of sound `a = sqrt(γ·R·T)` with `γ = 1.4`.
//! - The temperature reported is the standard's *molecular-scale* temperature `T_M`. It equals
//!   the kinetic temperature below 80 km and exceeds it by at most 0.04 % up to 86 km (the
//!   standard's `M/M0` ratio falls to 0.999579 there). Pressure, density and speed of sound depend
//!   on `T_M` only, so they are exact to the top.
//!
//! # Range
//! The model covers −5 km to 86 km geometric. Outside that band the altitude is **clamped** to it
//! (no panic, no extrapolation): the state returned is the one at −5 km or at 86 km, and its
//! [`AtmosphereState::altitude_m`] is the clamped altitude, so a caller can see that it happened.
//! A NaN altitude gives a state of NaNs.

use serde::{Deserialize, Serialize};

use crate::{Error, G0_MPS2, Result};

/// The universal gas constant of the 1976 standard, J/(kmol·K).
pub const R_STAR_J_PER_KMOL_K: f64 = 8314.32;
/// Mean molecular weight of sea-level air in the 1976 standard, kg/kmol.
pub const M0_KG_PER_KMOL: f64 = 28.9644;
/// Specific gas constant of air, `R*/M0`, J/(kg·K) (≈ 287.053).
pub const R_AIR_J_PER_KG_K: f64 = R_STAR_J_PER_KMOL_K / M0_KG_PER_KMOL;
/// Ratio of specific heats of air.
pub const GAMMA_AIR: f64 = 1.4;
/// Earth radius used by the standard for the geopotential conversion, m.
pub const EARTH_RADIUS_M: f64 = 6_356_766.0;
/// Lowest geometric altitude of the model, m (the standard's lower limit).
pub const MIN_ALTITUDE_M: f64 = -5_000.0;
/// Highest geometric altitude of the model, m (top of the seven lower layers, 84.852 km
/// geopotential).
pub const MAX_ALTITUDE_M: f64 = 86_000.0;
/// Sea-level standard temperature, K.
pub const SEA_LEVEL_TEMPERATURE_K: f64 = 288.15;
/// Sea-level standard pressure, Pa.
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;

/// `g0·M0/R*`, the hydrostatic constant, K/m (≈ 0.0341632).
const GMR_K_PER_M: f64 = G0_MPS2 * M0_KG_PER_KMOL / R_STAR_J_PER_KMOL_K;

/// One layer of the standard: base geopotential altitude (m), base temperature (K), lapse rate
/// (K per geopotential metre) and base pressure (Pa, the standard's Table 4).
#[derive(Debug, Clone, Copy)]
struct Layer {
    base_h_m: f64,
    base_t_k: f64,
    lapse_k_per_m: f64,
    base_p_pa: f64,
}

/// The seven layers below 84.852 km geopotential (86 km geometric).
const LAYERS: [Layer; 7] = [
    Layer {
        base_h_m: 0.0,
        base_t_k: 288.15,
        lapse_k_per_m: -0.0065,
        base_p_pa: 101_325.0,
    },
    Layer {
        base_h_m: 11_000.0,
        base_t_k: 216.65,
        lapse_k_per_m: 0.0,
        base_p_pa: 22_632.06,
    },
    Layer {
        base_h_m: 20_000.0,
        base_t_k: 216.65,
        lapse_k_per_m: 0.001,
        base_p_pa: 5_474.889,
    },
    Layer {
        base_h_m: 32_000.0,
        base_t_k: 228.65,
        lapse_k_per_m: 0.0028,
        base_p_pa: 868.0187,
    },
    Layer {
        base_h_m: 47_000.0,
        base_t_k: 270.65,
        lapse_k_per_m: 0.0,
        base_p_pa: 110.9063,
    },
    Layer {
        base_h_m: 51_000.0,
        base_t_k: 270.65,
        lapse_k_per_m: -0.0028,
        base_p_pa: 66.93887,
    },
    Layer {
        base_h_m: 71_000.0,
        base_t_k: 214.65,
        lapse_k_per_m: -0.002,
        base_p_pa: 3.956420,
    },
];

/// The state of the air at one altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AtmosphereState {
    /// Geometric altitude above mean sea level at which the state was evaluated, m (after
    /// clamping to the model's range, see the module docs).
    pub altitude_m: f64,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_mps: f64,
}

/// Geopotential altitude (m') of a geometric altitude (m), `H = r0·Z/(r0 + Z)`.
pub fn geopotential_altitude_m(geometric_altitude_m: f64) -> f64 {
    EARTH_RADIUS_M * geometric_altitude_m / (EARTH_RADIUS_M + geometric_altitude_m)
}

/// Temperature (K) and pressure (Pa) at a geopotential altitude inside the model.
fn temperature_pressure(geopotential_m: f64) -> (f64, f64) {
    // The lowest layer also serves −5 km … 0 km, as in the standard.
    let layer = LAYERS
        .iter()
        .rev()
        .find(|l| geopotential_m >= l.base_h_m)
        .unwrap_or(&LAYERS[0]);
    let dh = geopotential_m - layer.base_h_m;
    let t = layer.base_t_k + layer.lapse_k_per_m * dh;
    let p = if layer.lapse_k_per_m == 0.0 {
        layer.base_p_pa * (-GMR_K_PER_M * dh / layer.base_t_k).exp()
    } else {
        layer.base_p_pa * (layer.base_t_k / t).powf(GMR_K_PER_M / layer.lapse_k_per_m)
    };
    (t, p)
}

/// Density from the ideal gas law, kg/m³.
fn ideal_gas_density(pressure_pa: f64, temperature_k: f64) -> f64 {
    pressure_pa / (R_AIR_J_PER_KG_K * temperature_k)
}

/// Speed of sound in air at a temperature, m/s.
fn speed_of_sound(temperature_k: f64) -> f64 {
    (GAMMA_AIR * R_AIR_J_PER_KG_K * temperature_k).sqrt()
}

/// The 1976 U.S. Standard Atmosphere at a geometric altitude above mean sea level (m).
///
/// Altitudes outside −5 km … 86 km are clamped to that range (see the module docs); the returned
/// `altitude_m` is the altitude actually evaluated.
pub fn standard_atmosphere(geometric_altitude_m: f64) -> AtmosphereState {
    let z = if geometric_altitude_m.is_nan() {
        geometric_altitude_m
    } else {
        geometric_altitude_m.clamp(MIN_ALTITUDE_M, MAX_ALTITUDE_M)
    };
    let (t, p) = temperature_pressure(geopotential_altitude_m(z));
    AtmosphereState {
        altitude_m: z,
        temperature_k: t,
        pressure_pa: p,
        density_kg_m3: ideal_gas_density(p, t),
        speed_of_sound_mps: speed_of_sound(t),
    }
}

/// Lowest accepted site elevation, m (the model's lower limit).
pub const MIN_SITE_ELEVATION_M: f64 = MIN_ALTITUDE_M;
/// Highest accepted site elevation, m. Higher than any launch site; a larger value is almost
/// certainly feet given as metres.
pub const MAX_SITE_ELEVATION_M: f64 = 10_000.0;
/// Accepted range of a measured ground temperature, K. Outside it the value is most likely in
/// °C or °F.
pub const SITE_TEMPERATURE_RANGE_K: (f64, f64) = (180.0, 340.0);
/// Accepted range of a measured ground pressure, Pa. Outside it the value is most likely in hPa,
/// kPa or inHg.
pub const SITE_PRESSURE_RANGE_PA: (f64, f64) = (20_000.0, 120_000.0);
/// Number of Simpson intervals used by [`Site::mean_density`] (even).
pub const MEAN_DENSITY_INTERVALS: usize = 16;

/// The launch site: its elevation above mean sea level and, optionally, the ground temperature
/// and pressure measured there.
///
/// Without measurements the air is the standard atmosphere from `elevation_m` up. With them the
/// whole profile is offset:
/// - temperature: `T(z) = T_std(z) + ΔT` with `ΔT = temperature_k − T_std(elevation_m)`, the same
///   offset at every altitude;
/// - pressure: `p(z) = p_std(z) · pressure_pa / p_std(elevation_m)`, the same ratio at every
///   altitude (the shape of the standard profile is kept; with a temperature offset this is not
///   exactly hydrostatic, an error of under 0.1 % of density over a model rocket's few hundred
///   metres);
/// - density from the ideal gas law with the offset temperature and scaled pressure, and the
///   speed of sound from the offset temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Elevation of the launch pad above mean sea level, m.
    pub elevation_m: f64,
    /// Measured ground temperature at the pad, K (none: standard).
    #[serde(default)]
    pub temperature_k: Option<f64>,
    /// Measured ground (station, not sea-level-reduced) pressure at the pad, Pa (none: standard).
    #[serde(default)]
    pub pressure_pa: Option<f64>,
}

impl Default for Site {
    /// Sea level, standard day.
    fn default() -> Self {
        Self {
            elevation_m: 0.0,
            temperature_k: None,
            pressure_pa: None,
        }
    }
}

impl Site {
    /// Checks every field, reporting all problems at once (`site.elevation_m`,
    /// `site.temperature_k`, `site.pressure_pa`).
    pub fn validate(&self) -> Result<()> {
        let mut errors = Vec::new();
        if !(self.elevation_m.is_finite()
            && (MIN_SITE_ELEVATION_M..=MAX_SITE_ELEVATION_M).contains(&self.elevation_m))
        {
            errors.push(Error::out_of_range(
                "site.elevation_m",
                format!("must be within {MIN_SITE_ELEVATION_M} … {MAX_SITE_ELEVATION_M} m"),
                self.elevation_m,
            ));
        }
        if let Some(t) = self.temperature_k {
            let (lo, hi) = SITE_TEMPERATURE_RANGE_K;
            if !(t.is_finite() && (lo..=hi).contains(&t)) {
                errors.push(Error::out_of_range(
                    "site.temperature_k",
                    format!("must be within {lo} … {hi} K (kelvins, not °C)"),
                    t,
                ));
            }
        }
        if let Some(p) = self.pressure_pa {
            let (lo, hi) = SITE_PRESSURE_RANGE_PA;
            if !(p.is_finite() && (lo..=hi).contains(&p)) {
                errors.push(Error::out_of_range(
                    "site.pressure_pa",
                    format!("must be within {lo} … {hi} Pa (pascals, not hPa)"),
                    p,
                ));
            }
        }
        match errors.len() {
            0 => Ok(()),
            1 => Err(errors.remove(0)),
            _ => Err(Error::Many(errors)),
        }
    }

    /// Temperature offset ΔT (K) and pressure ratio applied to the standard profile.
    fn offsets(&self) -> (f64, f64) {
        if self.temperature_k.is_none() && self.pressure_pa.is_none() {
            return (0.0, 1.0);
        }
        let ground = standard_atmosphere(self.elevation_m);
        let dt = self.temperature_k.map_or(0.0, |t| t - ground.temperature_k);
        let ratio = self.pressure_pa.map_or(1.0, |p| p / ground.pressure_pa);
        (dt, ratio)
    }

    /// The air at a height above the pad (m, above ground level). `altitude_m` of the result is
    /// the geometric altitude above mean sea level (clamped to the model's range).
    pub fn at(&self, height_agl_m: f64) -> AtmosphereState {
        let std = standard_atmosphere(self.elevation_m + height_agl_m);
        let (dt, ratio) = self.offsets();
        if dt == 0.0 && ratio == 1.0 {
            return std;
        }
        let t = std.temperature_k + dt;
        let p = std.pressure_pa * ratio;
        AtmosphereState {
            altitude_m: std.altitude_m,
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: ideal_gas_density(p, t),
            speed_of_sound_mps: speed_of_sound(t),
        }
    }

    /// Height-averaged density over a band of heights above the pad (m AGL), kg/m³:
    /// `(1/(b − a))·∫ρ(h) dh`, by Simpson's rule with [`MEAN_DENSITY_INTERVALS`] intervals. The
    /// report's ρb and the coast-phase density of eqs. (C2)–(C5) are such averages. When
    /// `from_agl_m == to_agl_m` the density there is returned; the band may be given in either
    /// order.
    pub fn mean_density(&self, from_agl_m: f64, to_agl_m: f64) -> f64 {
        if from_agl_m == to_agl_m {
            return self.at(from_agl_m).density_kg_m3;
        }
        let n = MEAN_DENSITY_INTERVALS;
        let step = (to_agl_m - from_agl_m) / n as f64;
        let sum: f64 = (0..=n)
            .map(|i| {
                let weight = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                weight * self.at(from_agl_m + step * i as f64).density_kg_m3
            })
            .sum();
        // (step/3)·sum is the integral; divide by (to − from) = n·step.
        sum / (3.0 * n as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// Reference points `(Z m, T K, p Pa, ρ kg/m³, a m/s)`.
    ///
    /// 0–32 km: U.S. Standard Atmosphere 1976, Table I (geometric altitude, SI), as printed
    /// (5 significant figures). 46, 48 and 86 km: PDAS 1976 table (R. Carmichael, public domain),
    /// from its σ and δ columns (5 figures) times the sea-level values and its printed T and a.
    /// 47 350 m is the base of the stratopause layer (H = 47 km geopotential), whose T and p are
    /// the standard's defining Table 4 values.
    const TABLE: [(f64, f64, f64, f64, f64); 11] = [
        (0.0, 288.150, 101_325.0, 1.2250, 340.29),
        (1_000.0, 281.651, 89_876.0, 1.1117, 336.43),
        (5_000.0, 255.676, 54_048.0, 0.73643, 320.55),
        (11_000.0, 216.774, 22_700.0, 0.36480, 295.15),
        (20_000.0, 216.650, 5_529.3, 0.088910, 295.07),
        (32_000.0, 228.490, 889.06, 0.013555, 303.02),
        (
            46_000.0,
            266.9,
            101_325.0 * 1.2961e-3,
            1.2250 * 1.3992e-3,
            327.5,
        ),
        (47_350.0, 270.65, 110.91, 1.4275e-3, 329.80),
        (
            48_000.0,
            270.6,
            101_325.0 * 1.0095e-3,
            1.2250 * 1.0748e-3,
            329.8,
        ),
        (-2_000.0, 301.2, 101_325.0 * 1.2611, 1.2250 * 1.2067, 347.9),
        (
            86_000.0,
            186.9,
            101_325.0 * 3.6835e-6,
            1.2250 * 5.6777e-6,
            274.1,
        ),
    ];

    #[test]
    fn standard_atmosphere_table_values_within_0_1_percent() {
        // Tolerances: 0.1 % on every quantity; the T and a columns of the PDAS rows are printed
        // to 4 figures only (≤ 0.02 % rounding), still well inside.
        const TOL: f64 = 1e-3;
        for &(z, t, p, rho, a) in &TABLE {
            let s = standard_atmosphere(z);
            assert_eq!(s.altitude_m, z);
            assert!(
                rel(s.temperature_k, t) < TOL,
                "T at {z} m: {} vs {t}",
                s.temperature_k
            );
            assert!(
                rel(s.pressure_pa, p) < TOL,
                "p at {z} m: {} vs {p}",
                s.pressure_pa
            );
            assert!(
                rel(s.density_kg_m3, rho) < TOL,
                "rho at {z} m: {} vs {rho}",
                s.density_kg_m3
            );
            assert!(
                rel(s.speed_of_sound_mps, a) < TOL,
                "a at {z} m: {} vs {a}",
                s.speed_of_sound_mps
            );
        }
    }

    #[test]
    fn sea_level_values_tight() {
        let s = standard_atmosphere(0.0);
        assert_eq!(s.temperature_k, SEA_LEVEL_TEMPERATURE_K);
        assert_eq!(s.pressure_pa, SEA_LEVEL_PRESSURE_PA);
        assert!(rel(s.density_kg_m3, 1.225_00) < 2e-5);
        assert!(rel(s.speed_of_sound_mps, 340.294) < 2e-6);
    }

    #[test]
    fn base_pressures_consistent_with_hydrostatic_recursion() {
        // Each tabulated base pressure must equal the previous layer integrated to its top.
        for w in LAYERS.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            let t_top = lo.base_t_k + lo.lapse_k_per_m * (hi.base_h_m - lo.base_h_m);
            assert!(
                (t_top - hi.base_t_k).abs() < 1e-9,
                "T continuity at {} m'",
                hi.base_h_m
            );
            let (_, p_top) = temperature_pressure(hi.base_h_m - 1e-9);
            assert!(
                rel(p_top, hi.base_p_pa) < 2e-6,
                "p at {}: {p_top} vs {}",
                hi.base_h_m,
                hi.base_p_pa
            );
        }
        // Top of the model: 84.852 km', 186.946 K, 0.3734 Pa.
        let top = standard_atmosphere(MAX_ALTITUDE_M);
        assert!((geopotential_altitude_m(MAX_ALTITUDE_M) - 84_852.0).abs() < 0.5);
        assert!(rel(top.temperature_k, 186.946) < 1e-5);
        assert!(rel(top.pressure_pa, 0.373_383_6) < 1e-4);
    }

    #[test]
    fn standard_atmosphere_outside_range_clamps() {
        let low = standard_atmosphere(-20_000.0);
        assert_eq!(low, standard_atmosphere(MIN_ALTITUDE_M));
        assert_eq!(low.altitude_m, MIN_ALTITUDE_M);
        let high = standard_atmosphere(200_000.0);
        assert_eq!(high, standard_atmosphere(MAX_ALTITUDE_M));
        assert!(standard_atmosphere(f64::NAN).density_kg_m3.is_nan());
        assert_eq!(
            standard_atmosphere(f64::INFINITY).altitude_m,
            MAX_ALTITUDE_M
        );
    }

    #[test]
    fn density_decreases_monotonically() {
        let mut prev = f64::INFINITY;
        for i in 0..=910 {
            let z = -5_000.0 + 100.0 * i as f64;
            let rho = standard_atmosphere(z).density_kg_m3;
            assert!(rho < prev, "density not decreasing at {z} m");
            prev = rho;
        }
    }

    #[test]
    fn site_default_is_standard_sea_level() {
        let site = Site::default();
        assert!(site.validate().is_ok());
        assert_eq!(site.at(0.0), standard_atmosphere(0.0));
        assert_eq!(site.at(1234.0), standard_atmosphere(1234.0));
    }

    #[test]
    fn site_elevation_shifts_profile() {
        let site = Site {
            elevation_m: 1_500.0,
            ..Site::default()
        };
        assert_eq!(site.at(100.0), standard_atmosphere(1_600.0));
        assert_eq!(site.at(0.0).altitude_m, 1_500.0);
    }

    #[test]
    fn site_temperature_offset_applies_at_all_altitudes() {
        let elevation_m = 300.0;
        let std_ground = standard_atmosphere(elevation_m);
        let site = Site {
            elevation_m,
            temperature_k: Some(std_ground.temperature_k + 20.0),
            pressure_pa: None,
        };
        site.validate().expect("valid site");
        for h in [0.0, 50.0, 500.0, 3_000.0] {
            let s = site.at(h);
            let std = standard_atmosphere(elevation_m + h);
            assert!((s.temperature_k - std.temperature_k - 20.0).abs() < 1e-9);
            assert!(
                rel(s.pressure_pa, std.pressure_pa) < 1e-12,
                "pressure untouched"
            );
            // Warmer air at the same pressure is thinner, by the ideal gas law.
            let expected = std.density_kg_m3 * std.temperature_k / (std.temperature_k + 20.0);
            assert!(rel(s.density_kg_m3, expected) < 1e-12);
            assert!(
                rel(
                    s.speed_of_sound_mps,
                    std.speed_of_sound_mps * (s.temperature_k / std.temperature_k).sqrt()
                ) < 1e-12
            );
        }
        assert!((site.at(0.0).temperature_k - (std_ground.temperature_k + 20.0)).abs() < 1e-9);
    }

    #[test]
    fn site_pressure_ratio_applies_at_all_altitudes() {
        let elevation_m = 0.0;
        let site = Site {
            elevation_m,
            temperature_k: None,
            pressure_pa: Some(98_000.0),
        };
        let ratio = 98_000.0 / SEA_LEVEL_PRESSURE_PA;
        assert!(rel(site.at(0.0).pressure_pa, 98_000.0) < 1e-12);
        for h in [0.0, 200.0, 2_000.0] {
            let s = site.at(h);
            let std = standard_atmosphere(h);
            assert!(rel(s.pressure_pa, std.pressure_pa * ratio) < 1e-12);
            assert!(rel(s.density_kg_m3, std.density_kg_m3 * ratio) < 1e-9);
            assert_eq!(s.temperature_k, std.temperature_k);
        }
    }

    #[test]
    fn site_both_measurements_give_ideal_gas_density_at_ground() {
        let site = Site {
            elevation_m: 1_200.0,
            temperature_k: Some(303.15),
            pressure_pa: Some(87_000.0),
        };
        let g = site.at(0.0);
        assert!(rel(g.temperature_k, 303.15) < 1e-12);
        assert!(rel(g.pressure_pa, 87_000.0) < 1e-12);
        assert!(rel(g.density_kg_m3, 87_000.0 / (R_AIR_J_PER_KG_K * 303.15)) < 1e-12);
    }

    #[test]
    fn site_validate_names_each_bad_field() {
        let bad = Site {
            elevation_m: 5_000.0 * 3.3,
            temperature_k: Some(20.0),
            pressure_pa: Some(1013.0),
        };
        let err = bad.validate().expect_err("three bad fields");
        let Error::Many(list) = &err else {
            panic!("expected Many, got {err:?}")
        };
        assert_eq!(list.len(), 3);
        let text = err.to_string();
        for needle in [
            "site.elevation_m",
            "16500",
            "site.temperature_k",
            "got 20",
            "site.pressure_pa",
            "got 1013",
        ] {
            assert!(text.contains(needle), "{needle:?} missing from {text:?}");
        }
        let one = Site {
            elevation_m: f64::NAN,
            ..Site::default()
        }
        .validate()
        .expect_err("NaN");
        assert!(matches!(one, Error::OutOfRange { ref field, .. } if field == "site.elevation_m"));
    }

    #[test]
    fn site_deserializes_with_defaults_and_rejects_unknown_keys() {
        let site: Site = toml::from_str("elevation_m = 250.0").expect("parse");
        assert_eq!(
            site,
            Site {
                elevation_m: 250.0,
                ..Site::default()
            }
        );
        let site: Site =
            toml::from_str("elevation_m = 0.0\ntemperature_k = 295.0\npressure_pa = 100000.0")
                .expect("parse");
        assert_eq!(site.pressure_pa, Some(100_000.0));
        assert!(toml::from_str::<Site>("elevation_m = 0.0\ntemp_c = 20.0").is_err());
    }

    #[test]
    fn mean_density_matches_fine_integral_and_degenerate_band() {
        let site = Site {
            elevation_m: 400.0,
            temperature_k: Some(280.0),
            pressure_pa: None,
        };
        assert_eq!(
            site.mean_density(100.0, 100.0),
            site.at(100.0).density_kg_m3
        );
        let (a, b) = (0.0, 3_000.0);
        let n = 100_000;
        let fine: f64 = (0..n)
            .map(|i| {
                site.at(a + (b - a) * (i as f64 + 0.5) / n as f64)
                    .density_kg_m3
            })
            .sum::<f64>()
            / n as f64;
        let simpson = site.mean_density(a, b);
        assert!(rel(simpson, fine) < 1e-6, "{simpson} vs {fine}");
        assert!(
            rel(site.mean_density(b, a), simpson) < 1e-12,
            "order of the band does not matter"
        );
        // The mean lies between the end values.
        assert!(simpson < site.at(a).density_kg_m3 && simpson > site.at(b).density_kg_m3);
    }
}
