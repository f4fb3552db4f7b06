//! # tipoff-msgs
//!
//! Wire messages of tipoff: serde types, the key expressions, the ROS 2 names, JSON and CDR.
//! The same messages are a ROS 2 interface package in `msgs/ros2/tipoff_msgs/` (`msg/*.msg`);
//! each struct's fields are in the order of its `.msg` file, which a test checks against
//! [`Message::FIELDS`], the `.msg` file and the JSON the struct serializes to.
//!
//! # Layout
//! - [`WindSample`], [`MotorSelection`], [`FlightCard`]: inputs of a node.
//! - [`LaunchAdvice`], [`TrajectoryPreview`] (with [`TrajectorySummary`], [`TrajectorySample`]),
//!   [`NodeStatus`] (with [`WindSourceStatus`]): outputs.
//! - [`Time`]: stamps, as ROS 2 `builtin_interfaces/Time`.
//! - [`keys`]: key expressions `tipoff/<site>/<pad>/{wind,motor,rocket,advice,preview,status}`.
//! - [`ros2`]: ROS 2 package, type and topic names, QoS.
//! - [`rihs`]: REP 2011 type-description hashes (`RIHS01_…`) computed from the `.msg` files.
//! - [`Encoding`]: JSON (`application/json`) or CDR (`application/cdr`), encode and decode.
//!
//! # Conventions
//! - SI units, the unit in the name; degrees only where a name says `_deg`.
//! - Wind *direction* (`direction_from_deg`, `wind_from_deg`) is where the wind blows **from**,
//!   degrees clockwise from true north. *Tilt* is from vertical; the launcher leans toward
//!   `tilt_azimuth_deg`, the wind heading (`from + 180 mod 360`).
//! - Optional fields are `null`/value in JSON and `T[<=1]` sequences in CDR and `.msg`.
//! - Validation returns the first bad field by name: `speed_mps must be finite and >= 0, got NaN`.

pub mod advice;
mod cdr_check;
pub mod encoding;
pub mod error;
pub mod flight_card;
pub mod keys;
pub mod motor;
pub mod optional;
pub mod preview;
pub mod rihs;
pub mod ros2;
pub mod status;
pub mod time;
pub mod wind;

pub use advice::LaunchAdvice;
pub use encoding::Encoding;
pub use error::{Error, Result};
pub use flight_card::FlightCard;
pub use keys::Topic;
pub use motor::MotorSelection;
pub use preview::{TrajectoryPreview, TrajectorySample, TrajectorySummary};
pub use status::{NodeState, NodeStatus, WindSourceStatus};
pub use time::Time;
pub use wind::WindSample;

use serde::Serialize;
use serde::de::DeserializeOwned;

/// A field of a message: name and ROS 2 type as written in the `.msg` file.
pub type Field = (&'static str, &'static str);

/// A tipoff message: a serde struct that is also a ROS 2 message of package `tipoff_msgs`.
pub trait Message:
    Serialize + DeserializeOwned + Clone + std::fmt::Debug + Send + Sync + 'static
{
    /// Short name, e.g. `LaunchAdvice`.
    const NAME: &'static str;
    /// `tipoff_msgs/msg/<NAME>`.
    const TYPE_NAME: &'static str;
    /// Fields in `.msg` order, with their ROS 2 types.
    const FIELDS: &'static [Field];
    /// The `.msg` file's text.
    const DEFINITION: &'static str;
    /// Checks every field; the error names the first bad one.
    fn validate(&self) -> Result<()>;
}

macro_rules! message {
    ($ty:ident, $file:literal, [$(($f:literal, $t:literal)),* $(,)?], |$s:ident| $validate:expr) => {
        impl Message for $ty {
            const NAME: &'static str = stringify!($ty);
            const TYPE_NAME: &'static str = concat!("tipoff_msgs/msg/", stringify!($ty));
            const FIELDS: &'static [Field] = &[$(($f, $t)),*];
            const DEFINITION: &'static str = include_str!(concat!("../ros2/tipoff_msgs/msg/", $file));
            fn validate(&self) -> Result<()> {
                let $s = self;
                $validate
            }
        }
    };
}

