//! The checks behind the fuzz targets, shared with the bounded proptest run of the normal test
//! suite (`tests/tests/integration/fuzz.rs` includes this file), so both exercise the same code.
//!
//! - [`check_decoders`]: bytes into every JSON and CDR decoder: no panic; an error names the
//!   type (undecodable) or a field of it (invalid); a valid message re-encodes and decodes again
//!   (CDR: to the same message).
//! - [`Setup::from_bytes`] and [`ops_from_bytes`]: a byte stream becomes a rocket variant, a
//!   motor, the advisor's settings and a sequence of operations (wind, motor selection, heartbeat,
//!   `get`, undecodable input, clock steps, landing ellipses as a preview would bring them); a
//!   recovery field on about a third of the setups ([`field_from`]); [`run_advisor`] feeds them
//!   to the advisor and checks every advice it publishes or answers against
//!   [`tipoff_node::safety::WindOracle`], which knows the field too.
//!
//! Only `tipoff-*` crates and `std` are used here: the fuzz crate adds libfuzzer, the test suite
//! proptest.

#![allow(dead_code)]

use std::sync::OnceLock;

use tipoff_estimator::advice::Limits;
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::field::Field;
use tipoff_estimator::motor::{Catalog, Motor};
use tipoff_estimator::rocket::Rocket;
use tipoff_msgs::{
    Encoding, Error, LaunchAdvice, Message, MotorSelection, NodeStatus, Time, Topic,
    TrajectoryPreview, TrajectorySample, TrajectorySummary, WindSample,
};
use tipoff_node::advisor::{Advisor, AdvisorSettings, GustMode, LandingSettings, Update};
use tipoff_node::safety::WindOracle;

/// The rocket files of `config/rockets/`.
pub const ROCKETS: [(&str, &str); 2] = [
    (
        "report-validation.toml",
        include_str!("../config/rockets/report-validation.toml"),
    ),
    (
        "estes-alpha-iii.toml",
        include_str!("../config/rockets/estes-alpha-iii.toml"),
    ),
];

/// The source the advisor accepts motor selections from when a setup restricts them.
pub const RANGE_SAFETY: &str = "range-safety";

/// The bundled catalog, parsed once.
pub fn catalog() -> &'static Catalog {
    static CATALOG: OnceLock<Catalog> = OnceLock::new();
    CATALOG.get_or_init(Catalog::bundled)
}

/// The rocket files, parsed once.
pub fn rockets() -> &'static [Rocket] {
    static ROCKET_LIST: OnceLock<Vec<Rocket>> = OnceLock::new();
    ROCKET_LIST.get_or_init(|| {
        ROCKETS
            .iter()
            .map(|(name, text)| Rocket::from_toml_str(text, name).expect("bundled rocket parses"))
            .collect()
    })
}

// ---------------------------------------------------------------------------------------------
// Decoders

fn check_error<T: Message>(e: &Error, encoding: Encoding) {
    let text = e.to_string();
    assert!(!text.is_empty(), "{}: an empty error", T::NAME);
    match e {
        Error::Decode {
            type_name,
            encoding: enc,
            message,
        } => {
            assert_eq!(*type_name, T::TYPE_NAME, "{text}");
            assert_eq!(*enc, encoding.mime(), "{text}");
            assert!(!message.is_empty(), "{text}");
        }
        Error::Invalid { field, .. } => {
            let head = field.split('.').next().unwrap_or(field);
            assert!(
                T::FIELDS.iter().any(|(f, _)| *f == *field || *f == head)
                    || TrajectorySummary::FIELDS
                        .iter()
                        .any(|(f, _)| field.ends_with(f)),
                "{}: invalid field {field:?} is not one of its fields ({text})",
                T::NAME
            );
        }
        Error::KeyChunk { field, .. } => {
            assert!(
                T::FIELDS.iter().any(|(f, _)| f == field),
                "{}: key chunk {field:?} is not one of its fields ({text})",
                T::NAME
            );
        }
        other => panic!("{}: unexpected error kind {other:?}", T::NAME),
    }
}

