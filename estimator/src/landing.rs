//! The predicted landing of the advised launch and its check against the recovery field.
//!
//! One flight of the 3DOF to the ground ([`crate::sim::preview`] without samples) under the
//! advice's mean wind, from the advised tilt, gives the landing point; the field check compares
//! it (and the dispersion ellipse's semi-major axis when one is known) with the field's edge,
//! and the field's smallest dimension with the safety codes' minimum for the motor's total
//! impulse ([`crate::field::required_site_dimension_m`]). The verdict itself stays in
//! [`crate::advice::verdict`].

use crate::conditions::Conditions;
use crate::error::Result;
use crate::field::{Field, FieldCheck, LandingPoint, required_site_dimension_m};
use crate::motor::Motor;
use crate::rocket::Rocket;
use serde::{Deserialize, Serialize};

use crate::sim::dispersion::{EllipseShape, LandingEllipse};
use crate::sim::{LandingOptions, Outcome, preview};

/// The landing of `rocket` with `motor` under `cond`, launched `tilt_deg` toward
/// `tilt_azimuth_deg`; none when the flight does not come down whole (tumble, caps).
pub fn predict_landing(
    rocket: &Rocket,
    motor: &Motor,
    cond: &Conditions,
    tilt_deg: f64,
    tilt_azimuth_deg: f64,
    options: &LandingOptions,
) -> Result<(Option<LandingPoint>, f64)> {
    let r = preview(rocket, motor, cond, tilt_deg, tilt_azimuth_deg, options, 0)?;
    let s = &r.summary;
    let point = match (
        &s.outcome,
        s.landing_east_m,
        s.landing_north_m,
        s.landing_distance_m,
        s.landing_bearing_deg,
    ) {
        (Outcome::Landed, Some(e), Some(n), Some(d), Some(b)) => Some(LandingPoint {
            east_m: e,
            north_m: n,
            distance_m: d,
            bearing_deg: b,
        }),
        _ => None,
    };
    Ok((point, s.apogee_m))
}

/// The field check of a landing (none: no landing predicted) and, when one is known, its
/// dispersion ellipse ([`crate::sim::dispersion`]), for `motor` flying to `apogee_m`. The
/// margin is the least of the point's and of the ellipse's (its centre and edge).
pub fn check_field(
    field: &Field,
    landing: Option<&LandingPoint>,
    ellipse: Option<&LandingEllipse>,
    motor: &Motor,
    apogee_m: f64,
) -> FieldCheck {
    let margin_m = match landing {
        Some(p) => {
            let point = field.margin_m(p.east_m, p.north_m);
            ellipse.map_or(point, |e| point.min(e.margin_m(field)))
        }
        None => f64::NAN,
    };
    FieldCheck {
        margin_m,
        dimension_m: field.min_dimension_m(),
        required_dimension_m: required_site_dimension_m(motor.total_impulse_ns(), apogee_m).0,
        ellipse_included: ellipse.is_some(),
    }
}

/// How the launcher's tilt is chosen (`tilt_policy` in `node.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TiltPolicy {
    /// Tilt with the wind by `|γ_wind|` (the report's; the most altitude).
    #[default]
    Altitude,
    /// The tilt within the site's limit that keeps the landing ellipse inside the field with
    /// the most margin, or (no field) brings the landing closest to the pad.
    Recovery,
}

impl TiltPolicy {
    /// Its name in config and messages.
    pub fn name(&self) -> &'static str {
        match self {
            TiltPolicy::Altitude => "altitude",
            TiltPolicy::Recovery => "recovery",
        }
    }
}

/// The recovery policy's choice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RecoveryTilt {
    /// Tilt from vertical (deg).
    pub tilt_deg: f64,
    /// Azimuth the launcher leans toward (deg clockwise from north).
    pub tilt_azimuth_deg: f64,
    /// The tilt signed along the wind's axis (deg): + downwind (toward the wind heading),
    /// − upwind (toward where the wind comes from).
    pub signed_tilt_deg: f64,
    /// The predicted landing from it.
    pub landing: LandingPoint,
    /// The ellipse about it, when a shape was given.
    pub ellipse: Option<LandingEllipse>,
    /// Its score (m): the field margin (ellipse included), or minus the landing's distance
    /// from the pad when no field is given.
    pub score_m: f64,
    /// 3DOF apogee from it (m).
    pub apogee_m: f64,
}

