//! The pad's wind window: the samples received over the last `span_s`, their mean wind, their
//! gust and their age. Pure: no clock, no I/O; every receive time arrives as an argument.
//!
//! - **Window.** Samples are kept for `span_s` after they are received (the newest is always
//!   kept). The mean wind is the window's mean speed and the direction of its mean wind vector
//!   (the speed-weighted mean of the unit vectors, so 350° and 10° average to 0°, not 180°); the
//!   gust is, by [`GustMode`], the highest 3-second running mean of the speeds received (WMO's
//!   gust, the default) or the highest single sample (`peak`); a sample's own gust (a station's,
//!   e.g. Tempest `obs_st` or Ecowitt) counts as it is.
//! - **Memory is bounded.** Samples received within `span_s / WINDOW_SLOTS` of each other share
//!   one slot (their sums and their peak gust), so a flood of samples keeps at most about
//!   [`WINDOW_SLOTS`] slots (and never more than twice that, even when the clock steps back); a
//!   slot leaves the window with its newest sample (a gust is kept up to one slot longer, never
//!   shorter).
//! - **Ages** are measured from when a sample was received ([`ReceiveTime`]), not from the
//!   sample's own stamp, so an anemometer with a wrong clock cannot make data look fresh or
//!   stale. The window is **stale** when it is empty or its newest sample is older than
//!   `staleness_s` (the verdict then says NO-GO, `advice::verdict`).

use std::collections::VecDeque;

use crate::sim::dispersion::circular_spread_deg;

/// Slots of the wind window per `span_s` (bounds its memory under a flood of samples).
pub const WINDOW_SLOTS: usize = 1000;

/// Length of WMO's gust averaging (s): the gust is the highest running mean over this span.
pub const WMO_GUST_S: f64 = 3.0;

/// Most entries of the 3-second running mean (samples received at the same instant share one).
/// Beyond it (thousands of samples within 3 s: no anemometer) the oldest are dropped and, while
/// they would still count, the gust is at least the highest speed among the samples in the
/// running mean and those dropped: never below the exact running mean.
pub const WMO_GUST_MAX_ENTRIES: usize = 4096;

/// A receive time: the window only ever asks how many seconds separate two of them.
pub trait ReceiveTime: Copy + PartialEq {
    /// Seconds from `earlier` to `self` (negative when `earlier` is in fact later, e.g. after
    /// the clock stepped back).
    fn seconds_since(self, earlier: Self) -> f64;
}

/// Seconds on any fixed origin.
impl ReceiveTime for f64 {
    fn seconds_since(self, earlier: Self) -> f64 {
        self - earlier
    }
}

/// How the window's gust is formed (`[wind] gust` in the node's `config/node.toml`).
///
/// `wmo3s`: with samples faster than about 1 Hz, the gust is the highest **3-second running
/// mean** of the speeds, not the highest single sample: WMO-No. 8, *Guide to Instruments and
/// Methods of Observation* (2008 ed., 2010 update), Part I, Chapter 5, 5.1.1 (the peak gust,
/// and its duration set by a running average over t₀ s), and WMO-No. 306, *Manual on Codes*,
/// Vol. I.1, Part A, 15.5.5 ("peak gusts should represent a three-second average"). Each sample,
/// on arrival, is given the mean speed of the samples received within the 3 s up to it
/// (itself included); the window's gust is the highest of these, and never below the window's
/// mean wind. A sample slower than one per 3 s averages with nothing: its gust is its speed. A
/// sample's own gust field (a station's gust) is taken as it is. `peak`: the highest single
/// sample (its gust, else its speed): a sensor's spikes count in full.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GustMode {
    /// The highest 3-second running mean (WMO).
    #[default]
    Wmo3s,
    /// The highest single sample.
    Peak,
}

impl GustMode {
    /// `"wmo3s"` or `"peak"`.
    pub fn as_str(self) -> &'static str {
        match self {
            GustMode::Wmo3s => "wmo3s",
            GustMode::Peak => "peak",
        }
    }
}