/// Decodes `bytes` as `T` in `encoding`: a named error or a valid message that survives a round
/// trip. Returns whether it decoded to a valid message.
pub fn check_decoder<T: Message + PartialEq>(encoding: Encoding, bytes: &[u8]) -> bool {
    match encoding.decode_valid::<T>(bytes) {
        Ok(msg) => {
            let again = encoding
                .encode(&msg)
                .unwrap_or_else(|e| panic!("{}: a valid message fails to encode: {e}", T::NAME));
            let back: T = encoding
                .decode_valid(&again)
                .unwrap_or_else(|e| panic!("{}: its own encoding does not decode: {e}", T::NAME));
            if encoding == Encoding::Cdr {
                assert_eq!(back, msg, "{}: CDR round trip", T::NAME);
            }
            true
        }
        Err(e) => {
            check_error::<T>(&e, encoding);
            false
        }
    }
}

fn every_type(encoding: Encoding, bytes: &[u8]) -> usize {
    [
        check_decoder::<WindSample>(encoding, bytes),
        check_decoder::<MotorSelection>(encoding, bytes),
        check_decoder::<LaunchAdvice>(encoding, bytes),
        check_decoder::<NodeStatus>(encoding, bytes),
        check_decoder::<TrajectoryPreview>(encoding, bytes),
        check_decoder::<TrajectorySummary>(encoding, bytes),
        check_decoder::<TrajectorySample>(encoding, bytes),
    ]
    .into_iter()
    .filter(|ok| *ok)
    .count()
}

/// Every JSON decoder on `bytes`; the number of types it decoded to.
pub fn check_json(bytes: &[u8]) -> usize {
    every_type(Encoding::Json, bytes)
}

/// Every CDR decoder on `bytes` as they are and behind a CDR_LE header (so the body is reached).
pub fn check_cdr(bytes: &[u8]) -> usize {
    let mut framed = tipoff_msgs::encoding::CDR_LE_HEADER.to_vec();
    framed.extend_from_slice(bytes);
    every_type(Encoding::Cdr, bytes) + every_type(Encoding::Cdr, &framed)
}

/// Both.
pub fn check_decoders(bytes: &[u8]) -> usize {
    check_json(bytes) + check_cdr(bytes)
}

// ---------------------------------------------------------------------------------------------
// Byte stream → setup and operations

/// Reads numbers off a byte stream; past its end every read is zero.
#[derive(Debug)]
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data }
    }
    /// Whether anything is left.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// One byte.
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }
    /// Two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    /// A number in `lo ..= hi` from two bytes.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * f64::from(self.u16()) / f64::from(u16::MAX)
    }
    /// A wind-like number: mostly within `0 ..= hi`, sometimes a value every decoder must refuse
    /// or an edge (NaN, infinities, negative, just above the limit, the limit itself).
    pub fn speed(&mut self, hi: f64) -> f64 {
        match self.u8() {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1.0,
            3 => hi + 1e-9,
            4 => hi,
            5 => 0.0,
            6 => f64::from_bits(u64::from(self.u16()) << 48),
            _ => self.range(0.0, hi),
        }
    }
}

/// The rocket, motor, settings of one run.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The rocket (a file of `config/rockets/` with its fin span, CG and mass varied).
    pub rocket: Rocket,
    /// The configured motor (none: wait for a selection).
    pub motor: Option<Motor>,
    /// The advisor's settings.
    pub settings: AdvisorSettings,
}

/// How a rocket file is varied: fin span scale, CG shift (calibers aft), ballast (fraction of the
/// airframe mass, station as a fraction of the length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RocketVariant {
    /// Index into [`ROCKETS`].
    pub file: usize,
    /// Fin span × this.
    pub fin_span_scale: f64,
    /// Loaded CG pinned this many calibers aft of the airframe CG (none: computed).
    pub cg_shift_cal: Option<f64>,
    /// Ballast: (fraction of the airframe mass, station / length).
    pub ballast: Option<(f64, f64)>,
}

impl RocketVariant {
    /// The rocket, or the estimator's refusal of the variant.
    pub fn build(&self) -> tipoff_estimator::Result<Rocket> {
        let base = &rockets()[self.file % ROCKETS.len()];
        let mut r = base.with_fin_span(base.fins.span_m * self.fin_span_scale)?;
        if let Some((fraction, at)) = self.ballast {
            let (m0, _, _) = r.airframe()?;
            r = r.with_ballast(m0 * fraction, at * r.total_length_m())?;
        }
        if let Some(shift) = self.cg_shift_cal {
            let (_, cg0, _) = r.airframe()?;
            r = r.with_cg(cg0 + shift * r.reference_diameter_m())?;
        }
        Ok(r)
    }
}

