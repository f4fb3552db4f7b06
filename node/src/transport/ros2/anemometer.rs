//! Wind from plain ROS 2 anemometer drivers, converted to [`WindSample`] here and only here.
//!
//! - `geometry_msgs/msg/Vector3Stamped`: the wind **velocity**, in an ENU frame (x east, y north,
//!   z up, REP 103), m/s: the vector points where the air moves **to** (its heading). The speed is
//!   the horizontal norm `sqrt(x² + y²)` (z is left out: a pad's advice needs horizontal wind) and
//!   the direction is where it blows **from**: `atan2(−x, −y)` in degrees clockwise from north,
//!   in `[0, 360)`. A wind blowing toward the east, `(+1, 0, 0)`, is a west wind, 270°. Calm air
//!   (a zero vector) has direction 0. The header stamp becomes the sample's stamp.
//! - `std_msgs/msg/Float64`: the speed (m/s), with the configured fixed `direction_from_deg`.
//!
//! Out-of-range values (NaN, negative, over 75 m/s) are not clipped: they reach the advisor, which
//! rejects them with the field named, as for any other wind input.

use serde::{Deserialize, Serialize};
use tipoff_msgs::{Time, WindSample};

/// `std_msgs/msg/Header`, field order as in its `.msg`.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
pub struct Header {
    /// Stamp.
    pub stamp: Time,
    /// Frame the data is expressed in.
    pub frame_id: String,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, Default, PartialEq)]
pub struct Vector3 {
    /// East component (m/s) in ENU.
    pub x: f64,
    /// North component (m/s) in ENU.
    pub y: f64,
    /// Up component (m/s) in ENU.
    pub z: f64,
}

/// `geometry_msgs/msg/Vector3Stamped`.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
pub struct Vector3Stamped {
    /// Header.
    pub header: Header,
    /// The wind velocity.
    pub vector: Vector3,
}

/// `std_msgs/msg/Float64`.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, Default, PartialEq)]
pub struct Float64 {
    /// The wind speed (m/s).
    pub data: f64,
}

/// Speed (m/s) and FROM direction (deg clockwise from north, `[0, 360)`) of a horizontal wind
/// velocity `(east_mps, north_mps)` pointing where the air moves to.
pub fn speed_and_direction_from(east_mps: f64, north_mps: f64) -> (f64, f64) {
    let speed_mps = east_mps.hypot(north_mps);
    if speed_mps == 0.0 {
        return (0.0, 0.0);
    }
    // The FROM direction is the heading turned by 180°: atan2 of the reversed vector, measured
    // from north (y) toward east (x), i.e. clockwise seen from above.
    let from_deg = (-east_mps).atan2(-north_mps).to_degrees().rem_euclid(360.0);
    // rem_euclid can round a tiny negative angle up to exactly 360.
    (speed_mps, if from_deg >= 360.0 { 0.0 } else { from_deg })
}

/// A wind sample from a `Vector3Stamped` wind velocity.
pub fn from_vector3_stamped(msg: &Vector3Stamped, source: &str) -> WindSample {
    let (speed_mps, direction_from_deg) = speed_and_direction_from(msg.vector.x, msg.vector.y);
    WindSample {
        stamp: msg.header.stamp,
        speed_mps,
        direction_from_deg,
        gust_mps: None,
        source: source.to_string(),
    }
}

/// A wind sample from a `Float64` speed and the configured direction.
pub fn from_float64(msg: &Float64, direction_from_deg: f64, source: &str) -> WindSample {
    WindSample {
        stamp: Time::ZERO,
        speed_mps: msg.data,
        direction_from_deg,
        gust_mps: None,
        source: source.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_to_from_direction_compass_points() {
        // (east, north) of the air's motion → (speed, FROM direction).
        for ((e, n), (speed, from)) in [
            ((1.0, 0.0), (1.0, 270.0)),         // moving east: a west wind
            ((0.0, -2.0), (2.0, 0.0)),          // moving south: a north wind
            ((-3.0, 0.0), (3.0, 90.0)),         // moving west: an east wind
            ((0.0, 4.0), (4.0, 180.0)),         // moving north: a south wind
            ((1.0, 1.0), (2f64.sqrt(), 225.0)), // moving north-east: from the south-west
            ((0.0, 0.0), (0.0, 0.0)),           // calm
        ] {
            let (s, d) = speed_and_direction_from(e, n);
            assert!(
                (s - speed).abs() < 1e-12 && (d - from).abs() < 1e-9,
                "({e}, {n}) → ({s}, {d})"
            );
        }
    }

    #[test]
    fn vector3_stamped_keeps_stamp_and_ignores_vertical() {
        let msg = Vector3Stamped {
            header: Header {
                stamp: Time { sec: 5, nanosec: 6 },
                frame_id: "enu".into(),
            },
            vector: Vector3 {
                x: 0.0,
                y: -3.0,
                z: 9.0,
            },
        };
        let w = from_vector3_stamped(&msg, "a1");
        assert_eq!(
            (
                w.stamp,
                w.speed_mps,
                w.direction_from_deg,
                w.source.as_str()
            ),
            (msg.header.stamp, 3.0, 0.0, "a1")
        );
        assert!(w.validate().is_ok());
    }

    #[test]
    fn float64_bad_speed_reaches_validation() {
        let w = from_float64(&Float64 { data: f64::NAN }, 270.0, "a");
        let e = w.validate().expect_err("NaN speed").to_string();
        assert!(e.starts_with("speed_mps"), "{e}");
    }
}
