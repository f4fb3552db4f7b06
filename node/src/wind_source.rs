//! Which wind a pad uses when it hears both its own key and the site's: a fresh pad-specific
//! wind wins. Pure (the receive time is passed in).
//!
//! A pad sample is always taken and marks the pad's own wind fresh; a site sample
//! (`tipoff/<site>/wind`, the field's anemometer) is taken only when no pad sample was received
//! within `fresh_s` (the advisor's `staleness_s`: as long as the pad's own wind keeps its advice
//! fresh). So a pad with its own anemometer ignores the site's, and falls back to it when its own
//! goes quiet.

use tipoff_msgs::Time;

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

#[cfg(test)]
mod tests {
    use super::*;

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