/// Limits varied around the defaults.
pub fn limits_from(b: &mut Bytes<'_>) -> Limits {
    if b.u8().is_multiple_of(2) {
        return Limits::default();
    }
    Limits {
        alpha_max_deg: b.range(2.0, 40.0),
        max_tilt_deg: b.range(0.0, 30.0),
        site_wind_limit_mps: b.range(1.0, 20.0),
        min_tip_off_mps: b.range(0.0, 25.0),
    }
}

/// A recovery field on about three setups in eight: a circle about the pad (20 m to 3 km), or
/// a quadrilateral about a point near it (its corners 10 m to 2 km out along four directions),
/// so that some landings fall inside, some outside and some on the way. A zero byte (and the
/// end of a short stream) gives none.
pub fn field_from(b: &mut Bytes<'_>) -> Option<Field> {
    match b.u8() % 8 {
        5 | 6 => Some(Field::circle(b.range(20.0, 3000.0))),
        7 => {
            let (east, north) = (b.range(-300.0, 300.0), b.range(-300.0, 300.0));
            let turn = b.range(0.0, 90.0);
            let points = (0..4)
                .map(|k| {
                    let bearing = (turn + 90.0 * f64::from(k)).to_radians();
                    let r = b.range(10.0, 2000.0);
                    [east + r * bearing.sin(), north + r * bearing.cos()]
                })
                .collect();
            Some(Field {
                radius_m: None,
                polygon_m: Some(points),
            })
        }
        _ => None,
    }
}

impl Setup {
    /// A setup from bytes, or `None` when the estimator refuses the variant (a named error,
    /// which is all that is asked of it).
    pub fn from_bytes(b: &mut Bytes<'_>) -> Option<Setup> {
        let variant = RocketVariant {
            file: usize::from(b.u8()),
            fin_span_scale: b.range(0.2, 2.5),
            cg_shift_cal: b.u8().is_multiple_of(3).then(|| b.range(-3.0, 2.0)),
            ballast: b
                .u8()
                .is_multiple_of(3)
                .then(|| (b.range(-0.3, 1.0), b.range(0.0, 1.0))),
        };
        let rocket = variant.build().ok()?;
        let motors = catalog().motors();
        let motor = match b.u8() % 4 {
            0 => None,
            1 => rocket.reference_motor(catalog()).ok().flatten(),
            _ => Some(motors[usize::from(b.u8()) % motors.len()].clone()),
        };
        let settings = AdvisorSettings {
            site: "field".into(),
            pad: "pad1".into(),
            // At least 3 s: the node refuses a shorter window (it could never hold the 3 s of
            // samples GO needs).
            span_s: [3.0, 4.5, 10.0][usize::from(b.u8()) % 3],
            staleness_s: [1.0, 5.0, 10.0][usize::from(b.u8()) % 3],
            launcher_m: b.range(0.3, 3.0),
            airframe_error_rad: None,
            thrust_misalignment_rad: None,
            atmosphere: Site::default(),
            limits: limits_from(b),
            preview: b.u8().is_multiple_of(2),
            allowed_motor_sources: if b.u8().is_multiple_of(2) {
                Vec::new()
            } else {
                vec![RANGE_SAFETY.to_string()]
            },
            allowed_card_sources: Vec::new(),
            landing: LandingSettings::default(),
            gust: if b.u8().is_multiple_of(2) {
                GustMode::Wmo3s
            } else {
                GustMode::Peak
            },
        };
        let settings = AdvisorSettings {
            landing: LandingSettings {
                field: field_from(b),
                ..settings.landing
            },
            ..settings
        };
        Some(Setup {
            rocket,
            motor,
            settings,
        })
    }
}

