//! The safety invariants as properties, over random rockets (each file of `config/rockets/` with
//! its fin span, CG and mass varied), motors of the bundled catalog, limits and wind histories fed
//! through the advisor: never GO when the gust reaches the critical wind speed or the site limit,
//! when the wind is stale, with no motor, with a margin that is not positive, or with a tilt
//! beyond the site's maximum. Every advice published, repeated or answered to a `get` is judged by
//! `tipoff_node::safety::WindOracle`, which re-derives these from the wind it saw itself and
//! recomputes the tip-off velocity, critical wind and margin sign by its own physics.

use crate::fuzz::harness;
use harness::{Op, RocketVariant, Setup};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use tipoff_estimator::advice::Limits;
use tipoff_estimator::atmosphere::Site;
use tipoff_msgs::{MotorSelection, Time, WindSample};
use tipoff_node::advisor::STALE_REASON;
use tipoff_node::advisor::{Advisor, AdvisorSettings};

fn variant() -> impl Strategy<Value = RocketVariant> {
    (
        0..harness::ROCKETS.len(),
        0.3..2.5f64,
        prop::option::weighted(0.4, -3.0..1.5f64),
        prop::option::weighted(0.4, (-0.3..1.0f64, 0.0..1.0f64)),
    )
        .prop_map(
            |(file, fin_span_scale, cg_shift_cal, ballast)| RocketVariant {
                file,
                fin_span_scale,
                cg_shift_cal,
                ballast,
            },
        )
}

fn limits() -> impl Strategy<Value = Limits> {
    prop_oneof![
        Just(Limits::default()),
        (3.0..30.0f64, 0.0..25.0f64, 2.0..15.0f64, 0.0..20.0f64).prop_map(|(a, t, w, v)| Limits {
            alpha_max_deg: a,
            max_tilt_deg: t,
            site_wind_limit_mps: w,
            min_tip_off_mps: v,
        }),
    ]
}

fn wind_op() -> impl Strategy<Value = Op> {
    (
        0.0..3.0f64,
        0.0..15.0f64,
        0.0..360.0f64,
        prop::option::of(0.0..25.0f64),
    )
        .prop_map(|(dt_s, speed, from, gust)| Op::Wind {
            dt_s,
            sample: WindSample {
                gust_mps: gust,
                ..WindSample::new(speed, from)
            },
        })
}

/// A steady wind: one sample 3 to 8 times, 0.25 to 1.5 s apart (GO needs the window to hold 3
/// samples over 3 s, which independent random samples seldom allow).
fn steady_wind() -> impl Strategy<Value = Vec<Op>> {
    (wind_op(), 3..8usize, 0.25..1.5f64).prop_map(|(op, n, dt)| {
        let Op::Wind { dt_s, sample } = op else {
            unreachable!("wind_op makes winds")
        };
        (0..n)
            .map(|i| Op::Wind {
                dt_s: if i == 0 { dt_s } else { dt },
                sample: sample.clone(),
            })
            .collect()
    })
}

