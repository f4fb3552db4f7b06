//! `TrajectoryPreview`: a 3DOF preview of the flight under the advised launch.

use serde::{Deserialize, Serialize};

use crate::error::{Result, check_finite};
use crate::{Time, keys};

/// Most samples a preview may carry.
pub const MAX_PREVIEW_SAMPLES: usize = 10_000;

/// One sample of the trajectory in the launch plane: +x downwind (the wind heading), +y up;
/// angles from vertical, positive toward +x. Field order as in `TrajectorySample.msg`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySample {
    /// Time since ignition (s).
    pub t_s: f64,
    /// Downrange position (m), + downwind.
    pub x_m: f64,
    /// Altitude above the pad (m).
    pub y_m: f64,
    /// Horizontal velocity (m/s).
    pub vx_mps: f64,
    /// Vertical velocity (m/s).
    pub vy_mps: f64,
    /// Body attitude from vertical (rad).
    pub theta_rad: f64,
    /// Angle of attack θ − γ (rad).
    pub alpha_rad: f64,
    /// Flight-path angle from vertical (rad).
    pub gamma_rad: f64,
}

/// Key figures of the trajectory. Field order as in `TrajectorySummary.msg`.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySummary {
    /// Apogee (m).
    pub apogee_m: f64,
    /// Time to apogee (s).
    pub time_to_apogee_s: f64,
    /// Downrange position at apogee (m), + downwind.
    pub downrange_m: f64,
    /// Speed at launcher exit (m/s).
    pub v_tip_mps: f64,
    /// Time of launcher exit (s).
    pub t_tip_s: f64,
    /// Largest |angle of attack| after launcher exit (rad).
    pub alpha_peak_rad: f64,
    /// When it occurs (s).
    pub t_alpha_peak_s: f64,
    /// Horizontal velocity at burnout (m/s).
    pub vx_burnout_mps: f64,
    /// Flight-path angle at burnout, from vertical (rad).
    pub gamma_burnout_rad: f64,
    /// How the simulation ended: `landed`, `apogee`, `tumble`, `truncated`.
    pub outcome: String,
    /// First recovery device out, after ignition (s); 0 when none.
    #[serde(default)]
    pub deploy_time_s: f64,
    /// Ground hit after ignition (s); 0 unless landed.
    #[serde(default)]
    pub landing_time_s: f64,
    /// Ground-frame speed at the ground hit (m/s).
    #[serde(default)]
    pub landing_speed_mps: f64,
    /// Landing point east of the pad (m).
    #[serde(default)]
    pub landing_east_m: f64,
    /// Landing point north of the pad (m).
    #[serde(default)]
    pub landing_north_m: f64,
    /// Landing distance from the pad (m).
    #[serde(default)]
    pub landing_distance_m: f64,
    /// Landing bearing from the pad, deg clockwise from north.
    #[serde(default)]
    pub landing_bearing_deg: f64,
    /// Flights of the landing ellipse; 0 when none was computed.
    #[serde(default)]
    pub ellipse_flights: u32,
    /// Of them, the flights that came down whole.
    #[serde(default)]
    pub ellipse_landed: u32,
    /// Centre of the landing ellipse east of the pad (m).
    #[serde(default)]
    pub ellipse_east_m: f64,
    /// Its centre north of the pad (m).
    #[serde(default)]
    pub ellipse_north_m: f64,
    /// Its semi-major axis (m).
    #[serde(default)]
    pub ellipse_semi_major_m: f64,
    /// Its semi-minor axis (m).
    #[serde(default)]
    pub ellipse_semi_minor_m: f64,
    /// Bearing of its major axis, deg clockwise from north, 0 to 180.
    #[serde(default)]
    pub ellipse_major_bearing_deg: f64,
    /// The tilt policy the preview flew: `altitude` (the advised tilt) or `recovery` (its
    /// choice, below); empty in messages from before it.
    #[serde(default)]
    pub tilt_policy: String,
    /// The recovery policy's tilt from vertical (deg); 0 under `altitude`.
    #[serde(default)]
    pub recovery_tilt_deg: f64,
    /// Its azimuth, deg clockwise from north.
    #[serde(default)]
    pub recovery_tilt_azimuth_deg: f64,
    /// 3DOF apogee from the altitude policy's tilt (m); 0 under `altitude`.
    #[serde(default)]
    pub altitude_tilt_apogee_m: f64,
}

