//! The safety verdict at its edges, and the two formulas the critical wind rests on (eqs. C1 and
//! B4). These are the tests mutation testing holds the verdict to (`docs/validation.md`,
//! "Mutation testing"): each limit at, just inside and just outside its edge, NaN in every
//! number, and the exact reason list.

use rstest::rstest;
use tipoff_estimator::G0_MPS2;
use tipoff_estimator::advice::{
    Limits, MIN_GO_WIND_COVER_S, MIN_GO_WIND_SAMPLES, VerdictInputs, WindHeld, verdict,
};
use tipoff_estimator::estimates::{critical_wind_speed, tip_off_velocity};
use tipoff_estimator::field::FieldCheck;

/// A GO under the default limits (site 8.94 m/s, tip-off ≥ 10 m/s, tilt ≤ 20°).
fn go() -> VerdictInputs {
    VerdictInputs {
        wind_mps: 2.0,
        gust_mps: 3.0,
        critical_wind_mps: 7.0,
        v_tip_mps: 20.0,
        static_margin_cal: 1.0,
        tilt_needed_deg: 5.0,
        wind_stale: false,
        motor_selected: true,
        field: None,
        wind_held: None,
    }
}

const EPS: f64 = 1e-9;

#[rstest]
#[case::go("go", None)]
#[case::gust_at_critical(
    "gust = critical",
    Some("gust 7.0 m/s reaches the critical wind speed 7.0 m/s")
)]
#[case::gust_below_critical("gust just below critical", None)]
#[case::gust_above_critical("gust above critical", Some("reaches the critical wind speed"))]
#[case::wind_at_site_limit(
    "wind = site limit",
    Some("wind 8.9 m/s reaches the site limit 8.94 m/s")
)]
#[case::wind_below_site_limit("wind just below site limit", None)]
#[case::gust_at_site_limit(
    "gust = site limit",
    Some("gust 8.9 m/s reaches the site limit 8.94 m/s")
)]
#[case::gust_below_site_limit("gust just below site limit", None)]
#[case::v_tip_at_minimum("v_tip = minimum", None)]
#[case::v_tip_below_minimum(
    "v_tip just below minimum",
    Some("tip-off velocity 10.0 m/s is below the minimum 10.0 m/s")
)]
#[case::margin_zero("margin 0", Some("static margin 0.00 cal is not positive"))]
#[case::margin_negative("margin -0.5", Some("static margin -0.50 cal is not positive"))]
#[case::margin_tiny("margin just above 0", None)]
#[case::tilt_at_max("tilt = max", None)]
#[case::tilt_above_max(
    "tilt just above max",
    Some("tilt needed 20.0° exceeds the site maximum 20.0°")
)]
#[case::stale("stale", Some("wind data stale"))]
#[case::no_motor("no motor", Some("no motor selected"))]
#[case::nan_gust("gust NaN", Some("reaches the critical wind speed"))]
#[case::nan_critical("critical NaN", Some("reaches the critical wind speed"))]
#[case::inf_critical("critical inf", Some("reaches the critical wind speed"))]
#[case::nan_wind("wind NaN", Some("reaches the site limit"))]
#[case::nan_v_tip("v_tip NaN", Some("tip-off velocity NaN"))]
#[case::nan_margin("margin NaN", Some("static margin NaN"))]
#[case::nan_tilt("tilt NaN", Some("tilt needed NaN"))]
#[case::field_inside("field inside", None)]
#[case::field_margin_zero("field margin 0", None)]
#[case::field_margin_below_zero(
    "field margin just below 0",
    Some("predicted landing outside the field")
)]
#[case::field_no_landing("field no landing", Some("predicted landing outside the field"))]
#[case::field_dimension_at_required("field dimension = required", None)]
#[case::field_dimension_below_required(
    "field dimension just below required",
    Some("field too small for the motor's total impulse (122 m across")
)]
#[case::field_dimension_nan("field dimension NaN", Some("field too small"))]
#[case::field_dimension_inf("field dimension inf", Some("field too small"))]
#[case::field_required_inf("field required inf", Some("field too small"))]
#[case::field_no_ellipse("field no ellipse", Some("landing ellipse not computed yet"))]
fn verdict_edges(#[case] what: &str, #[case] reason: Option<&str>) {
    let limits = Limits::default();
    let site = limits.site_wind_limit_mps;
    let mut v = go();
    match what {
        "go" => {}
        "gust = critical" => v.gust_mps = v.critical_wind_mps,
        "gust just below critical" => v.gust_mps = v.critical_wind_mps - EPS,
        "gust above critical" => v.gust_mps = 7.5,
        "wind = site limit" => (v.wind_mps, v.critical_wind_mps) = (site, 20.0),
        "wind just below site limit" => (v.wind_mps, v.critical_wind_mps) = (site - EPS, 20.0),
        "gust = site limit" => (v.gust_mps, v.critical_wind_mps) = (site, 20.0),
        "gust just below site limit" => (v.gust_mps, v.critical_wind_mps) = (site - EPS, 20.0),
        "v_tip = minimum" => v.v_tip_mps = limits.min_tip_off_mps,
        "v_tip just below minimum" => v.v_tip_mps = limits.min_tip_off_mps - EPS,
        "margin 0" => v.static_margin_cal = 0.0,
        "margin -0.5" => v.static_margin_cal = -0.5,
        "margin just above 0" => v.static_margin_cal = EPS,
        "tilt = max" => v.tilt_needed_deg = limits.max_tilt_deg,
        "tilt just above max" => v.tilt_needed_deg = limits.max_tilt_deg + EPS,
        "stale" => v.wind_stale = true,
        "no motor" => v.motor_selected = false,
        "gust NaN" => v.gust_mps = f64::NAN,
        "critical NaN" => v.critical_wind_mps = f64::NAN,
        "critical inf" => v.critical_wind_mps = f64::INFINITY,
        "wind NaN" => v.wind_mps = f64::NAN,
        "v_tip NaN" => v.v_tip_mps = f64::NAN,
        "margin NaN" => v.static_margin_cal = f64::NAN,
        "tilt NaN" => v.tilt_needed_deg = f64::NAN,
        // The field: a landing 10 m inside a 200 m field, a C motor's 400 ft (121.92 m) asked.
        field if field.starts_with("field") => {
            let mut f = FieldCheck {
                margin_m: 10.0,
                dimension_m: 200.0,
                required_dimension_m: 400.0 * 0.3048,
                ellipse_included: true,
            };
            match field {
                "field inside" => {}
                "field margin 0" => f.margin_m = 0.0,
                "field margin just below 0" => f.margin_m = -EPS,
                "field no landing" => f.margin_m = f64::NAN,
                "field dimension = required" => f.dimension_m = f.required_dimension_m,
                "field dimension just below required" => {
                    f.dimension_m = f.required_dimension_m - EPS;
                }
                "field dimension NaN" => f.dimension_m = f64::NAN,
                "field dimension inf" => f.dimension_m = f64::INFINITY,
                "field required inf" => f.required_dimension_m = f64::INFINITY,
                "field no ellipse" => f.ellipse_included = false,
                other => panic!("unknown case {other}"),
            }
            v.field = Some(f);
        }
        other => panic!("unknown case {other}"),
    }
    let (ok, reasons) = verdict(&v, &limits);
    match reason {
        None => {
            assert!(ok, "{what}: {reasons:?}");
            assert!(reasons.is_empty(), "{what}: {reasons:?}");
        }
        Some(needle) => {
            assert!(!ok, "{what}: GO");
            // Exactly one reason, the expected one: a mistake elsewhere adds another.
            assert_eq!(reasons.len(), 1, "{what}: {reasons:?}");
            assert!(
                reasons[0].contains(needle),
                "{what}: {reasons:?} lacks {needle:?}"
            );
        }
    }
}

