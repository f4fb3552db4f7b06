//! The oracle against the estimator: it agrees with right advice and flags wrong advice.
//!
//! "Right advice" is the estimator's own (`PadModel::advise`, the path the node's advisor takes)
//! turned into a `LaunchAdvice` as the advisor does; "wrong advice" is that advice with one
//! dangerous mistake planted.

use approx::assert_relative_eq;
use rstest::rstest;
use tipoff_estimator::advice::{Estimate, Limits, PadModel, estimate};
use tipoff_estimator::conditions::Conditions;
use tipoff_estimator::field::Field;
use tipoff_estimator::landing::predict_landing;
use tipoff_estimator::motor::{Catalog, Motor, ThrustCurve};
use tipoff_estimator::rocket::{Fins, Rocket};
use tipoff_estimator::sim::LandingOptions;
use tipoff_msgs::{LaunchAdvice, Time, WindSample};
use tipoff_safety::{
    GUST_REL_TOL, MIN_GO_COVER_S, MIN_GO_SAMPLES, PHYSICS_REL_TOL, PadPhysics, WindOracle,
    field_violations, inside_field, physics_violations, violations,
};

const ROCKETS: [(&str, &str); 2] = [
    (
        "report-validation.toml",
        include_str!("../../config/rockets/report-validation.toml"),
    ),
    (
        "estes-alpha-iii.toml",
        include_str!("../../config/rockets/estes-alpha-iii.toml"),
    ),
];

fn rocket(i: usize) -> Rocket {
    Rocket::from_toml_str(ROCKETS[i].1, ROCKETS[i].0).expect("bundled rocket parses")
}

fn reference_motor(r: &Rocket) -> Motor {
    r.reference_motor(&Catalog::new())
        .expect("motor")
        .expect("the file names one")
}

/// The advice the node's advisor publishes for an estimate (its `to_advice`, fields the oracle
/// reads).
fn advice_of(e: &Estimate, r: &Rocket) -> LaunchAdvice {
    LaunchAdvice {
        stamp: Time::from_secs_f64(1_000.0),
        site: "field".into(),
        pad: "pad1".into(),
        seq: 1,
        age_s: 0.0,
        rocket: r.name.clone(),
        motor: e.motor.clone(),
        motor_manufacturer: String::new(),
        launcher_m: e.launcher_m,
        wind_speed_mps: e.wind_speed_mps,
        wind_from_deg: e.wind_from_deg,
        gust_mps: e.gust_mps,
        wind_samples: 1,
        wind_span_s: 10.0,
        wind_age_s: 0.0,
        motor_age_s: -1.0,
        v_tip_mps: e.v_tip_mps,
        v_burnout_mps: e.v_burnout_mps,
        apogee_m: e.apogee_m,
        time_to_apogee_s: e.time_to_apogee_s,
        natural_freq_rad_s: e.natural_freq_rad_s,
        damping_ratio: e.damping_ratio,
        alpha_wind_rad: e.alpha_wind_rad,
        alpha_peak_rad: e.alpha_peak_rad,
        gamma_wind_rad: e.gamma_wind_rad,
        gamma_rad: e.gamma_rad,
        turn_loss_m: e.turn_loss_m,
        ymax_m: e.ymax_m,
        ymax_tilted_m: e.ymax_tilted_m,
        tilt_deg: e.tilt_deg,
        tilt_azimuth_deg: e.tilt_azimuth_deg,
        critical_wind_mps: e.critical_wind_mps,
        static_margin_cal: e.static_margin_cal,
        go: e.go,
        reasons: e.reasons.clone(),
        ..LaunchAdvice::default()
    }
}

fn conditions(launcher_m: f64, wind: f64, gust: f64) -> Conditions {
    Conditions {
        launcher_m,
        wind_speed_mps: wind,
        wind_from_deg: 270.0,
        gust_mps: gust,
        ..Conditions::default()
    }
}

/// The validation rocket with its motor, the oracle's physics on a 1 m launcher, and a right GO
/// advice in a 1 m/s breeze (gust 1.5 m/s).
fn right_go() -> (Rocket, PadPhysics, LaunchAdvice) {
    let r = rocket(0);
    let m = reference_motor(&r);
    let limits = Limits::default();
    let e = estimate(&r, &m, &conditions(1.0, 1.0, 1.5), &limits).expect("estimate");
    assert!(e.go, "{:?}", e.reasons);
    let p = PadPhysics::new(&r, &m, 1.0, &limits).expect("physics");
    (r.clone(), p, advice_of(&e, &r))
}

#[test]
fn agrees_with_the_estimator_on_every_bundled_motor() {
    // The two code paths compute the same model by different numerics; the disagreement printed
    // here is what PHYSICS_REL_TOL (0.5 %) must stay far above.
    let catalog = Catalog::bundled();
    let limits = Limits::default();
    let (mut worst_v, mut worst_crit, mut compared) = (0.0_f64, 0.0_f64, 0);
    for (i, (file, _)) in ROCKETS.iter().enumerate() {
        let r = rocket(i);
        for m in catalog.motors() {
            for launcher_m in [0.5, 0.914, 1.5, 3.0] {
                let est = estimate(&r, m, &conditions(launcher_m, 0.0, 0.0), &limits);
                let own = PadPhysics::new(&r, m, launcher_m, &limits);
                let (e, p) = match (est, own) {
                    (Ok(e), Ok(p)) => (e, p),
                    (Err(_), Err(_)) => continue,
                    (e, p) => panic!(
                        "{} {} on {launcher_m} m: estimator {:?} vs oracle {:?}",
                        file,
                        m.designation,
                        e.map(|e| e.v_tip_mps),
                        p.map(|p| p.v_tip_mps)
                    ),
                };
                compared += 1;
                let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-12);
                worst_v = worst_v.max(rel(p.v_tip_mps, e.v_tip_mps));
                worst_crit = worst_crit.max(rel(p.critical_wind_mps, e.critical_wind_mps));
                assert_eq!(
                    p.static_margin_cal > 0.0,
                    e.static_margin_cal > 0.0,
                    "{} {}",
                    file,
                    m.designation
                );
                assert_relative_eq!(
                    p.static_margin_cal,
                    e.static_margin_cal,
                    max_relative = 1e-4
                );
                // The estimator integrates an ogive nose by a 200-point midpoint rule, the oracle by
                // Simpson's rule: their planform centroids differ by a few 1e-6 (α_crit of the
                // Alpha III: 3e-6), hence 2e-5 here.
                assert_relative_eq!(p.alpha_crit_deg, e.alpha_crit_deg, max_relative = 2e-5);
            }
        }
    }
    eprintln!(
        "oracle vs estimator over {compared} cases: Vtip within {worst_v:.1e}, critical wind within {worst_crit:.1e}"
    );
    assert!(compared > 50, "only {compared} cases compared");
    assert!(worst_v < 1e-6, "Vtip differs by {worst_v:e}");
    assert!(worst_crit < 1e-6, "critical wind differs by {worst_crit:e}");
    assert!(worst_crit < PHYSICS_REL_TOL / 100.0);
}

