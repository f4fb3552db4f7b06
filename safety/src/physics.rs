//! The oracle's own physics: the tip-off velocity, the sign of the static margin and the critical
//! wind speed, computed from the rocket, the motor's thrust points, the launcher and the limits
//! by a code path of its own.
//!
//! Nothing here calls the estimator's estimate functions (`estimates`, `stability`,
//! `large_angle`, `advice`, `Motor::launcher_exit`, `Rocket::body_planform` and the like). From
//! the estimator it takes the plain data only: the rocket's dimensions, the motor's thrust points
//! and masses, the limits, the nose profile `NoseShape::radius_at` (the shape's definition), and
//! the loaded CG through `Rocket::liftoff` (the rocket's mass data: the CG its file pins, or the
//! airframe and motor combined; an input of the physics, not an estimate of it).
//!
//! - **Tip-off velocity** (report eq. C1 = B5, "Vtip ≈ sqrt(2·Yl·(Ft/Mt − g))", with our reading
//!   of `Ft` as the thrust averaged over the launcher's *length*, which makes C1 the exact speed
//!   at the end of a frictionless, drag-free launcher at constant mass): the motion on the
//!   launcher integrated in time with classical Runge–Kutta (RK4) steps of at most
//!   [`TIP_OFF_STEP_S`], each thrust segment cut into whole steps (the thrust is linear within a
//!   step, so RK4 is exact there), the rocket held on the pad until the thrust exceeds its
//!   weight, and the exit located by bisection of the last step.
//! - **Static margin** (Barrowman, the report's Appendix A): `CNα` and Cp of the nose (volume by
//!   Simpson's rule over the profile), a conical transition and every fin set (the rocket's
//!   `fins` and its `extra_fins`, such as an imported design's canards) with the fin–body
//!   interference factor, summed; margin `(Cp − Cg)/d`, `d` the nose diameter.
//! - **Critical wind speed** (report eq. B4, "Vw_max = tan(α_max)·Vtip"), with the choice
//!   documented in `docs/physics.md`: `α_max = min(limit, α_crit)`, `α_crit` the smallest angle of
//!   attack at which the large-angle model's pitching moment stops restoring (Appendix A,
//!   "Dynamic Normal Force Coefficient"): found by a 0.05° scan of the moment and bisection.

use tipoff_estimator::advice::Limits;
use tipoff_estimator::motor::Motor;
use tipoff_estimator::rocket::{Fins, Rocket};

/// Standard gravity (m/s²), by definition.
const G_MPS2: f64 = 9.806_65;

/// Largest time step of the tip-off integration (s).
pub const TIP_OFF_STEP_S: f64 = 1e-4;

/// Step of the scan for `α_crit` (rad): 0.05°.
const ALPHA_SCAN_STEP_RAD: f64 = 0.05 * std::f64::consts::PI / 180.0;

/// Intervals of the Simpson rule over the nose (even).
const NOSE_INTERVALS: u32 = 2000;

/// The oracle's figures for one rocket, motor, launcher and set of limits.
#[derive(Clone, Debug, PartialEq)]
pub struct PadPhysics {
    /// Motor designation.
    pub motor: String,
    /// Lift-off mass (kg): airframe plus loaded motor.
    pub liftoff_mass_kg: f64,
    /// Loaded CG (m from the nose tip).
    pub cg_m: f64,
    /// Barrowman total `CNα` (1/rad).
    pub cna_per_rad: f64,
    /// Barrowman Cp (m from the nose tip).
    pub cp_m: f64,
    /// Static margin (cal), positive when stable.
    pub static_margin_cal: f64,
    /// Tip-off velocity (m/s), eq. (C1) integrated.
    pub v_tip_mps: f64,
    /// Time after ignition of tip-off (s).
    pub t_tip_s: f64,
    /// `α_crit` of the large-angle model (deg).
    pub alpha_crit_deg: f64,
    /// The α used: `min(limit, α_crit)` (deg).
    pub alpha_used_deg: f64,
    /// Critical wind speed `tan(α_used)·Vtip` (m/s), eq. (B4).
    pub critical_wind_mps: f64,
}

