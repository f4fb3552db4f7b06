//! Motion along the launcher up to tip-off: the exact form of report eq. (C1).
//!
//! Report eq. (C1), `Vtip ≈ sqrt(2·Yl·(Ft/Mt − g))`, assumes: drag neglected (low speed on the
//! launcher), friction neglected, the lift-off mass `Mt` constant (little propellant burns on the
//! launcher), and an average thrust `Ft` on the launcher. [`Motor::launcher_exit`] keeps those
//! assumptions but integrates the real thrust curve exactly instead of using an average, and
//! reports two averages: the distance-average over the launcher, the `Ft` the estimator uses in
//! (C1) (it makes (C1) exact for any curve), and the time-average over the time spent moving,
//! the other reading of the report's words (lower when the thrust rises on the launcher). For a
//! constant-thrust motor they are equal and (C1) is exact with either.

use serde::Serialize;

use super::Motor;
use crate::error::require_positive;
use crate::{Error, G0_MPS2, Result};

/// The rocket at the end of a vertical launcher (tip-off).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LauncherExit {
    /// Time after ignition at which the rocket has travelled the launcher length, s.
    pub time_s: f64,
    /// Speed at the end of the launcher, m/s (the report's Vtip).
    pub speed_mps: f64,
    /// Time-average of the thrust from the start of motion to exit, N (the report's Ft).
    pub average_thrust_n: f64,
    /// Distance-average of the thrust over the launcher, N: `m·(v²/(2L) + g)`, the constant
    /// thrust that gives the exact exit speed through (C1) (work–energy). For a thrust rising
    /// on the launcher it exceeds the time-average, which makes (C1) read low (by up to ~25 %
    /// for black-powder spikes).
    pub distance_average_thrust_n: f64,
    /// Time after ignition at which the rocket started to move (thrust first exceeded the
    /// weight, or last exceeded it after falling back onto the pad), s.
    pub start_time_s: f64,
}

/// State of the rocket on the launcher within one linear thrust segment, as polynomials of the
/// time `u` since the segment's reference instant: `x(u) = x0 + v0·u + a0·u²/2 + j·u³/6`.
#[derive(Debug, Clone, Copy)]
struct Cubic {
    x0: f64,
    v0: f64,
    a0: f64,
    j: f64,
}

impl Cubic {
    fn x(&self, u: f64) -> f64 {
        self.x0 + u * (self.v0 + u * (0.5 * self.a0 + u * self.j / 6.0))
    }

    fn v(&self, u: f64) -> f64 {
        self.v0 + u * (self.a0 + 0.5 * self.j * u)
    }

    /// Roots of `v(u) = 0` strictly inside `(0, end)`, ascending (at most two).
    fn velocity_roots(&self, end: f64) -> ([f64; 2], usize) {
        let (a, b, c) = (0.5 * self.j, self.a0, self.v0);
        let mut roots = [f64::NAN; 2];
        let mut n = 0;
        let mut push = |r: f64| {
            if r > 0.0 && r < end {
                roots[n] = r;
                n += 1;
            }
        };
        let [lo, hi] = crate::roots::quadratic(a, b, c);
        push(lo);
        if hi != lo {
            push(hi);
        }
        (roots, n)
    }

    /// The `u` in `[lo, hi]` where `x(u) = target`, for `x` monotonic on the interval with the
    /// target between `x(lo)` and `x(hi)`: Newton steps kept inside a shrinking bracket.
    fn solve_x(&self, target: f64, lo: f64, hi: f64) -> f64 {
        let increasing = self.x(hi) >= self.x(lo);
        crate::roots::newton_bracketed(
            |u| (self.x(u) - target, self.v(u)),
            lo,
            hi,
            increasing,
            1e-15,
        )
    }
}

/// What happened to the rocket within a stretch of a segment.
enum Event {
    /// It reached the launcher's end at `u`.
    Exit(f64),
    /// It slid back onto the pad at `u` (thrust fell below the weight early on).
    Landed(f64),
    /// Neither; the state at the end of the stretch.
    Continue { x: f64, v: f64 },
}

