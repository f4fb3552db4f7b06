//! Which wind a pad uses when it hears both its own key and the site's: a fresh pad-specific
//! wind wins. Pure (the receive time is passed in).
//!
//! A pad sample is always taken and marks the pad's own wind fresh; a site sample
//! (`tipoff/<site>/wind`, the field's anemometer) is taken only when no pad sample was received
//! within `fresh_s` (the advisor's `staleness_s`: as long as the pad's own wind keeps its advice
//! fresh). So a pad with its own anemometer ignores the site's, and falls back to it when its own
//! goes quiet.
//!
//! [`WindSources`] keeps what the status lists of every source heard (each `source` name on each
//! key, at most [`MAX_WIND_SOURCES`]): its rate over the last [`RATE_WINDOW_S`], the age of its
//! last sample, its invalid samples and, for a sensor this node reads itself (`[[anemometer]]`),
//! its driver's counts of bad checksums, unusable and ignored input. Nothing in it enters the
//! advice but the name and origin of the newest sample the window took.

use std::collections::VecDeque;

use tipoff_msgs::Time;
use tipoff_msgs::status::{MAX_SHOWN_SOURCE_CHARS, MAX_WIND_SOURCES, WindSourceStatus};
use tipoff_msgs::wind::MAX_SOURCE_LEN;

/// Where a wind sample came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindOrigin {
    /// The pad's own key `tipoff/<site>/<pad>/wind`.
    Pad,
    /// The site key `tipoff/<site>/wind`.
    Site,
}

impl WindOrigin {
    /// `pad` or `site`.
    pub fn as_str(self) -> &'static str {
        match self {
            WindOrigin::Pad => "pad",
            WindOrigin::Site => "site",
        }
    }
}

impl std::fmt::Display for WindOrigin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The choice between the pad's and the site's wind.
#[derive(Clone, Debug)]
pub struct WindSelector {
    fresh_s: f64,
    last_pad: Option<Time>,
    /// Site samples dropped because the pad's own wind was fresh.
    pub site_dropped: u64,
}

impl WindSelector {
    /// A selector keeping a pad wind fresh for `fresh_s` seconds after its last sample.
    pub fn new(fresh_s: f64) -> Self {
        Self {
            fresh_s,
            last_pad: None,
            site_dropped: 0,
        }
    }

    /// Whether a sample from `origin` received at `now` is used.
    pub fn accept(&mut self, origin: WindOrigin, now: Time) -> bool {
        match origin {
            WindOrigin::Pad => {
                self.last_pad = Some(now);
                true
            }
            WindOrigin::Site => {
                let pad_fresh = self
                    .last_pad
                    .is_some_and(|t| (0.0..=self.fresh_s).contains(&now.seconds_since(t)));
                if pad_fresh {
                    self.site_dropped += 1;
                }
                !pad_fresh
            }
        }
    }
}

/// The span over which a source's rate is measured (s).
pub const RATE_WINDOW_S: f64 = 10.0;
/// Receive times kept per source: above 25.6 samples per second the rate is measured over the
/// last 256 samples.
const MAX_TIMES: usize = 256;

/// A source name as a status or an advice shows it: letters, digits, ASCII punctuation and
/// spaces kept, anything else (control characters, bidirectional overrides) escaped as
/// `\u{..}`, at most [`MAX_SHOWN_SOURCE_CHARS`] characters (the last an ellipsis when cut).
pub fn shown_source(source: &str) -> String {
    let mut out: Vec<char> = Vec::new();
    for c in source.chars() {
        if c.is_alphanumeric() || c.is_ascii_punctuation() || c == ' ' {
            out.push(c);
        } else {
            out.extend(c.escape_default());
        }
        if out.len() > MAX_SHOWN_SOURCE_CHARS {
            out.truncate(MAX_SHOWN_SOURCE_CHARS - 1);
            out.push('…');
            break;
        }
    }
    out.into_iter().collect()
}

/// The head of `source` that names it (at most the longest valid `source`, on a character
/// boundary): an over-long name of an invalid sample does not take more room.
fn key_of(source: &str) -> &str {
    let mut end = source.len().min(MAX_SOURCE_LEN);
    while !source.is_char_boundary(end) {
        end -= 1;
    }
    &source[..end]
}

/// A driver's counts of input that was not a sample (`tipoff_sensors::StatsSnapshot`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DriverCounts {
    /// Bad, malformed or missing checksums.
    pub bad_checksum: u64,
    /// Unusable data.
    pub invalid: u64,
    /// Not wind.
    pub ignored: u64,
}

#[derive(Clone, Debug)]
struct Source {
    origin: WindOrigin,
    key: String,
    shown: String,
    samples: u64,
    invalid: u64,
    first: Option<Time>,
    last: Option<Time>,
    times: VecDeque<Time>,
    driver: Option<DriverCounts>,
}

impl Source {
    fn new(origin: WindOrigin, key: &str) -> Self {
        Source {
            origin,
            key: key.to_string(),
            shown: shown_source(key),
            samples: 0,
            invalid: 0,
            first: None,
            last: None,
            times: VecDeque::new(),
            driver: None,
        }
    }