message!(
    WindSample,
    "WindSample.msg",
    [
        ("stamp", "builtin_interfaces/Time"),
        ("speed_mps", "float64"),
        ("direction_from_deg", "float64"),
        ("gust_mps", "float64[<=1]"),
        ("source", "string"),
    ],
    |s| s.validate()
);

message!(
    MotorSelection,
    "MotorSelection.msg",
    [
        ("stamp", "builtin_interfaces/Time"),
        ("motor", "string"),
        ("manufacturer", "string[<=1]"),
        ("count", "uint8"),
        ("source", "string"),
    ],
    |s| s.validate()
);

message!(
    FlightCard,
    "FlightCard.msg",
    [
        ("stamp", "builtin_interfaces/Time"),
        ("flyer", "string"),
        ("rocket_file", "string"),
        ("rocket", "uint8[<=2097152]"),
        ("motor", "string"),
        ("motor_manufacturer", "string[<=1]"),
        ("source", "string"),
        ("card_id", "string"),
    ],
    |s| s.validate()
);

message!(
    LaunchAdvice,
    "LaunchAdvice.msg",
    [
        ("stamp", "builtin_interfaces/Time"),
        ("site", "string"),
        ("pad", "string"),
        ("seq", "uint64"),
        ("age_s", "float64"),
        ("rocket", "string"),
        ("motor", "string"),
        ("motor_manufacturer", "string"),
        ("motor_delay", "string"),
        ("launcher_m", "float64"),
        ("wind_speed_mps", "float64"),
        ("wind_from_deg", "float64"),
        ("gust_mps", "float64"),
        ("wind_samples", "uint32"),
        ("wind_span_s", "float64"),
        ("wind_age_s", "float64"),
        ("wind_source", "string"),
        ("wind_origin", "string"),
        ("motor_age_s", "float64"),
        ("v_tip_mps", "float64"),
        ("v_burnout_mps", "float64"),
        ("apogee_m", "float64"),
        ("time_to_apogee_s", "float64"),
        ("natural_freq_rad_s", "float64"),
        ("damping_ratio", "float64"),
        ("alpha_wind_rad", "float64"),
        ("alpha_peak_rad", "float64"),
        ("gamma_wind_rad", "float64"),
        ("gamma_rad", "float64"),
        ("turn_loss_m", "float64"),
        ("ymax_m", "float64"),
        ("ymax_tilted_m", "float64"),
        ("tilt_deg", "float64"),
        ("tilt_azimuth_deg", "float64"),
        ("critical_wind_mps", "float64"),
        ("static_margin_cal", "float64"),
        ("landing_east_m", "float64"),
        ("landing_north_m", "float64"),
        ("landing_distance_m", "float64"),
        ("landing_bearing_deg", "float64"),
        ("landing_inside_field", "bool"),
        ("landing_ellipse_east_m", "float64"),
        ("landing_ellipse_north_m", "float64"),
        ("landing_ellipse_semi_major_m", "float64"),
        ("landing_ellipse_semi_minor_m", "float64"),
        ("landing_ellipse_bearing_deg", "float64"),
        ("tilt_policy", "string"),
        ("altitude_cost_m", "float64"),
        ("go", "bool"),
        ("reasons", "string[]"),
    ],
    |s| s.validate()
);

message!(
    TrajectorySample,
    "TrajectorySample.msg",
    [
        ("t_s", "float64"),
        ("x_m", "float64"),
        ("y_m", "float64"),
        ("vx_mps", "float64"),
        ("vy_mps", "float64"),
        ("theta_rad", "float64"),
        ("alpha_rad", "float64"),
        ("gamma_rad", "float64"),
    ],
    |s| {
        for (f, v) in [
            ("t_s", s.t_s),
            ("x_m", s.x_m),
            ("y_m", s.y_m),
            ("vx_mps", s.vx_mps),
            ("vy_mps", s.vy_mps),
            ("theta_rad", s.theta_rad),
            ("alpha_rad", s.alpha_rad),
            ("gamma_rad", s.gamma_rad),
        ] {
            error::check_finite(f, v)?;
        }
        Ok(())
    }
);

