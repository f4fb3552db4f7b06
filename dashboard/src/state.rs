//! What the dashboard knows of each pad, and what it shows. Pure: time arrives as an argument
//! (a monotonic [`Instant`] of receipt, never the senders' clocks), results are returned values.
//!
//! The one rule that matters: [`PadState::view`] says `go` only when the node's latest advice
//! says GO, that advice is younger than the node's staleness limit, the node was heard from
//! within the loss limit, and the advice's own gust is below its critical wind and the site
//! limit. Everything else is **NO DATA** (nothing trustworthy to show) or **NO-GO**.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use serde::Serialize;
use tipoff_msgs::{LaunchAdvice, NodeStatus, TrajectoryPreview, WindSample};

/// Span of the wind history the pad page charts (s).
pub const HISTORY_SPAN_S: u64 = 600;
/// Width of one bin of the wind history (s).
pub const HISTORY_BIN_S: f64 = 1.0;
/// Most trajectory points a pad page is sent (the preview is thinned to this).
pub const MAX_PREVIEW_POINTS: usize = 400;

/// The limits the dashboard judges freshness by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The node's staleness limit (s): advice older than this is never shown as GO.
    pub staleness_s: f64,
    /// A pad not heard from (advice or status) for this long is lost (s). Must exceed the
    /// node's heartbeat.
    pub lost_after_s: f64,
    /// The site wind limit (m/s), when known: drawn on the gauge, and a gust at or above it is
    /// never shown as GO.
    pub site_limit_mps: Option<f64>,
}

/// The recovery field drawn on the pad page, in metres east and north of the pad: a circle or
/// a polygon. It is the pad's own `[field]`, as its node's status carries it; the dashboard only
/// draws it (whether the landing is inside is the node's verdict, `landing_inside_field`).
#[derive(Serialize, Clone, Debug, Default, PartialEq)]
pub struct FieldOutline {
    /// A circle of this radius about the pad (m).
    pub radius_m: Option<f64>,
    /// A polygon, `[east_m, north_m]` points in order around the pad; empty for a circle.
    pub polygon_m: Vec<[f64; 2]>,
}

impl FieldOutline {
    /// The pad's field as its node's status gives it (validated: a radius, or 3 to 256 points),
    /// `None` when the node has none.
    pub fn of_status(s: &NodeStatus) -> Option<FieldOutline> {
        match s.field_radius_m {
            Some(r) => Some(FieldOutline {
                radius_m: Some(r),
                polygon_m: Vec::new(),
            }),
            None if !s.field_polygon_east_m.is_empty() => Some(FieldOutline {
                radius_m: None,
                polygon_m: s
                    .field_polygon_east_m
                    .iter()
                    .zip(&s.field_polygon_north_m)
                    .map(|(e, n)| [*e, *n])
                    .collect(),
            }),
            None => None,
        }
    }
}

/// Where the advice's flight to the ground comes down, as the pad page draws it: the point
/// and the inside/outside verdict both from the same advice (the node's), the time and speed
/// from the preview of that advice when it is the one held.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct LandingView {
    /// `seq` of the advice.
    pub advice_seq: u64,
    /// Landing point east of the pad (m).
    pub east_m: f64,
    /// Landing point north of the pad (m).
    pub north_m: f64,
    /// Distance from the pad (m).
    pub distance_m: f64,
    /// Bearing from the pad, deg clockwise from north.
    pub bearing_deg: f64,
    /// The advice's verdict: inside the field. `None` when the pad has no field (as its node's
    /// status says; before the first status, none either).
    pub inside_field: Option<bool>,
    /// Ground hit after ignition (s), from the preview of the same seq.
    pub landing_time_s: Option<f64>,
    /// Speed at the ground hit (m/s), from the preview of the same seq.
    pub landing_speed_mps: Option<f64>,
    /// The landing ellipse the advice's field check used, when it had one.
    pub ellipse: Option<EllipseView>,
}

/// A landing ellipse in metres east and north of the pad.
#[derive(Serialize, Clone, Copy, Debug, PartialEq)]
pub struct EllipseView {
    /// Centre east of the pad (m).
    pub east_m: f64,
    /// Centre north of the pad (m).
    pub north_m: f64,
    /// Semi-major axis (m).
    pub semi_major_m: f64,
    /// Semi-minor axis (m).
    pub semi_minor_m: f64,
    /// Bearing of the major axis, deg clockwise from north.
    pub major_bearing_deg: f64,
}

/// One bin of the wind history.
#[derive(Clone, Copy, Debug, PartialEq)]
struct WindBin {
    /// Start of the bin.
    start: Instant,
    sum_speed_mps: f64,
    count: u32,
    max_gust_mps: f64,
    from_deg: f64,
}

/// The wind heard on one key (a pad's own, or the site's): the newest sample with its receipt
/// time and the last [`HISTORY_SPAN_S`] in 1 s bins. Bounded: at most
/// `HISTORY_SPAN_S / HISTORY_BIN_S + 1` bins.
#[derive(Clone, Debug, Default)]
pub struct WindTrack {
    latest: Option<(WindSample, Instant)>,
    history: VecDeque<WindBin>,
}