/// One event of a run. `dt_s` is the time since the previous event (negative: the wall clock
/// stepped back).
#[derive(Clone, Debug)]
pub enum Op {
    /// A wind sample arrives.
    Wind { dt_s: f64, sample: WindSample },
    /// A motor selection arrives.
    Motor {
        dt_s: f64,
        selection: MotorSelection,
    },
    /// The heartbeat.
    Tick { dt_s: f64 },
    /// A `get` on the advice key.
    Get { dt_s: f64 },
    /// An undecodable payload on wind or motor.
    Undecodable { dt_s: f64, wind: bool },
    /// A preview with a landing ellipse, as the previewer would send back for the current
    /// advice: its `seq` moved by `seq_shift` (0: the current one), its nominal landing the
    /// advice's moved by `nominal_shift_m`, its ellipse about that.
    Preview {
        dt_s: f64,
        seq_shift: i8,
        nominal_shift_m: (f64, f64),
        ellipse: EllipseBytes,
    },
}

/// The landing ellipse of an [`Op::Preview`] (centre offset from the nominal landing, m).
#[derive(Clone, Debug)]
pub struct EllipseBytes {
    /// Centre east and north of the nominal landing (m).
    pub offset_m: (f64, f64),
    /// Semi-axes (m): anything, a NaN or a negative one included (the advisor refuses those).
    pub semi_major_m: f64,
    pub semi_minor_m: f64,
    /// Bearing of the major axis (deg).
    pub bearing_deg: f64,
    /// Flights of the Monte Carlo, and those that landed whole.
    pub flights: u32,
    pub landed: u32,
    /// The nominal flight's outcome is `landed` (else `apogee`: unusable).
    pub landed_outcome: bool,
}

impl EllipseBytes {
    fn from_bytes(b: &mut Bytes<'_>) -> Self {
        let semi_major_m = b.speed(400.0);
        let flights = [50, 30, 3, 2, 0][usize::from(b.u8()) % 5];
        EllipseBytes {
            offset_m: (b.range(-100.0, 100.0), b.range(-100.0, 100.0)),
            semi_major_m,
            // Mostly no longer than the major axis, sometimes anything (even a refusal).
            semi_minor_m: if b.u8() < 224 {
                semi_major_m * b.range(0.0, 1.0)
            } else {
                b.speed(400.0)
            },
            bearing_deg: b.range(0.0, 180.0),
            flights,
            landed: if b.u8() < 224 { flights } else { flights / 2 },
            landed_outcome: b.u8() < 240,
        }
    }
}

/// The preview `op` describes for `advice` (see [`Op::Preview`]).
fn preview_for(advice: &LaunchAdvice, op: &Op, now: Time) -> Option<TrajectoryPreview> {
    let Op::Preview {
        seq_shift,
        nominal_shift_m,
        ellipse: e,
        ..
    } = op
    else {
        return None;
    };
    let nominal = (
        advice.landing_east_m + nominal_shift_m.0,
        advice.landing_north_m + nominal_shift_m.1,
    );
    Some(TrajectoryPreview {
        stamp: now,
        site: "field".into(),
        pad: "pad1".into(),
        advice_seq: advice.seq.saturating_add_signed(i64::from(*seq_shift)),
        tilt_deg: advice.tilt_deg,
        tilt_azimuth_deg: advice.tilt_azimuth_deg,
        summary: TrajectorySummary {
            outcome: if e.landed_outcome { "landed" } else { "apogee" }.into(),
            landing_east_m: nominal.0,
            landing_north_m: nominal.1,
            ellipse_flights: e.flights,
            ellipse_landed: e.landed,
            ellipse_east_m: nominal.0 + e.offset_m.0,
            ellipse_north_m: nominal.1 + e.offset_m.1,
            ellipse_semi_major_m: e.semi_major_m,
            ellipse_semi_minor_m: e.semi_minor_m,
            ellipse_major_bearing_deg: e.bearing_deg,
            ..TrajectorySummary::default()
        },
        samples: Vec::new(),
    })
}

fn dt_from(b: &mut Bytes<'_>) -> f64 {
    match b.u8() {
        0 => -b.range(0.0, 2.0),
        1..=9 => b.range(0.0, 60.0),
        10..=40 => 0.0,
        _ => b.range(0.0, 1.5),
    }
}

