//! `LaunchAdvice`: what every dashboard shows.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_finite, check_len};
use crate::{Time, keys};

/// Launch advice for one pad. Field order as in `LaunchAdvice.msg`; the estimate fields carry the
/// names of `tipoff estimate --json`.
///
/// Angles of the flight are from vertical. The launcher is tilted *with* the wind: toward
/// `tilt_azimuth_deg = wind_from_deg + 180 (mod 360)`, degrees clockwise from north.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LaunchAdvice {
    /// When computed.
    pub stamp: Time,
    /// Site name (key chunk).
    pub site: String,
    /// Pad name (key chunk).
    pub pad: String,
    /// Increments with every recompute.
    pub seq: u64,
    /// Age of this advice when sent (s): 0 fresh, > 0 when the last good advice is repeated.
    pub age_s: f64,
    /// Rocket name.
    pub rocket: String,
    /// Motor common name.
    pub motor: String,
    /// Motor manufacturer.
    pub motor_manufacturer: String,
    /// The motor's ejection delay as the card or selection named it: seconds after burnout
    /// (`5` of `C6-5`), `P` (plugged: no ejection charge), or empty when none was named and the
    /// rocket file gives none. Shown after the motor: `C6-5`. Empty in messages from before it.
    #[serde(default)]
    pub motor_delay: String,
    /// Launcher length (m).
    pub launcher_m: f64,
    /// Mean wind speed over the window (m/s).
    pub wind_speed_mps: f64,
    /// Mean wind direction over the window, FROM, deg clockwise from north.
    pub wind_from_deg: f64,
    /// Max gust over the window (m/s).
    pub gust_mps: f64,
    /// Samples in the window.
    pub wind_samples: u32,
    /// Window span (s).
    pub wind_span_s: f64,
    /// Age of the newest wind sample at `stamp` (s).
    pub wind_age_s: f64,
    /// `source` of the newest wind sample (escaped, at most 64 characters; empty when unnamed or
    /// in messages from before it).
    #[serde(default)]
    pub wind_source: String,
    /// Where that sample came from: `pad` or `site` (empty in messages from before it).
    #[serde(default)]
    pub wind_origin: String,
    /// Age of the motor selection at `stamp` (s); −1 for the configured default.
    pub motor_age_s: f64,
    /// Tip-off velocity (m/s).
    pub v_tip_mps: f64,
    /// Burnout velocity (m/s).
    pub v_burnout_mps: f64,
    /// Apogee, no disturbance (m).
    pub apogee_m: f64,
    /// Time to apogee (s).
    pub time_to_apogee_s: f64,
    /// Natural frequency (rad/s).
    pub natural_freq_rad_s: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Peak angle of attack from wind (rad).
    pub alpha_wind_rad: f64,
    /// Combined peak angle of attack (rad).
    pub alpha_peak_rad: f64,
    /// Flight-path angle from wind, from vertical (rad).
    pub gamma_wind_rad: f64,
    /// Combined flight-path angle, from vertical (rad).
    pub gamma_rad: f64,
    /// Altitude lost to the turn (m).
    pub turn_loss_m: f64,
    /// Apogee after turn losses, vertical launch (m).
    pub ymax_m: f64,
    /// Apogee with the advised tilt (m).
    pub ymax_tilted_m: f64,
    /// Advised launcher tilt from vertical (deg).
    pub tilt_deg: f64,
    /// Azimuth the launcher leans toward, deg clockwise from north.
    pub tilt_azimuth_deg: f64,
    /// Wind at which the peak angle of attack reaches the limit (m/s).
    pub critical_wind_mps: f64,
    /// Static margin (calibers).
    pub static_margin_cal: f64,
    /// Predicted landing point east of the pad (m); 0 when none was predicted. Flown for this
    /// advice when a field is configured; without one, the latest preview's landing.
    #[serde(default)]
    pub landing_east_m: f64,
    /// Predicted landing point north of the pad (m).
    #[serde(default)]
    pub landing_north_m: f64,
    /// Predicted landing distance from the pad (m).
    #[serde(default)]
    pub landing_distance_m: f64,
    /// Predicted landing bearing from the pad, deg clockwise from north.
    #[serde(default)]
    pub landing_bearing_deg: f64,
    /// Whether the predicted landing is inside the configured field (false when no field is
    /// configured or no landing was predicted).
    #[serde(default)]
    pub landing_inside_field: bool,
    /// Centre of the landing ellipse the field check used, east of the pad (m); 0 when none.
    #[serde(default)]
    pub landing_ellipse_east_m: f64,
    /// Its centre north of the pad (m).
    #[serde(default)]
    pub landing_ellipse_north_m: f64,
    /// Its semi-major axis (m).
    #[serde(default)]
    pub landing_ellipse_semi_major_m: f64,
    /// Its semi-minor axis (m).
    #[serde(default)]
    pub landing_ellipse_semi_minor_m: f64,
    /// Bearing of its major axis, deg clockwise from north, 0 to 180.
    #[serde(default)]
    pub landing_ellipse_bearing_deg: f64,
    /// The tilt policy: `altitude` or `recovery` (empty in messages from before it).
    #[serde(default)]
    pub tilt_policy: String,
    /// 3DOF apogee lost against the altitude policy's tilt (m); 0 under `altitude`.
    #[serde(default)]
    pub altitude_cost_m: f64,
    /// GO (true) or NO-GO.
    pub go: bool,
    /// Why NO-GO; empty when GO.
    pub reasons: Vec<String>,
}

