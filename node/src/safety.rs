//! An independent check of the safety invariants on published advice: the oracle of the fuzz
//! targets, the property tests and `tipoff replay`.
//!
//! The verdict itself is decided in one place, `tipoff_estimator::advice::verdict`; this module
//! decides nothing. It re-derives, from the advice's own fields and from the wind the advisor was
//! fed, whether a GO could be wrong, so a bug in the verdict, in the wind window or in the
//! advisor's bookkeeping (a stale GO republished, a gust dropped from the window) shows up as a
//! named violation. The invariants: never GO when
//! - the gust reaches the critical wind speed, or the gust or the mean wind reaches the site limit;
//! - the wind data are stale (the newest valid sample is older than `staleness_s`);
//! - no motor is selected;
//! - the static margin is not positive;
//! - the tilt the wind calls for exceeds the site's maximum (and the tilt given exceeds it);
//! - the tip-off velocity is below the minimum;
//! - any number of the advice is not finite.

use std::collections::VecDeque;

use tipoff_estimator::advice::Limits;
use tipoff_msgs::{LaunchAdvice, Time, WindSample};

/// Relative slack for comparing the advice's numbers with the oracle's own (the advisor sums in
/// another order).
const REL_TOL: f64 = 1e-9;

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

/// The wind an advisor was fed, kept by the oracle itself: every valid sample with its receive
/// time, for `span_s` (plus the newest).
#[derive(Clone, Debug)]
pub struct WindOracle {
    limits: Limits,
    span_s: f64,
    staleness_s: f64,
    samples: VecDeque<(Time, f64)>,
    newest: Option<Time>,
    /// The latest clock reading seen ([`WindOracle::clock`]).
    latest: Option<Time>,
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
            latest: None,
        }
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
        self.samples.push_back((now, sample.peak_mps()));
        self.newest = Some(now);
        while self
            .samples
            .front()
            .is_some_and(|(t, _)| now.seconds_since(*t) > self.span_s)
        {
            self.samples.pop_front();
        }
    }

    /// Violations by an advice published at `now`: [`violations`], and a GO despite stale wind or
    /// despite a sample of the last `span_s` whose gust reaches a limit, and a gust below one of
    /// those samples (a gust lost from the window).
    pub fn check(&self, now: Time, advice: &LaunchAdvice) -> Vec<String> {
        let mut out = violations(advice, &self.limits);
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
        if max_peak > advice.gust_mps * (1.0 + REL_TOL) + REL_TOL {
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
            if max_peak >= advice.critical_wind_mps || max_peak >= self.limits.site_wind_limit_mps {
                out.push(format!(
                    "GO although a gust of {max_peak} m/s was received within {} s",
                    self.span_s
                ));
            }
        }
        out
    }
}