message!(
    TrajectorySummary,
    "TrajectorySummary.msg",
    [
        ("apogee_m", "float64"),
        ("time_to_apogee_s", "float64"),
        ("downrange_m", "float64"),
        ("v_tip_mps", "float64"),
        ("t_tip_s", "float64"),
        ("alpha_peak_rad", "float64"),
        ("t_alpha_peak_s", "float64"),
        ("vx_burnout_mps", "float64"),
        ("gamma_burnout_rad", "float64"),
        ("outcome", "string"),
        ("deploy_time_s", "float64"),
        ("landing_time_s", "float64"),
        ("landing_speed_mps", "float64"),
        ("landing_east_m", "float64"),
        ("landing_north_m", "float64"),
        ("landing_distance_m", "float64"),
        ("landing_bearing_deg", "float64"),
        ("ellipse_flights", "uint32"),
        ("ellipse_landed", "uint32"),
        ("ellipse_east_m", "float64"),
        ("ellipse_north_m", "float64"),
        ("ellipse_semi_major_m", "float64"),
        ("ellipse_semi_minor_m", "float64"),
        ("ellipse_major_bearing_deg", "float64"),
        ("tilt_policy", "string"),
        ("recovery_tilt_deg", "float64"),
        ("recovery_tilt_azimuth_deg", "float64"),
        ("altitude_tilt_apogee_m", "float64"),
    ],
    |s| {
        let p = TrajectoryPreview {
            site: "x".into(),
            pad: "x".into(),
            summary: s.clone(),
            ..Default::default()
        };
        p.validate()
    }
);

message!(
    TrajectoryPreview,
    "TrajectoryPreview.msg",
    [
        ("stamp", "builtin_interfaces/Time"),
        ("site", "string"),
        ("pad", "string"),
        ("advice_seq", "uint64"),
        ("tilt_deg", "float64"),
        ("tilt_azimuth_deg", "float64"),
        ("summary", "TrajectorySummary"),
        ("samples", "TrajectorySample[]"),
    ],
    |s| s.validate()
);

message!(
    NodeStatus,
    "NodeStatus.msg",
    [
        ("stamp", "builtin_interfaces/Time"),
        ("site", "string"),
        ("pad", "string"),
        ("state", "string"),
        ("last_error", "string"),
        ("last_error_stamp", "builtin_interfaces/Time"),
        ("uptime_s", "float64"),
        ("advice_age_s", "float64"),
        ("wind_age_s", "float64"),
        ("motor", "string"),
        ("wind_received", "uint64"),
        ("motor_received", "uint64"),
        ("bad_inputs", "uint64"),
        ("estimate_errors", "uint64"),
        ("advice_published", "uint64"),
        ("preview_published", "uint64"),
        ("heap_live_bytes", "uint64"),
        ("rss_bytes", "uint64"),
        ("wind_sources", "WindSourceStatus[<=16]"),
        ("field_radius_m", "float64[<=1]"),
        ("field_polygon_east_m", "float64[<=256]"),
        ("field_polygon_north_m", "float64[<=256]"),
        ("site_wind_limit_mps", "float64[<=1]"),
        ("rocket", "string"),
        ("card_id", "string"),
        ("card_verdict", "string"),
        ("card_error", "string"),
        ("card_warning", "string"),
    ],
    |s| s.validate()
);

message!(
    WindSourceStatus,
    "WindSourceStatus.msg",
    [
        ("source", "string"),
        ("origin", "string"),
        ("in_use", "bool"),
        ("samples", "uint64"),
        ("rate_hz", "float64"),
        ("last_sample_age_s", "float64"),
        ("bad_checksum", "uint64"),
        ("invalid", "uint64"),
        ("ignored", "uint64"),
    ],
    |s| s.validate()
);

#[cfg(test)]
mod tests;
