//! The hub: every pad's [`PadState`], and the latest-value channels the browsers read.
//!
//! Each change rebuilds the range view's JSON once and puts it in a [`watch`] channel: a client
//! always gets the newest snapshot and never a queue of old ones, so a slow (or stalled) client
//! holds one snapshot at most and delays no one. Pad pages get the same from one channel per
//! pad, built only while someone watches it.

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

use axum::extract::ws::Utf8Bytes;
use serde::Serialize;
use tipoff_msgs::{
    Encoding, LaunchAdvice, Message, NodeStatus, Topic, TrajectoryPreview, WindSample, keys,
};
use tokio::sync::watch;
use tracing::warn;

use crate::error::{Error, Result};
use crate::state::{Context, LINK_UP, Limits, LinkView, PadDetail, PadState, PadView, WindTrack};

/// Most pads the dashboard tracks; samples for further pads are dropped (and counted).
pub const MAX_PADS: usize = 64;
/// Largest payload accepted for advice, status and wind (bytes).
pub const MAX_PAYLOAD_BYTES: usize = 64 * 1024;
/// Largest payload accepted for a preview (bytes): 10 000 samples of JSON.
pub const MAX_PREVIEW_PAYLOAD_BYTES: usize = 4 * 1024 * 1024;

/// A decoded, validated message of one pad.
#[derive(Clone, Debug)]
pub enum Event {
    /// Launch advice.
    Advice(LaunchAdvice),
    /// Node status.
    Status(NodeStatus),
    /// Trajectory preview.
    Preview(TrajectoryPreview),
    /// A wind sample.
    Wind(WindSample),
}

/// The range view's push message.
#[derive(Serialize, Debug)]
struct RangeMessage<'a> {
    r#type: &'static str,
    site: &'a str,
    /// The dashboard's own Zenoh connection.
    link: LinkView,
    pads: Vec<PadView>,
}

/// The pad page's push message.
#[derive(Serialize, Debug)]
struct PadMessage<'a> {
    r#type: &'static str,
    site: &'a str,
    /// The dashboard's own Zenoh connection.
    link: LinkView,
    #[serde(flatten)]
    detail: PadDetail,
}

/// Counters of what the hub refused.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counters {
    /// Messages accepted.
    pub accepted: u64,
    /// Messages refused (undecodable, invalid, too large, wrong site or pad).
    pub refused: u64,
    /// Messages dropped because [`MAX_PADS`] pads are tracked already.
    pub pads_dropped: u64,
}

/// The dashboard session's link as last counted.
#[derive(Clone, Copy, Debug)]
struct Link {
    routers: usize,
    peers: usize,
    down_since: Option<Instant>,
    had_router: bool,
}

#[derive(Debug)]
struct Inner {
    pads: BTreeMap<String, PadState>,
    /// The wind on the site's key `tipoff/<site>/wind` (the field's anemometer).
    site_wind: WindTrack,
    /// The session's routers and peers as last counted, since when there were none, and
    /// whether it ever had a router; `None` before the first count (taken as up).
    link: Option<Link>,
    details: HashMap<String, watch::Sender<Utf8Bytes>>,
    counters: Counters,
    last_error: Option<String>,
}

/// Every pad of one site, and the channels the browsers read.
#[derive(Debug)]
pub struct Hub {
    site: String,
    limits: Limits,
    inner: Mutex<Inner>,
    range: watch::Sender<Utf8Bytes>,
}

/// Decodes a payload as `T` (JSON or CDR), validated, its size bounded.
pub fn decode<T: Message>(bytes: &[u8], encoding: Encoding, max_bytes: usize) -> Result<T> {
    if bytes.len() > max_bytes {
        return Err(Error::TooLarge {
            type_name: T::TYPE_NAME,
            len: bytes.len(),
            max: max_bytes,
        });
    }
    Ok(encoding.decode_valid(bytes)?)
}

impl Hub {
    /// An empty hub for `site`.
    pub fn new(site: &str, limits: Limits) -> Result<Arc<Self>> {
        keys::validate_name("site", site)?;
        let hub = Arc::new(Self {
            site: site.to_string(),
            limits,
            inner: Mutex::new(Inner {
                pads: BTreeMap::new(),
                site_wind: WindTrack::default(),
                link: None,
                details: HashMap::new(),
                counters: Counters::default(),
                last_error: None,
            }),
            range: watch::channel(Utf8Bytes::from_static("")).0,
        });
        hub.publish(Instant::now());
        Ok(hub)
    }

