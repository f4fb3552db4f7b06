//! Per-source counters: samples, bad checksums, invalid and ignored inputs, sample rate and the
//! age of the last sample. Time arrives as an argument (seconds on any monotonic clock).

use crate::{Event, RejectKind};

/// Samples over which the rate is measured.
const RATE_WINDOW: usize = 16;

/// Counters of one source.
#[derive(Clone, Debug, Default)]
pub struct SourceStats {
    samples: u64,
    bad_checksum: u64,
    invalid: u64,
    ignored: u64,
    /// Times of the last samples (a ring of [`RATE_WINDOW`]).
    times: [f64; RATE_WINDOW],
    last_error: Option<String>,
}

/// A copy of the counters at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StatsSnapshot {
    /// Samples passed on.
    pub samples: u64,
    /// Bad, malformed or missing checksums.
    pub bad_checksum: u64,
    /// Unusable data (status V, empty or out-of-range fields, noise, sensor errors).
    pub invalid: u64,
    /// Not wind (other sentences and packets, duplicates, banners).
    pub ignored: u64,
    /// Samples per second over the last few samples (0 until two were seen).
    pub rate_hz: f64,
    /// Seconds since the last sample (`None` before the first).
    pub last_sample_age_s: Option<f64>,
    /// The last reject's reason.
    pub last_error: Option<String>,
}

impl SourceStats {
    /// Counts a sample at `now_s`.
    pub fn sample(&mut self, now_s: f64) {
        self.times[(self.samples % RATE_WINDOW as u64) as usize] = now_s;
        self.samples += 1;
    }

    /// Counts a reject.
    pub fn reject(&mut self, kind: RejectKind, reason: &str) {
        match kind {
            RejectKind::BadChecksum => self.bad_checksum += 1,
            RejectKind::Invalid => self.invalid += 1,
            RejectKind::Ignored => self.ignored += 1,
        }
        if kind != RejectKind::Ignored {
            self.last_error = Some(reason.chars().take(200).collect());
        }
    }

    /// Counts a decoder event that is not turned into a sample here: rejects only.
    pub fn count_reject(&mut self, e: &Event) {
        if let Event::Reject(r) = e {
            self.reject(r.kind, &r.reason);
        }
    }

    /// The counters at `now_s`.
    pub fn snapshot(&self, now_s: f64) -> StatsSnapshot {
        let n = self.samples.min(RATE_WINDOW as u64) as usize;
        let last_i = ((self.samples + RATE_WINDOW as u64 - 1) % RATE_WINDOW as u64) as usize;
        let first_i = ((self.samples - n as u64) % RATE_WINDOW as u64) as usize;
        let last = (self.samples > 0).then(|| self.times[last_i]);
        let rate_hz = if n >= 2 {
            let span = self.times[last_i] - self.times[first_i];
            if span > 0.0 {
                (n - 1) as f64 / span
            } else {
                0.0
            }
        } else {
            0.0
        };
        StatsSnapshot {
            samples: self.samples,
            bad_checksum: self.bad_checksum,
            invalid: self.invalid,
            ignored: self.ignored,
            rate_hz,
            last_sample_age_s: last.map(|t| (now_s - t).max(0.0)),
            last_error: self.last_error.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_and_age() {
        let mut s = SourceStats::default();
        assert_eq!(s.snapshot(0.0).last_sample_age_s, None);
        for i in 0..40 {
            s.sample(f64::from(i) * 0.25);
        }
        s.reject(RejectKind::BadChecksum, "x");
        s.reject(RejectKind::Ignored, "y");
        s.reject(RejectKind::Invalid, "z");
        let snap = s.snapshot(10.0);
        assert_eq!(snap.samples, 40);
        assert!((snap.rate_hz - 4.0).abs() < 1e-9, "{snap:?}");
        assert!((snap.last_sample_age_s.expect("age") - 0.25).abs() < 1e-9);
        assert_eq!((snap.bad_checksum, snap.invalid, snap.ignored), (1, 1, 1));
        assert_eq!(snap.last_error.as_deref(), Some("z"));
    }
}