#[test]
fn verdict_lists_every_reason_in_order() {
    // All twelve reasons, the field's three last.
    let v = VerdictInputs {
        wind_mps: 9.0,
        gust_mps: 12.0,
        critical_wind_mps: 7.0,
        v_tip_mps: 5.0,
        static_margin_cal: -1.0,
        tilt_needed_deg: 30.0,
        wind_stale: true,
        motor_selected: false,
        wind_held: Some(WindHeld {
            samples: 1,
            covered_s: 0.0,
        }),
        field: Some(FieldCheck {
            margin_m: -5.0,
            dimension_m: 10.0,
            required_dimension_m: 100.0,
            ellipse_included: false,
        }),
    };
    let (ok, reasons) = verdict(&v, &Limits::default());
    assert!(!ok);
    let heads: Vec<&str> = reasons
        .iter()
        .map(|r| r.split(' ').next().unwrap_or(""))
        .collect();
    assert_eq!(
        heads,
        [
            "no",
            "wind",
            "wind",
            "gust",
            "wind",
            "gust",
            "tip-off",
            "static",
            "tilt",
            "predicted",
            "landing",
            "field"
        ],
        "{reasons:?}"
    );
}

#[test]
fn critical_wind_is_tan_alpha_times_vtip() {
    // (B4) Vw_max = tan(α_max)·Vtip: tan(15°)·26.2 = 7.0203 m/s; tan(0.3)·20 = 6.1867 m/s.
    // Closed form: exact to rounding (1e-12).
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let a = critical_wind_speed(15.0_f64.to_radians(), 26.2);
    assert!(rel(a, 0.267_949_192_431_122_7 * 26.2) < 1e-12, "{a}");
    let b = critical_wind_speed(0.3, 20.0);
    assert!(rel(b, 0.309_336_249_609_623_3 * 20.0) < 1e-12, "{b}");
    assert_eq!(critical_wind_speed(0.0, 20.0), 0.0);
}