/// The window's wind: what the estimate is computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindSummary {
    /// Mean speed of the samples in the window (m/s).
    pub speed_mps: f64,
    /// Direction (from, deg clockwise from north, `0 ..< 360`) of the mean wind vector; the
    /// newest sample's when the vector is (almost) zero.
    pub from_deg: f64,
    /// Gust ([`GustMode`]), never below `speed_mps` (m/s).
    pub gust_mps: f64,
}

/// One slot of the window: the samples received within `span_s / WINDOW_SLOTS`.
#[derive(Clone, Debug)]
struct Slot<T> {
    /// When its newest sample was received.
    at: T,
    /// When its first sample was received.
    first_at: T,
    /// Samples in the slot.
    count: u32,
    /// Sums of speed and of the wind vector's east and north parts (m/s).
    speed_sum: f64,
    east_sum: f64,
    north_sum: f64,
    /// Largest gust (or speed) of its samples (m/s).
    peak_mps: f64,
    /// Direction (from) of its newest sample (deg).
    last_from_deg: f64,
}

impl<T: ReceiveTime> Slot<T> {
    fn new(at: T, speed_mps: f64, from_deg: f64, gust_mps: f64) -> Self {
        let mut w = Slot {
            at,
            first_at: at,
            count: 0,
            speed_sum: 0.0,
            east_sum: 0.0,
            north_sum: 0.0,
            peak_mps: 0.0,
            last_from_deg: 0.0,
        };
        w.add(at, speed_mps, from_deg, gust_mps);
        w
    }

    /// Adds a sample whose gust (its own, or its running mean's) is `gust_mps`.
    fn add(&mut self, at: T, speed_mps: f64, from_deg: f64, gust_mps: f64) {
        let d = from_deg.to_radians();
        // The newest receive time: a clock stepped back must not age the slot early.
        if at.seconds_since(self.at) > 0.0 {
            self.at = at;
        }
        self.count = self.count.saturating_add(1);
        self.speed_sum += speed_mps;
        self.east_sum += speed_mps * d.sin();
        self.north_sum += speed_mps * d.cos();
        self.peak_mps = self.peak_mps.max(gust_mps);
        self.last_from_deg = from_deg;
    }
}

/// The 3-second running mean of the speeds received ([`GustMode::Wmo3s`]): each entry the
/// samples received at one instant (time, sum, count, highest). An entry leaves once a sample
/// arrives [`WMO_GUST_S`] or more after it (and never comes back, even if the clock steps back).
#[derive(Clone, Debug)]
struct RunningMean<T> {
    entries: VecDeque<(T, f64, u32, f64)>,
    /// Dropped for room while still within 3 s: the newest such receive time and the highest
    /// speed among them.
    dropped: Option<(T, f64)>,
}

impl<T: ReceiveTime> RunningMean<T> {
    fn new() -> Self {
        RunningMean {
            entries: VecDeque::new(),
            dropped: None,
        }
    }

    /// Adds a speed received at `now`; the running mean's gust at `now`.
    fn push(&mut self, now: T, speed_mps: f64) -> f64 {
        let within = |t: T| now.seconds_since(t) < WMO_GUST_S;
        self.entries.retain(|e| within(e.0));
        if self.dropped.is_some_and(|(t, _)| !within(t)) {
            self.dropped = None;
        }
        match self.entries.back_mut() {
            Some(e) if e.0 == now => {
                e.1 += speed_mps;
                e.2 = e.2.saturating_add(1);
                e.3 = e.3.max(speed_mps);
            }
            _ => {
                if self.entries.len() >= WMO_GUST_MAX_ENTRIES
                    && let Some((t, _, _, max)) = self.entries.pop_front()
                {
                    let (newest, highest) = self.dropped.unwrap_or((t, max));
                    let newest = if t.seconds_since(newest) > 0.0 {
                        t
                    } else {
                        newest
                    };
                    self.dropped = Some((newest, highest.max(max)));
                }
                self.entries.push_back((now, speed_mps, 1, speed_mps));
            }
        }
        let (sum, n, max) = self
            .entries
            .iter()
            .fold((0.0, 0u64, 0.0_f64), |(s, n, m), e| {
                (s + e.1, n + u64::from(e.2), m.max(e.3))
            });
        let mean = sum / n.max(1) as f64;
        match self.dropped {
            Some((_, d)) => mean.max(max).max(d),
            None => mean,
        }
    }
}