/// Which key a wind sample came on: the pad's own `tipoff/<site>/<pad>/wind` or the site's
/// `tipoff/<site>/wind` (the names of the advice's `wind_origin`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WindKey {
    /// The pad's own key.
    Pad,
    /// The site's key (the field's anemometer, for every pad).
    Site,
}

impl WindTrack {
    /// A validated wind sample arrived at `now`: kept as the newest and binned into the history.
    pub fn on_wind(&mut self, wind: WindSample, now: Instant) {
        let gust = wind.peak_mps();
        match self.history.back_mut() {
            Some(b) if secs(now.saturating_duration_since(b.start)) < HISTORY_BIN_S => {
                b.sum_speed_mps += wind.speed_mps;
                b.count += 1;
                b.max_gust_mps = b.max_gust_mps.max(gust);
                b.from_deg = wind.direction_from_deg;
            }
            _ => self.history.push_back(WindBin {
                start: now,
                sum_speed_mps: wind.speed_mps,
                count: 1,
                max_gust_mps: gust,
                from_deg: wind.direction_from_deg,
            }),
        }
        self.prune(now);
        self.latest = Some((wind, now));
    }

    /// Drops history bins older than [`HISTORY_SPAN_S`].
    pub fn prune(&mut self, now: Instant) {
        let span = Duration::from_secs(HISTORY_SPAN_S);
        while let Some(b) = self.history.front() {
            if now.saturating_duration_since(b.start) > span {
                self.history.pop_front();
            } else {
                break;
            }
        }
    }

    /// Bins in the history (bounded by `HISTORY_SPAN_S / HISTORY_BIN_S + 1`).
    pub fn history_len(&self) -> usize {
        self.history.len()
    }

    /// Whether a sample arrived within `within_s` of `now`.
    fn fresh(&self, now: Instant, within_s: f64) -> bool {
        self.latest
            .as_ref()
            .is_some_and(|(_, t)| secs(now.saturating_duration_since(*t)) <= within_s)
    }

    fn view(&self, now: Instant, key: WindKey) -> Option<WindView> {
        self.latest.as_ref().map(|(w, t)| WindView {
            speed_mps: w.speed_mps,
            from_deg: w.direction_from_deg,
            gust_mps: w.gust_mps,
            source: w.source.clone(),
            key,
            received_age_s: secs(now.saturating_duration_since(*t)),
        })
    }

    fn points(&self, now: Instant) -> Vec<WindPoint> {
        self.history
            .iter()
            .filter(|b| b.count > 0)
            .map(|b| WindPoint {
                ago_s: secs(now.saturating_duration_since(b.start)),
                speed_mps: b.sum_speed_mps / f64::from(b.count),
                gust_mps: b.max_gust_mps,
                from_deg: b.from_deg,
            })
            .collect()
    }
}

/// The dashboard's own Zenoh connection: the routers and peers its session has. With none, no
/// node can reach it, so a silent pad says nothing about its node.
#[derive(Serialize, Clone, Copy, Debug, PartialEq)]
pub struct LinkView {
    /// At least one router or peer.
    pub up: bool,
    /// Routers the session is connected to.
    pub routers: usize,
    /// Peers the session is connected to.
    pub peers: usize,
    /// Seconds since the last router or peer went away, while there is none.
    pub down_for_s: Option<f64>,
    /// Whether the session has had a router since it started (the field's layout: then a
    /// link down is the router lost).
    pub had_router: bool,
}

impl LinkView {
    /// A link with `routers` and `peers` (down for `down_for_s` when both are 0).
    pub fn new(routers: usize, peers: usize, down_for_s: f64, had_router: bool) -> Self {
        let up = routers + peers > 0;
        Self {
            up,
            routers,
            peers,
            down_for_s: (!up).then_some(down_for_s),
            had_router: had_router || routers > 0,
        }
    }

    /// The reason a tile gives while the link is down.
    pub fn reason(&self) -> String {
        let s = self.down_for_s.unwrap_or(0.0);
        if self.had_router {
            format!(
                "dashboard lost its router (Zenoh connection) {s:.1} s ago: it hears no node; the pad's node may be fine"
            )
        } else {
            format!(
                "dashboard has no Zenoh peer left ({s:.1} s): it hears no node (the dashboard's connection, or every node it connects to, is down)"
            )
        }
    }
}

/// A link with one router: what a test or a hub that never counted assumes.
pub const LINK_UP: LinkView = LinkView {
    up: true,
    routers: 1,
    peers: 0,
    down_for_s: None,
    had_router: true,
};

/// What the pad is judged and drawn with besides its own messages: the limits, the site's wind
/// (the field's anemometer on `tipoff/<site>/wind`), and the dashboard's own Zenoh link.
#[derive(Clone, Copy, Debug)]
pub struct Context<'a> {
    /// The limits in force.
    pub limits: &'a Limits,
    /// The wind on the site's key.
    pub site_wind: &'a WindTrack,
    /// The dashboard's Zenoh connection.
    pub link: LinkView,
}

/// What the dashboard holds of one pad: the latest of each topic with its receipt time, and the
/// wind on the pad's own key. Bounded: one message per topic, one [`WindTrack`].
#[derive(Clone, Debug)]
pub struct PadState {
    /// Pad name (a validated key chunk).
    pub pad: String,
    advice: Option<(LaunchAdvice, Instant)>,
    status: Option<(NodeStatus, Instant)>,
    preview: Option<(TrajectoryPreview, Instant)>,
    wind: WindTrack,
}