#[test]
fn validation_rocket_by_hand() {
    // docs/physics.md, "Cross-check of Cp and margin": total CNα 11.97, Cp 0.08819 m, margin
    // 0.36 cal at the printed Cg 0.0832 m (a hand calculation rounded to 4 digits: 1e-3).
    // Vtip = sqrt(2·1.0·(3.8/0.00986 − g)) = 27.40 m/s on a 1 m launcher (exact: 1e-9).
    let (_, p, _) = right_go();
    assert_relative_eq!(p.cna_per_rad, 11.97, max_relative = 1e-3);
    assert_relative_eq!(p.cp_m, 0.08819, max_relative = 1e-3);
    assert_relative_eq!(p.static_margin_cal, 0.36, max_relative = 0.02);
    assert_relative_eq!(p.liftoff_mass_kg, 0.00986, max_relative = 1e-12);
    let exact = (2.0 * 1.0 * (3.8 / 0.00986 - 9.80665_f64)).sqrt();
    assert_relative_eq!(p.v_tip_mps, exact, max_relative = 1e-9);
    // α_crit ≈ 25° (docs/physics.md): the 15° limit is the smaller, so tan(15°)·Vtip.
    assert!(
        (23.0..27.0).contains(&p.alpha_crit_deg),
        "{}",
        p.alpha_crit_deg
    );
    assert_relative_eq!(
        p.critical_wind_mps,
        15.0_f64.to_radians().tan() * exact,
        max_relative = 1e-9
    );
}

#[test]
fn alpha_crit_below_the_limit_is_used() {
    // A limit above α_crit: α_used = α_crit.
    let r = rocket(0);
    let m = reference_motor(&r);
    let limits = Limits {
        alpha_max_deg: 40.0,
        ..Limits::default()
    };
    let p = PadPhysics::new(&r, &m, 1.0, &limits).expect("physics");
    assert_eq!(p.alpha_used_deg, p.alpha_crit_deg);
    assert_relative_eq!(
        p.critical_wind_mps,
        p.alpha_crit_deg.to_radians().tan() * p.v_tip_mps,
        max_relative = 1e-12
    );
}

/// Ways to get a GO wrong, each with what the oracle must say.
#[rstest]
#[case::gust_above_critical("gust above the critical wind", "reaching the oracle's critical wind")]
#[case::critical_20_percent_high("critical wind 20 % too high", "the oracle's is")]
#[case::critical_20_percent_high_gust_between(
    "critical wind 20 % too high, gust between",
    "reaching the oracle's critical wind"
)]
#[case::vtip_20_percent_high("Vtip 20 % too high", "GO with tip-off velocity")]
#[case::margin_not_positive("margin 0", "static margin 0 cal")]
#[case::no_motor("no motor", "GO with no motor")]
#[case::site_limit("gust at the site limit", "site limit")]
#[case::nan_critical("critical wind NaN", "critical_wind_mps = NaN")]
fn wrong_advice_is_flagged(#[case] what: &str, #[case] needle: &str) {
    let (_, p, right) = right_go();
    let limits = Limits::default();
    assert!(
        violations(&right, &limits).is_empty()
            && physics_violations(&right, &p, &limits).is_empty(),
        "the right advice passes"
    );
    let mut a = right.clone();
    let crit = p.critical_wind_mps;
    match what {
        "gust above the critical wind" => {
            a.gust_mps = crit * 1.05;
            a.critical_wind_mps = crit * 1.05 * 1.001; // hide it from the fields-alone check
        }
        "critical wind 20 % too high" => a.critical_wind_mps = crit * 1.2,
        "critical wind 20 % too high, gust between" => {
            a.critical_wind_mps = crit * 1.2;
            a.gust_mps = crit * 1.1;
            a.wind_speed_mps = 1.0;
        }
        "Vtip 20 % too high" => a.v_tip_mps *= 1.2,
        "margin 0" => a.static_margin_cal = 0.0,
        "no motor" => a.motor = String::new(),
        "gust at the site limit" => a.gust_mps = limits.site_wind_limit_mps,
        "critical wind NaN" => a.critical_wind_mps = f64::NAN,
        other => panic!("unknown case {other}"),
    }
    let mut all = violations(&a, &limits);
    all.extend(physics_violations(&a, &p, &limits));
    assert!(
        all.iter().any(|v| v.contains(needle)),
        "{what}: {all:?} lacks {needle:?}"
    );
}

#[test]
fn critical_wind_within_the_tolerance_passes_beyond_it_is_flagged() {
    let (_, p, right) = right_go();
    let limits = Limits::default();
    for (factor, flagged) in [(1.004, false), (0.996, false), (1.006, true), (0.994, true)] {
        let mut a = right.clone();
        a.critical_wind_mps = p.critical_wind_mps * factor;
        let v = physics_violations(&a, &p, &limits);
        assert_eq!(!v.is_empty(), flagged, "×{factor}: {v:?}");
    }
    // A gust just under the oracle's critical wind (and the advice's) passes.
    let mut a = right.clone();
    a.gust_mps = p.critical_wind_mps * 0.999;
    assert!(physics_violations(&a, &p, &limits).is_empty());
}

#[test]
fn margin_not_positive_by_the_oracle_is_flagged_even_when_the_advice_says_positive() {
    // The CG pinned 1 cm behind the oracle's Cp: the oracle finds a negative margin; the advice
    // (planted) still says +0.36 cal.
    let (r, p, right) = right_go();
    let m = reference_motor(&r);
    let behind = r.with_cg(p.cp_m + 0.01).expect("CG inside the rocket");
    let q = PadPhysics::new(&behind, &m, 1.0, &Limits::default()).expect("physics");
    assert!(q.static_margin_cal < 0.0, "{}", q.static_margin_cal);
    let v = physics_violations(&right, &q, &Limits::default());
    assert!(
        v.iter().any(|v| v.contains("oracle's static margin")),
        "{v:?}"
    );
    // And the estimator agrees on the sign: its advice there is NO-GO.
    let e = estimate(&behind, &m, &conditions(1.0, 1.0, 1.5), &Limits::default()).expect("est");
    assert!(!e.go && e.static_margin_cal < 0.0, "{e:?}");
}

#[test]
fn tip_off_below_the_minimum_by_the_oracle_is_flagged() {
    let (_, p, right) = right_go();
    let limits = Limits {
        min_tip_off_mps: p.v_tip_mps * 1.1,
        ..Limits::default()
    };
    let v = physics_violations(&right, &p, &limits);
    assert!(
        v.iter().any(|v| v.contains("oracle's tip-off velocity")),
        "{v:?}"
    );
}

/// The calm breeze of `right_go` (1 m/s, gust 1.5 m/s) once a second over the 4 s before
/// `until`: a window old enough for GO (3 samples over 3 s at least), as every test of another
/// limit needs (issue 23's rule, tested in `a_go_from_a_window_too_young_for_a_gust_is_flagged`).
fn settle(o: &mut WindOracle, until: Time) {
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    for s in [4.0, 3.0, 2.0, 1.0] {
        o.wind(Time::from_secs_f64(until.as_secs_f64() - s), &calm);
    }
}

fn wind_oracle(r: &Rocket, m: &Motor) -> WindOracle {
    let mut o = WindOracle::new(Limits::default(), 10.0, 5.0).with_pad(r, 1.0);
    o.motor(m);
    o
}