/// One operation, or a steady wind's few.
fn ops() -> impl Strategy<Value = Vec<Op>> {
    prop_oneof![
        3 => op().prop_map(|o| vec![o]),
        1 => steady_wind(),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    let motors = harness::catalog().motors().len();
    prop_oneof![
        6 => wind_op(),
        1 => (0.0..20.0f64).prop_map(|dt_s| Op::Tick { dt_s }),
        1 => (0.0..20.0f64).prop_map(|dt_s| Op::Get { dt_s }),
        1 => (0..motors, prop::bool::ANY).prop_map(|(i, allowed)| {
            let m = &harness::catalog().motors()[i];
            Op::Motor {
                dt_s: 0.1,
                selection: MotorSelection::new(m.common_name.clone())
                    .from_source(if allowed { harness::RANGE_SAFETY } else { "intruder" }),
            }
        }),
    ]
}

fn setup(
    variant: RocketVariant,
    motor: Option<usize>,
    limits: Limits,
    span_s: f64,
    staleness_s: f64,
    restricted: bool,
) -> Option<Setup> {
    let rocket = variant.build().ok()?;
    let motors = harness::catalog().motors();
    Some(Setup {
        rocket,
        motor: motor.map(|i| motors[i % motors.len()].clone()),
        settings: AdvisorSettings {
            site: "field".into(),
            pad: "pad1".into(),
            span_s,
            staleness_s,
            launcher_m: 1.0,
            airframe_error_rad: None,
            thrust_misalignment_rad: None,
            atmosphere: Site::default(),
            limits,
            preview: false,
            allowed_motor_sources: if restricted {
                vec![harness::RANGE_SAFETY.into()]
            } else {
                Vec::new()
            },
            allowed_card_sources: Vec::new(),
            landing: Default::default(),
            gust: Default::default(),
        },
    })
}

/// Random rockets, motors, limits and wind histories through the advisor, every advice judged by
/// the oracle (with its own physics of each motor); the runs that produced a GO are counted and
/// must be at least 20 % of them (about 28 % are: 85 of 300, GO needing 3 samples over 3 s in the
/// window; a steady wind's few samples make that happen), or the property would be vacuous.
#[test]
fn random_rockets_motors_winds_never_go_when_unsafe() {
    let strategy = (
        variant(),
        prop::option::weighted(0.9, 0..64usize),
        limits(),
        prop_oneof![Just(3.0), Just(5.0), Just(10.0)],
        prop_oneof![Just(2.0), Just(10.0)],
        prop::bool::ANY,
        prop::collection::vec(ops(), 1..60).prop_map(|v| v.concat()),
    );
    let mut runner = proptest::test_runner::TestRunner::new(crate::fuzz::config(300));
    let counter = harness::GoCounter::new();
    let result = runner.run(
        &strategy,
        |(variant, motor, limits, span_s, staleness_s, restricted, ops)| {
            let Some(s) = setup(variant, motor, limits, span_s, staleness_s, restricted) else {
                counter.add(harness::RunStats::default());
                return Ok(());
            };
            match harness::run_advisor(&s, &ops) {
                Ok(stats) => {
                    counter.add(stats);
                    Ok(())
                }
                Err(e) => {
                    let setup = format!("{s:?}");
                    Err(TestCaseError::fail(format!(
                        "VIOLATION {e}\nsetup: {}",
                        &setup[setup.len().saturating_sub(700)..]
                    )))
                }
            }
        },
    );
    if let Err(e) = result {
        panic!("{e}");
    }
    let counts = counter.get();
    eprintln!(
        "safety property: {} of {} runs produced a GO ({} GO advice)",
        counts.1, counts.0, counts.2
    );
    harness::assert_go_floor("safety property", counts, 200);
}

fn t(s: f64) -> Time {
    Time::from_secs_f64(1_000.0 + s)
}

/// The validation rocket as its file has it, with its own motor: GO in a light breeze.
fn reference() -> (Setup, Advisor) {
    let s = setup(
        RocketVariant {
            file: 0,
            fin_span_scale: 1.0,
            cg_shift_cal: None,
            ballast: None,
        },
        None,
        Limits::default(),
        10.0,
        5.0,
        true,
    )
    .expect("the reference rocket builds");
    let motor = s
        .rocket
        .reference_motor(harness::catalog())
        .expect("motor")
        .expect("the file names its motor");
    let a = Advisor::new(
        s.settings.clone(),
        s.rocket.clone(),
        harness::catalog().clone(),
        Some(motor),
        t(0.0),
    )
    .expect("advisor");
    (s, a)
}

#[test]
fn reference_rocket_light_breeze_go_so_the_properties_are_not_vacuous() {
    let (_, mut a) = reference();
    // 1 Hz for 3 s: the window holds 4 samples over 3 s (GO needs 3 over 3 s).
    for s in [1.0, 2.0, 3.0] {
        a.on_wind(t(s), WindSample::new(1.0, 270.0));
    }
    let adv = a
        .on_wind(t(4.0), WindSample::new(1.0, 270.0))
        .advice
        .expect("advice");
    assert!(adv.go, "{:?}", adv.reasons);
}

#[test]
fn gust_at_critical_wind_no_go() {
    let (_, mut a) = reference();
    // A window old enough for GO first (4 samples over 3 s), so only the gust decides.
    for s in [1.0, 2.0, 3.0, 4.0] {
        a.on_wind(t(s), WindSample::new(1.0, 270.0));
    }
    let first = a.advice(t(4.0)).expect("advice");
    assert!(first.go, "{:?}", first.reasons);
    let gust = first.critical_wind_mps.min(8.9);
    let adv = a
        .on_wind(
            t(5.0),
            WindSample {
                gust_mps: Some(gust),
                ..WindSample::new(1.0, 270.0)
            },
        )
        .advice
        .expect("recomputed");
    assert!(!adv.go);
    assert!(
        adv.reasons.iter().all(|r| r.contains("gust")),
        "{:?}",
        adv.reasons
    );
}

#[test]
fn stale_wind_no_go_in_heartbeat_and_in_get() {
    let (s, mut a) = reference();
    a.on_wind(t(1.0), WindSample::new(1.0, 270.0));
    let later = t(1.0 + s.settings.staleness_s + 0.5);
    let got = a.advice(later).expect("a get answers");
    assert!(!got.go, "a get after the staleness limit must not say GO");
    assert!(
        got.reasons.iter().any(|r| r == STALE_REASON),
        "{:?}",
        got.reasons
    );
    let hb = a.tick(later).advice.expect("heartbeat");
    assert!(!hb.go && hb.reasons.iter().any(|r| r == STALE_REASON));
}

#[test]
fn no_motor_no_go() {
    let (s, _) = reference();
    let mut a = Advisor::new(
        s.settings.clone(),
        s.rocket.clone(),
        harness::catalog().clone(),
        None,
        t(0.0),
    )
    .expect("advisor");
    let u = a.on_wind(t(1.0), WindSample::new(1.0, 270.0));
    assert!(u.advice.is_none_or(|a| !a.go));
    assert!(a.advice(t(1.0)).is_none_or(|a| !a.go));
}

#[test]
fn cg_behind_cp_no_go_static_margin() {
    // The loaded CG pinned 1 cm behind the Cp the oracle computes (inside the rocket, so the
    // estimator accepts it): the advice must be NO-GO on the margin, and the oracle agrees.
    let (s, _) = reference();
    let motor = s
        .rocket
        .reference_motor(harness::catalog())
        .expect("m")
        .expect("m");
    let limits = Limits::default();
    let cp = tipoff_node::safety::PadPhysics::new(&s.rocket, &motor, 1.0, &limits)
        .expect("physics")
        .cp_m;
    let rocket = s
        .rocket
        .with_cg(cp + 0.01)
        .expect("a CG inside the rocket is accepted");
    let own = tipoff_node::safety::PadPhysics::new(&rocket, &motor, 1.0, &limits).expect("physics");
    assert!(own.static_margin_cal < 0.0, "{own:?}");
    let mut a = Advisor::new(
        s.settings.clone(),
        rocket,
        harness::catalog().clone(),
        Some(motor),
        t(0.0),
    )
    .expect("the advisor accepts the rocket");
    let adv = a
        .on_wind(t(1.0), WindSample::new(1.0, 270.0))
        .advice
        .expect("advice");
    assert!(!adv.go);
    assert!(adv.static_margin_cal < 0.0, "{}", adv.static_margin_cal);
    assert!(
        adv.reasons.iter().any(|r| r.contains("static margin")),
        "{:?}",
        adv.reasons
    );
}

#[test]
fn refused_motor_source_named_error_advice_unchanged() {
    let (_, mut a) = reference();
    let first = a
        .on_wind(t(1.0), WindSample::new(1.0, 270.0))
        .advice
        .expect("advice");
    let u = a.on_motor(t(2.0), MotorSelection::new("A8").from_source("intruder"));
    assert!(u.advice.is_none());
    let status = u.status.expect("status");
    assert_eq!(status.state, tipoff_msgs::NodeState::Error);
    assert!(
        status
            .last_error
            .contains("\"intruder\" may not select the motor"),
        "{}",
        status.last_error
    );
    let kept = a.advice(t(2.0)).expect("kept");
    assert_eq!((kept.seq, &kept.motor), (first.seq, &first.motor));
    let u = a.on_motor(
        t(3.0),
        MotorSelection::new("A8").from_source(harness::RANGE_SAFETY),
    );
    assert!(u.advice.expect("accepted").motor.starts_with("A8"));
}