/// Follows the cubic over `[0, end]`, splitting where the velocity changes sign so that `x` is
/// monotonic on each piece.
fn advance(c: &Cubic, end: f64, launcher_m: f64) -> Event {
    let (roots, n) = c.velocity_roots(end);
    let mut lo = 0.0;
    for hi in roots[..n].iter().copied().chain(std::iter::once(end)) {
        let (x_lo, x_hi) = (c.x(lo), c.x(hi));
        if x_hi >= launcher_m && x_hi > x_lo {
            return Event::Exit(c.solve_x(launcher_m, lo, hi));
        }
        if x_hi <= 0.0 && x_hi < x_lo {
            let u = if x_lo <= 0.0 {
                lo
            } else {
                c.solve_x(0.0, lo, hi)
            };
            return Event::Landed(u);
        }
        lo = hi;
    }
    Event::Continue {
        x: c.x(end),
        v: c.v(end),
    }
}

impl Motor {
    /// Leaves a vertical launcher of length `launcher_m` with a rocket of lift-off mass
    /// `liftoff_mass_kg`: report eq. (C1), integrated exactly.
    ///
    /// Assumptions, as in (C1): no drag, no friction, constant mass (the lift-off mass), vertical
    /// launcher. The rocket sits on the pad until the thrust exceeds its weight `m·g`; should the
    /// thrust drop below the weight and the rocket slide back to the pad, it sits again. Thrust is
    /// linear between the curve's points, so within each segment the position is a cubic in time,
    /// solved exactly (Newton inside a bracket, to machine precision): no step size.
    ///
    /// Returns the exit time, the exact exit speed, the distance-averaged thrust over the
    /// launcher (the `Ft` of (C1) that gives that speed) and the time-averaged thrust between the
    /// start of motion and exit. For a constant-thrust motor both averages are the thrust and the
    /// speed is `sqrt(2·L·(F/m − g))`.
    ///
    /// # Errors
    /// - `launcher_m` or `liftoff_mass_kg` not finite and positive;
    /// - `liftoff_mass_kg`: the thrust never exceeds the weight;
    /// - `launcher_m`: the rocket has not reached the launcher's end when the motor burns out.
    pub fn launcher_exit(&self, launcher_m: f64, liftoff_mass_kg: f64) -> Result<LauncherExit> {
        require_positive("launcher_m", "m", launcher_m)?;
        require_positive("liftoff_mass_kg", "kg", liftoff_mass_kg)?;
        let m = liftoff_mass_kg;
        let weight_n = m * G0_MPS2;
        if self.peak_thrust_n() <= weight_n {
            return Err(Error::out_of_range(
                "liftoff_mass_kg",
                format!(
                    "must be < {:.4} kg for motor '{}' (peak thrust {} N) to lift off",
                    self.peak_thrust_n() / G0_MPS2,
                    self.designation,
                    self.peak_thrust_n()
                ),
                m,
            ));
        }

        let points = self.curve.points();
        let (mut x, mut v) = (0.0_f64, 0.0_f64);
        let mut start_s: Option<f64> = None;
        for w in points.windows(2) {
            let ((ta, fa), (tb, fb)) = (w[0], w[1]);
            let span = tb - ta;
            let slope = (fb - fa) / span;
            // Local time within the segment at which the current stretch starts.
            let mut tau = 0.0;
            // Thrust is linear within a segment and crosses the weight at most once, so a
            // segment holds at most a landing and a restart; the bound only guards termination.
            for _ in 0..8 {
                if tau >= span {
                    break;
                }
                if start_s.is_none() {
                    // On the pad: wait for F > m·g (or F = m·g and rising).
                    if fa + slope * tau <= weight_n {
                        if slope > 0.0 && fb > weight_n {
                            tau = tau.max((weight_n - fa) / slope);
                        } else {
                            break;
                        }
                    }
                    start_s = Some(ta + tau);
                    x = 0.0;
                    v = 0.0;
                }
                let mut a0 = (fa + slope * tau) / m - G0_MPS2;
                if x == 0.0 && v == 0.0 {
                    // Leaving the pad: F >= m·g here, whatever the rounding of the crossing time.
                    a0 = a0.max(0.0);
                }
                let cubic = Cubic {
                    x0: x,
                    v0: v,
                    a0,
                    j: slope / m,
                };
                match advance(&cubic, span - tau, launcher_m) {
                    Event::Exit(u) => {
                        let time_s = ta + tau + u;
                        let start = start_s.unwrap_or(0.0);
                        let average_thrust_n =
                            (self.impulse_at(time_s) - self.impulse_at(start)) / (time_s - start);
                        let speed_mps = cubic.v(u);
                        return Ok(LauncherExit {
                            time_s,
                            speed_mps,
                            average_thrust_n,
                            distance_average_thrust_n: m
                                * (speed_mps * speed_mps / (2.0 * launcher_m) + G0_MPS2),
                            start_time_s: start,
                        });
                    }
                    Event::Landed(u) => {
                        // Back on the pad; the next pass waits for the thrust to exceed the
                        // weight again, later in this segment or in a following one.
                        tau += u;
                        start_s = None;
                        x = 0.0;
                        v = 0.0;
                    }
                    Event::Continue { x: x1, v: v1 } => {
                        x = x1;
                        v = v1;
                        tau = span;
                    }
                }
            }
        }
        if start_s.is_none() {
            return Err(Error::out_of_range(
                "liftoff_mass_kg",
                format!(
                    "is too heavy for motor '{}': its thrust exceeds the weight only briefly and the rocket falls back onto the pad",
                    self.designation
                ),
                m,
            ));
        }
        Err(Error::out_of_range(
            "launcher_m",
            format!(
                "must be < {:.4} m, the distance a {} kg rocket travels before motor '{}' burns out at {} s",
                x,
                m,
                self.designation,
                self.burn_time_s()
            ),
            launcher_m,
        ))
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::motor::{Catalog, report_validation_motor};

    /// Brute force: semi-analytic fixed step (velocity Verlet with the thrust sampled at both
    /// ends of the step), pad hold-down, `n` steps per second.
    fn brute_force(motor: &Motor, launcher_m: f64, m: f64, dt: f64) -> Option<(f64, f64)> {
        let (mut t, mut x, mut v) = (0.0, 0.0, 0.0);
        let accel = |t: f64| motor.thrust_at(t) / m - G0_MPS2;
        while t < motor.burn_time_s() {
            let (a0, a1) = (accel(t), accel(t + dt));
            let x_new = x + v * dt + dt * dt * (2.0 * a0 + a1) / 6.0;
            let v_new = v + 0.5 * (a0 + a1) * dt;
            if x_new >= launcher_m {
                // Linear interpolation inside the last step.
                let frac = (launcher_m - x) / (x_new - x);
                return Some((t + frac * dt, v + frac * (v_new - v)));
            }
            if x_new <= 0.0 {
                x = 0.0;
                v = 0.0;
            } else {
                x = x_new;
                v = v_new;
            }
            t += dt;
        }
        None
    }

    #[test]
    fn constant_thrust_exit_is_exact() {
        let motor = report_validation_motor();
        for (launcher_m, m) in [(0.914, 0.00986), (1.83, 0.00986), (0.5, 0.02), (0.01, 0.3)] {
            let exit = motor
                .launcher_exit(launcher_m, m)
                .expect("leaves the launcher");
            let accel = 3.8 / m - G0_MPS2;
            let speed = (2.0 * launcher_m * accel).sqrt();
            assert!(
                ((exit.speed_mps - speed) / speed).abs() < 1e-12,
                "{exit:?} vs {speed}"
            );
            assert!(((exit.time_s - speed / accel) / exit.time_s).abs() < 1e-12);
            assert!((exit.average_thrust_n - 3.8).abs() < 1e-12);
            assert!((exit.distance_average_thrust_n - 3.8).abs() < 1e-9);
            assert_eq!(exit.start_time_s, 0.0);
        }
    }

    #[test]
    fn real_curves_match_brute_force_within_half_percent() {
        let catalog = Catalog::bundled();
        let cases = [
            ("1/2A3T", None, 0.914, 0.00986),
            ("1/2A3T", None, 1.83, 0.00986),
            ("C6", None, 1.0, 0.060),
            ("D12", None, 1.5, 0.150),
            ("A8", None, 0.914, 0.040),
            ("H128W", None, 1.8, 1.2),
            ("G80", Some("CTI"), 1.5, 0.8),
            ("M1670", None, 5.0, 20.0),
        ];
        for (name, mfr, launcher_m, m) in cases {
            let motor = catalog.find(name, mfr).expect("bundled");
            let exit = motor
                .launcher_exit(launcher_m, m)
                .expect("leaves the launcher");
            let (t_bf, v_bf) =
                brute_force(motor, launcher_m, m, 1e-6).expect("brute force leaves too");
            // The brief asks for 0.5 %; the exact integration agrees with a 1 µs-step brute
            // force to about 1e-11, so hold it to 1e-6 to catch real regressions.
            assert!(
                ((exit.speed_mps - v_bf) / v_bf).abs() < 1e-6,
                "{name}: {exit:?} vs v {v_bf}"
            );
            assert!(
                ((exit.time_s - t_bf) / t_bf).abs() < 1e-6,
                "{name}: {exit:?} vs t {t_bf}"
            );
            // (C1) with the distance-averaged thrust is exact; with the time-average it is the
            // report's approximation (it reads low here: thrust rises on the launcher).
            let c1 = |f: f64| (2.0 * launcher_m * (f / m - G0_MPS2)).sqrt();
            assert!(
                (c1(exit.distance_average_thrust_n) - exit.speed_mps).abs() < 1e-9 * exit.speed_mps,
                "{name}"
            );
            assert!(
                c1(exit.average_thrust_n) < exit.speed_mps,
                "{name}: {exit:?}"
            );
            assert!(exit.average_thrust_n > m * G0_MPS2);
            // Time-average by brute force, from the start of motion to exit.
            let n = 100_000;
            let span = exit.time_s - exit.start_time_s;
            let mean = (0..n)
                .map(|k| motor.thrust_at(exit.start_time_s + span * (k as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            assert!(
                (mean - exit.average_thrust_n).abs() < 1e-4 * mean,
                "{name}: {mean} vs {exit:?}"
            );
        }
    }

    #[test]
    fn hold_down_waits_for_thrust_above_weight() {
        // Ramp 0 → 20 N over 1 s: a 1 kg rocket starts when F = m·g, at t = g/20.
        let motor = Motor::constant("ramp", 1.0, 1.0, 2.0, 0.5, 0.05, 0.3)
            .map(|mut m| {
                m.curve =
                    crate::motor::ThrustCurve::new(vec![(1.0, 20.0), (2.0, 20.0)]).expect("valid");
                m
            })
            .expect("valid");
        let exit = motor.launcher_exit(0.5, 1.0).expect("leaves");
        assert!(
            (exit.start_time_s - G0_MPS2 / 20.0).abs() < 1e-12,
            "{exit:?}"
        );
        let (t_bf, v_bf) = brute_force(&motor, 0.5, 1.0, 1e-6).expect("leaves");
        assert!(
            (exit.time_s - t_bf).abs() < 1e-4 && (exit.speed_mps - v_bf).abs() / v_bf < 1e-3,
            "{exit:?} {t_bf} {v_bf}"
        );
    }

    #[test]
    fn falls_back_then_lifts_off_again() {
        // A spike above the weight, a dip below it (the rocket rises a little and falls back),
        // then a sustained thrust above it. Like the ignition spike of A8_..0897 with a heavy rocket.
        let curve = crate::motor::ThrustCurve::new(vec![
            (0.01, 15.0),
            (0.02, 2.0),
            (0.2, 2.0),
            (0.25, 20.0),
            (1.0, 20.0),
            (1.01, 0.0),
        ])
        .expect("valid");
        let mut motor = report_validation_motor();
        motor.curve = curve;
        let exit = motor.launcher_exit(1.0, 1.0).expect("leaves");
        let (t_bf, v_bf) = brute_force(&motor, 1.0, 1.0, 1e-6).expect("leaves");
        assert!(exit.start_time_s > 0.2, "restarted after the dip: {exit:?}");
        assert!(
            (exit.time_s - t_bf).abs() / t_bf < 1e-3,
            "{exit:?} vs {t_bf}"
        );
        assert!(
            (exit.speed_mps - v_bf).abs() / v_bf < 1e-3,
            "{exit:?} vs {v_bf}"
        );
    }

    #[test]
    fn never_leaving_is_an_error_naming_the_field() {
        let motor = report_validation_motor();
        // Too heavy: 3.8 N lifts at most 0.387 kg.
        let err = motor.launcher_exit(1.0, 0.5).expect_err("too heavy");
        assert!(
            matches!(err, Error::OutOfRange { ref field, .. } if field == "liftoff_mass_kg"),
            "{err}"
        );
        assert!(err.to_string().contains("1/2A3-const"), "{err}");
        // Burns out on a 100 m launcher.
        let err = motor.launcher_exit(100.0, 0.00986).expect_err("too long");
        assert!(
            matches!(err, Error::OutOfRange { ref field, value, .. } if field == "launcher_m" && value == 100.0),
            "{err}"
        );
        assert!(err.to_string().contains("burns out"), "{err}");
        for bad in [0.0, -1.0, f64::NAN] {
            assert!(motor.launcher_exit(bad, 0.01).is_err());
            assert!(motor.launcher_exit(1.0, bad).is_err());
        }
    }

    #[test]
    fn launcher_exit_is_cheap_enough_to_call_often() {
        // No timing assertion (machines vary); this is the loop a bench would time, kept simple.
        let catalog = Catalog::bundled();
        let motor = catalog.find("C6", None).expect("bundled");
        let started = std::time::Instant::now();
        let mut sum = 0.0;
        for k in 0..10_000 {
            let exit = motor
                .launcher_exit(0.5 + 1e-4 * k as f64, 0.05)
                .expect("leaves");
            sum += exit.speed_mps;
        }
        assert!(sum.is_finite() && sum > 0.0);
        eprintln!(
            "launcher_exit: {:?} per call ({} build)",
            started.elapsed() / 10_000,
            if cfg!(debug_assertions) {
                "debug"
            } else {
                "optimised"
            }
        );
    }

    proptest! {
        #[test]
        fn heavier_rocket_leaves_slower(
            motor_index in 0usize..16,
            launcher_m in 0.3f64..2.0,
            mass_fraction in 0.05f64..0.5,
            extra in 1.001f64..2.0,
        ) {
            let catalog = Catalog::bundled();
            let motors = catalog.motors();
            let motor = &motors[motor_index % motors.len()];
            // A lift-off mass the motor can lift: a fraction of peak thrust / g.
            let light = mass_fraction * motor.average_thrust_n() / G0_MPS2;
            let heavy = light * extra;
            let a = motor.launcher_exit(launcher_m, light);
            let b = motor.launcher_exit(launcher_m, heavy);
            prop_assume!(a.is_ok() && b.is_ok());
            let (a, b) = (a.expect("checked"), b.expect("checked"));
            prop_assert!(b.speed_mps < a.speed_mps, "{a:?} vs {b:?}");
            prop_assert!(b.time_s > a.time_s);
        }
    }
}