impl PadPhysics {
    /// The oracle's figures, or why it cannot give them (the rocket never leaves the launcher,
    /// a mass or dimension is unusable). `rocket` is the rocket as the advisor uses it (fin span
    /// and CG overrides applied).
    pub fn new(
        rocket: &Rocket,
        motor: &Motor,
        launcher_m: f64,
        limits: &Limits,
    ) -> Result<Self, String> {
        pad_physics(rocket, motor, launcher_m, limits)
    }
}

/// [`PadPhysics::new`] (a function of its own so that mutation testing reaches it).
fn pad_physics(
    rocket: &Rocket,
    motor: &Motor,
    launcher_m: f64,
    limits: &Limits,
) -> Result<PadPhysics, String> {
    if !(launcher_m.is_finite() && launcher_m > 0.0) {
        return Err(format!("launcher_m must be > 0 m, got {launcher_m}"));
    }
    let mass = rocket.mass.airframe_mass_kg + motor.total_mass_kg;
    if !(mass.is_finite() && mass > 0.0) {
        return Err(format!("lift-off mass must be > 0 kg, got {mass}"));
    }
    let cg = rocket
        .liftoff(motor)
        .map_err(|e| format!("loaded CG: {e}"))?
        .cg_m;
    let aero = Aero::of(rocket);
    let (cna, cp) = aero.total();
    let margin = (cp - cg) / rocket.nose.diameter_m;
    let (v_tip, t_tip) = tip_off(motor.curve.points(), mass, launcher_m)?;
    let alpha_crit = aero.alpha_crit_rad(cg);
    let alpha_used = limits.alpha_max_deg.to_radians().min(alpha_crit);
    Ok(PadPhysics {
        motor: motor.designation.clone(),
        liftoff_mass_kg: mass,
        cg_m: cg,
        cna_per_rad: cna,
        cp_m: cp,
        static_margin_cal: margin,
        v_tip_mps: v_tip,
        t_tip_s: t_tip,
        alpha_crit_deg: alpha_crit.to_degrees(),
        alpha_used_deg: alpha_used.to_degrees(),
        critical_wind_mps: alpha_used.tan() * v_tip,
    })
}

// ---------------------------------------------------------------------------------------------
// Tip-off

/// One RK4 step of `x'' = F(t)/m − g` from `(x, v)` at `t` over `h`, `F` the thrust of the
/// segment in force (N).
fn rk4(thrust: impl Fn(f64) -> f64, m: f64, t: f64, x: f64, v: f64, h: f64) -> (f64, f64) {
    let a = |t: f64| thrust(t) / m - G_MPS2;
    let (a1, a2, a4) = (a(t), a(t + 0.5 * h), a(t + h));
    // k1..k4 of (x, v): the acceleration depends on t only, so k2 and k3 share a2.
    let (kx1, kv1) = (v, a1);
    let (kx2, kv2) = (v + 0.5 * h * kv1, a2);
    let (kx3, kv3) = (v + 0.5 * h * kv2, a2);
    let (kx4, kv4) = (v + h * kv3, a4);
    (
        x + h / 6.0 * (kx1 + 2.0 * kx2 + 2.0 * kx3 + kx4),
        v + h / 6.0 * (kv1 + 2.0 * kv2 + 2.0 * kv3 + kv4),
    )
}