fn name_from(b: &mut Bytes<'_>) -> String {
    let motors = catalog().motors();
    match b.u8() {
        0 => String::new(),
        1 => "Z999".into(),
        2 => "X".repeat(200),
        i => {
            let m = &motors[usize::from(i) % motors.len()];
            if b.u8().is_multiple_of(2) {
                m.common_name.clone()
            } else {
                m.designation.clone()
            }
        }
    }
}

/// Operations from the rest of the stream, at most `max` of them.
pub fn ops_from_bytes(b: &mut Bytes<'_>, max: usize) -> Vec<Op> {
    let mut ops = Vec::new();
    let mut last_wind: Option<WindSample> = None;
    while !b.is_empty() && ops.len() < max {
        let op = match b.u8() % 9 {
            // The last wind again 0.25 to 1.5 s later (a steady anemometer): GO needs the window
            // to hold 3 samples over 3 s, which independent random samples seldom allow.
            1..=3 if last_wind.is_some() => Op::Wind {
                dt_s: b.range(0.25, 1.5),
                sample: last_wind.clone().expect("a wind before"),
            },
            0..=3 => Op::Wind {
                dt_s: dt_from(b),
                sample: WindSample {
                    stamp: Time::from_secs_f64(f64::from(b.u16())),
                    speed_mps: b.speed(20.0),
                    direction_from_deg: b.speed(360.0),
                    gust_mps: b.u8().is_multiple_of(2).then(|| b.speed(30.0)),
                    source: "anemometer".into(),
                },
            },
            4 => Op::Motor {
                dt_s: dt_from(b),
                selection: MotorSelection {
                    stamp: Time::ZERO,
                    motor: name_from(b),
                    manufacturer: match b.u8() % 4 {
                        0 => Some("Estes".into()),
                        1 => Some(String::new()),
                        _ => None,
                    },
                    count: [1, 1, 1, 0, 2][usize::from(b.u8()) % 5],
                    source: [RANGE_SAFETY, "intruder", ""][usize::from(b.u8()) % 3].into(),
                },
            },
            5 => Op::Tick { dt_s: dt_from(b) },
            6 => Op::Get { dt_s: dt_from(b) },
            7 => Op::Preview {
                dt_s: dt_from(b),
                seq_shift: [0, 0, 0, 0, 0, 0, -1, 1][usize::from(b.u8()) % 8],
                nominal_shift_m: if b.u8() < 192 {
                    (0.0, 0.0)
                } else {
                    (b.range(-50.0, 50.0), b.range(-50.0, 50.0))
                },
                ellipse: EllipseBytes::from_bytes(b),
            },
            _ => Op::Undecodable {
                dt_s: dt_from(b),
                wind: b.u8().is_multiple_of(2),
            },
        };
        if let Op::Wind { sample, .. } = &op {
            last_wind = Some(sample.clone());
        }
        ops.push(op);
    }
    ops
}

// ---------------------------------------------------------------------------------------------
// The advisor run

/// What a run saw.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunStats {
    /// Advice published or answered.
    pub advice: usize,
    /// Of which GO.
    pub go: usize,
    /// Whether a recovery field was configured (every GO then went through the oracle's field
    /// check).
    pub field: bool,
}

fn check_update(
    what: &str,
    now: Time,
    u: &Update,
    oracle: &WindOracle,
    stats: &mut RunStats,
) -> Result<(), String> {
    if let Some(s) = &u.status {
        s.validate()
            .map_err(|e| format!("{what}: invalid status: {e}"))?;
    }
    if let Some(a) = &u.advice {
        check_advice(what, now, a, oracle, stats)?;
    }
    Ok(())
}

fn check_advice(
    what: &str,
    now: Time,
    a: &LaunchAdvice,
    oracle: &WindOracle,
    stats: &mut RunStats,
) -> Result<(), String> {
    a.validate()
        .map_err(|e| format!("{what}: invalid advice: {e}"))?;
    let v = oracle.check(now, a);
    if !v.is_empty() {
        return Err(format!("{what}: {v:?} in {a:?}"));
    }
    stats.advice += 1;
    stats.go += usize::from(a.go);
    Ok(())
}

