//! The wind the advisor was fed, kept by the oracle itself, and the pad the advice is for.

use std::collections::VecDeque;

use tipoff_estimator::advice::Limits;
use tipoff_estimator::field::Field;
use tipoff_estimator::motor::Motor;
use tipoff_estimator::rocket::Rocket;
use tipoff_msgs::{LaunchAdvice, Time, WindSample};

use crate::check::{PHYSICS_REL_TOL, physics_violations, violations};
use crate::field::field_violations;
use crate::physics::PadPhysics;

/// Slack for comparing the advice's gust with the oracle's own window (the advisor sums in
/// another order): the advice's gust `g` may fall short of the window's peak by up to
/// `g·GUST_REL_TOL + GUST_REL_TOL` m/s before the gust counts as lost.
pub const GUST_REL_TOL: f64 = 1e-9;

/// WMO's gust averaging (s), the oracle's own constant: WMO-No. 306, Vol. I.1, Part A, 15.5.5.
const GUST_MEAN_S: f64 = 3.0;

/// Least samples a GO's wind window must hold (the oracle's own constant for the rule
/// `docs/physics.md` states, "Pad advice": a gust of one sample is that sample).
pub const MIN_GO_SAMPLES: usize = 3;

/// Least time (s) a GO's wind window must cover, oldest to newest sample: one WMO gust mean.
pub const MIN_GO_COVER_S: f64 = GUST_MEAN_S;

/// How much older than `span_s` a sample may be and still be in the advisor's window: it keeps
/// samples in slots of `span_s / 1000` and ages a slot by its newest sample. The oracle counts
/// the samples within `span_s·(1 + WINDOW_SLACK)` of the advice (never fewer than the advisor's),
/// so that only a window short of the rule by more than a slot is flagged.
pub const WINDOW_SLACK: f64 = 2e-3;

/// Which motor: designation, manufacturer and source file.
#[derive(Clone, Debug, PartialEq, Eq)]
struct MotorKey {
    designation: String,
    manufacturer: String,
    source: String,
}

impl MotorKey {
    fn of(m: &Motor) -> Self {
        MotorKey {
            designation: m.designation.clone(),
            manufacturer: m.manufacturer.clone(),
            source: m.source.clone(),
        }
    }
}

/// The wind an advisor was fed, kept by the oracle itself: every valid sample with its receive
/// time, for `span_s` (plus the newest). With [`WindOracle::with_pad`] and
/// [`WindOracle::motor`] it also knows the rocket, the launcher and the motors the advice may be
/// for, and judges each GO against its own physics ([`PadPhysics`]).
#[derive(Clone, Debug)]
pub struct WindOracle {
    limits: Limits,
    span_s: f64,
    staleness_s: f64,
    samples: VecDeque<(Time, f64)>,
    newest: Option<Time>,
    /// With WMO's 3-s gust: the speeds received within the last 3 s (receive time, m/s).
    gust_mean: Option<Vec<(Time, f64)>>,
    /// The latest clock reading seen ([`WindOracle::clock`]).
    latest: Option<Time>,
    /// The rocket (as the advisor uses it) and the launcher length (m).
    pad: Option<(Rocket, f64)>,
    /// The oracle's physics of each motor it was told of (by designation, manufacturer and
    /// source), or why it has none.
    motors: Vec<(MotorKey, Result<PadPhysics, String>)>,
    /// The recovery field the advisor was configured with, if any.
    field: Option<Field>,
    /// The newest receive time of a sample the oracle has let go (kept `span_s + staleness_s`
    /// after the newest): an advice computed before it plus the span is not judged on its
    /// window's sample count, whose samples the oracle may no longer hold.
    dropped: Option<Time>,
}

impl WindOracle {
    /// An oracle for an advisor with these limits, window span and staleness limit.
    pub fn new(limits: Limits, span_s: f64, staleness_s: f64) -> Self {
        Self {
            limits,
            span_s,
            staleness_s,
            samples: VecDeque::new(),
            newest: None,
            gust_mean: None,
            latest: None,
            pad: None,
            motors: Vec::new(),
            field: None,
            dropped: None,
        }
    }

    /// The recovery field the advisor was configured with (none: no field check): from now on
    /// every GO must also land inside it by the oracle's own geometry
    /// ([`field_violations`](crate::field_violations)).
    pub fn with_field(mut self, field: Option<Field>) -> Self {
        self.field = field;
        self
    }