/// Speed (m/s) and time (s) at the end of a vertical launcher of length `launcher_m` for a
/// rocket of constant mass `m` on the thrust polyline `points`: no drag, no friction, held on
/// the pad while the thrust does not exceed the weight (and put back on it if it slides back).
fn tip_off(points: &[(f64, f64)], m: f64, launcher_m: f64) -> Result<(f64, f64), String> {
    let weight = m * G_MPS2;
    let (mut x, mut v) = (0.0_f64, 0.0_f64);
    let mut on_pad = true;
    for w in points.windows(2) {
        let ((ta, fa), (tb, fb)) = (w[0], w[1]);
        if tb <= ta {
            continue;
        }
        let force = |t: f64| fa + (fb - fa) * (t - ta) / (tb - ta);
        let n = ((tb - ta) / TIP_OFF_STEP_S).ceil().max(1.0);
        let h = (tb - ta) / n;
        let mut k = 0.0;
        while k < n {
            let t0 = ta + k * h;
            let t1 = ta + (k + 1.0) * h;
            k += 1.0;
            let (mut start, mut step) = (t0, h);
            if on_pad {
                let (f0, f1) = (force(t0), force(t1));
                if f1 <= weight {
                    continue;
                }
                if f0 < weight {
                    // Thrust crosses the weight inside this step (linear there).
                    start = t0 + (weight - f0) / (f1 - f0) * h;
                    step = t1 - start;
                }
                on_pad = false;
            }
            let (x1, v1) = rk4(force, m, start, x, v, step);
            if x1 >= launcher_m {
                // Bisect the step for the instant x = launcher_m.
                let (mut lo, mut hi) = (0.0, step);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if rk4(force, m, start, x, v, mid).0 >= launcher_m {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let (_, v_exit) = rk4(force, m, start, x, v, hi);
                return Ok((v_exit, start + hi));
            }
            if x1 <= 0.0 {
                (x, v, on_pad) = (0.0, 0.0, true);
            } else {
                (x, v) = (x1, v1);
            }
        }
    }
    if on_pad && x == 0.0 {
        Err(format!(
            "the thrust never lifts {m} kg off the pad for the length of the launcher"
        ))
    } else {
        Err(format!(
            "the rocket has travelled {x:.4} m of the {launcher_m} m launcher at burnout"
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// Barrowman and the large-angle model

/// One Barrowman term: normal-force slope (1/rad, on the nose's reference area) and its Cp (m).
#[derive(Clone, Copy, Debug)]
struct Term {
    cna: f64,
    x_m: f64,
}

/// What the oracle needs of the rocket's aerodynamics.
#[derive(Clone, Debug)]
struct Aero {
    nose: Term,
    transition: Option<Term>,
    /// Every fin set: the rocket's `fins`, then its `extra_fins`.
    fins: Vec<Term>,
    /// Planform (side-view) area of the body, nose to tail (m²), and its centroid (m).
    planform_m2: f64,
    planform_x_m: f64,
    /// Reference area (m²).
    sref_m2: f64,
    cutout_cd: f64,
    stall_rad: f64,
}

/// One fin set with the fin–body interference `Kfb = 1 + R/(s + R)` (`d_ref` the reference
/// diameter, `r_body` the body radius at the fins).
fn fin_term(f: &Fins, d_ref: f64, r_body: f64) -> Term {
    let (cr, ct, s) = (f.root_chord_m, f.tip_chord_m, f.span_m);
    let sweep = f.sweep_offset_m();
    let mid_chord_line = s.hypot(sweep + 0.5 * (ct - cr));
    let interference = (s + 2.0 * r_body) / (s + r_body);
    let slope = 4.0 * f64::from(f.count) * (s / d_ref).powi(2)
        / (1.0 + (1.0 + (2.0 * mid_chord_line / (cr + ct)).powi(2)).sqrt());
    Term {
        cna: interference * slope,
        x_m: f.position_m
            + sweep * (cr + 2.0 * ct) / (3.0 * (cr + ct))
            + (cr + ct - cr * ct / (cr + ct)) / 6.0,
    }
}

/// Simpson's rule of `f` over `[a, b]` with [`NOSE_INTERVALS`] intervals.
fn simpson(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let n = NOSE_INTERVALS;
    let h = (b - a) / f64::from(n);
    let mut sum = f(a) + f(b);
    for i in 1..n {
        let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += weight * f(a + h * f64::from(i));
    }
    sum * h / 3.0
}

impl Aero {
    fn of(rocket: &Rocket) -> Self {
        use std::f64::consts::PI;
        let nose = &rocket.nose;
        let (l, r) = (nose.length_m, nose.diameter_m / 2.0);
        let d_ref = nose.diameter_m;
        let profile = |x: f64| nose.shape.radius_at(x, l, r, nose.parameter());
        // Nose: CNα = 2 (its base is the reference), Cp = L − V/A_base.
        let volume = simpson(0.0, l, |x| PI * profile(x).powi(2));
        let nose_term = Term {
            cna: 2.0,
            x_m: l - volume / (PI * r * r),
        };
        let nose_area = simpson(0.0, l, |x| 2.0 * profile(x));
        let nose_moment = simpson(0.0, l, |x| 2.0 * profile(x) * x);

        // Body: tube, and a conical transition inside it.
        let tail = l + rocket.body.length_m;
        let d_body = rocket.body.diameter_m;
        let mut area = nose_area;
        let mut moment = nose_moment;
        // A trapezoid of the side view from station a (diameter da) to b (diameter db).
        let mut side = |a: f64, b: f64, da: f64, db: f64| {
            if b > a {
                let len = b - a;
                // Rectangle da·len at its middle plus triangle (db − da)·len/2 at 2/3.
                area += da * len + 0.5 * (db - da) * len;
                moment +=
                    da * len * (a + 0.5 * len) + 0.5 * (db - da) * len * (a + len * 2.0 / 3.0);
            }
        };
        let transition = match &rocket.transition {
            None => {
                side(l, tail, d_body, d_body);
                None
            }
            Some(t) => {
                let d1 = t.fore_diameter_m.unwrap_or(d_body);
                let d2 = t.aft_diameter_m;
                side(l, t.position_m, d_body, d_body);
                side(t.position_m, t.position_m + t.length_m, d1, d2);
                side(t.position_m + t.length_m, tail, d2, d2);
                if t.length_m > 0.0 && (d2 - d1).abs() > 1e-12 {
                    // Barrowman's conical transition: CNα = 2[(d2/d)² − (d1/d)²],
                    // X = Xp + L/3·(1 + (1 − d1/d2)/(1 − (d1/d2)²)) = Xp + L/3·(1 + 1/(1 + d1/d2)).
                    Some(Term {
                        cna: 2.0 * (d2 * d2 - d1 * d1) / (d_ref * d_ref),
                        x_m: t.position_m + t.length_m / 3.0 * (1.0 + 1.0 / (1.0 + d1 / d2)),
                    })
                } else {
                    None
                }
            }
        };

        // Every fin set: the main one and any further sets (canards, control fins).
        let r_body = d_body / 2.0;
        let fins = std::iter::once(&rocket.fins)
            .chain(&rocket.extra_fins)
            .map(|f| fin_term(f, d_ref, r_body))
            .collect();
        Aero {
            nose: nose_term,
            transition,
            fins,
            planform_m2: area,
            planform_x_m: moment / area,
            sref_m2: PI * d_ref * d_ref / 4.0,
            cutout_cd: rocket.aero.cutout_cd,
            stall_rad: rocket.aero.stall_deg.to_radians(),
        }
    }

    /// Body alone (nose and transition): `CNα` and Cp.
    fn body(&self) -> (f64, f64) {
        let terms = [Some(self.nose), self.transition];
        let cna: f64 = terms.iter().flatten().map(|t| t.cna).sum();
        let moment: f64 = terms.iter().flatten().map(|t| t.cna * t.x_m).sum();
        (cna, if cna != 0.0 { moment / cna } else { 0.0 })
    }

    /// Whole rocket, every fin set included: `CNα` and Cp.
    fn total(&self) -> (f64, f64) {
        let (cb, xb) = self.body();
        let (mut cna, mut moment) = (cb, cb * xb);
        for f in &self.fins {
            cna += f.cna;
            moment += f.cna * f.x_m;
        }
        (cna, moment / cna)
    }

    /// The large-angle model's pitching moment about `cg` (times `Q·Sref`), negative when
    /// restoring, for `0 < alpha ≤ π/2` (Appendix A as `docs/physics.md` states it).
    fn moment(&self, cg: f64, alpha: f64) -> f64 {
        let (cna, cpo) = self.total();
        let (cna_body0, cp_body0) = self.body();
        let cnac = self.cutout_cd * self.planform_m2 / self.sref_m2;
        let cla = self.planform_x_m;
        // With fins attached: CNα fixed, Cp moving aft with sin α toward the planform centroid.
        let attached = |a: f64| cna * (cg - (cpo + a.sin() * (cla - cp_body0))) * a.sin();
        // Body alone: CNα and Cp both blend toward the cross-flow values with sin α.
        let body = |a: f64| {
            let s = a.sin();
            let cn = cna_body0 + s * (cnac - cna_body0);
            let cp = cp_body0 + s * (cla - cp_body0);
            cn * (cg - cp) * s
        };
        if alpha <= self.stall_rad {
            attached(alpha)
        } else {
            // Above stall the fins' share stays what it was at stall; the body carries on.
            let stall = self.stall_rad;
            let fins_at_stall = attached(stall) - body(stall);
            body(alpha) + fins_at_stall
        }
    }

    /// `α_crit` (rad): the first angle from 0 at which the moment is no longer restoring; 0 when
    /// it never restores, π/2 when it restores up to 90°.
    fn alpha_crit_rad(&self, cg: f64) -> f64 {
        let half_pi = std::f64::consts::FRAC_PI_2;
        if self.moment(cg, 1e-4) >= 0.0 {
            return 0.0;
        }
        let mut lo = 1e-4;
        loop {
            let hi = (lo + ALPHA_SCAN_STEP_RAD).min(half_pi);
            if self.moment(cg, hi) >= 0.0 {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..100 {
                    let mid = 0.5 * (a + b);
                    if self.moment(cg, mid) >= 0.0 {
                        b = mid;
                    } else {
                        a = mid;
                    }
                }
                return b;
            }
            if hi >= half_pi {
                return half_pi;
            }
            lo = hi;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn constant_thrust_tip_off_is_c1_exactly() {
        // 3.8 N on 9.86 g over 0.914 m: sqrt(2·0.914·(3.8/0.00986 − g)) = 26.20 m/s.
        let points = [(0.0, 3.8), (0.325, 3.8)];
        let (v, t) = tip_off(&points, 0.00986, 0.914).expect("leaves");
        let a = 3.8 / 0.00986 - G_MPS2;
        assert_relative_eq!(v, (2.0 * 0.914 * a).sqrt(), max_relative = 1e-9);
        assert_relative_eq!(t, v / a, max_relative = 1e-9);
    }

    #[test]
    fn ramp_holds_the_rocket_until_thrust_exceeds_weight() {
        // 0 → 20 N over 1 s on 1 kg: starts at t0 = g/20; then x = 20(t − t0)³/6 (exactly,
        // since F − mg = 20(t − t0)); exit at x = 0.2 m, before the ramp ends at 1 s.
        let points = [(0.0, 0.0), (1.0, 20.0), (2.0, 20.0)];
        let (v, t) = tip_off(&points, 1.0, 0.2).expect("leaves");
        let t0 = G_MPS2 / 20.0;
        let dt = (0.2 * 6.0 / 20.0_f64).cbrt();
        assert!(t0 + dt < 1.0);
        assert_relative_eq!(t, t0 + dt, max_relative = 1e-9);
        assert_relative_eq!(v, 10.0 * dt * dt, max_relative = 1e-9);
    }

    #[test]
    fn never_leaving_is_an_error() {
        let points = [(0.0, 3.8), (0.325, 3.8)];
        let heavy = tip_off(&points, 0.5, 1.0).expect_err("too heavy");
        assert!(heavy.contains("never lifts"), "{heavy}");
        let long = tip_off(&points, 0.00986, 100.0).expect_err("too long");
        assert!(long.contains("at burnout"), "{long}");
    }
}