/// Sums over the slots of a window (m/s): speed, the wind vector's east and north parts, and
/// the highest slot gust.
#[derive(Clone, Copy, Debug)]
struct Sums {
    speed_mps: f64,
    east_mps: f64,
    north_mps: f64,
    gust_mps: f64,
}

/// The wind window (see the module docs). `T` is the receive time ([`ReceiveTime`]).
#[derive(Clone, Debug)]
pub struct WindWindow<T> {
    span_s: f64,
    staleness_s: f64,
    gust: GustMode,
    slots: VecDeque<Slot<T>>,
    running: RunningMean<T>,
}

impl<T: ReceiveTime> WindWindow<T> {
    /// An empty window over `span_s` (s), stale after `staleness_s` (s), its gust by `gust`.
    /// The caller validates the spans (the node's configuration does).
    pub fn new(span_s: f64, staleness_s: f64, gust: GustMode) -> Self {
        WindWindow {
            span_s,
            staleness_s,
            gust,
            slots: VecDeque::new(),
            running: RunningMean::new(),
        }
    }

    /// Adds a valid sample received at `now` (speed, direction from, its own gust if any; m/s
    /// and deg): into the newest slot when that slot is younger than `span_s / WINDOW_SLOTS`,
    /// else as a new slot (and into the newest anyway when the window is full, e.g. after the
    /// clock stepped back). Does not prune: call [`WindWindow::prune`].
    pub fn push(&mut self, now: T, speed_mps: f64, from_deg: f64, own_gust_mps: Option<f64>) {
        let gust = match self.gust {
            GustMode::Peak => own_gust_mps.map_or(speed_mps, |g| g.max(speed_mps)),
            GustMode::Wmo3s => {
                let mean = self.running.push(now, speed_mps);
                own_gust_mps.map_or(mean, |g| g.max(mean))
            }
        };
        let slot_s = self.span_s / WINDOW_SLOTS as f64;
        let full = self.slots.len() >= 2 * WINDOW_SLOTS;
        if let Some(back) = self.slots.back_mut() {
            let age = now.seconds_since(back.first_at);
            if (0.0..slot_s).contains(&age) || full {
                back.add(now, speed_mps, from_deg, gust);
                return;
            }
        }
        self.slots
            .push_back(Slot::new(now, speed_mps, from_deg, gust));
    }

    /// Drops the samples received more than `span_s` before `now`, always keeping the newest.
    pub fn prune(&mut self, now: T) {
        while self.slots.len() > 1
            && self
                .slots
                .front()
                .is_some_and(|w| now.seconds_since(w.at) > self.span_s)
        {
            self.slots.pop_front();
        }
    }

    /// Samples in the window.
    pub fn count(&self) -> u32 {
        self.slots
            .iter()
            .fold(0u32, |n, w| n.saturating_add(w.count))
    }

    /// The time the window's samples cover (s): from the first sample of its oldest slot to the
    /// newest sample (0 for one sample; never negative); none when the window is empty.
    pub fn covered_s(&self) -> Option<f64> {
        let (front, back) = (self.slots.front()?, self.slots.back()?);
        Some(back.at.seconds_since(front.first_at).max(0.0))
    }

    /// Age of the newest sample at `now` (s, never negative); none when the window is empty.
    pub fn age_s(&self, now: T) -> Option<f64> {
        self.slots.back().map(|w| now.seconds_since(w.at).max(0.0))
    }

    /// Empty, or the newest sample older than `staleness_s` at `now` (exactly at the limit is
    /// not stale).
    pub fn is_stale(&self, now: T) -> bool {
        self.age_s(now).is_none_or(|age| age > self.staleness_s)
    }

    /// Sums over the window: speed, the wind vector's east and north parts, the highest gust.
    fn sums(&self) -> Sums {
        let mut sums = Sums {
            speed_mps: 0.0,
            east_mps: 0.0,
            north_mps: 0.0,
            gust_mps: 0.0,
        };
        for w in &self.slots {
            sums.speed_mps += w.speed_sum;
            sums.east_mps += w.east_sum;
            sums.north_mps += w.north_sum;
            sums.gust_mps = sums.gust_mps.max(w.peak_mps);
        }
        sums
    }