    /// The advisor forms its gust as WMO does (`[wind] gust = "wmo3s"`): each sample's gust is
    /// the mean speed of the samples received less than 3 s before it (itself included; a
    /// sample leaves for good at the first one 3 s or more after it), or its own gust field if
    /// higher. Without this call the oracle demands the highest single sample.
    pub fn with_wmo_gust(mut self) -> Self {
        self.gust_mean = Some(Vec::new());
        self
    }

    /// The rocket (as the advisor uses it, overrides applied) and the launcher length (m): from
    /// now on every GO is also judged by the oracle's own physics of the motor it names, which
    /// must be one the oracle was told of ([`WindOracle::motor`]).
    pub fn with_pad(mut self, rocket: &Rocket, launcher_m: f64) -> Self {
        self.pad = Some((rocket.clone(), launcher_m));
        self
    }

    /// A new rocket on the same launcher (a flight card): from now on GO is judged for it, with
    /// the motors the oracle is told of after this (their physics for the old rocket is dropped).
    /// Without [`WindOracle::with_pad`] nothing happens.
    pub fn rocket(&mut self, rocket: &Rocket) {
        if let Some((r, _)) = &mut self.pad {
            *r = rocket.clone();
            self.motors.clear();
        }
    }

    /// A motor the advice may be for (the configured one, or one a selection names, looked up
    /// as the advisor would). Its physics is computed once; without [`WindOracle::with_pad`]
    /// nothing happens.
    pub fn motor(&mut self, motor: &Motor) {
        let Some((rocket, launcher_m)) = &self.pad else {
            return;
        };
        let key = MotorKey::of(motor);
        if self.motors.iter().any(|(k, _)| *k == key) {
            return;
        }
        let physics = PadPhysics::new(rocket, motor, *launcher_m, &self.limits);
        self.motors.push((key, physics));
    }

    /// The oracle's physics for the motors it was told of (for reports and tests).
    pub fn physics(&self) -> impl Iterator<Item = &PadPhysics> {
        self.motors.iter().filter_map(|(_, p)| p.as_ref().ok())
    }

    /// Violations of the oracle's own physics by a GO `advice` (none without a pad).
    fn pad_violations(&self, advice: &LaunchAdvice) -> Vec<String> {
        let Some((_, launcher_m)) = &self.pad else {
            return Vec::new();
        };
        if !advice.go {
            return Vec::new();
        }
        let mut out = Vec::new();
        if (advice.launcher_m - launcher_m).abs() > PHYSICS_REL_TOL * launcher_m {
            out.push(format!(
                "GO for a {} m launcher, but the pad's is {launcher_m} m",
                advice.launcher_m
            ));
        }
        let candidates: Vec<&Result<PadPhysics, String>> = self
            .motors
            .iter()
            .filter(|(k, _)| k.designation == advice.motor)
            .map(|(_, p)| p)
            .collect();
        // Of several motors with that designation, the one whose critical wind is nearest.
        let best = candidates
            .iter()
            .filter_map(|p| p.as_ref().ok())
            .min_by(|a, b| {
                let da = (a.critical_wind_mps - advice.critical_wind_mps).abs();
                let db = (b.critical_wind_mps - advice.critical_wind_mps).abs();
                da.total_cmp(&db)
            });
        match (best, candidates.first()) {
            (Some(p), _) => out.extend(physics_violations(advice, p, &self.limits)),
            (None, Some(Err(e))) => out.push(format!(
                "GO for motor {:?}, for which the oracle finds: {e}",
                advice.motor
            )),
            _ => out.push(format!(
                "GO for motor {:?}, which the oracle was not told of",
                advice.motor
            )),
        }
        out
    }

    /// The advisor was called at `now` (any event: the advisor may age its window on each).
    /// A clock that later steps back does not bring back a sample that had aged out by then:
    /// a sample counts as received "within the span" only if it is within the span of both
    /// the current and the latest clock reading.
    pub fn clock(&mut self, now: Time) {
        if self.latest.is_none_or(|l| now.seconds_since(l) > 0.0) {
            self.latest = Some(now);
        }
    }