/// The newest wind sample as shown.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct WindView {
    /// Mean speed (m/s).
    pub speed_mps: f64,
    /// Where it blows from, deg clockwise from north.
    pub from_deg: f64,
    /// Gust (m/s), when reported.
    pub gust_mps: Option<f64>,
    /// Who measured it (text from the network: shown as text).
    pub source: String,
    /// The key it came on: `pad` (the pad's own) or `site` (the site's anemometer).
    pub key: WindKey,
    /// Seconds since the dashboard received it.
    pub received_age_s: f64,
}

/// What the range view shows of a pad; `/api/pads` is a list of these.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PadView {
    /// Pad name.
    pub pad: String,
    /// Site name, from the advice (empty before the first).
    pub site: String,
    /// `"go"`, `"no-go"` or `"no-data"`: what the tile shows.
    pub state: &'static str,
    /// GO as shown: the node's GO, fresh, heard from, and consistent (see the module docs).
    pub go: bool,
    /// True when there is nothing trustworthy to show: no advice, advice older than the
    /// staleness limit, or the node not heard from within the loss limit.
    pub stale: bool,
    /// True when the node has not been heard from within the loss limit.
    pub lost: bool,
    /// Whether the dashboard's own Zenoh session has a router or peer; false: NO DATA because
    /// the dashboard is cut off, not because the node is silent.
    pub zenoh_link_up: bool,
    /// Advised tilt from vertical (deg).
    pub tilt_deg: Option<f64>,
    /// Azimuth the launcher leans toward, deg clockwise from north.
    pub tilt_azimuth_deg: Option<f64>,
    /// Critical wind (m/s).
    pub critical_wind_mps: Option<f64>,
    /// The advice's mean wind (m/s).
    pub wind_speed_mps: Option<f64>,
    /// The advice's mean wind direction, FROM, deg clockwise from north.
    pub wind_from_deg: Option<f64>,
    /// The advice's gust (m/s).
    pub gust_mps: Option<f64>,
    /// Rocket name (text).
    pub rocket: String,
    /// Motor (text).
    pub motor: String,
    /// Motor manufacturer (text).
    pub motor_manufacturer: String,
    /// The motor's ejection delay as the advice names it (`5` of `C6-5`, `P` plugged; empty:
    /// none named; text).
    pub motor_delay: String,
    /// Age of the advice now (s): its age when sent plus the time since it arrived.
    pub age_s: Option<f64>,
    /// Seconds since the node was last heard from (advice or status).
    pub received_age_s: Option<f64>,
    /// Why not GO: the node's reasons, then the dashboard's own.
    pub reasons: Vec<String>,
    /// The advice's sequence number.
    pub seq: Option<u64>,
    /// What the node said (before the dashboard's checks).
    pub advice_go: Option<bool>,
    /// Launcher length (m).
    pub launcher_m: Option<f64>,
    /// Apogee with the advised tilt (m).
    pub ymax_tilted_m: Option<f64>,
    /// Static margin (calibers).
    pub static_margin_cal: Option<f64>,
    /// Age of the newest wind sample when the advice was computed (s).
    pub wind_age_s: Option<f64>,
    /// Age of the motor selection when the advice was computed (s), −1 for the default.
    pub motor_age_s: Option<f64>,
    /// Samples in the advice's wind window.
    pub wind_samples: Option<u32>,
    /// The source of the advice's newest wind sample, as the node escaped it (text).
    pub wind_source: String,
    /// Where it came from: `pad` or `site` (empty before the node says).
    pub wind_origin: String,
    /// The node's state (`ok`, `stale`, …), from its status.
    pub node_state: Option<&'static str>,
    /// The node's last error (text).
    pub last_error: String,
    /// The verdict on the last flight card the node judged: `accepted`, `refused`, empty for
    /// none yet (its status).
    pub card_verdict: String,
    /// Why the last card was refused, kept by the node until a card is accepted (text).
    pub card_error: String,
    /// What the card in force was accepted despite (text).
    pub card_warning: String,
    /// The newest wind sample of the key the node's advice used (its `wind_origin`: the pad's
    /// own or the site's); before the node says, the pad's own while fresh, else the site's.
    pub wind: Option<WindView>,
    /// The site wind limit (m/s): the one the node's verdict applies (its status), else the
    /// dashboard's own (`--site-limit-mps`, `--config`); none when neither is known.
    pub site_limit_mps: Option<f64>,
    /// The staleness limit in force (s).
    pub staleness_s: f64,
    /// The loss limit in force (s).
    pub lost_after_s: f64,
}

/// One point of the wind chart.
#[derive(Serialize, Clone, Copy, Debug, PartialEq)]
pub struct WindPoint {
    /// Seconds before now (≥ 0).
    pub ago_s: f64,
    /// Mean of the bin (m/s).
    pub speed_mps: f64,
    /// Largest gust (or speed) of the bin (m/s).
    pub gust_mps: f64,
    /// Direction of the bin's last sample, FROM (deg).
    pub from_deg: f64,
}

/// One point of the preview trajectory, in the launch plane (+x downwind).
#[derive(Serialize, Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryPoint {
    /// Time since ignition (s).
    pub t_s: f64,
    /// Downrange (m), + downwind.
    pub x_m: f64,
    /// Altitude (m).
    pub y_m: f64,
}