    /// Mean speed, mean-vector direction and gust of the window; none when it is empty.
    pub fn summary(&self) -> Option<WindSummary> {
        let newest = self.slots.back()?;
        let n = f64::from(self.count().max(1));
        let Sums {
            speed_mps: speed,
            east_mps: east,
            north_mps: north,
            gust_mps: gust,
        } = self.sums();
        let from_deg = if east.hypot(north) > 1e-9 {
            east.atan2(north).to_degrees().rem_euclid(360.0)
        } else {
            newest.last_from_deg.rem_euclid(360.0)
        };
        // The WMO gust, a mean over 3 s, can fall below the mean of a shorter window: never.
        let speed_mps = speed / n;
        Some(WindSummary {
            speed_mps,
            from_deg,
            gust_mps: gust.max(speed_mps),
        })
    }

    /// Circular standard deviation of the window's wind direction (deg; 0 when empty or calm),
    /// from the speed-weighted vector sums (`sim::dispersion::circular_spread_deg`).
    pub fn from_spread_deg(&self) -> f64 {
        let s = self.sums();
        circular_spread_deg(s.east_mps, s.north_mps, s.speed_mps)
    }
}

#[cfg(test)]
mod tests {
    //! Every comparison of the window at its edge (cargo-mutants, `tests/mutants.sh` run 3):
    //! exactly at the staleness limit and the span, samples exactly 3 s and one slot apart, a
    //! single sample, samples slower than one per 3 s, the clock stepped back, a full window
    //! and a full running mean. Times are `f64` seconds; the values chosen are exact in binary.
    use super::*;

    /// A 10 s window (slots of 10 ms), stale after 5 s.
    fn window(gust: GustMode) -> WindWindow<f64> {
        WindWindow::new(10.0, 5.0, gust)
    }

    fn summary(w: &WindWindow<f64>) -> WindSummary {
        w.summary().expect("a sample in the window")
    }

    #[test]
    fn gust_mode_names_and_config_words() {
        assert_eq!(GustMode::Wmo3s.as_str(), "wmo3s");
        assert_eq!(GustMode::Peak.as_str(), "peak");
        assert_eq!(GustMode::default(), GustMode::Wmo3s);
        for m in [GustMode::Wmo3s, GustMode::Peak] {
            let json = serde_json::to_string(&m).expect("serialises");
            assert_eq!(json, format!("\"{}\"", m.as_str()));
        }
    }

    #[test]
    fn seconds_as_receive_time() {
        assert_eq!(5.5.seconds_since(2.0), 3.5);
        assert_eq!(2.0.seconds_since(5.5), -3.5);
    }

    #[test]
    fn empty_window_is_stale_and_has_no_wind() {
        let w = window(GustMode::Wmo3s);
        assert!(w.summary().is_none());
        assert_eq!((w.count(), w.age_s(1.0)), (0, None));
        assert!(w.is_stale(1.0));
        assert_eq!(w.from_spread_deg(), 0.0);
    }

    #[test]
    fn single_sample_is_the_wind_and_is_stale_only_past_the_limit() {
        for gust in [GustMode::Wmo3s, GustMode::Peak] {
            let mut w = window(gust);
            w.push(100.0, 3.0, 90.0, None);
            w.prune(100.0);
            let s = summary(&w);
            assert_eq!((s.speed_mps, s.gust_mps, w.count()), (3.0, 3.0, 1));
            assert!((s.from_deg - 90.0).abs() < 1e-9, "{}", s.from_deg);
            assert_eq!(w.from_spread_deg(), 0.0);
            assert_eq!(w.age_s(102.0), Some(2.0));
            // A clock behind the sample: age 0, not negative.
            assert_eq!(w.age_s(99.0), Some(0.0));
            assert!(!w.is_stale(100.0));
            assert!(!w.is_stale(102.0));
            // Exactly at the 5 s limit: not stale; just past it: stale.
            assert!(!w.is_stale(105.0));
            assert!(w.is_stale(105.0 + 1e-9));
            // The newest sample is kept however old: its age says it is stale.
            w.prune(1000.0);
            assert_eq!((w.count(), w.age_s(1000.0)), (1, Some(900.0)));
            assert!(w.is_stale(1000.0));
        }
    }

