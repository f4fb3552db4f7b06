//! How the sensor is mounted: where its north mark points, the local magnetic declination,
//! and its height above the ground.

use tipoff_msgs::{Time, WindSample};

use crate::error::{Error, Result};
use crate::{Reading, Reference, Reject};

/// The mounting of one sensor. Angles in degrees at this edge, as in the CLI and config.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mounting {
    /// Bearing of the sensor's north mark, degrees clockwise from **true** north: a sensor
    /// whose N mark points east has `90`. Added to every [`Reference::Sensor`] angle.
    pub north_offset_deg: f64,
    /// Magnetic declination, degrees, **east positive** (true = magnetic + declination).
    /// Added to every [`Reference::Magnetic`] angle.
    pub declination_deg: f64,
    /// Height of the sensor above the ground (m), for the landing work; `None` when not given.
    pub height_m: Option<f64>,
}

impl Mounting {
    /// A validated mounting: both angles within `-360 ..= 360` deg, height `0 ..= 1000` m.
    pub fn new(north_offset_deg: f64, declination_deg: f64, height_m: Option<f64>) -> Result<Self> {
        for (field, v) in [
            ("north_offset_deg", north_offset_deg),
            ("declination_deg", declination_deg),
        ] {
            if !(v.is_finite() && (-360.0..=360.0).contains(&v)) {
                return Err(Error::Invalid {
                    field,
                    requirement: "must be within -360 ..= 360 deg",
                    value: v.to_string(),
                });
            }
        }
        if let Some(h) = height_m
            && !(h.is_finite() && (0.0..=1000.0).contains(&h))
        {
            return Err(Error::Invalid {
                field: "height_m",
                requirement: "must be within 0 ..= 1000 m",
                value: h.to_string(),
            });
        }
        Ok(Self {
            north_offset_deg,
            declination_deg,
            height_m,
        })
    }

    /// The direction from true north of a reading (`0 ..< 360`); a calm reading without a
    /// direction gives `0` (its speed is below what any vector mean can notice).
    pub fn true_direction_deg(&self, r: &Reading) -> f64 {
        let Some(d) = r.direction_deg else {
            return 0.0;
        };
        let t = match r.reference {
            Reference::Sensor => d + self.north_offset_deg,
            Reference::True => d,
            Reference::Magnetic => d + self.declination_deg,
        };
        let t = t.rem_euclid(360.0);
        // rem_euclid can round up to 360.0 for tiny negatives.
        if t >= 360.0 { 0.0 } else { t }
    }

    /// The reading as a validated sample from `source`, stamped with the sensor's time when it
    /// sent one and it is within `max_skew_s` of `now` (a sensor clock far off is ignored, the
    /// node then stamps on receipt), else with `now`.
    pub fn apply(
        &self,
        r: &Reading,
        source: &str,
        now: Time,
        max_skew_s: f64,
    ) -> std::result::Result<WindSample, Reject> {
        let stamp = r
            .epoch_s
            .filter(|e| (now.as_secs_f64() - e).abs() <= max_skew_s)
            .map(Time::from_secs_f64)
            .unwrap_or(now);
        let sample = WindSample {
            stamp,
            speed_mps: r.speed_mps,
            direction_from_deg: self.true_direction_deg(r),
            gust_mps: r.gust_mps,
            source: source.to_string(),
        };
        sample
            .validate()
            .map_err(|e| Reject::invalid(e.to_string()))?;
        Ok(sample)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_by_reference() {
        let m = Mounting::new(90.0, -12.5, Some(3.0)).expect("valid");
        let r = |d, reference| Reading::new(1.0, Some(d), reference);
        assert_eq!(m.true_direction_deg(&r(300.0, Reference::Sensor)), 30.0);
        assert_eq!(m.true_direction_deg(&r(300.0, Reference::True)), 300.0);
        assert_eq!(m.true_direction_deg(&r(5.0, Reference::Magnetic)), 352.5);
        assert_eq!(
            m.true_direction_deg(&Reading::new(0.01, None, Reference::Sensor)),
            0.0
        );
        let tiny = Mounting::new(-1e-17, 0.0, None).expect("valid");
        assert!(tiny.true_direction_deg(&r(0.0, Reference::Sensor)) < 360.0);
    }

    #[test]
    fn bad_settings_named() {
        let e = Mounting::new(f64::NAN, 0.0, None).expect_err("nan");
        assert!(e.to_string().starts_with("north_offset_deg "), "{e}");
        let e = Mounting::new(0.0, 400.0, None).expect_err("400");
        assert!(e.to_string().starts_with("declination_deg "), "{e}");
        let e = Mounting::new(0.0, 0.0, Some(-1.0)).expect_err("-1");
        assert!(e.to_string().starts_with("height_m "), "{e}");
    }

    #[test]
    fn stamp_from_sensor_only_when_close() {
        let m = Mounting::default();
        let now = Time::from_secs_f64(1_700_000_000.0);
        let mut r = Reading::new(2.0, Some(10.0), Reference::Sensor);
        r.epoch_s = Some(1_700_000_000.0 - 3.0);
        assert_eq!(
            m.apply(&r, "a", now, 30.0).expect("ok").stamp.sec,
            1_699_999_997
        );
        r.epoch_s = Some(1_000_000_000.0);
        assert_eq!(m.apply(&r, "a", now, 30.0).expect("ok").stamp, now);
        // Found by the ecowitt fuzz target: an upload dated in the year 0 (before i32 seconds).
        r.epoch_s = crate::ecowitt::parse_dateutc("0000-01-01 00:00:00");
        assert_eq!(m.apply(&r, "a", now, 30.0).expect("ok").stamp, now);
    }
}