/// A 3DOF preview of the flight under one advice. Field order as in `TrajectoryPreview.msg`.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryPreview {
    /// When computed.
    pub stamp: Time,
    /// Site name.
    pub site: String,
    /// Pad name.
    pub pad: String,
    /// `seq` of the advice it previews.
    pub advice_seq: u64,
    /// Launcher tilt used, from vertical (deg).
    pub tilt_deg: f64,
    /// Azimuth the launcher leans toward, deg clockwise from north.
    pub tilt_azimuth_deg: f64,
    /// Key figures.
    pub summary: TrajectorySummary,
    /// The trajectory.
    pub samples: Vec<TrajectorySample>,
}

impl TrajectoryPreview {
    /// Checks names, sample count and that every number is finite.
    pub fn validate(&self) -> Result<()> {
        self.stamp.validate("stamp")?;
        keys::validate_name("site", &self.site)?;
        keys::validate_name("pad", &self.pad)?;
        check_finite("tilt_deg", self.tilt_deg)?;
        check_finite("tilt_azimuth_deg", self.tilt_azimuth_deg)?;
        let s = &self.summary;
        for (field, v) in [
            ("summary.apogee_m", s.apogee_m),
            ("summary.time_to_apogee_s", s.time_to_apogee_s),
            ("summary.downrange_m", s.downrange_m),
            ("summary.v_tip_mps", s.v_tip_mps),
            ("summary.t_tip_s", s.t_tip_s),
            ("summary.alpha_peak_rad", s.alpha_peak_rad),
            ("summary.t_alpha_peak_s", s.t_alpha_peak_s),
            ("summary.vx_burnout_mps", s.vx_burnout_mps),
            ("summary.gamma_burnout_rad", s.gamma_burnout_rad),
            ("summary.deploy_time_s", s.deploy_time_s),
            ("summary.landing_time_s", s.landing_time_s),
            ("summary.landing_speed_mps", s.landing_speed_mps),
            ("summary.landing_east_m", s.landing_east_m),
            ("summary.landing_north_m", s.landing_north_m),
            ("summary.landing_distance_m", s.landing_distance_m),
            ("summary.landing_bearing_deg", s.landing_bearing_deg),
            ("summary.ellipse_east_m", s.ellipse_east_m),
            ("summary.ellipse_north_m", s.ellipse_north_m),
            ("summary.ellipse_semi_major_m", s.ellipse_semi_major_m),
            ("summary.ellipse_semi_minor_m", s.ellipse_semi_minor_m),
            (
                "summary.ellipse_major_bearing_deg",
                s.ellipse_major_bearing_deg,
            ),
            ("summary.recovery_tilt_deg", s.recovery_tilt_deg),
            (
                "summary.recovery_tilt_azimuth_deg",
                s.recovery_tilt_azimuth_deg,
            ),
            ("summary.altitude_tilt_apogee_m", s.altitude_tilt_apogee_m),
        ] {
            check_finite(field, v)?;
        }
        if self.samples.len() > MAX_PREVIEW_SAMPLES {
            return Err(crate::Error::invalid(
                "samples",
                format!("must hold at most {MAX_PREVIEW_SAMPLES} samples"),
                self.samples.len(),
            ));
        }
        for p in &self.samples {
            for (field, v) in [
                ("samples.t_s", p.t_s),
                ("samples.x_m", p.x_m),
                ("samples.y_m", p.y_m),
                ("samples.vx_mps", p.vx_mps),
                ("samples.vy_mps", p.vy_mps),
                ("samples.theta_rad", p.theta_rad),
                ("samples.alpha_rad", p.alpha_rad),
                ("samples.gamma_rad", p.gamma_rad),
            ] {
                check_finite(field, v)?;
            }
        }
        Ok(())
    }
}