    #[test]
    fn the_time_the_samples_cover() {
        let mut w = window(GustMode::Wmo3s);
        assert_eq!(w.covered_s(), None);
        w.push(100.0, 3.0, 90.0, None);
        assert_eq!(w.covered_s(), Some(0.0));
        w.push(100.5, 3.0, 90.0, None);
        w.push(103.0, 3.0, 90.0, None);
        assert_eq!(w.covered_s(), Some(3.0));
        // The oldest leaves with the span: the cover shrinks to what is left.
        w.push(110.25, 3.0, 90.0, None);
        w.prune(110.25);
        assert_eq!((w.count(), w.covered_s()), (3, Some(9.75)));
        w.prune(1000.0);
        assert_eq!((w.count(), w.covered_s()), (1, Some(0.0)));
    }

    #[test]
    fn mean_speed_and_mean_vector_direction() {
        let mut w = window(GustMode::Peak);
        // 2 m/s from 350° and 4 m/s from 10°, in two slots: a little east of north.
        w.push(1.0, 2.0, 350.0, None);
        w.push(2.0, 4.0, 10.0, None);
        let s = summary(&w);
        assert_eq!(s.speed_mps, 3.0);
        let (s10, c10) = 10f64.to_radians().sin_cos();
        let (s350, c350) = 350f64.to_radians().sin_cos();
        let expect = (4.0 * s10 + 2.0 * s350)
            .atan2(4.0 * c10 + 2.0 * c350)
            .to_degrees();
        assert!(expect > 0.0 && expect < 10.0);
        assert!(
            (s.from_deg - expect).abs() < 1e-9,
            "{} vs {expect}",
            s.from_deg
        );
        // West of south: atan2 is negative, the direction is taken into 0..360.
        let mut w = window(GustMode::Peak);
        w.push(1.0, 1.0, 200.0, None);
        w.push(1.005, 3.0, 220.0, None); // the same slot
        w.push(2.0, 2.0, 210.0, None);
        let s = summary(&w);
        assert_eq!((s.speed_mps, w.count()), (2.0, 3));
        assert!(s.from_deg > 210.0 && s.from_deg < 220.0, "{}", s.from_deg);
        let (e, n) = [(1.0, 200f64), (3.0, 220.0), (2.0, 210.0)]
            .iter()
            .fold((0.0, 0.0), |(e, n), (v, d)| {
                (e + v * d.to_radians().sin(), n + v * d.to_radians().cos())
            });
        let expect = e.atan2(n).to_degrees() + 360.0;
        assert!(
            (s.from_deg - expect).abs() < 1e-9,
            "{} vs {expect}",
            s.from_deg
        );
    }

    #[test]
    fn calm_window_takes_the_newest_direction() {
        // Vector sum of exactly 1e-9 m/s (the threshold): calm, the newest sample's direction.
        let mut w = window(GustMode::Peak);
        w.push(1.0, 1e-9, 90.0, None);
        w.push(2.0, 0.0, 180.0, None);
        assert_eq!(summary(&w).from_deg, 180.0);
        // 360° is 0°.
        let mut w = window(GustMode::Peak);
        w.push(1.0, 0.0, 360.0, None);
        assert_eq!(summary(&w).from_deg, 0.0);
        // Just above the threshold, the vector counts.
        let mut w = window(GustMode::Peak);
        w.push(1.0, 2e-9, 90.0, None);
        w.push(2.0, 0.0, 180.0, None);
        assert!((summary(&w).from_deg - 90.0).abs() < 1e-9);
    }

    #[test]
    fn direction_spread_of_two_winds_90_degrees_apart() {
        // R = cos 45°, σ = √(−2 ln R) = √(ln 2) rad = 47.70°.
        let mut w = window(GustMode::Peak);
        w.push(1.0, 1.0, 0.0, None);
        w.push(2.0, 1.0, 90.0, None);
        let want = 2f64.ln().sqrt().to_degrees();
        let got = w.from_spread_deg();
        assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    }