/// Runs `ops` through an advisor for `setup`, checking every advice published (and answered to a
/// `get`) against the oracle and that a refused motor source changes nothing. `Err` names the
/// first violation and the operation that caused it.
pub fn run_advisor(setup: &Setup, ops: &[Op]) -> Result<RunStats, String> {
    let mut now = Time::from_secs_f64(1_000_000.0);
    let Ok(mut advisor) = Advisor::new(
        setup.settings.clone(),
        setup.rocket.clone(),
        catalog().clone(),
        setup.motor.clone(),
        now,
    ) else {
        return Ok(RunStats::default()); // a named refusal of the configuration
    };
    let s = &setup.settings;
    // The oracle knows the rocket and launcher, and every motor the advice may be for (the
    // configured one, each one a selection names, looked up as the advisor would): each GO is
    // judged by its own physics too.
    let mut oracle = WindOracle::new(s.limits, s.span_s, s.staleness_s)
        .with_pad(&setup.rocket, s.launcher_m)
        .with_field(s.landing.field.clone());
    if s.gust == GustMode::Wmo3s {
        oracle = oracle.with_wmo_gust();
    }
    if let Some(m) = &setup.motor {
        oracle.motor(m);
    }
    let mut stats = RunStats::default();
    let step = |now: Time, dt_s: f64| Time::from_secs_f64((now.as_secs_f64() + dt_s).max(0.0));
    for (i, op) in ops.iter().enumerate() {
        let what = format!("op {i} {op:?}");
        let dt_s = match op {
            Op::Wind { dt_s, .. }
            | Op::Motor { dt_s, .. }
            | Op::Tick { dt_s }
            | Op::Get { dt_s }
            | Op::Undecodable { dt_s, .. }
            | Op::Preview { dt_s, .. } => *dt_s,
        };
        oracle.clock(step(now, dt_s));

        match op {
            Op::Wind { dt_s, sample } => {
                now = step(now, *dt_s);
                oracle.wind(now, sample);
                let u = advisor.on_wind(now, sample.clone());
                check_update(&what, now, &u, &oracle, &mut stats)?;
            }
            Op::Motor { dt_s, selection } => {
                now = step(now, *dt_s);
                if let Ok(m) = catalog().find(&selection.motor, selection.manufacturer.as_deref()) {
                    oracle.motor(m);
                }
                let before = advisor.advice(now).map(|a| (a.seq, a.motor));
                let u = advisor.on_motor(now, selection.clone());
                let refused = !s.allowed_motor_sources.is_empty()
                    && !s.allowed_motor_sources.contains(&selection.source);
                if refused {
                    let after = advisor.advice(now).map(|a| (a.seq, a.motor));
                    if u.advice.is_some() || after != before {
                        return Err(format!("{what}: a refused source changed the advice"));
                    }
                    let err = advisor.last_error().unwrap_or("");
                    // An invalid selection is refused for that first; either way, named.
                    let expected = if selection.validate().is_ok() {
                        "motor: source"
                    } else {
                        "motor: "
                    };
                    if !err.starts_with(expected) {
                        return Err(format!("{what}: refused without a named error: {err:?}"));
                    }
                }
                check_update(&what, now, &u, &oracle, &mut stats)?;
            }
            Op::Tick { dt_s } => {
                now = step(now, *dt_s);
                let u = advisor.tick(now);
                check_update(&what, now, &u, &oracle, &mut stats)?;
            }
            Op::Get { dt_s } => {
                now = step(now, *dt_s);
                if let Some(a) = advisor.advice(now) {
                    check_advice(&what, now, &a, &oracle, &mut stats)?;
                }
            }
            Op::Undecodable { dt_s, wind } => {
                now = step(now, *dt_s);
                let topic = if *wind { Topic::Wind } else { Topic::Motor };
                let u = advisor.on_undecodable(now, topic, "cannot decode");
                if u.advice.is_some() {
                    return Err(format!("{what}: undecodable input published advice"));
                }
                check_update(&what, now, &u, &oracle, &mut stats)?;
            }
            Op::Preview { dt_s, .. } => {
                now = step(now, *dt_s);
                let Some(preview) = advisor.advice(now).and_then(|a| preview_for(&a, op, now))
                else {
                    continue;
                };
                let u = advisor.on_preview(now, &preview);
                check_update(&what, now, &u, &oracle, &mut stats)?;
            }
        }
    }
    stats.field = s.landing.field.is_some();
    Ok(stats)
}