/// The preview as the pad page draws it.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PreviewView {
    /// `seq` of the advice it previews.
    pub advice_seq: u64,
    /// Tilt used (deg).
    pub tilt_deg: f64,
    /// Azimuth of the lean (deg).
    pub tilt_azimuth_deg: f64,
    /// Apogee (m).
    pub apogee_m: f64,
    /// Downrange at apogee (m).
    pub downrange_m: f64,
    /// Time to apogee (s).
    pub time_to_apogee_s: f64,
    /// Launcher exit speed (m/s).
    pub v_tip_mps: f64,
    /// How the simulation ended (text).
    pub outcome: String,
    /// Seconds since the dashboard received it.
    pub received_age_s: f64,
    /// The trajectory, thinned to at most [`MAX_PREVIEW_POINTS`].
    pub points: Vec<TrajectoryPoint>,
}

/// The node's status as the pad page lists it.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct StatusView {
    /// State.
    pub state: &'static str,
    /// Last error (text).
    pub last_error: String,
    /// Uptime (s).
    pub uptime_s: f64,
    /// Wind samples received.
    pub wind_received: u64,
    /// Bad inputs.
    pub bad_inputs: u64,
    /// Advice published.
    pub advice_published: u64,
    /// The node's RSS (bytes).
    pub rss_bytes: u64,
    /// Each wind source the node hears (names as the node escaped them: text).
    pub wind_sources: Vec<tipoff_msgs::WindSourceStatus>,
    /// Seconds since the dashboard received it.
    pub received_age_s: f64,
}

/// Everything the pad page shows.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PadDetail {
    /// What the range view shows.
    #[serde(flatten)]
    pub view: PadView,
    /// The last [`HISTORY_SPAN_S`] of the wind shown (the key of `wind`), oldest first.
    pub history: Vec<WindPoint>,
    /// The latest preview.
    pub preview: Option<PreviewView>,
    /// The latest status.
    pub status: Option<StatusView>,
    /// Where the latest preview's flight lands, when it flew to the ground.
    pub landing: Option<LandingView>,
    /// The pad's own field drawn around it, from its node's status; `None`: the pad has none.
    pub field: Option<FieldOutline>,
}