    #[test]
    fn peak_gust_is_the_highest_sample_or_own_gust() {
        let mut w = window(GustMode::Peak);
        w.push(1.0, 2.0, 90.0, Some(5.0));
        w.push(2.0, 4.0, 90.0, Some(3.0)); // its own gust below its speed: the speed
        let s = summary(&w);
        assert_eq!((s.speed_mps, s.gust_mps), (3.0, 5.0));
        let mut w = window(GustMode::Peak);
        w.push(1.0, 4.0, 90.0, Some(3.0));
        w.push(1.001, 1.0, 90.0, None); // the same slot
        assert_eq!(summary(&w).gust_mps, 4.0);
        // The WMO mode keeps a station's gust as it is, and never below the running mean.
        let mut w = window(GustMode::Wmo3s);
        w.push(1.0, 2.0, 90.0, Some(4.5));
        assert_eq!(summary(&w).gust_mps, 4.5);
        let mut w = window(GustMode::Wmo3s);
        w.push(1.0, 5.0, 90.0, Some(1.0));
        assert_eq!(summary(&w).gust_mps, 5.0);
    }

    #[test]
    fn wmo_gust_is_the_highest_3s_running_mean_not_a_spike() {
        // 4 Hz: 2 m/s with one 0.25 s spike to 8 m/s; the spike's 3-s mean is over 12 samples.
        let feed = |gust| {
            let mut w = window(gust);
            for i in 0..40 {
                let t = 1.0 + 0.25 * f64::from(i);
                w.push(t, if i == 20 { 8.0 } else { 2.0 }, 90.0, None);
                w.prune(t);
            }
            summary(&w)
        };
        assert_eq!(feed(GustMode::Peak).gust_mps, 8.0);
        let wmo = feed(GustMode::Wmo3s);
        let want = (11.0 * 2.0 + 8.0) / 12.0;
        assert!(
            (wmo.gust_mps - want).abs() < 1e-12,
            "{} vs {want}",
            wmo.gust_mps
        );
        assert_eq!(wmo.speed_mps, (39.0 * 2.0 + 8.0) / 40.0);
    }

    #[test]
    fn wmo_samples_exactly_3s_apart_average_with_nothing() {
        let mut r = RunningMean::new();
        assert_eq!(r.push(0.0, 8.0), 8.0);
        // Exactly 3 s later the first has left the running mean.
        assert_eq!(r.push(3.0, 2.0), 2.0);
        let mut r = RunningMean::new();
        r.push(0.0, 8.0);
        // Just inside 3 s it still counts.
        assert_eq!(r.push(2.5, 2.0), 5.0);
        // Through the window: slow samples (one per 3 s) are each their own gust.
        let mut w = WindWindow::new(2.5, 5.0, GustMode::Wmo3s);
        w.push(0.0, 8.0, 90.0, None);
        w.push(3.0, 2.0, 90.0, None);
        w.prune(3.0);
        let s = summary(&w);
        assert_eq!((w.count(), s.speed_mps, s.gust_mps), (1, 2.0, 2.0));
    }

    #[test]
    fn wmo_samples_at_one_instant_share_an_entry_that_leaves_whole() {
        let mut r = RunningMean::new();
        r.push(0.0, 2.0);
        assert_eq!(r.push(0.0, 4.0), 3.0);
        assert_eq!(r.entries.len(), 1);
        // Entries of different instants are not merged: the 8 m/s at 0 s leaves at 3.5 s,
        // the 2 m/s of 2.5 s stays.
        let mut r = RunningMean::new();
        r.push(0.0, 8.0);
        assert_eq!(r.push(2.5, 2.0), 5.0);
        assert_eq!(r.push(3.5, 4.0), 3.0);
        assert_eq!(r.entries.len(), 2);
    }