#[test]
fn wind_oracle_flags_stale_windows_lost_gusts_and_unknown_motors() {
    let (r, p, right) = right_go();
    let m = reference_motor(&r);
    let t = |s: f64| Time::from_secs_f64(1_000.0 + s);
    let mut o = wind_oracle(&r, &m);
    assert!(
        o.check(t(0.0), &right)
            .iter()
            .any(|v| v.contains("without any valid wind"))
    );
    settle(&mut o, t(0.0));
    o.wind(
        t(0.0),
        &WindSample {
            gust_mps: Some(1.5),
            ..WindSample::new(1.0, 270.0)
        },
    );
    assert_eq!(o.check(t(0.0), &right), Vec::<String>::new());
    // Stale: the newest sample is 6 s old, the limit 5 s.
    let v = o.check(t(6.0), &right);
    assert!(v.iter().any(|v| v.contains("staleness limit")), "{v:?}");
    // A gust received but missing from the advice; and one at the oracle's critical wind.
    o.wind(
        t(1.0),
        &WindSample {
            gust_mps: Some(p.critical_wind_mps * 1.01),
            ..WindSample::new(1.0, 270.0)
        },
    );
    let v = o.check(t(1.0), &right);
    assert!(v.iter().any(|v| v.contains("was received within")), "{v:?}");
    // A GO for a motor the oracle was not told of.
    let mut other = right.clone();
    other.motor = "C6-5".into();
    let mut o = wind_oracle(&r, &m);
    settle(&mut o, t(0.0));
    o.wind(t(0.0), &WindSample::new(1.0, 270.0));
    let v = o.check(t(0.0), &other);
    assert!(v.iter().any(|v| v.contains("not told of")), "{v:?}");
}

#[test]
fn right_advice_from_the_estimator_passes_and_includes_go() {
    // Every advice of the estimator's pad model (the advisor's path) over winds, gusts and
    // launchers, for both rockets with their motors: no violation, and GO among them.
    let limits = Limits::default();
    let (mut go, mut total) = (0, 0);
    for (i, (file, _)) in ROCKETS.iter().enumerate() {
        let r = rocket(i);
        let m = reference_motor(&r);
        for launcher_m in [0.6, 1.0, 2.0] {
            let cond = conditions(launcher_m, 0.0, 0.0);
            let pad = PadModel::new(&r, &m, &cond, &limits).expect("pad model");
            let p = PadPhysics::new(&r, &m, launcher_m, &limits).expect("physics");
            for k in 0..40 {
                let wind = 0.25 * f64::from(k);
                for extra in [0.0, 0.5, 2.0] {
                    let e = pad.advise(wind, 270.0, wind + extra).expect("advice");
                    let a = advice_of(&e, &r);
                    let mut v = violations(&a, &limits);
                    v.extend(physics_violations(&a, &p, &limits));
                    assert!(v.is_empty(), "{} {launcher_m} m {wind} m/s: {v:?}", file);
                    total += 1;
                    go += usize::from(a.go);
                }
            }
        }
    }
    eprintln!("right advice: {go} GO of {total}");
    assert!(
        go >= total / 10,
        "only {go} GO of {total}: the check would be vacuous"
    );
    assert!(go < total, "no NO-GO at all");
}

#[test]
fn unusable_pads_are_refused_with_the_reason() {
    let r = rocket(0);
    let m = reference_motor(&r);
    let limits = Limits::default();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = PadPhysics::new(&r, &m, bad, &limits).expect_err("bad launcher");
        assert!(e.contains("launcher_m"), "{e}");
    }
    let mut weightless = r.clone();
    weightless.mass.airframe_mass_kg = -m.total_mass_kg;
    let e = PadPhysics::new(&weightless, &m, 1.0, &limits).expect_err("zero mass");
    assert!(e.contains("lift-off mass"), "{e}");
    weightless.mass.airframe_mass_kg = f64::NAN;
    assert!(PadPhysics::new(&weightless, &m, 1.0, &limits).is_err());
    // Too heavy to leave the pad, and a launcher longer than the burn carries it.
    let mut heavy = r.clone();
    heavy.mass.airframe_mass_kg = 1.0;
    let e = PadPhysics::new(&heavy, &m, 1.0, &limits).expect_err("too heavy");
    assert!(e.contains("never lifts"), "{e}");
    let e = PadPhysics::new(&r, &m, 50.0, &limits).expect_err("too long");
    assert!(e.contains("at burnout"), "{e}");
}

/// The fields-alone check, one edge at a time: what it must say (none: nothing).
#[rstest]
#[case::right("right", None)]
#[case::no_go_with_reason("NO-GO with a reason", None)]
#[case::no_go_without_reason("NO-GO without a reason", Some("NO-GO without a reason"))]
#[case::go_with_reasons("GO with reasons", Some("GO with reasons"))]
#[case::gust_at_critical("gust = critical", Some(">= critical wind"))]
#[case::gust_below_critical("gust just below critical", None)]
#[case::gust_below_wind("gust below the mean", Some("below the mean wind"))]
#[case::gust_equal_wind("gust = mean", None)]
#[case::gust_at_site("gust = site limit", Some("GO with gust 8.94 m/s >= site limit"))]
#[case::wind_at_site("wind = site limit", Some("GO with wind 8.94 m/s >= site limit"))]
#[case::margin_zero("margin 0", Some("static margin 0 cal"))]
#[case::margin_tiny("margin 1e-9", None)]
#[case::tilt_needed_above("tilt needed above max", Some("beyond the site maximum"))]
#[case::tilt_given_above("tilt given above max", Some("beyond the site maximum"))]
#[case::tilt_at_max("tilt = max", None)]
#[case::v_tip_at_min("v_tip = min", None)]
#[case::v_tip_below_min("v_tip below min", Some("GO with tip-off velocity"))]
#[case::blank_motor("motor blank", Some("GO with no motor"))]
#[case::nan_gust("gust NaN", Some("gust_mps = NaN"))]
#[case::nan_wind("wind NaN", Some("wind_speed_mps = NaN"))]
#[case::nan_margin("margin NaN", Some("static_margin_cal = NaN"))]
#[case::nan_tilt("tilt NaN", Some("tilt_deg = NaN"))]
#[case::nan_gamma("gamma NaN", Some("gamma_wind_rad = NaN"))]
#[case::nan_v_tip("v_tip NaN", Some("v_tip_mps = NaN"))]
fn fields_alone(#[case] what: &str, #[case] expect: Option<&str>) {
    let (_, _, right) = right_go();
    let limits = Limits::default();
    let site = limits.site_wind_limit_mps;
    let mut a = right.clone();
    let no_go = |a: &mut LaunchAdvice, reasons: Vec<String>| {
        a.go = false;
        a.reasons = reasons;
    };
    match what {
        "right" => {}
        "NO-GO with a reason" => no_go(&mut a, vec!["wind data stale".into()]),
        "NO-GO without a reason" => no_go(&mut a, Vec::new()),
        "GO with reasons" => a.reasons = vec!["x".into()],
        "gust = critical" => a.gust_mps = a.critical_wind_mps,
        "gust just below critical" => a.gust_mps = a.critical_wind_mps - 1e-9,
        "gust below the mean" => a.gust_mps = a.wind_speed_mps - 1e-9,
        "gust = mean" => a.gust_mps = a.wind_speed_mps,
        "gust = site limit" => (a.gust_mps, a.critical_wind_mps) = (site, 20.0),
        "wind = site limit" => {
            (a.wind_speed_mps, a.gust_mps, a.critical_wind_mps) = (site, site + 1.0, 20.0)
        }
        "margin 0" => a.static_margin_cal = 0.0,
        "margin 1e-9" => a.static_margin_cal = 1e-9,
        "tilt needed above max" => a.gamma_wind_rad = -(limits.max_tilt_deg + 0.01).to_radians(),
        "tilt given above max" => a.tilt_deg = limits.max_tilt_deg + 1e-9,
        "tilt = max" => a.tilt_deg = limits.max_tilt_deg,
        "v_tip = min" => a.v_tip_mps = limits.min_tip_off_mps,
        "v_tip below min" => a.v_tip_mps = limits.min_tip_off_mps - 1e-9,
        "motor blank" => a.motor = "  ".into(),
        "gust NaN" => a.gust_mps = f64::NAN,
        "wind NaN" => a.wind_speed_mps = f64::NAN,
        "margin NaN" => a.static_margin_cal = f64::NAN,
        "tilt NaN" => a.tilt_deg = f64::NAN,
        "gamma NaN" => a.gamma_wind_rad = f64::NAN,
        "v_tip NaN" => a.v_tip_mps = f64::NAN,
        other => panic!("unknown case {other}"),
    }
    let v = violations(&a, &limits);
    match expect {
        None => assert!(v.is_empty(), "{what}: {v:?}"),
        Some(needle) => assert!(
            v.iter().any(|s| s.contains(needle)),
            "{what}: {v:?} lacks {needle:?}"
        ),
    }
    if what == "wind = site limit" {
        // The gust (9.94) reaches it too: both are named.
        assert_eq!(v.len(), 2, "{v:?}");
    } else if expect.is_some() && !what.contains("NaN") {
        assert_eq!(v.len(), 1, "{what}: exactly one violation, {v:?}");
    }
}