impl LaunchAdvice {
    /// Checks names and that every number is finite.
    pub fn validate(&self) -> Result<()> {
        self.stamp.validate("stamp")?;
        keys::validate_name("site", &self.site)?;
        keys::validate_name("pad", &self.pad)?;
        let numbers: [(&'static str, f64); 35] = [
            ("age_s", self.age_s),
            ("launcher_m", self.launcher_m),
            ("wind_speed_mps", self.wind_speed_mps),
            ("wind_from_deg", self.wind_from_deg),
            ("gust_mps", self.gust_mps),
            ("wind_span_s", self.wind_span_s),
            ("wind_age_s", self.wind_age_s),
            ("motor_age_s", self.motor_age_s),
            ("v_tip_mps", self.v_tip_mps),
            ("v_burnout_mps", self.v_burnout_mps),
            ("apogee_m", self.apogee_m),
            ("time_to_apogee_s", self.time_to_apogee_s),
            ("natural_freq_rad_s", self.natural_freq_rad_s),
            ("damping_ratio", self.damping_ratio),
            ("alpha_wind_rad", self.alpha_wind_rad),
            ("alpha_peak_rad", self.alpha_peak_rad),
            ("gamma_wind_rad", self.gamma_wind_rad),
            ("gamma_rad", self.gamma_rad),
            ("turn_loss_m", self.turn_loss_m),
            ("ymax_m", self.ymax_m),
            ("ymax_tilted_m", self.ymax_tilted_m),
            ("tilt_deg", self.tilt_deg),
            ("tilt_azimuth_deg", self.tilt_azimuth_deg),
            ("critical_wind_mps", self.critical_wind_mps),
            ("static_margin_cal", self.static_margin_cal),
            ("landing_east_m", self.landing_east_m),
            ("landing_north_m", self.landing_north_m),
            ("landing_distance_m", self.landing_distance_m),
            ("landing_bearing_deg", self.landing_bearing_deg),
            ("landing_ellipse_east_m", self.landing_ellipse_east_m),
            ("landing_ellipse_north_m", self.landing_ellipse_north_m),
            (
                "landing_ellipse_semi_major_m",
                self.landing_ellipse_semi_major_m,
            ),
            (
                "landing_ellipse_semi_minor_m",
                self.landing_ellipse_semi_minor_m,
            ),
            (
                "landing_ellipse_bearing_deg",
                self.landing_ellipse_bearing_deg,
            ),
            ("altitude_cost_m", self.altitude_cost_m),
        ];
        for (field, v) in numbers {
            check_finite(field, v)?;
        }
        check_len(
            "wind_source",
            &self.wind_source,
            4 * crate::status::MAX_SHOWN_SOURCE_CHARS,
        )?;
        crate::status::check_origin("wind_origin", &self.wind_origin, true)?;
        if !self.go && self.reasons.is_empty() {
            return Err(Error::invalid(
                "reasons",
                "must not be empty when go is false",
                "[]",
            ));
        }
        Ok(())
    }
}