    #[test]
    fn wmo_full_running_mean_is_never_below_the_exact_mean() {
        // 9 m/s first, then 1 m/s, 0.1 ms apart: more samples within 3 s than it keeps.
        let mut r = RunningMean::new();
        let step = |i: usize| 1e-4 * i as f64;
        let mut g = 0.0;
        for i in 0..WMO_GUST_MAX_ENTRIES {
            g = r.push(step(i), if i == 0 { 9.0 } else { 1.0 });
        }
        // Full but nothing dropped yet: the exact mean.
        let n = WMO_GUST_MAX_ENTRIES as f64;
        assert_eq!(g, (9.0 + (n - 1.0)) / n);
        assert!(r.dropped.is_none());
        // One more: the 9 m/s sample is dropped but still within 3 s: the gust keeps it.
        assert_eq!(r.push(step(WMO_GUST_MAX_ENTRIES), 1.0), 9.0);
        assert_eq!(r.entries.len(), WMO_GUST_MAX_ENTRIES);
        for i in 1..=10 {
            assert_eq!(r.push(step(WMO_GUST_MAX_ENTRIES + i), 1.0), 9.0);
        }
        // The newest dropped was received at step(10): at 3 s + step(5) it is still within 3 s
        // (the first dropped is not), so the 9 m/s still counts.
        assert_eq!(r.push(3.0 + step(5), 1.0), 9.0);
        // Past 3 s after the newest dropped, only the running mean.
        assert_eq!(r.push(4.0, 1.0), 1.0);
        assert!(r.dropped.is_none());
    }

    #[test]
    fn samples_within_one_slot_share_it_and_a_slot_leaves_with_its_newest() {
        // Slots of 10 s / 1000 = 10 ms.
        let mut w = window(GustMode::Peak);
        w.push(0.0, 1.0, 90.0, None);
        w.push(0.005, 3.0, 90.0, Some(7.0));
        assert_eq!((w.slots.len(), w.count()), (1, 2));
        // Exactly one slot after the slot's first sample: a new slot.
        w.push(0.01, 2.0, 90.0, None);
        assert_eq!((w.slots.len(), w.count()), (2, 3));
        assert_eq!(summary(&w).speed_mps, 2.0);
        // The first slot leaves with its newest sample (5 ms), not its first.
        w.prune(10.004);
        assert_eq!(w.count(), 3);
        assert_eq!(summary(&w).gust_mps, 7.0);
        w.prune(10.006);
        assert_eq!((w.slots.len(), w.count()), (1, 1));
        assert_eq!(summary(&w).gust_mps, 2.0);
    }

    #[test]
    fn a_slot_is_as_new_as_its_newest_sample_even_out_of_order() {
        let mut w = window(GustMode::Peak);
        w.push(0.0, 1.0, 90.0, None);
        w.push(0.008, 1.0, 90.0, None);
        w.push(0.004, 1.0, 90.0, None); // received late, the same slot
        assert_eq!(w.slots.len(), 1);
        assert_eq!(w.age_s(1.0), Some(1.0 - 0.008));
    }

    #[test]
    fn prune_at_the_edge_of_the_span() {
        let mut w = window(GustMode::Peak);
        w.push(0.0, 1.0, 90.0, None);
        w.push(5.0, 3.0, 90.0, None);
        // Exactly 10 s old: kept.
        w.prune(10.0);
        assert_eq!(w.count(), 2);
        assert_eq!(summary(&w).speed_mps, 2.0);
        // Just past: gone, the newer stays.
        w.prune(10.0 + 1e-9);
        assert_eq!(w.count(), 1);
        assert_eq!(summary(&w).speed_mps, 3.0);
    }

    #[test]
    fn clock_stepped_back_makes_slots_up_to_twice_the_bound() {
        let mut w = window(GustMode::Peak);
        let n = 2 * WINDOW_SLOTS;
        for i in 0..n + 5 {
            // Each sample received before the last: a new slot, until the window is full.
            w.push(1e6 - i as f64, 1.0, 90.0, None);
        }
        assert_eq!(w.slots.len(), n);
        assert_eq!(w.count() as usize, n + 5);
        // The samples past the bound joined the newest slot, which stays as new as its newest.
        assert_eq!(w.slots.back().map(|s| s.count), Some(6));
        assert_eq!(
            w.age_s(1e6),
            Some(f64::from(u32::try_from(n).expect("small")) - 1.0)
        );
    }
}