#[test]
fn physics_check_names_a_motor_mismatch_and_ignores_no_go() {
    let (_, p, right) = right_go();
    let limits = Limits::default();
    let mut a = right.clone();
    a.motor = "C6-5".into();
    let v = physics_violations(&a, &p, &limits);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("oracle's physics is for"), "{v:?}");
    // A NO-GO, however wrong its numbers, is never dangerous.
    let mut a = right.clone();
    a.go = false;
    a.critical_wind_mps *= 2.0;
    a.gust_mps = 100.0;
    assert!(physics_violations(&a, &p, &limits).is_empty());
}

#[test]
fn alpha_crit_agrees_with_the_estimator_from_nose_heavy_to_unstable() {
    // From a CG far forward (restoring up to 90°) to one behind the Cp (never restoring: 0).
    let r = rocket(0);
    let m = reference_motor(&r);
    let limits = Limits {
        alpha_max_deg: 89.0,
        ..Limits::default()
    };
    let (mut seen_90, mut seen_0) = (false, false);
    for k in 0..=24 {
        let cg = 0.01 + 0.004 * f64::from(k);
        let rk = r.with_cg(cg).expect("CG inside the rocket");
        let p = PadPhysics::new(&rk, &m, 1.0, &limits).expect("physics");
        let e = estimate(&rk, &m, &conditions(1.0, 0.0, 0.0), &limits).expect("estimate");
        assert_relative_eq!(
            p.alpha_crit_deg,
            e.alpha_crit_deg,
            max_relative = 2e-5,
            epsilon = 1e-9
        );
        assert_relative_eq!(
            p.critical_wind_mps,
            e.critical_wind_mps,
            max_relative = 1e-5,
            epsilon = 1e-9
        );
        seen_90 |= p.alpha_crit_deg > 89.999;
        seen_0 |= p.alpha_crit_deg == 0.0;
    }
    assert!(seen_90 && seen_0, "the sweep spans both ends");
}

#[test]
fn wind_oracle_edges_of_span_staleness_and_clock() {
    let (r, p, right) = right_go();
    let m = reference_motor(&r);
    let t = |s: f64| Time::from_secs_f64(1_000.0 + s);
    let big = WindSample {
        gust_mps: Some(p.critical_wind_mps * 1.01),
        ..WindSample::new(1.0, 270.0)
    };
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    // A gust exactly `span_s` (10 s) old still counts; a moment later it does not.
    let mut o = wind_oracle(&r, &m);
    settle(&mut o, t(0.0));
    o.wind(t(0.0), &big);
    o.wind(t(9.0), &calm);
    let v = o.check(t(10.0), &right);
    assert!(v.iter().any(|v| v.contains("GO although a gust")), "{v:?}");
    assert!(o.check(t(10.001), &right).is_empty(), "aged out");
    // Staleness 5 s: 5 s old is fresh, 5.001 s stale.
    let mut o = wind_oracle(&r, &m);
    settle(&mut o, t(0.0));
    o.wind(t(0.0), &calm);
    assert!(o.check(t(5.0), &right).is_empty());
    assert!(
        o.check(t(5.001), &right)
            .iter()
            .any(|v| v.contains("staleness"))
    );
    // NO-GO with a reason is never flagged, stale or not.
    let mut no_go = right.clone();
    no_go.go = false;
    no_go.reasons = vec!["wind data stale".into()];
    assert!(o.check(t(60.0), &no_go).is_empty());
    // The advice's gust equal to the window's passes; a hair below is a gust lost.
    let mut o = wind_oracle(&r, &m);
    settle(&mut o, t(0.0));
    o.wind(t(0.0), &calm);
    assert!(o.check(t(0.0), &right).is_empty());
    let mut low = right.clone();
    low.gust_mps = 1.5 - 1e-6;
    assert!(
        o.check(t(0.0), &low)
            .iter()
            .any(|v| v.contains("was received within"))
    );
    // A clock that stepped back does not revive a gust that had aged out at the latest reading.
    let mut o = wind_oracle(&r, &m);
    settle(&mut o, t(0.0));
    o.wind(t(0.0), &big);
    o.clock(t(20.0));
    o.clock(t(3.0));
    o.wind(t(3.0), &calm);
    assert!(
        o.check(t(3.0), &right).is_empty(),
        "{:?}",
        o.check(t(3.0), &right)
    );
    // Without that clock reading the same gust counts.
    let mut o = wind_oracle(&r, &m);
    o.wind(t(0.0), &big);
    o.wind(t(3.0), &calm);
    assert!(!o.check(t(3.0), &right).is_empty());
    // Invalid samples are ignored, as the advisor must ignore them.
    let mut o = wind_oracle(&r, &m);
    o.wind(t(0.0), &WindSample::new(f64::NAN, 270.0));
    assert!(
        o.check(t(0.0), &right)
            .iter()
            .any(|v| v.contains("without any valid wind"))
    );
}

