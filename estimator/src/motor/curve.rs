//! Piecewise-linear thrust curves.

use serde::Serialize;

use crate::{Error, Result};

/// A thrust-time curve: points `(t_s, thrust_n)` joined by straight lines, thrust 0 before the
/// first point and after the last.
///
/// Invariants (checked by [`ThrustCurve::new`]):
/// - the first point is at `t = 0`; as in RASP, a `(0, 0)` point is inserted when the data start
///   later;
/// - times strictly increase, thrusts are finite and `>= 0`;
/// - at least one point after `t = 0`, and a positive total impulse.
///
/// A first point `(0, F)` with `F > 0` is a vertical rise at ignition, and a last point with
/// `F > 0` a vertical drop at burnout; the generic constant-thrust motor is the two points
/// `(0, F), (tb, F)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustCurve {
    points: Vec<(f64, f64)>,
    /// Impulse delivered from `t = 0` up to each point, N·s (trapezoid rule, exact for the
    /// piecewise-linear curve).
    #[serde(skip)]
    cumulative_ns: Vec<f64>,
    #[serde(skip)]
    peak_n: f64,
}

impl ThrustCurve {
    /// Builds a curve from `(t_s, thrust_n)` points, inserting the implicit `(0, 0)` start when
    /// the first time is after 0. Errors name the offending point (`curve.points[i]`) and value.
    pub fn new(mut points: Vec<(f64, f64)>) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::invalid(
                "curve.points",
                "a thrust curve needs at least one point after t = 0",
            ));
        }
        for (i, &(t, f)) in points.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0) {
                return Err(Error::out_of_range(
                    format!("curve.points[{i}].t_s"),
                    "must be a finite time >= 0 s",
                    t,
                ));
            }
            if !(f.is_finite() && f >= 0.0) {
                return Err(Error::out_of_range(
                    format!("curve.points[{i}].thrust_n"),
                    "must be a finite thrust >= 0 N",
                    f,
                ));
            }
            if i > 0 && t <= points[i - 1].0 {
                return Err(Error::out_of_range(
                    format!("curve.points[{i}].t_s"),
                    format!(
                        "must be after the previous point's {} s (times strictly increase)",
                        points[i - 1].0
                    ),
                    t,
                ));
            }
        }
        if points[0].0 > 0.0 {
            points.insert(0, (0.0, 0.0));
        }
        if points.len() < 2 {
            return Err(Error::invalid(
                "curve.points",
                "a thrust curve needs at least one point after t = 0",
            ));
        }
        let mut cumulative_ns = Vec::with_capacity(points.len());
        let mut acc = 0.0;
        cumulative_ns.push(0.0);
        for w in points.windows(2) {
            acc += 0.5 * (w[1].0 - w[0].0) * (w[0].1 + w[1].1);
            cumulative_ns.push(acc);
        }
        if acc.is_nan() || acc <= 0.0 {
            return Err(Error::out_of_range(
                "curve.total_impulse_ns",
                "must be > 0 N·s (all thrusts are zero)",
                acc,
            ));
        }
        let peak_n = points.iter().map(|p| p.1).fold(0.0, f64::max);
        Ok(Self {
            points,
            cumulative_ns,
            peak_n,
        })
    }

    /// The points, starting at `t = 0`.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Time of the last point, s (the RASP burn time).
    pub fn last_time_s(&self) -> f64 {
        self.points[self.points.len() - 1].0
    }

    /// Total impulse, N·s (trapezoid rule over the points).
    pub fn total_impulse_ns(&self) -> f64 {
        self.cumulative_ns[self.cumulative_ns.len() - 1]
    }

    /// Largest thrust of the curve, N.
    pub fn peak_thrust_n(&self) -> f64 {
        self.peak_n
    }

    /// Index `i` of the segment `[points[i], points[i+1]]` holding `t`, for `0 <= t < last`.
    fn segment(&self, t_s: f64) -> usize {
        // Number of points at or before t, minus one; t >= 0 = points[0].0 so it is >= 0.
        let i = self
            .points
            .partition_point(|p| p.0 <= t_s)
            .saturating_sub(1);
        i.min(self.points.len() - 2)
    }

    /// Thrust at time `t_s` (s after ignition), N: linear interpolation, 0 before 0 and after
    /// the last point (the last point itself gives its own thrust).
    pub fn thrust_at(&self, t_s: f64) -> f64 {
        let last = self.last_time_s();
        if !(t_s >= 0.0 && t_s <= last) {
            return 0.0;
        }
        let i = self.segment(t_s);
        let (t0, f0) = self.points[i];
        let (t1, f1) = self.points[i + 1];
        f0 + (f1 - f0) * (t_s - t0) / (t1 - t0)
    }

    /// Impulse delivered from ignition up to `t_s`, N·s: `∫₀ᵗ F dt`, exact for the
    /// piecewise-linear curve. 0 before ignition, the total after burnout.
    pub fn impulse_at(&self, t_s: f64) -> f64 {
        if t_s.is_nan() || t_s <= 0.0 {
            return 0.0;
        }
        if t_s >= self.last_time_s() {
            return self.total_impulse_ns();
        }
        let i = self.segment(t_s);
        let (t0, f0) = self.points[i];
        self.cumulative_ns[i] + 0.5 * (t_s - t0) * (f0 + self.thrust_at(t_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_without_zero_start_gets_one() {
        let c = ThrustCurve::new(vec![(0.1, 10.0), (0.3, 0.0)]).expect("valid");
        assert_eq!(c.points(), &[(0.0, 0.0), (0.1, 10.0), (0.3, 0.0)]);
        assert!((c.total_impulse_ns() - (0.5 * 0.1 * 10.0 + 0.5 * 0.2 * 10.0)).abs() < 1e-12);
        assert_eq!(c.last_time_s(), 0.3);
        assert_eq!(c.peak_thrust_n(), 10.0);
    }

    #[test]
    fn thrust_at_interpolates_and_is_zero_outside() {
        let c = ThrustCurve::new(vec![(0.1, 10.0), (0.3, 0.0)]).expect("valid");
        assert_eq!(c.thrust_at(-0.01), 0.0);
        assert_eq!(c.thrust_at(0.0), 0.0);
        assert!((c.thrust_at(0.05) - 5.0).abs() < 1e-12);
        assert_eq!(c.thrust_at(0.1), 10.0);
        assert!((c.thrust_at(0.2) - 5.0).abs() < 1e-12);
        assert_eq!(c.thrust_at(0.3), 0.0);
        assert_eq!(c.thrust_at(0.31), 0.0);
        assert_eq!(c.thrust_at(f64::NAN), 0.0);
    }

    #[test]
    fn step_curve_holds_thrust_between_ends() {
        let c = ThrustCurve::new(vec![(0.0, 3.8), (0.325, 3.8)]).expect("valid");
        assert_eq!(c.thrust_at(0.0), 3.8);
        assert_eq!(c.thrust_at(0.2), 3.8);
        assert_eq!(c.thrust_at(0.325), 3.8);
        assert_eq!(c.thrust_at(0.3251), 0.0);
        assert!((c.total_impulse_ns() - 3.8 * 0.325).abs() < 1e-15);
    }

    #[test]
    fn impulse_at_is_running_integral() {
        let c = ThrustCurve::new(vec![(0.1, 10.0), (0.2, 6.0), (0.3, 0.0)]).expect("valid");
        let n = 30_000;
        let mut acc = 0.0;
        for k in 0..n {
            let (a, b) = (0.3 * k as f64 / n as f64, 0.3 * (k + 1) as f64 / n as f64);
            acc += 0.5 * (b - a) * (c.thrust_at(a) + c.thrust_at(b));
            if k % 997 == 0 {
                assert!((c.impulse_at(b) - acc).abs() < 1e-9, "at {b}");
            }
        }
        assert_eq!(c.impulse_at(-1.0), 0.0);
        assert_eq!(c.impulse_at(5.0), c.total_impulse_ns());
    }

    #[test]
    fn bad_curves_name_the_point() {
        let cases: [(Vec<(f64, f64)>, &str); 6] = [
            (vec![], "curve.points"),
            (vec![(0.0, 1.0)], "curve.points"),
            (vec![(0.1, 1.0), (0.1, 2.0)], "curve.points[1].t_s"),
            (vec![(0.1, -1.0)], "curve.points[0].thrust_n"),
            (vec![(f64::NAN, 1.0)], "curve.points[0].t_s"),
            (vec![(0.1, 0.0), (0.2, 0.0)], "curve.total_impulse_ns"),
        ];
        for (points, field) in cases {
            let err = ThrustCurve::new(points.clone()).expect_err("invalid");
            assert!(err.to_string().starts_with(field), "{points:?}: {err}");
        }
    }
}