/// The fuzz entry point for the advisor: setup and operations from one byte stream. Returns
/// what the run saw (the callers count the GO cases: a stream that never yields GO proves
/// nothing).
pub fn fuzz_advisor(data: &[u8]) -> RunStats {
    let mut b = Bytes::new(data);
    let Some(setup) = Setup::from_bytes(&mut b) else {
        return RunStats::default();
    };
    let ops = ops_from_bytes(&mut b, 256);
    match run_advisor(&setup, &ops) {
        Ok(stats) => stats,
        Err(e) => panic!("safety invariant violated: {e}\nsetup: {setup:?}"),
    }
}

/// Counts of GO over many runs, with a floor: at least `floor_per_mille` ‰ of the runs must
/// have published a GO once `runs` reaches `check_from` (and at every later power of two), or
/// the counts are reported and the process panics.
#[derive(Debug, Default)]
pub struct GoCounter {
    runs: std::sync::atomic::AtomicU64,
    runs_with_go: std::sync::atomic::AtomicU64,
    go_advice: std::sync::atomic::AtomicU64,
    runs_with_field: std::sync::atomic::AtomicU64,
    runs_with_field_go: std::sync::atomic::AtomicU64,
}

impl GoCounter {
    /// A counter at zero.
    pub const fn new() -> Self {
        use std::sync::atomic::AtomicU64;
        Self {
            runs: AtomicU64::new(0),
            runs_with_go: AtomicU64::new(0),
            go_advice: AtomicU64::new(0),
            runs_with_field: AtomicU64::new(0),
            runs_with_field_go: AtomicU64::new(0),
        }
    }

    /// Adds one run; returns (runs, runs with a GO, GO advice) so far.
    pub fn add(&self, stats: RunStats) -> (u64, u64, u64) {
        use std::sync::atomic::Ordering::Relaxed;
        let runs = self.runs.fetch_add(1, Relaxed) + 1;
        let with_go = self
            .runs_with_go
            .fetch_add(u64::from(stats.go > 0), Relaxed)
            + u64::from(stats.go > 0);
        let go = self.go_advice.fetch_add(stats.go as u64, Relaxed) + stats.go as u64;
        self.runs_with_field
            .fetch_add(u64::from(stats.field), Relaxed);
        self.runs_with_field_go
            .fetch_add(u64::from(stats.field && stats.go > 0), Relaxed);
        (runs, with_go, go)
    }

    /// (runs, runs with a recovery field, of those the runs with a GO) so far: each GO of those
    /// passed the oracle's field check.
    pub fn field(&self) -> (u64, u64, u64) {
        use std::sync::atomic::Ordering::Relaxed;
        (
            self.runs.load(Relaxed),
            self.runs_with_field.load(Relaxed),
            self.runs_with_field_go.load(Relaxed),
        )
    }

    /// (runs, runs with a GO, GO advice) so far.
    pub fn get(&self) -> (u64, u64, u64) {
        use std::sync::atomic::Ordering::Relaxed;
        (
            self.runs.load(Relaxed),
            self.runs_with_go.load(Relaxed),
            self.go_advice.load(Relaxed),
        )
    }
}

/// Panics when fewer than `floor_ppm` parts per million of `runs` had a GO with a recovery
/// field (the oracle's field check would be vacuous).
pub fn assert_field_go_floor(
    what: &str,
    (runs, with_field, field_go): (u64, u64, u64),
    floor_ppm: u64,
) {
    assert!(
        field_go * 1_000_000 >= floor_ppm * runs,
        "{what}: only {field_go} of {runs} runs ({with_field} with a recovery field) produced a GO with a field, below the floor of {floor_ppm} per million: the oracle's field check would be vacuous"
    );
}

/// Panics when fewer than `floor_per_mille` ‰ of `runs` had a GO (a vacuous run).
pub fn assert_go_floor(what: &str, (runs, with_go, go): (u64, u64, u64), floor_per_mille: u64) {
    assert!(
        with_go * 1000 >= floor_per_mille * runs,
        "{what}: only {with_go} of {runs} runs produced a GO ({go} GO advice), below the floor of {floor_per_mille} per mille: the safety check would be vacuous"
    );
}