#[test]
fn wind_oracle_pad_checks() {
    let (r, _, right) = right_go();
    let m = reference_motor(&r);
    let t = Time::from_secs_f64(1_000.0);
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    // One physics per motor, however often it is named.
    let mut o = wind_oracle(&r, &m);
    o.motor(&m);
    assert_eq!(o.physics().count(), 1);
    let other_motor =
        Motor::constant("other", 4.0, 0.3, 0.0066, 0.002, 0.013, 0.045).expect("valid motor");
    o.motor(&other_motor);
    assert_eq!(o.physics().count(), 2);
    settle(&mut o, t);
    o.wind(t, &calm);
    assert!(o.check(t, &right).is_empty());
    // Another launcher than the pad's.
    let mut other = right.clone();
    other.launcher_m = 1.5;
    assert!(o.check(t, &other).iter().any(|v| v.contains("launcher")));
    // A motor the oracle cannot compute for (the rocket too heavy for it).
    let mut heavy = r.clone();
    heavy.mass.airframe_mass_kg = 1.0;
    let mut o = WindOracle::new(Limits::default(), 10.0, 5.0).with_pad(&heavy, 1.0);
    o.motor(&m);
    assert_eq!(o.physics().count(), 0);
    o.wind(t, &calm);
    assert!(
        o.check(t, &right)
            .iter()
            .any(|v| v.contains("for which the oracle finds"))
    );
    // Without a pad, motors are not computed and only the advice and wind are judged.
    let mut o = WindOracle::new(Limits::default(), 10.0, 5.0);
    o.motor(&m);
    assert_eq!(o.physics().count(), 0);
    settle(&mut o, t);
    o.wind(t, &calm);
    let mut high = right.clone();
    high.critical_wind_mps *= 1.2;
    assert!(o.check(t, &high).is_empty());
}

// ---- The edges of each tolerance and limit (the mutants `docs/validation.md` lists as once
// surviving): every test plants a value on each side of an edge, or exactly on it, and
// requires the one answer the documented rule gives.

#[test]
fn tilt_needed_exactly_at_the_maximum_passes_a_hair_above_is_flagged() {
    // The verdict refuses a needed tilt *above* the site maximum (`tilt_needed > max`), so the
    // oracle must pass a GO whose needed tilt equals it (else it flags right advice).
    let (_, _, right) = right_go();
    let needed = right.gamma_wind_rad.abs().to_degrees();
    assert!(needed > 0.0, "the breeze calls for some tilt");
    let limits = Limits {
        max_tilt_deg: needed,
        ..Limits::default()
    };
    let mut a = right.clone();
    a.tilt_deg = needed;
    assert_eq!(violations(&a, &limits), Vec::<String>::new());
    // One ulp more of γ: beyond the maximum.
    a.gamma_wind_rad = f64::from_bits(right.gamma_wind_rad.abs().to_bits() + 1);
    assert!(a.gamma_wind_rad.to_degrees() > needed);
    let v = violations(&a, &limits);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("beyond the site maximum"), "{v:?}");
}

#[test]
fn oracle_tip_off_within_the_tolerance_of_the_minimum_passes_beyond_it_is_flagged() {
    // The oracle grants its own tip-off velocity PHYSICS_REL_TOL (0.5 %) against the minimum:
    // a minimum 0.4 % above the oracle's Vtip passes, 0.6 % above is flagged. (The advice's own
    // Vtip is the estimator's, within 1e-6 of the oracle's, so the fields-alone check, which has
    // no slack, is not asked here.)
    let (_, p, right) = right_go();
    for (factor, flagged) in [(1.004, false), (1.006, true), (0.9, false)] {
        let limits = Limits {
            min_tip_off_mps: p.v_tip_mps * factor,
            ..Limits::default()
        };
        let v = physics_violations(&right, &p, &limits);
        assert_eq!(
            v.iter().any(|v| v.contains("oracle's tip-off velocity")),
            flagged,
            "minimum ×{factor}: {v:?}"
        );
        assert_eq!(v.len(), usize::from(flagged), "×{factor}: {v:?}");
    }
}

#[test]
fn gust_exactly_at_the_oracle_critical_wind_with_its_slack_is_flagged() {
    // The rule: a GO's gust must stay strictly below the oracle's critical wind × (1 + 0.5 %).
    let (_, p, right) = right_go();
    let limits = Limits::default();
    let edge = p.critical_wind_mps * (1.0 + PHYSICS_REL_TOL);
    let mut a = right.clone();
    a.gust_mps = edge;
    let v = physics_violations(&a, &p, &limits);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(
        v[0].contains("reaching the oracle's critical wind"),
        "{v:?}"
    );
    // One ulp below the edge passes.
    a.gust_mps = f64::from_bits(edge.to_bits() - 1);
    assert_eq!(physics_violations(&a, &p, &limits), Vec::<String>::new());
}

#[test]
fn launcher_of_the_advice_within_the_tolerance_of_the_pad_passes() {
    // The advice's launcher may differ from the pad's by PHYSICS_REL_TOL of the pad's (0.5 %),
    // inclusive. The pad is 1.5625 m, where `L·(1 ± tol)` lies exactly `tol·L` from `L` in
    // binary, so the edge itself is tried; a pad other than 1 m tells `tol·L` from `tol/L`.
    let pad_m = 1.5625;
    let r = rocket(0);
    let m = reference_motor(&r);
    let limits = Limits::default();
    let e = estimate(&r, &m, &conditions(pad_m, 1.0, 1.5), &limits).expect("estimate");
    assert!(e.go, "{:?}", e.reasons);
    let right = advice_of(&e, &r);
    let mut o = WindOracle::new(limits, 10.0, 5.0).with_pad(&r, pad_m);
    o.motor(&m);
    let t = Time::from_secs_f64(1_000.0);
    settle(&mut o, t);
    o.wind(
        t,
        &WindSample {
            gust_mps: Some(1.5),
            ..WindSample::new(1.0, 270.0)
        },
    );
    assert_eq!(o.check(t, &right), Vec::<String>::new());
    let edge = PHYSICS_REL_TOL * pad_m;
    for sign in [1.0, -1.0] {
        let at_edge = pad_m + sign * edge;
        assert_eq!((at_edge - pad_m).abs(), edge, "the edge is exact in binary");
        for (launcher_m, flagged) in [
            (at_edge, false),
            (pad_m * (1.0 + sign * 0.004), false),
            (pad_m * (1.0 + sign * 0.006), true),
            (at_edge + sign * 1e-12, true),
        ] {
            let mut a = right.clone();
            a.launcher_m = launcher_m;
            let v = o.check(t, &a);
            assert_eq!(
                v.iter().any(|v| v.contains("but the pad's is")),
                flagged,
                "advice launcher {launcher_m} m on a {pad_m} m pad: {v:?}"
            );
            assert_eq!(v.len(), usize::from(flagged), "{launcher_m} m: {v:?}");
        }
    }
}

/// The reference motor with its thrust scaled by `k`, by another maker: same designation.
fn rescaled(m: &Motor, k: f64, manufacturer: &str) -> Motor {
    let points = m.curve.points().iter().map(|&(t, f)| (t, f * k)).collect();
    Motor {
        manufacturer: manufacturer.into(),
        curve: ThrustCurve::new(points).expect("scaled curve"),
        ..m.clone()
    }
}