    /// The site.
    pub fn site(&self) -> &str {
        &self.site
    }

    /// The limits in force.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        // Nothing panics while the lock is held; a poisoned lock still holds valid state.
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Decodes the payload of `key` into an event. The key must be a pad topic of this site; the
    /// message's own site and pad must match it.
    pub fn decode(&self, key: &str, bytes: &[u8], encoding: Encoding) -> Result<(String, Event)> {
        let bad_key = || Error::Key(key.to_string());
        let (site, pad, topic) = keys::parse_key(key).ok_or_else(bad_key)?;
        if site != self.site || keys::validate_name("pad", pad).is_err() {
            return Err(bad_key());
        }
        let check = |field: &'static str, got: &str, want: &str| {
            if got == want {
                Ok(())
            } else {
                Err(Error::Mismatch {
                    field,
                    got: got.to_string(),
                    key: key.to_string(),
                })
            }
        };
        let event = match topic {
            Topic::Advice => {
                let a: LaunchAdvice = decode(bytes, encoding, MAX_PAYLOAD_BYTES)?;
                check("site", &a.site, site)?;
                check("pad", &a.pad, pad)?;
                Event::Advice(a)
            }
            Topic::Status => {
                let s: NodeStatus = decode(bytes, encoding, MAX_PAYLOAD_BYTES)?;
                check("site", &s.site, site)?;
                check("pad", &s.pad, pad)?;
                Event::Status(s)
            }
            Topic::Preview => {
                let p: TrajectoryPreview = decode(bytes, encoding, MAX_PREVIEW_PAYLOAD_BYTES)?;
                check("site", &p.site, site)?;
                check("pad", &p.pad, pad)?;
                Event::Preview(p)
            }
            Topic::Wind => Event::Wind(decode(bytes, encoding, MAX_PAYLOAD_BYTES)?),
            Topic::Motor | Topic::Rocket => return Err(bad_key()),
        };
        Ok((pad.to_string(), event))
    }

    /// Decodes a sample of the site's wind key `tipoff/<site>/wind`.
    pub fn decode_site_wind(
        &self,
        key: &str,
        bytes: &[u8],
        encoding: Encoding,
    ) -> Result<WindSample> {
        match keys::parse_site_wind(key) {
            Some(site) if site == self.site => decode(bytes, encoding, MAX_PAYLOAD_BYTES),
            _ => Err(Error::Key(key.to_string())),
        }
    }

    /// Applies a sample of the site's wind received at `now` (every pad may show it), then
    /// pushes the new views.
    pub fn apply_site_wind(&self, wind: WindSample, now: Instant) {
        {
            let mut inner = self.lock();
            inner.counters.accepted += 1;
            inner.site_wind.on_wind(wind, now);
        }
        self.publish(now);
    }

    /// Counts a refused message, and logs it (the first of each kind at warn).
    pub fn refuse(&self, error: &Error) {
        let text = error.to_string();
        let mut inner = self.lock();
        inner.counters.refused += 1;
        if inner.last_error.as_deref() != Some(text.as_str()) {
            warn!(error = %text, "refused a message");
            inner.last_error = Some(text);
        }
    }

    /// Applies an event of `pad` received at `now`, then pushes the new views.
    pub fn apply(&self, pad: &str, event: Event, now: Instant) {
        {
            let mut inner = self.lock();
            if !inner.pads.contains_key(pad) {
                if inner.pads.len() >= MAX_PADS {
                    inner.counters.pads_dropped += 1;
                    return;
                }
                inner.pads.insert(pad.to_string(), PadState::new(pad));
            }
            inner.counters.accepted += 1;
            let state = inner.pads.get_mut(pad).expect("inserted above");
            match event {
                Event::Advice(a) => state.on_advice(a, now),
                Event::Status(s) => state.on_status(s, now),
                Event::Preview(p) => state.on_preview(p, now),
                Event::Wind(w) => state.on_wind(w, now),
            }
        }
        self.publish_pad(pad, now);
    }

    /// The range view at `now`, one entry per pad in name order.
    pub fn views(&self, now: Instant) -> Vec<PadView> {
        let inner = self.lock();
        let ctx = self.context(&inner, now);
        inner.pads.values().map(|p| p.view(now, &ctx)).collect()
    }

    fn context<'a>(&'a self, inner: &'a Inner, now: Instant) -> Context<'a> {
        Context {
            limits: &self.limits,
            site_wind: &inner.site_wind,
            link: Self::link_of(inner, now),
        }
    }

    fn link_of(inner: &Inner, now: Instant) -> LinkView {
        match inner.link {
            None => LINK_UP,
            Some(l) => LinkView::new(
                l.routers,
                l.peers,
                l.down_since
                    .map_or(0.0, |t| now.saturating_duration_since(t).as_secs_f64()),
                l.had_router,
            ),
        }
    }

    /// The dashboard's session counted `routers` and `peers` at `now`; pushes the views when the
    /// link came up or went down.
    pub fn set_link(&self, routers: usize, peers: usize, now: Instant) {
        let changed = {
            let mut inner = self.lock();
            let was_up = Self::link_of(&inner, now).up;
            let up = routers + peers > 0;
            let down_since = match inner.link {
                _ if up => None,
                Some(Link {
                    down_since: Some(t),
                    ..
                }) => Some(t),
                _ => Some(now),
            };
            let had_router = routers > 0 || inner.link.is_some_and(|l| l.had_router);
            inner.link = Some(Link {
                routers,
                peers,
                down_since,
                had_router,
            });
            if up != was_up {
                if up {
                    tracing::info!(routers, peers, "the dashboard's Zenoh link is up");
                } else {
                    warn!("the dashboard lost its Zenoh link: no router or peer");
                }
            }
            up != was_up
        };
        if changed {
            self.publish(now);
        }
    }

    /// The dashboard's Zenoh link at `now`.
    pub fn link(&self, now: Instant) -> LinkView {
        Self::link_of(&self.lock(), now)
    }

    /// The pad page of `pad` at `now`, `None` for a pad never heard from.
    pub fn detail(&self, pad: &str, now: Instant) -> Option<PadDetail> {
        let inner = self.lock();
        let ctx = self.context(&inner, now);
        inner.pads.get(pad).map(|p| p.detail(now, &ctx))
    }

    /// What was accepted and refused.
    pub fn counters(&self) -> Counters {
        self.lock().counters
    }

    /// The range view's JSON at `now`.
    pub fn range_json(&self, now: Instant) -> String {
        self.range_json_of(&self.lock(), now)
    }

    fn range_json_of(&self, inner: &Inner, now: Instant) -> String {
        let ctx = self.context(inner, now);
        let msg = RangeMessage {
            r#type: "pads",
            site: &self.site,
            link: ctx.link,
            pads: inner.pads.values().map(|p| p.view(now, &ctx)).collect(),
        };
        serde_json::to_string(&msg).expect("views serialize (no maps with non-string keys)")
    }

    fn pad_json(&self, link: LinkView, detail: PadDetail) -> String {
        let msg = PadMessage {
            r#type: "pad",
            site: &self.site,
            link,
            detail,
        };
        serde_json::to_string(&msg).expect("details serialize")
    }

    /// Pushes the range view, and every watched pad page, as of `now` (the periodic tick: ages
    /// grow and losses show even when nothing arrives).
    pub fn publish(&self, now: Instant) {
        let mut inner = self.lock();
        inner.site_wind.prune(now);
        self.send_range(&inner, now);
        inner.details.retain(|_, tx| tx.receiver_count() > 0);
        for pad in inner.details.keys() {
            self.send_detail(&inner, pad, now);
        }
    }

    /// Pushes the range view and `pad`'s page (if watched) as of `now`.
    fn publish_pad(&self, pad: &str, now: Instant) {
        let inner = self.lock();
        self.send_range(&inner, now);
        self.send_detail(&inner, pad, now);
    }

    // The views are built and sent under the lock: callbacks on several Zenoh threads and the
    // tick publish at once, and a view built before another's but sent after it would replace
    // the newer one in the latest-value channel.
    fn send_range(&self, inner: &Inner, now: Instant) {
        self.range
            .send_replace(Utf8Bytes::from(self.range_json_of(inner, now)));
    }

    fn send_detail(&self, inner: &Inner, pad: &str, now: Instant) {
        let Some(tx) = inner.details.get(pad).filter(|tx| tx.receiver_count() > 0) else {
            return;
        };
        if let Some(p) = inner.pads.get(pad) {
            let ctx = self.context(inner, now);
            let detail = p.detail(now, &ctx);
            tx.send_replace(Utf8Bytes::from(self.pad_json(ctx.link, detail)));
        }
    }

    /// A receiver of the range view's pushes (it holds the latest at once).
    pub fn subscribe_range(&self) -> watch::Receiver<Utf8Bytes> {
        self.range.subscribe()
    }

    /// A receiver of `pad`'s page pushes, or `None` when `pad` is not a valid name or too many
    /// pads are watched.
    pub fn subscribe_pad(&self, pad: &str, now: Instant) -> Option<watch::Receiver<Utf8Bytes>> {
        keys::validate_name("pad", pad).ok()?;
        let mut inner = self.lock();
        if !inner.details.contains_key(pad) && inner.details.len() >= MAX_PADS {
            inner.details.retain(|_, tx| tx.receiver_count() > 0);
            if inner.details.len() >= MAX_PADS {
                return None;
            }
        }
        let rx = inner
            .details
            .entry(pad.to_string())
            .or_insert_with(|| watch::channel(Utf8Bytes::from_static("")).0)
            .subscribe();
        self.send_detail(&inner, pad, now);
        Some(rx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::Limits;

    fn hub() -> Arc<Hub> {
        Hub::new(
            "field",
            Limits {
                staleness_s: 10.0,
                lost_after_s: 1.5,
                site_limit_mps: None,
            },
        )
        .expect("hub")
    }

    fn advice_json(site: &str, pad: &str) -> Vec<u8> {
        let a = LaunchAdvice {
            site: site.into(),
            pad: pad.into(),
            go: true,
            gust_mps: 3.0,
            critical_wind_mps: 6.0,
            ..LaunchAdvice::default()
        };
        serde_json::to_vec(&a).expect("json")
    }

    #[test]
    fn decode_refuses_wrong_site_pad_key_and_size() {
        let h = hub();
        let ok = h.decode(
            "tipoff/field/pad1/advice",
            &advice_json("field", "pad1"),
            Encoding::Json,
        );
        assert!(matches!(ok, Ok((ref p, Event::Advice(_))) if p == "pad1"));
        let e = h
            .decode(
                "tipoff/field/pad2/advice",
                &advice_json("field", "pad1"),
                Encoding::Json,
            )
            .expect_err("pad mismatch");
        assert!(e.to_string().contains("pad"), "{e}");
        assert!(
            h.decode(
                "tipoff/other/pad1/advice",
                &advice_json("other", "pad1"),
                Encoding::Json
            )
            .is_err()
        );
        assert!(
            h.decode("tipoff/field/pad1/motor", b"{}", Encoding::Json)
                .is_err()
        );
        let big = vec![b' '; MAX_PAYLOAD_BYTES + 1];
        let e = h
            .decode("tipoff/field/pad1/wind", &big, Encoding::Json)
            .expect_err("too large");
        assert!(e.to_string().contains("65537"), "{e}");
    }

    #[test]
    fn pads_bounded() {
        let h = hub();
        let now = Instant::now();
        for i in 0..(MAX_PADS + 10) {
            h.apply(
                &format!("p{i}"),
                Event::Wind(WindSample::new(1.0, 0.0)),
                now,
            );
        }
        assert_eq!(h.views(now).len(), MAX_PADS);
        assert_eq!(h.counters().pads_dropped, 10);
    }

    #[test]
    fn range_channel_holds_latest_only() {
        let h = hub();
        let mut rx = h.subscribe_range();
        let now = Instant::now();
        for i in 0..100 {
            h.apply(
                "pad1",
                Event::Wind(WindSample::new(f64::from(i) * 0.1, 0.0)),
                now,
            );
        }
        assert!(rx.has_changed().expect("open"));
        let latest = rx.borrow_and_update().to_string();
        assert!(latest.contains("\"speed_mps\":9.9"), "{latest}");
        assert!(!rx.has_changed().expect("open"), "one value, not a queue");
    }
}
