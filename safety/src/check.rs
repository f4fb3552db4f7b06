//! The checks of one advice: from its own fields ([`violations`]) and against the oracle's own
//! physics ([`physics_violations`]).

use tipoff_estimator::advice::Limits;
use tipoff_msgs::LaunchAdvice;

use crate::physics::PadPhysics;

/// Relative tolerance between the advice's tip-off velocity and critical wind and the oracle's
/// ([`PadPhysics`]), and the slack granted to a gust over the oracle's critical wind.
///
/// The two code paths compute the same model (eq. C1 with the distance-averaged launcher thrust,
/// eq. B4 with `min(limit, α_crit)`) by different numerics: exact cubic segments and a cubic's
/// root for α_crit in the estimator; RK4 steps, Simpson's rule for the nose and a scan for α_crit
/// here. On every bundled motor with both rocket files they agree to better than 1e-6 relative
/// (the test `agrees_with_the_estimator_on_every_bundled_motor`), so 0.5 % is margin against
/// false alarms, not slack for the model: it is well below the mistakes the oracle exists to
/// catch (a critical wind 20 % too high, α_max taken past α_crit, a time-averaged launcher
/// thrust that reads Vtip low by a few per cent on curves with an ignition spike).
pub const PHYSICS_REL_TOL: f64 = 0.005;

/// Violations of the safety invariants by one advice, judged from its fields alone.
pub fn violations(advice: &LaunchAdvice, limits: &Limits) -> Vec<String> {
    let mut out = Vec::new();
    if !advice.go {
        if advice.reasons.is_empty() {
            out.push("NO-GO without a reason".into());
        }
        return out;
    }
    if !advice.reasons.is_empty() {
        out.push(format!("GO with reasons {:?}", advice.reasons));
    }
    let numbers = [
        ("gust_mps", advice.gust_mps),
        ("wind_speed_mps", advice.wind_speed_mps),
        ("critical_wind_mps", advice.critical_wind_mps),
        ("static_margin_cal", advice.static_margin_cal),
        ("tilt_deg", advice.tilt_deg),
        ("gamma_wind_rad", advice.gamma_wind_rad),
        ("v_tip_mps", advice.v_tip_mps),
    ];
    for (name, v) in numbers {
        if !v.is_finite() {
            out.push(format!("GO with {name} = {v}"));
        }
    }
    if advice.gust_mps >= advice.critical_wind_mps {
        out.push(format!(
            "GO with gust {} m/s >= critical wind {} m/s",
            advice.gust_mps, advice.critical_wind_mps
        ));
    }
    if advice.gust_mps < advice.wind_speed_mps {
        out.push(format!(
            "gust {} m/s below the mean wind {} m/s",
            advice.gust_mps, advice.wind_speed_mps
        ));
    }
    if advice.gust_mps >= limits.site_wind_limit_mps {
        out.push(format!(
            "GO with gust {} m/s >= site limit {} m/s",
            advice.gust_mps, limits.site_wind_limit_mps
        ));
    }
    if advice.wind_speed_mps >= limits.site_wind_limit_mps {
        out.push(format!(
            "GO with wind {} m/s >= site limit {} m/s",
            advice.wind_speed_mps, limits.site_wind_limit_mps
        ));
    }
    if advice.static_margin_cal <= 0.0 {
        out.push(format!(
            "GO with static margin {} cal",
            advice.static_margin_cal
        ));
    }
    let needed_deg = advice.gamma_wind_rad.abs().to_degrees();
    if needed_deg > limits.max_tilt_deg || advice.tilt_deg > limits.max_tilt_deg {
        out.push(format!(
            "GO with tilt needed {needed_deg}° / given {}° beyond the site maximum {}°",
            advice.tilt_deg, limits.max_tilt_deg
        ));
    }
    if advice.v_tip_mps < limits.min_tip_off_mps {
        out.push(format!(
            "GO with tip-off velocity {} m/s below {} m/s",
            advice.v_tip_mps, limits.min_tip_off_mps
        ));
    }
    if advice.motor.trim().is_empty() {
        out.push("GO with no motor".into());
    }
    out
}

/// Violations by a GO advice of the oracle's own physics `p` (for the rocket, motor, launcher
/// and limits the advice was given under): a gust reaching the oracle's critical wind, a tip-off
/// velocity below the minimum or a margin not positive by the oracle's figures, and a tip-off
/// velocity or critical wind in the advice that differs from the oracle's by more than
/// [`PHYSICS_REL_TOL`]. A NO-GO is never dangerous: nothing to check. A NaN anywhere counts as
/// a violation (hence the negated comparisons).
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn physics_violations(advice: &LaunchAdvice, p: &PadPhysics, limits: &Limits) -> Vec<String> {
    let mut out = Vec::new();
    if !advice.go {
        return out;
    }
    let tol = PHYSICS_REL_TOL;
    let differs = |ours: f64, theirs: f64| !((theirs - ours).abs() <= tol * ours.abs());
    if advice.motor != p.motor {
        out.push(format!(
            "GO for motor {:?}, but the oracle's physics is for {:?}",
            advice.motor, p.motor
        ));
    }
    if p.static_margin_cal <= 0.0 {
        out.push(format!(
            "GO, but the oracle's static margin is {:.3} cal (not positive)",
            p.static_margin_cal
        ));
    }
    if !(p.v_tip_mps * (1.0 + tol) >= limits.min_tip_off_mps) {
        out.push(format!(
            "GO, but the oracle's tip-off velocity {:.3} m/s is below the minimum {} m/s",
            p.v_tip_mps, limits.min_tip_off_mps
        ));
    }
    if differs(p.v_tip_mps, advice.v_tip_mps) {
        out.push(format!(
            "GO with tip-off velocity {} m/s, the oracle's is {:.4} m/s",
            advice.v_tip_mps, p.v_tip_mps
        ));
    }
    if differs(p.critical_wind_mps, advice.critical_wind_mps) {
        out.push(format!(
            "GO with critical wind {} m/s, the oracle's is {:.4} m/s (α {:.2}°)",
            advice.critical_wind_mps, p.critical_wind_mps, p.alpha_used_deg
        ));
    }
    if !(advice.gust_mps < p.critical_wind_mps * (1.0 + tol)) {
        out.push(format!(
            "GO with gust {} m/s reaching the oracle's critical wind {:.4} m/s",
            advice.gust_mps, p.critical_wind_mps
        ));
    }
    out
}