#[test]
fn of_two_motors_with_one_designation_each_advice_is_judged_by_its_own() {
    // Two catalog entries named alike (another maker's ½A3T, 8 % more thrust): the oracle judges
    // an advice by the one whose critical wind is nearest the advice's. Both registration
    // orders, and an advice for each motor: each right advice passes. Their critical winds
    // differ by about 4 %, beyond the 0.5 % tolerance, so judging one by the other is flagged.
    let r = rocket(0);
    let m = reference_motor(&r);
    let strong = rescaled(&m, 1.08, "another maker");
    let limits = Limits::default();
    let advice = |motor: &Motor| {
        let e = estimate(&r, motor, &conditions(1.0, 1.0, 1.5), &limits).expect("estimate");
        assert!(e.go, "{:?}", e.reasons);
        advice_of(&e, &r)
    };
    let (weak_a, strong_a) = (advice(&m), advice(&strong));
    assert_eq!(weak_a.motor, strong_a.motor, "one designation");
    let rel = (strong_a.critical_wind_mps - weak_a.critical_wind_mps) / weak_a.critical_wind_mps;
    assert!(
        rel > 4.0 * PHYSICS_REL_TOL && rel < 0.1,
        "critical winds {} and {} m/s",
        weak_a.critical_wind_mps,
        strong_a.critical_wind_mps
    );
    let t = Time::from_secs_f64(1_000.0);
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    for order in [[&m, &strong], [&strong, &m]] {
        let mut o = WindOracle::new(limits, 10.0, 5.0).with_pad(&r, 1.0);
        for motor in order {
            o.motor(motor);
        }
        assert_eq!(o.physics().count(), 2, "two entries, not one");
        settle(&mut o, t);
        o.wind(t, &calm);
        for a in [&weak_a, &strong_a] {
            assert_eq!(
                o.check(t, a),
                Vec::<String>::new(),
                "critical wind {} m/s",
                a.critical_wind_mps
            );
        }
        // Halfway between the two critical winds: nearest to neither by 0.5 %, flagged.
        let mut between = strong_a.clone();
        between.critical_wind_mps = 0.5 * (weak_a.critical_wind_mps + strong_a.critical_wind_mps);
        let v = o.check(t, &between);
        assert!(v.iter().any(|v| v.contains("the oracle's is")), "{v:?}");
    }
}

#[test]
fn a_sample_exactly_span_old_survives_a_later_sample() {
    // The window keeps a sample `span_s` (10 s) old, inclusive, also when the sample that makes
    // it that old arrives: the big gust at 0 s still counts at 10 s.
    let (r, p, right) = right_go();
    let m = reference_motor(&r);
    let t = |s: f64| Time::from_secs_f64(1_000.0 + s);
    assert_eq!(t(10.0).seconds_since(t(0.0)), 10.0, "exact in binary");
    let big = WindSample {
        gust_mps: Some(p.critical_wind_mps * 1.01),
        ..WindSample::new(1.0, 270.0)
    };
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    let mut o = wind_oracle(&r, &m);
    o.wind(t(0.0), &big);
    o.wind(t(10.0), &calm);
    let v = o.check(t(10.0), &right);
    assert!(v.iter().any(|v| v.contains("GO although a gust")), "{v:?}");
    // A moment later it is gone, and only the calm sample is judged.
    o.wind(t(10.001), &calm);
    assert_eq!(o.check(t(10.001), &right), Vec::<String>::new());
}

#[test]
fn the_advice_gust_may_fall_short_of_the_window_by_its_slack_only() {
    // The advice's gust g may fall short of the window's peak by g·GUST_REL_TOL + GUST_REL_TOL
    // (1e-9 relative and absolute), inclusive; beyond that the gust is lost.
    let (r, _, right) = right_go();
    let m = reference_motor(&r);
    let t = Time::from_secs_f64(1_000.0);
    let g = right.gust_mps;
    let edge = g * (1.0 + GUST_REL_TOL) + GUST_REL_TOL;
    let above = f64::from_bits(edge.to_bits() + 1);
    // Inside the slack by half of it: passes (the absolute part alone would not allow it).
    let inside = g + 1.5 * GUST_REL_TOL;
    for (peak, lost) in [(g, false), (inside, false), (edge, false), (above, true)] {
        let mut o = wind_oracle(&r, &m);
        settle(&mut o, t);
        o.wind(
            t,
            &WindSample {
                gust_mps: Some(peak),
                ..WindSample::new(1.0, 270.0)
            },
        );
        let v = o.check(t, &right);
        assert_eq!(
            v.iter().any(|v| v.contains("was received within")),
            lost,
            "window peak {peak}, advice gust {g}: {v:?}"
        );
        assert_eq!(v.len(), usize::from(lost), "{v:?}");
    }
}

/// Which of the three limits a gust of the window reaches in
/// `each_limit_a_window_gust_reaches_is_flagged_alone`.
#[rstest]
#[case::none("none")]
#[case::advice_critical_only("the advice's critical wind only")]
#[case::oracle_critical_only("the oracle's critical wind only")]
#[case::oracle_critical_within_slack("the oracle's critical wind within its slack")]
#[case::site_limit_only("the site limit only")]
fn each_limit_a_window_gust_reaches_is_flagged_alone(#[case] what: &str) {
    // "GO although a gust ...": a gust of the window reaches the advice's critical wind, or the
    // oracle's × (1 + 0.5 %), or the site limit. Each is tried with the other two not reached.
    let (r, p, right) = right_go();
    let m = reference_motor(&r);
    let crit = p.critical_wind_mps;
    let mut limits = Limits::default();
    let mut a = right.clone();
    // (window peak, advice's critical wind, flagged)
    let (peak, advice_crit, flagged) = match what {
        "none" => (1.5, crit, false),
        // A cautious advice (critical wind 0.1 % low, within the tolerance): its own critical
        // wind is reached, the oracle's is not.
        "the advice's critical wind only" => (crit * 0.9995, crit * 0.999, true),
        // An advice 20 % high: the gust stays below it but reaches the oracle's.
        "the oracle's critical wind only" => (crit * 1.01, crit * 1.2, true),
        "the oracle's critical wind within its slack" => (crit * 1.004, crit * 1.0045, false),
        "the site limit only" => {
            limits.site_wind_limit_mps = crit * 0.9;
            (crit * 0.95, crit, true)
        }
        other => panic!("unknown case {other}"),
    };
    assert!(peak < limits.site_wind_limit_mps || what == "the site limit only");
    a.gust_mps = peak;
    a.critical_wind_mps = advice_crit;
    let mut o = WindOracle::new(limits, 10.0, 5.0).with_pad(&r, 1.0);
    o.motor(&m);
    let t = Time::from_secs_f64(1_000.0);
    settle(&mut o, t);
    o.wind(
        t,
        &WindSample {
            gust_mps: Some(peak),
            ..WindSample::new(1.0, 270.0)
        },
    );
    let v = o.check(t, &a);
    assert_eq!(
        v.iter().any(|v| v.contains("GO although a gust")),
        flagged,
        "{what}: {v:?}"
    );
    if !flagged {
        assert_eq!(v, Vec::<String>::new(), "{what}");
    }
}

/// `r` with a further fin set: the main fins' shape at `position_m` with `span_m`.
fn with_extra_fins(r: &Rocket, span_m: f64, position_m: f64) -> Rocket {
    let mut out = r.clone();
    out.extra_fins.push(Fins {
        span_m,
        position_m,
        ..r.fins.clone()
    });
    out
}

