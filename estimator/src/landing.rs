//! The predicted landing of the advised launch and its check against the recovery field.
//!
//! One flight of the 3DOF to the ground ([`crate::sim::preview`] without samples) under the
//! advice's mean wind, from the advised tilt, gives the landing point; the field check compares
//! it (and the dispersion ellipse's semi-major axis when one is known) with the field's edge,
//! and the field's smallest dimension with the safety codes' minimum for the motor's total
//! impulse ([`crate::field::required_site_dimension_m`]). The verdict itself stays in
//! [`crate::advice::verdict`].

use crate::advice::Conditions;
use crate::error::Result;
use crate::field::{Field, FieldCheck, LandingPoint, required_site_dimension_m};
use crate::motor::Motor;
use crate::rocket::Rocket;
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

/// The field check of a landing (none: no landing predicted), with `spread_m` the dispersion
/// ellipse's semi-major axis (0 when none is known), for `motor` flying to `apogee_m`.
pub fn check_field(
    field: &Field,
    landing: Option<&LandingPoint>,
    spread_m: f64,
    motor: &Motor,
    apogee_m: f64,
) -> FieldCheck {
    let margin_m = match landing {
        Some(p) => field.margin_m(p.east_m, p.north_m) - spread_m.max(0.0),
        None => f64::NAN,
    };
    FieldCheck {
        margin_m,
        dimension_m: field.min_dimension_m(),
        required_dimension_m: required_site_dimension_m(motor.total_impulse_ns(), apogee_m).0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::advice::{Limits, estimate};
    use crate::motor::Catalog;

    fn alpha_iii() -> (Rocket, Motor) {
        let r = Rocket::from_toml_str(
            include_str!("../../config/rockets/estes-alpha-iii.toml"),
            "a.toml",
        )
        .expect("Alpha III");
        let m = r
            .reference_motor(&Catalog::bundled())
            .expect("motor")
            .expect("reference");
        (r, m)
    }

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
        // A 1 km field holds it (and is big enough for a C6: 400 ft).
        let big = Field::circle(1000.0);
        e.field = Some(check_field(&big, Some(&p), 0.0, &m, apogee));
        e.reassess(&limits, false);
        assert!(e.go, "{:?}", e.reasons);
        // A field radius smaller than the drift: NO-GO, with the reason.
        let small = Field::circle(0.8 * p.distance_m);
        e.field = Some(check_field(&small, Some(&p), 0.0, &m, apogee));
        e.reassess(&limits, false);
        assert!(!e.go);
        assert!(
            e.reasons
                .iter()
                .any(|r| r.starts_with("predicted landing outside the field")),
            "{:?}",
            e.reasons
        );
        // The ellipse counts: a field just big enough for the point but not its spread.
        let tight = Field::circle(p.distance_m + 10.0);
        e.field = Some(check_field(&tight, Some(&p), 20.0, &m, apogee));
        e.reassess(&limits, false);
        assert!(!e.go);
        // No landing predicted is not inside.
        e.field = Some(check_field(&big, None, 0.0, &m, apogee));
        e.reassess(&limits, false);
        assert!(!e.go);
    }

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
        let c = check_field(&f, Some(&p), 0.0, &m, 300.0);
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
        };
        let (go, reasons) = crate::advice::verdict(&v, &Limits::default());
        assert!(!go);
        assert_eq!(reasons.len(), 1, "{reasons:?}");
        assert!(reasons[0].starts_with("field too small for the motor's total impulse"));
    }
}