    /// Samples per second: over [`RATE_WINDOW_S`] once the source has been heard that long,
    /// before that (or above [`MAX_TIMES`] samples in the window) over the span of the samples
    /// in it.
    fn rate_hz(&self, now: Time) -> f64 {
        let within: Vec<f64> = self
            .times
            .iter()
            .map(|t| now.seconds_since(*t))
            .filter(|age| (0.0..=RATE_WINDOW_S).contains(age))
            .collect();
        let n = within.len();
        let known_s = self.first.map_or(0.0, |t| now.seconds_since(t));
        if known_s >= RATE_WINDOW_S && self.times.len() < MAX_TIMES {
            return n as f64 / RATE_WINDOW_S;
        }
        let (oldest, newest) = within
            .iter()
            .fold((f64::MIN, f64::MAX), |(o, y), a| (o.max(*a), y.min(*a)));
        let span = oldest - newest;
        if n >= 2 && span > 0.0 {
            (n - 1) as f64 / span
        } else {
            0.0
        }
    }
}

/// Every wind source heard, for the status (pure: times are passed in).
#[derive(Clone, Debug, Default)]
pub struct WindSources {
    sources: Vec<Source>,
    /// The newest sample the window took: its origin and its name as shown.
    used: Option<(WindOrigin, String)>,
}

impl WindSources {
    fn entry(&mut self, origin: WindOrigin, source: &str) -> &mut Source {
        let key = key_of(source);
        if let Some(i) = self
            .sources
            .iter()
            .position(|s| s.origin == origin && s.key == key)
        {
            return &mut self.sources[i];
        }
        if self.sources.len() >= MAX_WIND_SOURCES {
            // Room for the new one: the source silent longest goes (never heard first), a
            // driver of this node's own last (it is re-listed with its next counts anyway).
            let oldest = self
                .sources
                .iter()
                .enumerate()
                .min_by(|(_, a), (_, b)| {
                    let ka = (a.driver.is_some(), a.last.map(Time::as_secs_f64));
                    let kb = (b.driver.is_some(), b.last.map(Time::as_secs_f64));
                    ka.partial_cmp(&kb).unwrap_or(std::cmp::Ordering::Equal)
                })
                .map(|(i, _)| i);
            if let Some(i) = oldest {
                self.sources.remove(i);
            }
        }
        self.sources.push(Source::new(origin, key));
        self.sources.last_mut().expect("just pushed")
    }

    /// A sample from `origin` named `source` was received at `now` (used or not); `valid`:
    /// whether it passed validation.
    pub fn heard(&mut self, origin: WindOrigin, source: &str, now: Time, valid: bool) {
        let s = self.entry(origin, source);
        s.samples = s.samples.saturating_add(1);
        if !valid {
            s.invalid = s.invalid.saturating_add(1);
            return;
        }
        s.first.get_or_insert(now);
        s.last = Some(now);
        while s.times.len() >= MAX_TIMES
            || s.times
                .front()
                .is_some_and(|t| now.seconds_since(*t) > RATE_WINDOW_S)
        {
            s.times.pop_front();
        }
        s.times.push_back(now);
    }

    /// The window took a sample from `origin` named `source`: the advice now names it.
    pub fn used(&mut self, origin: WindOrigin, source: &str) {
        self.used = Some((origin, shown_source(key_of(source))));
    }

    /// The name (as shown) and origin of the newest sample the window took.
    pub fn in_use(&self) -> Option<(&str, WindOrigin)> {
        self.used.as_ref().map(|(o, s)| (s.as_str(), *o))
    }

    /// The counts of this node's own driver of the sensor named `source` on `origin`'s key.
    pub fn driver(&mut self, origin: WindOrigin, source: &str, counts: DriverCounts) {
        self.entry(origin, source).driver = Some(counts);
    }