#[test]
fn tip_off_velocity_is_c1() {
    // (C1) Vtip = sqrt(2·Yl·(Ft/Mt − g)): 3.8 N on 9.86 g over 1 m = 27.40 m/s; over 0.914 m =
    // 26.20 m/s (the report's); zero when the thrust does not exceed the weight.
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let exact = |l: f64, f: f64, m: f64| (2.0 * l * (f / m - G0_MPS2)).sqrt();
    for (l, f, m) in [(1.0, 3.8, 0.00986), (0.914, 3.8, 0.00986), (2.5, 80.0, 1.2)] {
        let v = tip_off_velocity(l, f, m);
        assert!(rel(v, exact(l, f, m)) < 1e-12, "{l} {f} {m}: {v}");
    }
    assert!(rel(tip_off_velocity(1.0, 3.8, 0.00986), 27.40) < 1e-3);
    assert_eq!(tip_off_velocity(1.0, 0.05, 0.01), 0.0);
}

#[test]
fn pad_model_advice_carries_the_wind_it_was_given() {
    // The advisor's path: the wind-independent model, then one wind. The advice must be for
    // that wind, gust and direction (a gust dropped here would be judged as calm air).
    use tipoff_estimator::advice::PadModel;
    use tipoff_estimator::conditions::Conditions;
    use tipoff_estimator::motor::Catalog;
    use tipoff_estimator::rocket::Rocket;
    let r = Rocket::from_toml_str(
        include_str!("../../config/rockets/report-validation.toml"),
        "report-validation.toml",
    )
    .expect("rocket");
    let m = r
        .reference_motor(&Catalog::new())
        .expect("motor")
        .expect("reference motor");
    let pad = PadModel::new(&r, &m, &Conditions::default(), &Limits::default()).expect("pad");
    let e = pad.advise(5.0, 250.0, 7.5).expect("advice");
    assert_eq!(
        (e.wind_speed_mps, e.wind_from_deg, e.gust_mps),
        (5.0, 250.0, 7.5)
    );
    assert_eq!(e.tilt_azimuth_deg, 70.0);
    assert!(
        !e.go,
        "a 7.5 m/s gust reaches the critical wind: {:?}",
        e.reasons
    );
    let err = pad
        .advise(1.0, 400.0, 1.0)
        .expect_err("direction out of range");
    assert!(err.to_string().contains("wind_from_deg"), "{err}");
}