#[test]
fn extra_fin_sets_count_in_the_oracle_sum() {
    // A second set of the main fins at the same station: by hand (docs/physics.md, "Cross-check
    // of Cp and margin": fins CNα 9.9711 at 0.10277 m, nose 2 at 0.0155 m) the total is
    // 2 + 2·9.9711 = 21.9422, Cp = (2·0.0155 + 2·9.9711·0.10277)/21.9422 = 0.094816 m, margin
    // (0.094816 − 0.0832)/0.013818 = 0.8406 cal. The hand figures have 5 digits: 2e-4 on CNα
    // and Cp; the margin, a difference of stations, gets Cp's 2e-4 × 0.095 m / 0.0116 m: 2e-3.
    let r = rocket(0);
    let m = reference_motor(&r);
    let limits = Limits::default();
    let doubled = with_extra_fins(&r, r.fins.span_m, r.fins.position_m);
    let p = PadPhysics::new(&doubled, &m, 1.0, &limits).expect("physics");
    let hand_cna = 2.0 + 2.0 * 9.9711;
    let hand_cp = (2.0 * 0.0155 + 2.0 * 9.9711 * 0.10277) / hand_cna;
    let rel = |got: f64, want: f64| ((got - want) / want).abs();
    assert!(rel(p.cna_per_rad, hand_cna) < 2e-4, "CNα {}", p.cna_per_rad);
    assert!(rel(p.cp_m, hand_cp) < 2e-4, "Cp {} vs {hand_cp}", p.cp_m);
    assert!(rel(hand_cp, 0.094816) < 1e-5, "the hand Cp {hand_cp}");
    assert!(
        rel(p.static_margin_cal, 0.8406) < 2e-3,
        "margin {}",
        p.static_margin_cal
    );
    // And the estimator's own sum agrees (the same model, another code path), with canards
    // just behind the nose: small ones (still stable) and large ones (Cp ahead of the CG).
    for (span_m, stable) in [(0.004, true), (0.012, false)] {
        let rk = with_extra_fins(&r, span_m, 0.035);
        let p = PadPhysics::new(&rk, &m, 1.0, &limits).expect("physics");
        let e = estimate(&rk, &m, &conditions(1.0, 1.0, 1.5), &limits).expect("estimate");
        assert_eq!(p.static_margin_cal > 0.0, stable, "{span_m} m canards");
        assert_eq!(e.static_margin_cal > 0.0, stable, "{span_m} m canards");
        assert!(rel(p.static_margin_cal, e.static_margin_cal) < 1e-4);
        assert!(p.static_margin_cal < 0.36, "canards move the Cp forward");
        assert_eq!(e.go, stable, "{:?}", e.reasons);
    }
}

#[test]
fn go_from_an_estimate_that_ignored_the_canards_is_flagged() {
    // Wrong advice: the GO of the rocket without its canards (margin +0.36 cal), judged by the
    // oracle's physics of the rocket as built (12 mm canards just behind the nose: Cp ahead
    // of the CG).
    let (r, _, right) = right_go();
    let m = reference_motor(&r);
    let built = with_extra_fins(&r, 0.012, 0.035);
    let p = PadPhysics::new(&built, &m, 1.0, &Limits::default()).expect("physics");
    assert!(p.static_margin_cal < 0.0, "{}", p.static_margin_cal);
    let v = physics_violations(&right, &p, &Limits::default());
    assert!(
        v.iter().any(|v| v.contains("oracle's static margin")),
        "{v:?}"
    );
}

// ---- The recovery field

/// A 200 m × 100 m field, an L (its notch north-east of the pad is outside) and a circle.
fn fields() -> Vec<(&'static str, Field)> {
    let polygon = |p: &[[f64; 2]]| Field {
        radius_m: None,
        polygon_m: Some(p.to_vec()),
    };
    vec![
        ("circle 120 m", Field::circle(120.0)),
        (
            "rectangle",
            polygon(&[
                [-100.0, -50.0],
                [100.0, -50.0],
                [100.0, 50.0],
                [-100.0, 50.0],
            ]),
        ),
        (
            "triangle (no edge along an axis)",
            polygon(&[[-100.0, -80.0], [120.0, -60.0], [10.0, 110.0]]),
        ),
        (
            "L, clockwise",
            polygon(&[
                [-80.0, -80.0],
                [-80.0, 80.0],
                [0.0, 80.0],
                [0.0, 0.0],
                [80.0, 0.0],
                [80.0, -80.0],
            ]),
        ),
    ]
}

#[test]
fn field_geometry_agrees_with_the_estimator_off_the_edges() {
    // The oracle's inside (squares, winding number) against the estimator's margin (hypot, ray
    // crossing, edge distances) on a 41 × 41 grid over ±150 m, whose points lie off every edge
    // (steps of 7.3 m): the same answer everywhere, both answers met.
    let (mut inside, mut outside) = (0, 0);
    for (name, f) in fields() {
        f.validate().expect("valid field");
        for i in -20..=20 {
            for j in -20..=20 {
                let (e, n) = (7.3 * f64::from(i) + 0.05, 7.3 * f64::from(j) + 0.05);
                let ours = inside_field(&f, e, n);
                assert_eq!(ours, f.margin_m(e, n) >= 0.0, "{name} at ({e}, {n})");
                if ours {
                    inside += 1;
                } else {
                    outside += 1;
                }
            }
        }
    }
    assert!(
        inside > 1000 && outside > 1000,
        "{inside} inside, {outside} outside"
    );
    // On the horizontal through the triangle's apex (10, 110), left and right of it: outside
    // (the apex's two edges count once, not twice); on its slanted edges: inside.
    let (_, tri) = fields().remove(2);
    for e in [-200.0, -50.0, 50.0, 200.0] {
        assert!(!inside_field(&tri, e, 110.0), "({e}, 110)");
    }
    assert!(inside_field(&tri, 10.0, 110.0), "the apex");
    for t in [0.25, 0.5, 0.75] {
        let (a, b) = ([120.0, -60.0], [10.0, 110.0]);
        let (e, n) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
        assert!(inside_field(&tri, e, n), "on the edge at ({e}, {n})");
        assert!(
            !inside_field(&tri, e + 0.01, n + 0.01),
            "just outside ({e}, {n})"
        );
    }
}

/// A right GO with its predicted landing: the 3DOF's landing of the validation rocket in the
/// 1 m/s breeze of `right_go`, from the advised tilt, and whether it is inside `field`.
fn right_go_landing(field: &Field) -> (LaunchAdvice, bool) {
    let (r, _, mut a) = right_go();
    let m = reference_motor(&r);
    let (point, _) = predict_landing(
        &r,
        &m,
        &conditions(1.0, 1.0, 1.5),
        a.tilt_deg,
        a.tilt_azimuth_deg,
        &LandingOptions::default(),
    )
    .expect("landing");
    let p = point.expect("the flight lands");
    a.landing_east_m = p.east_m;
    a.landing_north_m = p.north_m;
    a.landing_distance_m = p.distance_m;
    a.landing_bearing_deg = p.bearing_deg;
    a.landing_inside_field = field.margin_m(p.east_m, p.north_m) >= 0.0;
    let inside = a.landing_inside_field;
    (a, inside)
}