    /// The list a status carries at `now`, in the order first heard.
    pub fn status(&self, now: Time) -> Vec<WindSourceStatus> {
        self.sources
            .iter()
            .map(|s| {
                let d = s.driver.unwrap_or_default();
                WindSourceStatus {
                    source: s.shown.clone(),
                    origin: s.origin.as_str().to_string(),
                    in_use: self
                        .used
                        .as_ref()
                        .is_some_and(|(o, n)| *o == s.origin && *n == s.shown),
                    samples: s.samples,
                    rate_hz: s.rate_hz(now),
                    last_sample_age_s: s.last.map_or(-1.0, |t| now.seconds_since(t).max(0.0)),
                    bad_checksum: d.bad_checksum,
                    invalid: s.invalid.saturating_add(d.invalid),
                    ignored: d.ignored,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: f64) -> Time {
        Time::from_secs_f64(1_700_000_000.0 + s)
    }

    #[test]
    fn rates_ages_and_counts_per_source_and_origin() {
        let mut w = WindSources::default();
        for i in 0..80 {
            let now = t(f64::from(i) * 0.25);
            w.heard(WindOrigin::Site, "mast", now, true);
            if i % 2 == 0 {
                w.heard(WindOrigin::Pad, "vane", now, true);
            }
        }
        w.heard(WindOrigin::Pad, "vane", t(19.8), false);
        // The same name on the other key is another source.
        w.heard(WindOrigin::Pad, "mast", t(19.9), true);
        w.used(WindOrigin::Pad, "vane");
        w.driver(
            WindOrigin::Site,
            "mast",
            DriverCounts {
                bad_checksum: 3,
                invalid: 2,
                ignored: 1,
            },
        );
        let s = w.status(t(20.0));
        assert_eq!(s.len(), 3, "{s:?}");
        let (mast, vane) = (&s[0], &s[1]);
        assert_eq!(
            (mast.source.as_str(), mast.origin.as_str()),
            ("mast", "site")
        );
        assert!((mast.rate_hz - 4.0).abs() <= 0.1 * 4.0, "{mast:?}");
        assert!((vane.rate_hz - 2.0).abs() <= 0.1 * 2.0, "{vane:?}");
        assert!((mast.last_sample_age_s - 0.25).abs() < 1e-6, "{mast:?}");
        assert_eq!((mast.bad_checksum, mast.invalid, mast.ignored), (3, 2, 1));
        assert_eq!((vane.samples, vane.invalid, vane.bad_checksum), (41, 1, 0));
        assert!(vane.in_use && !mast.in_use && !s[2].in_use);
        assert_eq!(w.in_use(), Some(("vane", WindOrigin::Pad)));
        // Silent for longer than the window: the rate falls to zero, the age grows.
        let later = w.status(t(40.0));
        assert_eq!(later[0].rate_hz, 0.0);
        assert!((later[0].last_sample_age_s - 20.25).abs() < 1e-6);
        // A young source: the rate over its samples so far.
        let mut y = WindSources::default();
        for i in 0..5 {
            y.heard(WindOrigin::Site, "new", t(f64::from(i) * 0.1), true);
        }
        // Times of 1.7e9 s in f64 are good to about 0.2 µs: 1e-4 relative.
        assert!((y.status(t(0.45))[0].rate_hz - 10.0).abs() < 1e-4 * 10.0);
        // Never a sample yet (only a driver's counts).
        let mut d = WindSources::default();
        d.driver(WindOrigin::Site, "deaf", DriverCounts::default());
        assert_eq!(d.status(t(1.0))[0].last_sample_age_s, -1.0);
    }

    #[test]
    fn at_most_sixteen_sources_the_longest_silent_dropped() {
        let mut w = WindSources::default();
        for i in 0..20u32 {
            w.heard(WindOrigin::Site, &format!("s{i}"), t(f64::from(i)), true);
        }
        let s = w.status(t(20.0));
        assert_eq!(s.len(), MAX_WIND_SOURCES);
        assert_eq!(s[0].source, "s4");
        assert_eq!(s[MAX_WIND_SOURCES - 1].source, "s19");
        // A flood of samples from one source keeps its memory bounded.
        for i in 0..10_000u32 {
            w.heard(
                WindOrigin::Pad,
                "flood",
                t(30.0 + f64::from(i) * 1e-3),
                true,
            );
        }
        let flood = w.status(t(40.0));
        let f = flood.iter().find(|s| s.source == "flood").expect("listed");
        assert!((f.rate_hz - 1000.0).abs() < 1.0, "{f:?}");
        assert!(w.sources.iter().all(|s| s.times.len() <= MAX_TIMES));
    }

    #[test]
    fn names_escaped_and_bounded() {
        assert_eq!(
            shown_source("anemometer-1 (mât nord)"),
            "anemometer-1 (mât nord)"
        );
        assert_eq!(shown_source("a\u{202e}b\n"), "a\\u{202e}b\\n");
        let long = shown_source(&"x".repeat(500));
        assert_eq!(long.chars().count(), MAX_SHOWN_SOURCE_CHARS);
        assert!(long.ends_with('…'));
        // Names longer than a valid source are one source by their head.
        let mut w = WindSources::default();
        let a = "é".repeat(100);
        w.heard(WindOrigin::Pad, &a, t(0.0), false);
        w.heard(WindOrigin::Pad, &format!("{a}zz"), t(0.0), false);
        assert_eq!(w.status(t(0.0)).len(), 1);
    }

    #[test]
    fn fresh_pad_wind_wins_then_site_takes_over() {
        let t = |s: f64| Time::from_secs_f64(1_700_000_000.0 + s);
        let mut w = WindSelector::new(10.0);
        assert!(w.accept(WindOrigin::Site, t(0.0)));
        assert!(w.accept(WindOrigin::Pad, t(1.0)));
        assert!(!w.accept(WindOrigin::Site, t(2.0)));
        assert!(!w.accept(WindOrigin::Site, t(11.0)));
        assert!(w.accept(WindOrigin::Site, t(11.5)));
        assert_eq!(w.site_dropped, 2);
        // A clock stepped back does not keep the pad's wind fresh for ever.
        assert!(w.accept(WindOrigin::Pad, t(100.0)));
        assert!(w.accept(WindOrigin::Site, t(50.0)));
    }
}