#[test]
fn report_as_printed_is_table_2_with_the_printed_turn_loss() {
    // The report's own estimate (Figures 6 and 7 are reproduced with it) differs from the
    // default constants in the turn-loss reading only. cargo-mutants lists the field deletions
    // of this constant's expression whatever the filter: without `turn_loss: Printed` it would
    // silently become the default. (C9)–(C10) as printed, `Mt·Vtip²·(Cdo + CNα·α²)/CNα`, and the
    // induced reading `Mt·Vtip²·α²`, by hand for the validation rocket's figures (9.86 g,
    // 26.2 m/s, α 0.1 rad, CNα 11.97, Cdo 0.29 + 4.5·0.02): exact to rounding (1e-12).
    use tipoff_estimator::estimates::{
        Constants, REPORT_AS_PRINTED, TABLE_2, TurnLoss, turn_loss_energy_as,
    };
    assert_eq!(REPORT_AS_PRINTED.turn_loss, TurnLoss::Printed);
    assert_eq!(TABLE_2.turn_loss, TurnLoss::Induced);
    assert_eq!(
        Constants {
            turn_loss: TurnLoss::Induced,
            ..REPORT_AS_PRINTED
        },
        TABLE_2
    );
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let (mt, v, alpha, cna, cd0) = (0.00986, 26.2, 0.1, 11.97, 0.29 + 4.5 * 0.02);
    let printed = mt * v * v * (cd0 + cna * alpha * alpha) / cna;
    let induced = mt * v * v * alpha * alpha;
    let e = |c: Constants| turn_loss_energy_as(c.turn_loss, mt, v, alpha, cna, cd0);
    assert!(
        rel(e(REPORT_AS_PRINTED), printed) < 1e-12,
        "{}",
        e(REPORT_AS_PRINTED)
    );
    assert!(rel(e(TABLE_2), induced) < 1e-12, "{}", e(TABLE_2));
}

/// The wind window's least samples and cover (issue 23, item 9): at, just inside and just
/// outside each edge; none (a wind given by hand) is not judged; NaN cover counts against GO.
#[test]
fn a_wind_window_too_young_for_a_gust_is_no_go() {
    let held = |samples: u32, covered_s: f64| VerdictInputs {
        wind_held: Some(WindHeld { samples, covered_s }),
        ..go()
    };
    let young = |v: &VerdictInputs| {
        let (ok, reasons) = verdict(v, &Limits::default());
        assert_eq!(ok, reasons.is_empty());
        reasons
            .iter()
            .any(|r| r.starts_with("wind window too young"))
    };
    assert_eq!((MIN_GO_WIND_SAMPLES, MIN_GO_WIND_COVER_S), (3, 3.0));
    assert!(!young(&go()));
    assert!(verdict(&held(3, 3.0), &Limits::default()).0);
    assert!(verdict(&held(40, 9.5), &Limits::default()).0);
    for (n, s) in [
        (1, 0.0),
        (2, 5.0),
        (3, 3.0 - EPS),
        (100, 2.9),
        (3, f64::NAN),
    ] {
        assert!(young(&held(n, s)), "{n} samples over {s} s");
    }
    let (_, reasons) = verdict(&held(1, 0.0), &Limits::default());
    assert_eq!(
        reasons,
        ["wind window too young for a gust: 1 samples over 0.0 s (GO needs 3 over 3 s)"]
    );
}