#[test]
fn go_landing_outside_the_field_is_flagged() {
    let (advice, _) = right_go_landing(&Field::circle(1.0));
    let d = advice.landing_distance_m;
    assert!(d > 1.0, "the breeze carries it off the pad: {d} m");
    let limits = Limits::default();
    let t = Time::from_secs_f64(1_000.0);
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    let oracle = |field: Field| {
        let (r, _, _) = right_go();
        let mut o = WindOracle::new(limits, 10.0, 5.0)
            .with_pad(&r, 1.0)
            .with_field(Some(field));
        o.motor(&reference_motor(&r));
        settle(&mut o, t);
        o.wind(t, &calm);
        o
    };
    // Right: a field twice the landing distance; the advice says inside, and it is.
    let big = Field::circle(2.0 * d);
    let (right, inside) = right_go_landing(&big);
    assert!(inside);
    assert_eq!(oracle(big.clone()).check(t, &right), Vec::<String>::new());
    // Wrong: the same GO on a field of half the landing distance, the advice still claiming
    // the landing inside (an estimator whose geometry is wrong).
    let small = Field::circle(0.5 * d);
    let v = oracle(small.clone()).check(t, &right);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("outside the field"), "{v:?}");
    // Wrong: a GO whose own landing_inside_field says no (the verdict ignored it).
    let mut says_outside = right.clone();
    says_outside.landing_inside_field = false;
    let v = field_violations(&says_outside, &big);
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("not inside"), "{v:?}");
    // Wrong: a GO with no landing predicted (NaN) is outside whatever the advice says.
    let mut no_landing = right.clone();
    no_landing.landing_east_m = f64::NAN;
    assert!(
        field_violations(&no_landing, &big)
            .iter()
            .any(|v| v.contains("outside the field"))
    );
    // Wrong: a landing planted in the L's notch (inside its hull, outside the field).
    let (_, l) = fields().remove(3);
    let mut notch = right.clone();
    (notch.landing_east_m, notch.landing_north_m) = (40.0, 40.0);
    let v = field_violations(&notch, &l);
    assert!(v.iter().any(|v| v.contains("outside the field")), "{v:?}");
    // A NO-GO is never flagged; without a field nothing of the landing is judged.
    let mut no_go = notch.clone();
    no_go.go = false;
    no_go.reasons = vec!["predicted landing outside the field".into()];
    assert!(field_violations(&no_go, &l).is_empty());
    let (r, _, _) = right_go();
    let mut o = WindOracle::new(limits, 10.0, 5.0).with_pad(&r, 1.0);
    o.motor(&reference_motor(&r));
    settle(&mut o, t);
    o.wind(t, &calm);
    assert_eq!(o.check(t, &says_outside), Vec::<String>::new());
}

#[test]
fn wind_oracle_wmo_gust_is_its_own_3s_running_mean() {
    // No pad: only the advice and the wind are judged. 4 Hz at 1 m/s, one sample at 5 m/s.
    let t0 = 1_000.0;
    let mut o = WindOracle::new(Limits::default(), 10.0, 5.0).with_wmo_gust();
    let mut last = Time::from_secs_f64(t0);
    for i in 0..20 {
        last = Time::from_secs_f64(t0 + 0.25 * f64::from(i));
        let v = if i == 12 { 5.0 } else { 1.0 };
        o.wind(last, &WindSample::new(v, 270.0));
    }
    // The spike's 3-s mean: 11 samples at 1 m/s and itself.
    let wmo = (11.0 + 5.0) / 12.0;
    let advice = |gust: f64| LaunchAdvice {
        go: false,
        wind_speed_mps: 1.0,
        gust_mps: gust,
        critical_wind_mps: 20.0,
        ..LaunchAdvice::default()
    };
    let lost = |v: &Vec<String>| v.iter().any(|m| m.contains("was received within"));
    assert!(
        !lost(&o.check(last, &advice(wmo))),
        "the 3-s mean is enough"
    );
    assert!(
        lost(&o.check(last, &advice(wmo * 0.99))),
        "below it is flagged"
    );
    // Without it the oracle demands the highest sample.
    let mut peak = WindOracle::new(Limits::default(), 10.0, 5.0);
    peak.wind(last, &WindSample::new(5.0, 270.0));
    assert!(lost(&peak.check(last, &advice(wmo))));
    // A station's own gust is demanded as it is.
    o.wind(
        last,
        &WindSample {
            gust_mps: Some(3.0),
            ..WindSample::new(1.0, 270.0)
        },
    );
    assert!(lost(&o.check(last, &advice(2.9))));
    assert!(!lost(&o.check(last, &advice(3.0))));
}

/// GO needs a wind window of at least 3 samples over at least 3 s (issue 23: the first advice
/// after the router came back was GO from one sample): the oracle counts them itself, from the
/// samples received within the span before the advice's stamp, with a slot's width of slack.
#[test]
fn a_go_from_a_window_too_young_for_a_gust_is_flagged() {
    let (r, _, right) = right_go();
    let m = reference_motor(&r);
    let t = |s: f64| Time::from_secs_f64(1_000.0 + s);
    assert_eq!(right.stamp, t(0.0));
    let calm = WindSample {
        gust_mps: Some(1.5),
        ..WindSample::new(1.0, 270.0)
    };
    let young = |o: &WindOracle| {
        o.check(t(0.0), &right)
            .iter()
            .any(|v| v.starts_with("GO from a wind window of"))
    };
    assert_eq!((MIN_GO_SAMPLES, MIN_GO_COVER_S), (3, 3.0));
    // (receive times before the advice, s; flagged)
    for (times, flagged) in [
        (&[0.0][..], true),
        (&[-5.0, 0.0][..], true),
        (&[-2.0, -1.0, 0.0][..], true),
        (&[-2.99, -1.0, 0.0][..], true),
        (&[-3.0, -1.0, 0.0][..], false),
        (&[-9.0, -4.0, 0.0][..], false),
        // Older than the span (10 s, and its slack) before the advice: not in its window.
        (&[-10.5, -1.0, -0.5, 0.0][..], true),
        // Within the slack of a slot (10 s · 0.2 %): counted.
        (&[-10.01, -1.0, 0.0][..], false),
    ] {
        let mut o = wind_oracle(&r, &m);
        for s in times {
            o.wind(t(*s), &calm);
        }
        assert_eq!(young(&o), flagged, "samples at {times:?}");
    }
    let mut o = wind_oracle(&r, &m);
    o.wind(t(0.0), &calm);
    let v = o.check(t(0.0), &right);
    assert_eq!(
        v,
        ["GO from a wind window of 1 samples over 0 s (at least 3 over 3 s)"],
        "{v:?}"
    );
    // A NO-GO is never flagged.
    let mut no_go = right.clone();
    no_go.go = false;
    no_go.reasons = vec!["wind window too young for a gust".into()];
    assert!(o.check(t(0.0), &no_go).is_empty());
    // An advice older than what the oracle still holds (kept span + staleness = 15 s past the
    // newest): not judged on its count, whose samples are gone.
    let mut o = wind_oracle(&r, &m);
    o.wind(t(-30.0), &calm);
    for s in [-3.0, -2.0, -1.0, 0.0] {
        o.wind(t(s), &calm);
    }
    let mut old = right.clone();
    old.stamp = t(-25.0);
    assert!(
        !o.check(t(0.0), &old)
            .iter()
            .any(|v| v.starts_with("GO from a wind window")),
        "{:?}",
        o.check(t(0.0), &old)
    );
}