/// Coarse steps of the recovery search over `[−max, +max]` (then two refinements).
pub const RECOVERY_SEARCH_STEPS: usize = 16;

/// How much more margin (m) another tilt must keep than the recovery tilt in force, each
/// judged with a landing ellipse of its own, before the advice moves to it
/// ([`recovery_tilt_held`]). In a steady wind the margin of a tilt wanders by a few metres
/// from one advice to the next (the window's mean, gust and direction, the in-line flight);
/// 10 m is above that and small beside a field (a 150 m half-width) or an ellipse (≈ 60 × 110 m
/// for the Alpha III in 1.6 m/s).
pub const RECOVERY_HOLD_M: f64 = 10.0;

/// +1 when a launcher leaning toward `tilt_azimuth_deg` leans downwind of a wind from
/// `wind_from_deg` (within 90° of the wind heading), −1 when it leans upwind.
pub fn downwind_sign(wind_from_deg: f64, tilt_azimuth_deg: f64) -> f64 {
    let heading = wind_from_deg + 180.0;
    if (tilt_azimuth_deg - heading).to_radians().cos() < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// A recovery candidate's score (m): the field margin of the landing and its ellipse, or,
/// without a field, minus the distance of the landing (the ellipse's centre) from the pad.
fn recovery_score(field: Option<&Field>, p: &LandingPoint, e: Option<&LandingEllipse>) -> f64 {
    match field {
        Some(f) => {
            let m = f.margin_m(p.east_m, p.north_m);
            e.map_or(m, |e| m.min(e.margin_m(f)))
        }
        None => -e.map_or(p.distance_m, |e| e.east_m.hypot(e.north_m)),
    }
}

/// One candidate of the recovery policy: the launcher `signed_tilt_deg` along the wind's axis
/// (+ downwind, − upwind), flown to the ground under `cond`, the ellipse `shape` carried to its
/// landing, scored as [`recovery_tilt`] scores. None when the flight does not come down whole.
pub fn recovery_candidate(
    rocket: &Rocket,
    motor: &Motor,
    cond: &Conditions,
    signed_tilt_deg: f64,
    options: &LandingOptions,
    field: Option<&Field>,
    shape: Option<&EllipseShape>,
) -> Result<Option<RecoveryTilt>> {
    let (tilt, az) = if signed_tilt_deg >= 0.0 {
        (
            signed_tilt_deg,
            (cond.wind_from_deg + 180.0).rem_euclid(360.0),
        )
    } else {
        (-signed_tilt_deg, cond.wind_from_deg.rem_euclid(360.0))
    };
    let (point, apogee) = predict_landing(rocket, motor, cond, tilt, az, options)?;
    let Some(p) = point else { return Ok(None) };
    let ellipse = shape.map(|s| s.about(p.east_m, p.north_m));
    Ok(Some(RecoveryTilt {
        tilt_deg: tilt,
        tilt_azimuth_deg: az,
        signed_tilt_deg,
        landing: p,
        ellipse,
        score_m: recovery_score(field, &p, ellipse.as_ref()),
        apogee_m: apogee,
    }))
}

/// The recovery policy: over tilts within `max_tilt_deg` along the wind's axis (downwind
/// toward the wind heading, upwind toward where it comes from), the one whose landing keeps
/// the ellipse (`shape`, carried with each candidate's predicted landing) inside `field` with
/// the most margin, or, without a field, brings the landing (the ellipse's centre) closest to
/// the pad. A coarse grid of [`RECOVERY_SEARCH_STEPS`] + 1 tilts, then two halvings about the
/// best: 21 flights to the ground. None when no candidate came down whole.
pub fn recovery_tilt(
    rocket: &Rocket,
    motor: &Motor,
    cond: &Conditions,
    max_tilt_deg: f64,
    options: &LandingOptions,
    field: Option<&Field>,
    shape: Option<&EllipseShape>,
) -> Result<Option<RecoveryTilt>> {
    let max = max_tilt_deg.clamp(0.0, crate::sim::MAX_TILT_DEG);
    let fly = |signed: f64| recovery_candidate(rocket, motor, cond, signed, options, field, shape);
    let better = |a: &Option<(f64, RecoveryTilt)>, b: &RecoveryTilt| {
        a.as_ref().is_none_or(|(_, x)| b.score_m > x.score_m)
    };
    let mut best: Option<(f64, RecoveryTilt)> = None;
    let n = RECOVERY_SEARCH_STEPS;
    let mut step = 2.0 * max / n as f64;
    for i in 0..=n {
        let s = -max + step * i as f64;
        if let Some(r) = fly(s)?
            && better(&best, &r)
        {
            best = Some((s, r));
        }
    }
    for _ in 0..2 {
        step *= 0.5;
        let Some((centre, _)) = best else { break };
        for s in [centre - step, centre + step] {
            if s.abs() > max + 1e-9 || step <= 0.0 {
                continue;
            }
            if let Some(r) = fly(s)?
                && better(&best, &r)
            {
                best = Some((s, r));
            }
        }
    }
    Ok(best.map(|(_, r)| r))
}

/// The recovery policy with the tilt in force held: the search ([`recovery_tilt`]) scores every
/// candidate with the latest ellipse's shape, which was computed for the tilt in force and is
/// carried to the others; far from that tilt the carried shape can be badly wrong (for the
/// Alpha III in 1.6 m/s the ellipse's centre lies ≈ 80 m upwind of the nominal landing from a
/// 14° upwind tilt and ≈ 90 m downwind of it from vertical), and over a field whose margin is
/// set by its width across the wind many tilts score within a few metres of each other, so
/// the search's best moved with every breath of the wind (issue 23: GO at 20° upwind, NO-GO
/// at 0°, every second). So the advice moves from the tilt in force (`in_force`, signed along
/// the wind's axis, flown again in this wind) only when the search's best beats it by more than
/// [`RECOVERY_HOLD_M`] (by any margin while the tilt in force is outside the field, score ≤ 0),
/// and still does so judged with an ellipse of its own (`ellipse_of`, the landing dispersion
/// flown from it; none: the carried shape's score stands). Returns the tilt advised and the
/// ellipse `ellipse_of` gave for it. Without a tilt in force (the first search, or it no longer
/// comes down whole): the search's best.
#[allow(clippy::too_many_arguments)]
pub fn recovery_tilt_held(
    rocket: &Rocket,
    motor: &Motor,
    cond: &Conditions,
    max_tilt_deg: f64,
    options: &LandingOptions,
    field: Option<&Field>,
    shape: Option<&EllipseShape>,
    in_force: Option<f64>,
    mut ellipse_of: impl FnMut(&RecoveryTilt) -> Result<Option<LandingEllipse>>,
) -> Result<Option<(RecoveryTilt, Option<LandingEllipse>)>> {
    let max = max_tilt_deg.clamp(0.0, crate::sim::MAX_TILT_DEG);
    let best = recovery_tilt(rocket, motor, cond, max_tilt_deg, options, field, shape)?;
    let held = match in_force.filter(|s| s.is_finite()) {
        Some(s) => recovery_candidate(
            rocket,
            motor,
            cond,
            s.clamp(-max, max),
            options,
            field,
            shape,
        )?,
        None => None,
    };
    let beats = |score: f64, h: &RecoveryTilt| {
        score > h.score_m + RECOVERY_HOLD_M || (h.score_m <= 0.0 && score > h.score_m)
    };
    let choose = |r: RecoveryTilt, e: Option<LandingEllipse>| {
        let score_m = e.map_or(r.score_m, |e| recovery_score(field, &r.landing, Some(&e)));
        let ellipse = e.or(r.ellipse);
        (
            RecoveryTilt {
                ellipse,
                score_m,
                ..r
            },
            e,
        )
    };
    Ok(match (best, held) {
        (None, None) => None,
        (Some(b), None) => {
            let e = ellipse_of(&b)?;
            Some(choose(b, e))
        }
        (None, Some(h)) => {
            let e = ellipse_of(&h)?;
            Some(choose(h, e))
        }
        (Some(b), Some(h)) => {
            if !beats(b.score_m, &h) {
                let e = ellipse_of(&h)?;
                Some(choose(h, e))
            } else {
                let e = ellipse_of(&b)?;
                let (b, e) = choose(b, e);
                if beats(b.score_m, &h) {
                    Some((b, e))
                } else {
                    let e = ellipse_of(&h)?;
                    Some(choose(h, e))
                }
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::advice::{Limits, estimate};
    use crate::fixtures::alpha_iii;

    #[test]
    fn a_field_smaller_than_the_drift_is_no_go_with_the_reason() {
        let (r, m) = alpha_iii();
        let cond = Conditions {
            wind_speed_mps: 3.0,
            gust_mps: 3.0,
            wind_from_deg: 270.0,
            ..Conditions::default()
        };
        let limits = Limits::default();
        let mut e = estimate(&r, &m, &cond, &limits).expect("estimate");
        assert!(e.go, "{:?}", e.reasons);
        let opts = LandingOptions {
            ejection_delay_s: r.reference_delay_s(),
            ..LandingOptions::default()
        };
        let (p, apogee) =
            predict_landing(&r, &m, &cond, e.tilt_deg, e.tilt_azimuth_deg, &opts).expect("flight");
        let p = p.expect("landed");
        assert!(
            p.distance_m > 100.0 && (p.bearing_deg - 90.0).abs() < 1.0,
            "{p:?}"
        );
        // An ellipse about the point, 20 m along the wind, 10 m across.
        let ell = LandingEllipse {
            east_m: p.east_m,
            north_m: p.north_m,
            semi_major_m: 20.0,
            semi_minor_m: 10.0,
            major_bearing_deg: 90.0,
            scale: 2.5,
            flights: 200,
            landed: 200,
        };
        // A 1 km field holds it (and is big enough for a C6: 400 ft).
        let big = Field::circle(1000.0);
        e.field = Some(check_field(&big, Some(&p), Some(&ell), &m, apogee));
        e.reassess(&limits, false);
        assert!(e.go, "{:?}", e.reasons);
        // Without the ellipse the field check is not done: NO-GO until it is.
        e.field = Some(check_field(&big, Some(&p), None, &m, apogee));
        e.reassess(&limits, false);
        assert!(!e.go);
        assert_eq!(
            e.reasons,
            vec![crate::advice::LANDING_ELLIPSE_PENDING_REASON.to_string()]
        );
        // A field radius smaller than the drift: NO-GO, with the reason.
        let small = Field::circle(0.8 * p.distance_m);
        e.field = Some(check_field(&small, Some(&p), Some(&ell), &m, apogee));
        e.reassess(&limits, false);
        assert!(!e.go);
        assert!(
            e.reasons
                .iter()
                .any(|r| r.starts_with("predicted landing outside the field")),
            "{:?}",
            e.reasons
        );
        // The ellipse counts: a field just big enough for the point but not its spread along
        // the wind (20 m east of the point), though wide enough across it.
        let tight = Field::circle(p.distance_m + 15.0);
        let c = check_field(&tight, Some(&p), Some(&ell), &m, apogee);
        assert!((c.margin_m + 5.0).abs() < 0.5, "{c:?}");
        e.field = Some(c);
        e.reassess(&limits, false);
        assert!(!e.go);
        assert!(
            e.reasons[0].starts_with("predicted landing outside the field (ellipse included"),
            "{:?}",
            e.reasons
        );
        // No landing predicted is not inside.
        e.field = Some(check_field(&big, None, Some(&ell), &m, apogee));
        e.reassess(&limits, false);
        assert!(!e.go);
    }

    #[test]
    fn recovery_policy_keeps_the_landing_inside_a_field_where_altitude_does_not() {
        use crate::sim::dispersion::{DispersionConfig, landing_ellipse};
        let (r, m) = alpha_iii();
        let cond = Conditions {
            wind_speed_mps: 3.0,
            gust_mps: 4.0,
            wind_from_deg: 270.0,
            ..Conditions::default()
        };
        let limits = Limits::default();
        let e = estimate(&r, &m, &cond, &limits).expect("estimate");
        let opts = LandingOptions {
            ejection_delay_s: r.reference_delay_s(),
            ..LandingOptions::default()
        };
        // The altitude policy: tilted downwind (east), it lands far east.
        let (p, apogee) =
            predict_landing(&r, &m, &cond, e.tilt_deg, e.tilt_azimuth_deg, &opts).expect("flight");
        let p = p.expect("landed");
        let config = DispersionConfig {
            flights: 40,
            ..DispersionConfig::default()
        };
        let ell = landing_ellipse(
            &r,
            &m,
            &cond,
            0.0,
            e.tilt_deg,
            e.tilt_azimuth_deg,
            &opts,
            &config,
        )
        .expect("flights")
        .expect("ellipse");
        let shape = EllipseShape {
            ellipse: ell,
            nominal_east_m: p.east_m,
            nominal_north_m: p.north_m,
        };
        let field = Field::circle(FIELD_RADIUS_M);
        let altitude = check_field(&field, Some(&p), Some(&ell), &m, apogee);
        assert!(!altitude.landing_inside(), "{p:?} {ell:?} {altitude:?}");
        // The recovery policy: tilted into the wind, the ellipse stays inside.
        let rec = recovery_tilt(
            &r,
            &m,
            &cond,
            limits.max_tilt_deg,
            &opts,
            Some(&field),
            Some(&shape),
        )
        .expect("flights")
        .expect("a tilt");
        assert_eq!(rec.tilt_azimuth_deg, 270.0, "{rec:?}");
        assert!(rec.tilt_deg > 0.0 && rec.tilt_deg <= limits.max_tilt_deg);
        let recovery = check_field(&field, Some(&rec.landing), rec.ellipse.as_ref(), &m, apogee);
        assert!(recovery.landing_inside(), "{rec:?} {recovery:?}");
        assert!((recovery.margin_m - rec.score_m).abs() < 1e-9);
        assert!(rec.landing.distance_m < p.distance_m);
        // It costs altitude.
        assert!(rec.apogee_m < apogee, "{} vs {apogee}", rec.apogee_m);
        // Without a field: the landing closest to the pad, no farther than the altitude one.
        let near = recovery_tilt(&r, &m, &cond, limits.max_tilt_deg, &opts, None, None)
            .expect("flights")
            .expect("a tilt");
        assert!(near.landing.distance_m <= rec.landing.distance_m + 1e-9);
        assert!(
            (near.score_m + near.landing.distance_m).abs() < 1e-9,
            "{near:?}"
        );
    }

    /// A circle about the pad that holds the recovery policy's ellipse, not the altitude one's
    /// (3 m/s from the west, gusting 4: from 20° upwind the Alpha III's ellipse reaches ≈ 620 m
    /// east; the mean of the draws lies ≈ 160 m downwind of the nominal landing, whose ψ and β
    /// take the signs that turn the flight upwind, and whose wind is the mean, not the gust).
    const FIELD_RADIUS_M: f64 = 700.0;

    #[test]
    fn a_field_too_small_for_the_impulse_is_no_go() {
        let (_, m) = alpha_iii();
        // A C6 (≈ 9 N·s) needs 400 ft (121.9 m); a 50 m radius field is 100 m across.
        let f = Field::circle(50.0);
        let p = LandingPoint {
            east_m: 0.0,
            north_m: 0.0,
            distance_m: 0.0,
            bearing_deg: 0.0,
        };
        let ell = LandingEllipse {
            east_m: 0.0,
            north_m: 0.0,
            semi_major_m: 1.0,
            semi_minor_m: 1.0,
            major_bearing_deg: 0.0,
            scale: 2.5,
            flights: 10,
            landed: 10,
        };
        let c = check_field(&f, Some(&p), Some(&ell), &m, 300.0);
        assert!(c.landing_inside());
        assert!(c.dimension_m < c.required_dimension_m);
        let v = crate::advice::VerdictInputs {
            wind_mps: 0.0,
            gust_mps: 0.0,
            critical_wind_mps: 10.0,
            v_tip_mps: 20.0,
            static_margin_cal: 1.0,
            tilt_needed_deg: 0.0,
            wind_stale: false,
            motor_selected: true,
            field: Some(c),
            wind_held: None,
        };
        let (go, reasons) = crate::advice::verdict(&v, &Limits::default());
        assert!(!go);
        assert_eq!(reasons.len(), 1, "{reasons:?}");
        assert!(reasons[0].starts_with("field too small for the motor's total impulse"));
    }
}