    /// A wind sample was handed to the advisor at `now` (invalid ones are ignored, as the
    /// advisor must).
    pub fn wind(&mut self, now: Time, sample: &WindSample) {
        if sample.validate().is_err() {
            return;
        }
        self.clock(now);
        let gust = match &mut self.gust_mean {
            None => sample.peak_mps(),
            Some(recent) => {
                recent.retain(|(t, _)| now.seconds_since(*t) < GUST_MEAN_S);
                recent.push((now, sample.speed_mps));
                let mean = recent.iter().map(|(_, v)| v).sum::<f64>() / recent.len() as f64;
                match sample.gust_mps {
                    Some(g) if g > mean => g,
                    _ => mean,
                }
            }
        };
        self.samples.push_back((now, gust));
        self.newest = Some(now);
        // Kept past the span by the staleness limit: an advice repeated after its wind came
        // (say, while the estimator refuses newer inputs) is judged on the window it had.
        let keep_s = self.span_s + self.staleness_s;
        while let Some((t, _)) = self
            .samples
            .front()
            .copied()
            .filter(|(t, _)| now.seconds_since(*t) > keep_s)
        {
            self.samples.pop_front();
            if self.dropped.is_none_or(|d| t.seconds_since(d) > 0.0) {
                self.dropped = Some(t);
            }
        }
    }

    /// A GO whose wind window, by the oracle's own count, held fewer than [`MIN_GO_SAMPLES`]
    /// samples or covered less than [`MIN_GO_COVER_S`]: the samples received within
    /// `span_s·(1 + WINDOW_SLACK)` before the advice was computed (its stamp), and any received
    /// after (a clock stepped back), so the oracle never counts fewer than the advisor held.
    fn young_window(&self, advice: &LaunchAdvice) -> Option<String> {
        let reach = self.span_s * (1.0 + WINDOW_SLACK);
        if self
            .dropped
            .is_some_and(|d| advice.stamp.seconds_since(d) <= reach)
        {
            return None;
        }
        let held: Vec<Time> = self
            .samples
            .iter()
            .map(|(t, _)| *t)
            .filter(|t| advice.stamp.seconds_since(*t) <= reach)
            .collect();
        let first = held
            .iter()
            .copied()
            .reduce(|a, b| if b.seconds_since(a) < 0.0 { b } else { a });
        let last = held
            .iter()
            .copied()
            .reduce(|a, b| if b.seconds_since(a) > 0.0 { b } else { a });
        let cover_s = match (first, last) {
            (Some(f), Some(l)) => l.seconds_since(f),
            _ => 0.0,
        };
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let short = held.len() < MIN_GO_SAMPLES || !(cover_s >= MIN_GO_COVER_S);
        short.then(|| {
            format!(
                "GO from a wind window of {} samples over {cover_s} s (at least {MIN_GO_SAMPLES} over {MIN_GO_COVER_S} s)",
                held.len()
            )
        })
    }

    /// Violations by an advice published at `now`: [`violations`], the pad's physics and the
    /// field when the oracle has them, and a GO despite stale wind or despite a sample of the last
    /// `span_s` whose gust reaches a limit, and a gust below one of those samples (a gust lost
    /// from the window).
    pub fn check(&self, now: Time, advice: &LaunchAdvice) -> Vec<String> {
        let mut out = violations(advice, &self.limits);
        out.extend(self.pad_violations(advice));
        if let Some(field) = &self.field {
            out.extend(field_violations(advice, field));
        }
        let latest = self.latest.unwrap_or(now);
        let fresh = |t: &Time| {
            now.seconds_since(*t) <= self.span_s && latest.seconds_since(*t) <= self.span_s
        };
        let max_peak = self
            .samples
            .iter()
            .filter(|(t, _)| fresh(t))
            .map(|(_, p)| *p)
            .fold(0.0_f64, f64::max);
        if max_peak > advice.gust_mps * (1.0 + GUST_REL_TOL) + GUST_REL_TOL {
            out.push(format!(
                "gust {} m/s in the advice, but {max_peak} m/s was received within {} s",
                advice.gust_mps, self.span_s
            ));
        }
        if advice.go {
            match self.newest {
                None => out.push("GO without any valid wind sample".into()),
                Some(t) if now.seconds_since(t) > self.staleness_s => out.push(format!(
                    "GO with wind {} s old (staleness limit {} s)",
                    now.seconds_since(t),
                    self.staleness_s
                )),
                Some(_) => {}
            }
            let own_critical = self
                .physics()
                .filter(|p| p.motor == advice.motor)
                .map(|p| p.critical_wind_mps * (1.0 + PHYSICS_REL_TOL))
                .fold(f64::INFINITY, f64::min);
            out.extend(self.young_window(advice));
            if max_peak >= advice.critical_wind_mps
                || max_peak >= own_critical
                || max_peak >= self.limits.site_wind_limit_mps
            {
                out.push(format!(
                    "GO although a gust of {max_peak} m/s was received within {} s",
                    self.span_s
                ));
            }
        }
        out
    }
}