/// `v < limit`, false when either is NaN.
fn below(v: f64, limit: f64) -> bool {
    v.partial_cmp(&limit) == Some(std::cmp::Ordering::Less)
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

impl PadState {
    /// A pad nothing has been heard from.
    pub fn new(pad: impl Into<String>) -> Self {
        Self {
            pad: pad.into(),
            advice: None,
            status: None,
            preview: None,
            wind: WindTrack::default(),
        }
    }

    /// A validated advice arrived at `now`.
    pub fn on_advice(&mut self, advice: LaunchAdvice, now: Instant) {
        self.advice = Some((advice, now));
    }

    /// A validated status arrived at `now`.
    pub fn on_status(&mut self, status: NodeStatus, now: Instant) {
        self.status = Some((status, now));
    }

    /// A validated preview arrived at `now`.
    pub fn on_preview(&mut self, preview: TrajectoryPreview, now: Instant) {
        self.preview = Some((preview, now));
    }

    /// A validated wind sample on the pad's own key arrived at `now`.
    pub fn on_wind(&mut self, wind: WindSample, now: Instant) {
        self.wind.on_wind(wind, now);
    }

    /// The wind on the pad's own key.
    pub fn own_wind(&self) -> &WindTrack {
        &self.wind
    }

    /// The wind the pad page shows: the key the node's latest advice says it used
    /// (`wind_origin`); before the node says, the pad's own while fresh (within the staleness
    /// limit, the node's own rule), else the site's when heard.
    fn shown_wind<'a>(&'a self, now: Instant, ctx: &Context<'a>) -> (&'a WindTrack, WindKey) {
        let origin = self.advice.as_ref().map(|(a, _)| a.wind_origin.as_str());
        match origin {
            Some("site") => (ctx.site_wind, WindKey::Site),
            Some("pad") => (&self.wind, WindKey::Pad),
            _ if self.wind.fresh(now, ctx.limits.staleness_s) || ctx.site_wind.latest.is_none() => {
                (&self.wind, WindKey::Pad)
            }
            _ => (ctx.site_wind, WindKey::Site),
        }
    }

    /// When the node was last heard from (advice or status).
    fn last_heard(&self) -> Option<Instant> {
        let a = self.advice.as_ref().map(|(_, t)| *t);
        let s = self.status.as_ref().map(|(_, t)| *t);
        a.max(s)
    }

    /// What the range view shows at `now` in `ctx`.
    pub fn view(&self, now: Instant, ctx: &Context<'_>) -> PadView {
        let limits = ctx.limits;
        let received_age_s = self
            .last_heard()
            .map(|t| secs(now.saturating_duration_since(t)));
        let lost = received_age_s.is_none_or(|a| a > limits.lost_after_s);
        let advice = self.advice.as_ref();
        let age_s = advice.map(|(a, t)| a.age_s.max(0.0) + secs(now.saturating_duration_since(*t)));
        let mut reasons: Vec<String> = Vec::new();
        // Cut off from Zenoh, nothing fresh can arrive: NO DATA at once, and the reason is the
        // dashboard's link, not the node.
        let mut stale = lost || !ctx.link.up;
        if !ctx.link.up {
            reasons.push(ctx.link.reason());
        }
        match (advice, received_age_s) {
            (None, _) => {
                stale = true;
                reasons.push("no advice received yet".into());
            }
            (Some((a, _)), heard) => {
                reasons.extend(a.reasons.iter().cloned());
                if lost && ctx.link.up {
                    reasons.push(format!(
                        "node not heard from for {:.1} s (limit {:.1} s)",
                        heard.unwrap_or(f64::INFINITY),
                        limits.lost_after_s
                    ));
                }
                if let Some(age) = age_s
                    && age > limits.staleness_s
                {
                    stale = true;
                    reasons.push(format!(
                        "advice is {age:.1} s old (staleness limit {:.1} s)",
                        limits.staleness_s
                    ));
                }
            }
        }
        // The dashboard's own check on a GO, no arithmetic shared with the node: the advice's
        // gust must be below its critical wind and the site limit (the lower of the node's and
        // the dashboard's own, when both are known).
        let node_limit = self
            .status
            .as_ref()
            .and_then(|(s, _)| s.site_wind_limit_mps);
        let check_limit = match (node_limit, limits.site_limit_mps) {
            (Some(n), Some(d)) => Some(n.min(d)),
            (n, d) => n.or(d),
        };
        let mut consistent = true;
        if let Some((a, _)) = advice
            && a.go
        {
            if !below(a.gust_mps, a.critical_wind_mps) {
                consistent = false;
                reasons.push(format!(
                    "advice says GO but its gust {:.1} m/s is not below its critical wind {:.1} m/s",
                    a.gust_mps, a.critical_wind_mps
                ));
            }
            if let Some(limit) = check_limit
                && !below(a.gust_mps, limit)
            {
                consistent = false;
                reasons.push(format!(
                    "advice says GO but its gust {:.1} m/s is not below the site limit {limit:.1} m/s",
                    a.gust_mps
                ));
            }
        }
        let go = !stale && consistent && advice.is_some_and(|(a, _)| a.go);
        let state = if stale {
            "no-data"
        } else if go {
            "go"
        } else {
            "no-go"
        };
        let a = advice.map(|(a, _)| a);
        let status = self.status.as_ref().map(|(s, _)| s);
        PadView {
            pad: self.pad.clone(),
            site: a.map(|a| a.site.clone()).unwrap_or_default(),
            state,
            go,
            stale,
            lost,
            zenoh_link_up: ctx.link.up,
            tilt_deg: a.map(|a| a.tilt_deg),
            tilt_azimuth_deg: a.map(|a| a.tilt_azimuth_deg),
            critical_wind_mps: a.map(|a| a.critical_wind_mps),
            wind_speed_mps: a.map(|a| a.wind_speed_mps),
            wind_from_deg: a.map(|a| a.wind_from_deg),
            gust_mps: a.map(|a| a.gust_mps),
            rocket: a.map(|a| a.rocket.clone()).unwrap_or_default(),
            motor: a.map(|a| a.motor.clone()).unwrap_or_default(),
            motor_manufacturer: a.map(|a| a.motor_manufacturer.clone()).unwrap_or_default(),
            motor_delay: a.map(|a| a.motor_delay.clone()).unwrap_or_default(),
            age_s,
            received_age_s,
            reasons,
            seq: a.map(|a| a.seq),
            advice_go: a.map(|a| a.go),
            launcher_m: a.map(|a| a.launcher_m),
            ymax_tilted_m: a.map(|a| a.ymax_tilted_m),
            static_margin_cal: a.map(|a| a.static_margin_cal),
            wind_age_s: a.map(|a| a.wind_age_s),
            motor_age_s: a.map(|a| a.motor_age_s),
            wind_samples: a.map(|a| a.wind_samples),
            wind_source: a.map(|a| a.wind_source.clone()).unwrap_or_default(),
            wind_origin: a.map(|a| a.wind_origin.clone()).unwrap_or_default(),
            node_state: status.map(|s| s.state.as_str()),
            last_error: status.map(|s| s.last_error.clone()).unwrap_or_default(),
            card_verdict: status.map(|s| s.card_verdict.clone()).unwrap_or_default(),
            card_error: status.map(|s| s.card_error.clone()).unwrap_or_default(),
            card_warning: status.map(|s| s.card_warning.clone()).unwrap_or_default(),
            wind: {
                let (track, key) = self.shown_wind(now, ctx);
                track.view(now, key)
            },
            site_limit_mps: node_limit.or(limits.site_limit_mps),
            staleness_s: limits.staleness_s,
            lost_after_s: limits.lost_after_s,
        }
    }

    /// Everything the pad page shows at `now`, with the pad's own field (its status's) drawn.
    pub fn detail(&self, now: Instant, ctx: &Context<'_>) -> PadDetail {
        let field = self
            .status
            .as_ref()
            .and_then(|(s, _)| FieldOutline::of_status(s));
        let history = self.shown_wind(now, ctx).0.points(now);
        let preview = self.preview.as_ref().map(|(p, t)| {
            let step = p.samples.len().div_ceil(MAX_PREVIEW_POINTS).max(1);
            let mut points: Vec<TrajectoryPoint> = p
                .samples
                .iter()
                .step_by(step)
                .map(|s| TrajectoryPoint {
                    t_s: s.t_s,
                    x_m: s.x_m,
                    y_m: s.y_m,
                })
                .collect();
            if let Some(last) = p.samples.last()
                && (p.samples.len() - 1) % step != 0
            {
                points.push(TrajectoryPoint {
                    t_s: last.t_s,
                    x_m: last.x_m,
                    y_m: last.y_m,
                });
            }
            PreviewView {
                advice_seq: p.advice_seq,
                tilt_deg: p.tilt_deg,
                tilt_azimuth_deg: p.tilt_azimuth_deg,
                apogee_m: p.summary.apogee_m,
                downrange_m: p.summary.downrange_m,
                time_to_apogee_s: p.summary.time_to_apogee_s,
                v_tip_mps: p.summary.v_tip_mps,
                outcome: p.summary.outcome.clone(),
                received_age_s: secs(now.saturating_duration_since(*t)),
                points,
            }
        });
        let status = self.status.as_ref().map(|(s, t)| StatusView {
            state: s.state.as_str(),
            last_error: s.last_error.clone(),
            uptime_s: s.uptime_s,
            wind_received: s.wind_received,
            bad_inputs: s.bad_inputs,
            advice_published: s.advice_published,
            rss_bytes: s.rss_bytes,
            wind_sources: s.wind_sources.clone(),
            received_age_s: secs(now.saturating_duration_since(*t)),
        });
        // The advice's landing fields are 0 when it predicted none; a landing at the pad itself
        // is told apart by a landed preview of the same seq.
        let landed_preview = self
            .preview
            .as_ref()
            .map(|(p, _)| p)
            .filter(|p| p.summary.outcome == "landed");
        let landing = self.advice.as_ref().map(|(a, _)| a).and_then(|a| {
            let preview = landed_preview.filter(|p| p.advice_seq == a.seq);
            (a.landing_distance_m > 0.0 || preview.is_some()).then(|| LandingView {
                advice_seq: a.seq,
                east_m: a.landing_east_m,
                north_m: a.landing_north_m,
                distance_m: a.landing_distance_m,
                bearing_deg: a.landing_bearing_deg,
                inside_field: field.as_ref().map(|_| a.landing_inside_field),
                landing_time_s: preview.map(|p| p.summary.landing_time_s),
                landing_speed_mps: preview.map(|p| p.summary.landing_speed_mps),
                ellipse: (a.landing_ellipse_semi_major_m > 0.0).then_some(EllipseView {
                    east_m: a.landing_ellipse_east_m,
                    north_m: a.landing_ellipse_north_m,
                    semi_major_m: a.landing_ellipse_semi_major_m,
                    semi_minor_m: a.landing_ellipse_semi_minor_m,
                    major_bearing_deg: a.landing_ellipse_bearing_deg,
                }),
            })
        });
        PadDetail {
            view: self.view(now, ctx),
            history,
            preview,
            status,
            landing,
            field,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: Limits = Limits {
        staleness_s: 10.0,
        lost_after_s: 1.5,
        site_limit_mps: Some(8.94),
    };
    static NO_SITE_WIND: WindTrack = WindTrack {
        latest: None,
        history: VecDeque::new(),
    };
    static CTX: Context<'static> = Context {
        limits: &LIMITS,
        site_wind: &NO_SITE_WIND,
        link: LINK_UP,
    };

    fn advice(go: bool, gust: f64, critical: f64) -> LaunchAdvice {
        LaunchAdvice {
            site: "field".into(),
            pad: "pad1".into(),
            seq: 3,
            gust_mps: gust,
            critical_wind_mps: critical,
            tilt_deg: 4.5,
            tilt_azimuth_deg: 90.0,
            go,
            reasons: if go { vec![] } else { vec!["gust".into()] },
            rocket: "<img src=x onerror=alert(1)>".into(),
            ..LaunchAdvice::default()
        }
    }

    #[test]
    fn view_fresh_go_is_go() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        p.on_advice(advice(true, 5.0, 7.0), t0);
        let v = p.view(t0 + Duration::from_millis(500), &CTX);
        assert_eq!((v.state, v.go, v.stale, v.lost), ("go", true, false, false));
        assert_eq!(v.tilt_deg, Some(4.5));
        assert_eq!(
            v.rocket, "<img src=x onerror=alert(1)>",
            "names kept as text"
        );
        assert!(v.reasons.is_empty(), "{:?}", v.reasons);
    }

    #[test]
    fn view_nothing_heard_no_data() {
        let v = PadState::new("pad1").view(Instant::now(), &CTX);
        assert_eq!(
            (v.state, v.go, v.stale, v.lost),
            ("no-data", false, true, true)
        );
        assert_eq!(v.reasons, ["no advice received yet"]);
    }

    #[test]
    fn view_node_silent_past_loss_limit_no_data() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        p.on_advice(advice(true, 5.0, 7.0), t0);
        let v = p.view(t0 + Duration::from_millis(1400), &CTX);
        assert_eq!(v.state, "go", "within the loss limit");
        let v = p.view(t0 + Duration::from_millis(1600), &CTX);
        assert_eq!((v.state, v.go, v.lost), ("no-data", false, true));
        assert!(
            v.reasons[0].starts_with("node not heard from"),
            "{:?}",
            v.reasons
        );
    }

    #[test]
    fn view_status_keeps_node_heard_but_old_advice_no_data() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        let mut a = advice(true, 5.0, 7.0);
        a.age_s = 9.0;
        p.on_advice(a, t0);
        p.on_status(NodeStatus::default(), t0 + Duration::from_millis(1200));
        let v = p.view(t0 + Duration::from_millis(1300), &CTX);
        assert_eq!((v.state, v.lost), ("no-data", false), "9 s + 1.3 s > 10 s");
        assert!(
            v.reasons[0].starts_with("advice is 10.3 s old"),
            "{:?}",
            v.reasons
        );
    }

    #[test]
    fn view_go_with_gust_at_critical_is_no_go() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        p.on_advice(advice(true, 7.0, 7.0), t0);
        let v = p.view(t0, &CTX);
        assert_eq!((v.state, v.go, v.advice_go), ("no-go", false, Some(true)));
        p.on_advice(advice(true, 9.0, 12.0), t0);
        let v = p.view(t0, &CTX);
        assert_eq!(
            v.state, "no-go",
            "gust above the site limit: {:?}",
            v.reasons
        );
        p.on_advice(advice(true, f64::NAN, 12.0), t0);
        assert_eq!(p.view(t0, &CTX).state, "no-go", "NaN is not below");
    }

    #[test]
    fn view_no_go_advice_shows_node_reasons() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        p.on_advice(advice(false, 9.0, 7.0), t0);
        let v = p.view(t0, &CTX);
        assert_eq!((v.state, v.go), ("no-go", false));
        assert_eq!(v.reasons, ["gust"]);
    }

    #[test]
    fn history_bins_bounded_to_ten_minutes() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        for i in 0..(20 * 60 * 10) {
            let mut w = WindSample::new(3.0, 270.0);
            w.gust_mps = Some(3.0 + f64::from(i % 10));
            p.on_wind(w, t0 + Duration::from_millis(100 * u64::from(i as u32)));
        }
        assert!(
            p.own_wind().history_len() <= 601,
            "{}",
            p.own_wind().history_len()
        );
        let d = p.detail(t0 + Duration::from_secs(1200), &CTX);
        assert!(d.history.iter().all(|b| b.ago_s <= 600.0 + 1e-9));
        assert!(d.history.iter().all(|b| (b.gust_mps - 12.0).abs() < 1e-9));
        assert!(d.history.iter().all(|b| (b.speed_mps - 3.0).abs() < 1e-9));
    }

    #[test]
    fn preview_thinned_keeps_last_point() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        let samples = (0..1001)
            .map(|i| tipoff_msgs::TrajectorySample {
                t_s: f64::from(i) * 0.01,
                y_m: f64::from(i),
                ..Default::default()
            })
            .collect();
        p.on_preview(
            TrajectoryPreview {
                samples,
                ..Default::default()
            },
            t0,
        );
        let d = p.detail(t0, &CTX);
        let pts = d.preview.expect("preview").points;
        assert!(pts.len() <= MAX_PREVIEW_POINTS + 1, "{}", pts.len());
        assert_eq!(pts.last().expect("points").y_m, 1000.0);
    }

    fn landed_preview(seq: u64, east: f64, north: f64) -> TrajectoryPreview {
        let mut p = TrajectoryPreview {
            advice_seq: seq,
            ..Default::default()
        };
        p.summary.outcome = "landed".into();
        p.summary.landing_east_m = east;
        p.summary.landing_north_m = north;
        p.summary.landing_distance_m = east.hypot(north);
        p.summary.landing_bearing_deg = 90.0;
        p.summary.landing_time_s = 98.0;
        p
    }

    #[test]
    fn landing_is_the_advices_with_its_own_verdict() {
        let t0 = Instant::now();
        let field = FieldOutline {
            radius_m: Some(300.0),
            polygon_m: Vec::new(),
        };
        let mut p = PadState::new("pad1");
        // The pad's field is its node's: a 300 m circle in its status.
        let with_field = NodeStatus {
            field_radius_m: Some(300.0),
            ..NodeStatus::default()
        };
        p.on_status(with_field.clone(), t0);
        let mut a = advice(true, 3.0, 8.0);
        a.seq = 7;
        a.landing_east_m = 488.0;
        a.landing_north_m = -1.5;
        a.landing_distance_m = 488.0_f64.hypot(1.5);
        a.landing_inside_field = false;
        p.on_advice(a.clone(), t0);
        // No preview yet: the advice's point and verdict, no time or speed.
        let l = p.detail(t0, &CTX).landing.expect("a landing");
        assert_eq!((l.east_m, l.north_m, l.advice_seq), (488.0, -1.5, 7));
        assert_eq!(l.inside_field, Some(false));
        assert_eq!(l.landing_time_s, None);
        assert_eq!(l.ellipse, None, "no ellipse in the advice: none drawn");
        a.landing_ellipse_east_m = 480.0;
        a.landing_ellipse_north_m = 2.0;
        a.landing_ellipse_semi_major_m = 60.0;
        a.landing_ellipse_semi_minor_m = 20.0;
        a.landing_ellipse_bearing_deg = 95.0;
        p.on_advice(a.clone(), t0);
        let e = p.detail(t0, &CTX).landing.expect("l").ellipse;
        let e = e.expect("the advice's ellipse");
        assert_eq!(
            (e.east_m, e.semi_major_m, e.major_bearing_deg),
            (480.0, 60.0, 95.0)
        );
        // The preview of the same seq adds its time and speed; its own point is not used.
        p.on_preview(landed_preview(7, 10.0, 0.0), t0);
        let d = p.detail(t0, &CTX);
        let l = d.landing.expect("landing");
        assert_eq!((l.east_m, l.landing_time_s), (488.0, Some(98.0)));
        assert_eq!(d.field.as_ref(), Some(&field));
        // A preview of another seq adds nothing.
        p.on_preview(landed_preview(6, 10.0, 0.0), t0);
        let l = p.detail(t0, &CTX).landing.expect("landing");
        assert_eq!(l.landing_time_s, None);
        // The node says it has no field: none drawn, no inside/outside shown either.
        p.on_status(NodeStatus::default(), t0);
        let d = p.detail(t0, &CTX);
        assert_eq!(d.field, None);
        assert_eq!(d.landing.expect("l").inside_field, None);
        // A polygon field, as the status carries it.
        p.on_status(
            NodeStatus {
                field_polygon_east_m: vec![-100.0, 100.0, 0.0],
                field_polygon_north_m: vec![-50.0, -50.0, 200.0],
                ..NodeStatus::default()
            },
            t0,
        );
        let d = p.detail(t0, &CTX);
        assert_eq!(
            d.field.expect("a polygon").polygon_m,
            [[-100.0, -50.0], [100.0, -50.0], [0.0, 200.0]]
        );
        assert_eq!(d.landing.expect("l").inside_field, Some(false));
        p.on_status(with_field, t0);
        // An advice that predicted no landing (all zero) and no landed preview: nothing drawn.
        a.landing_east_m = 0.0;
        a.landing_north_m = 0.0;
        a.landing_distance_m = 0.0;
        p.on_advice(a.clone(), t0);
        assert!(p.detail(t0, &CTX).landing.is_none());
        // ... but a landed preview of that seq says it came down at the pad.
        p.on_preview(landed_preview(7, 0.0, 0.0), t0);
        assert!(p.detail(t0, &CTX).landing.is_some());
    }

    #[test]
    fn link_down_is_no_data_blaming_the_dashboard_not_the_node() {
        let t0 = Instant::now();
        let mut p = PadState::new("pad1");
        p.on_advice(advice(true, 5.0, 7.0), t0);
        let down = Context {
            link: LinkView::new(0, 0, 0.3, true),
            ..CTX
        };
        // Heard 0.5 s ago, within the loss limit: still NO DATA, the dashboard is cut off.
        let v = p.view(t0 + Duration::from_millis(500), &down);
        assert_eq!((v.state, v.go, v.zenoh_link_up), ("no-data", false, false));
        assert!(v.reasons[0].contains("lost its router"), "{:?}", v.reasons);
        // Past the loss limit: the link is the reason, not the node.
        let v = p.view(t0 + Duration::from_secs(3), &down);
        assert!(
            v.reasons.iter().all(|r| !r.contains("node not heard from")),
            "{:?}",
            v.reasons
        );
        // Link up, node silent: the node is blamed.
        let v = p.view(t0 + Duration::from_secs(3), &CTX);
        assert!(v.zenoh_link_up);
        assert!(
            v.reasons.iter().any(|r| r.contains("node not heard from")),
            "{:?}",
            v.reasons
        );
        let peers = LinkView::new(0, 2, 1.0, false);
        assert!(peers.up && peers.down_for_s.is_none() && !peers.had_router);
        let gone = LinkView::new(0, 0, 1.0, false);
        assert!(
            gone.reason().contains("no Zenoh peer left"),
            "{}",
            gone.reason()
        );
    }

    #[test]
    fn site_limit_is_the_nodes_and_a_go_past_either_limit_is_no_go() {
        let t0 = Instant::now();
        let no_limit = Limits {
            site_limit_mps: None,
            ..LIMITS
        };
        let ctx = Context {
            limits: &no_limit,
            ..CTX
        };
        let mut p = PadState::new("pad1");
        p.on_advice(advice(true, 5.0, 9.0), t0);
        assert_eq!(p.view(t0, &ctx).site_limit_mps, None, "nobody told");
        p.on_status(
            NodeStatus {
                site_wind_limit_mps: Some(4.5),
                ..NodeStatus::default()
            },
            t0,
        );
        let v = p.view(t0, &ctx);
        assert_eq!(v.site_limit_mps, Some(4.5), "the node's limit");
        assert_eq!(
            v.state, "no-go",
            "gust 5 past the node's 4.5: {:?}",
            v.reasons
        );
        // The dashboard's own, lower, limit is checked too; the node's is shown.
        p.on_status(
            NodeStatus {
                site_wind_limit_mps: Some(12.0),
                ..NodeStatus::default()
            },
            t0,
        );
        let low = Limits {
            site_limit_mps: Some(4.0),
            ..LIMITS
        };
        let v = p.view(
            t0,
            &Context {
                limits: &low,
                ..CTX
            },
        );
        assert_eq!((v.site_limit_mps, v.state), (Some(12.0), "no-go"));
        assert_eq!(p.view(t0, &CTX).state, "go", "5 < 8.94 and < 12");
    }
}
