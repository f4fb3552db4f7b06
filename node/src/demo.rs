//! The demo's synthetic gusty anemometer and its live table. Pure: time in, samples and lines out.

use tipoff_msgs::{LaunchAdvice, Time, WindSample};

/// A deterministic gusty wind: a mean that drifts slowly, a veering direction, and gust bursts.
#[derive(Clone, Debug)]
pub struct SyntheticAnemometer {
    /// Mean speed (m/s).
    pub mean_mps: f64,
    /// Mean direction, FROM (deg).
    pub from_deg: f64,
    state: u64,
}

impl SyntheticAnemometer {
    /// A wind of `mean_mps` from `from_deg`, with a fixed seed.
    pub fn new(mean_mps: f64, from_deg: f64) -> Self {
        Self {
            mean_mps,
            from_deg,
            state: 0x9e37_79b9_7f4a_7c15,
        }
    }

    /// Uniform in [0, 1) (xorshift64*, enough for a demo).
    fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let x = self.state.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The sample at `t_s` seconds into the demo, stamped `stamp`.
    pub fn sample(&mut self, t_s: f64, stamp: Time) -> WindSample {
        use std::f64::consts::TAU;
        let drift = 0.35 * self.mean_mps * (TAU * t_s / 40.0).sin();
        let turbulence = 0.6 * (self.uniform() - 0.5);
        let speed = (self.mean_mps + drift + turbulence).max(0.0);
        let burst = if self.uniform() < 0.06 {
            1.5 + 2.0 * self.uniform()
        } else {
            0.5 * self.uniform()
        };
        let direction =
            (self.from_deg + 20.0 * (TAU * t_s / 55.0).sin() + 4.0 * (self.uniform() - 0.5))
                .rem_euclid(360.0);
        WindSample {
            stamp,
            speed_mps: speed,
            direction_from_deg: direction,
            gust_mps: Some(speed + burst),
            source: "demo-anemometer".into(),
        }
    }
}

/// The table header.
pub fn table_header() -> String {
    format!(
        "{:>5} {:>6} {:>6} {:>5} {:>6} {:>7} {:>6} {:>7} {:>5}  {}",
        "seq", "wind", "from", "gust", "tilt", "toward", "crit", "apogee", "", "reasons"
    ) + "\n"
        + &format!(
            "{:>5} {:>6} {:>6} {:>5} {:>6} {:>7} {:>6} {:>7} {:>5}  {}",
            "", "m/s", "deg", "m/s", "deg", "deg", "m/s", "m", "", ""
        )
}

/// One table row for an advice.
pub fn table_row(a: &LaunchAdvice) -> String {
    format!(
        "{:>5} {:>6.2} {:>6.1} {:>5.1} {:>6.2} {:>7.1} {:>6.2} {:>7.1} {:>5}  {}",
        a.seq,
        a.wind_speed_mps,
        a.wind_from_deg,
        a.gust_mps,
        a.tilt_deg,
        a.tilt_azimuth_deg,
        a.critical_wind_mps,
        a.ymax_tilted_m,
        if a.go { "GO" } else { "NO-GO" },
        a.reasons.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthetic_samples_valid_and_gusty() {
        let mut a = SyntheticAnemometer::new(4.0, 270.0);
        let samples: Vec<_> = (0..400)
            .map(|i| a.sample(f64::from(i) * 0.5, Time::ZERO))
            .collect();
        for s in &samples {
            s.validate().expect("valid sample");
            assert!(s.gust_mps.expect("gust") >= s.speed_mps);
        }
        let max = samples.iter().map(|s| s.speed_mps).fold(0.0, f64::max);
        let min = samples
            .iter()
            .map(|s| s.speed_mps)
            .fold(f64::INFINITY, f64::min);
        assert!(max - min > 2.0, "the wind varies: {min}..{max}");
    }
}
