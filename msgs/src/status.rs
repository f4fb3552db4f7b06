//! `NodeStatus`: the health of a node, with the wind sources it hears ([`WindSourceStatus`]).

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::error::{Error, Result, check_len};
use crate::{Time, keys};

/// What a node is doing. Carried as a string (`"ok"`, …) in JSON and CDR alike.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[serde(try_from = "String", into = "&'static str")]
pub enum NodeState {
    /// No advice yet (waiting for wind, or for a motor).
    #[default]
    Waiting,
    /// Advice fresh.
    Ok,
    /// Wind data stale: the advice is NO-GO.
    Stale,
    /// The last input was bad; the last good advice is kept.
    Error,
}

impl NodeState {
    /// All states.
    pub const ALL: [NodeState; 4] = [
        NodeState::Waiting,
        NodeState::Ok,
        NodeState::Stale,
        NodeState::Error,
    ];

    /// `"waiting"`, `"ok"`, `"stale"` or `"error"`.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeState::Waiting => "waiting",
            NodeState::Ok => "ok",
            NodeState::Stale => "stale",
            NodeState::Error => "error",
        }
    }
}

impl From<NodeState> for &'static str {
    fn from(s: NodeState) -> Self {
        s.as_str()
    }
}

impl TryFrom<String> for NodeState {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        NodeState::ALL
            .into_iter()
            .find(|st| st.as_str() == s)
            .ok_or_else(|| format!("state must be one of waiting, ok, stale, error, got {s:?}"))
    }
}

impl fmt::Display for NodeState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Health of a node. Field order as in `NodeStatus.msg`.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NodeStatus {
    /// When sent.
    pub stamp: Time,
    /// Site name.
    pub site: String,
    /// Pad name.
    pub pad: String,
    /// State.
    pub state: NodeState,
    /// Last error, naming the topic and the field; empty when none.
    pub last_error: String,
    /// When the last error happened (zero when none).
    pub last_error_stamp: Time,
    /// Seconds since the node started.
    pub uptime_s: f64,
    /// Age of the last advice (s), −1 when none.
    pub advice_age_s: f64,
    /// Age of the newest wind sample (s), −1 when none.
    pub wind_age_s: f64,
    /// Motor in use.
    pub motor: String,
    /// Wind samples received (good and bad).
    pub wind_received: u64,
    /// Motor selections received (good and bad).
    pub motor_received: u64,
    /// Undecodable or invalid samples and unknown motors.
    pub bad_inputs: u64,
    /// Inputs the estimator refused.
    pub estimate_errors: u64,
    /// Advice messages published.
    pub advice_published: u64,
    /// Previews published.
    pub preview_published: u64,
    /// Heap bytes the node holds (allocated, not yet freed), counted by the `tipoff` binary's
    /// allocator; 0 when not counted (the node run as a library).
    pub heap_live_bytes: u64,
    /// The process's resident set size (bytes); 0 where the platform does not tell.
    pub rss_bytes: u64,
    /// Each wind source heard, at most [`MAX_WIND_SOURCES`] (empty in messages from before it).
    #[serde(default)]
    pub wind_sources: Vec<WindSourceStatus>,
    /// The pad's recovery field (`[field]`) as a circle of this radius about the pad (m); none
    /// when the field is a polygon or there is none.
    #[serde(default, with = "crate::optional")]
    pub field_radius_m: Option<f64>,
    /// The pad's field as a polygon: its points east of the pad (m), in order around it, 3 to
    /// [`MAX_FIELD_POINTS`]; empty when a circle or none. No radius and no points: the pad has
    /// no field, and its advice's `landing_inside_field` says nothing.
    #[serde(default)]
    pub field_polygon_east_m: Vec<f64>,
    /// The same points north of the pad (m), as many as `field_polygon_east_m`.
    #[serde(default)]
    pub field_polygon_north_m: Vec<f64>,
    /// The site wind limit the node's verdict applies (m/s): a gust at or above it is NO-GO.
    /// None when not told (a sender from before it).
    #[serde(default, with = "crate::optional")]
    pub site_wind_limit_mps: Option<f64>,
    /// The rocket in force: the config's, or the last accepted flight card's (empty in messages
    /// from before it).
    #[serde(default)]
    pub rocket: String,
    /// `card_id` of the last flight card judged, as its sender set it (empty: none yet, or a
    /// card without one, or one that could not be decoded).
    #[serde(default)]
    pub card_id: String,
    /// That card's verdict: `accepted` or `refused` ([`CARD_VERDICTS`]); empty: no card yet.
    #[serde(default)]
    pub card_verdict: String,
    /// Why the last card was refused (naming the field and value); kept until a card is
    /// accepted, so a screen shows the refusal until then. Empty otherwise.
    #[serde(default)]
    pub card_error: String,
    /// What the card in force was accepted despite (a delay its motor's data does not list);
    /// empty: nothing.
    #[serde(default)]
    pub card_warning: String,
}

/// Most points of a field polygon a status carries (`float64[<=256]`), as the node's `[field]`.
pub const MAX_FIELD_POINTS: usize = 256;

/// The verdicts on a flight card a [`NodeStatus`] gives (`card_verdict`).
pub const CARD_VERDICTS: [&str; 2] = ["accepted", "refused"];

/// Most wind sources a status lists (`WindSourceStatus[<=16]`); a node hearing more drops the
/// one silent longest.
pub const MAX_WIND_SOURCES: usize = 16;
/// Longest `source` a status or an advice shows (characters, after escaping).
pub const MAX_SHOWN_SOURCE_CHARS: usize = 64;

/// Where a wind sample came from: `"pad"` or `"site"` (the `origin` of [`WindSourceStatus`] and
/// the `wind_origin` of an advice).
pub const WIND_ORIGINS: [&str; 2] = ["pad", "site"];

/// One wind source as a [`NodeStatus`] lists it. Field order as in `WindSourceStatus.msg`.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindSourceStatus {
    /// The samples' `source`, escaped, at most [`MAX_SHOWN_SOURCE_CHARS`] characters.
    pub source: String,
    /// `"pad"` (the pad's own key) or `"site"` (the site's key).
    pub origin: String,
    /// Whether the advice's newest wind sample is from this source.
    pub in_use: bool,
    /// Samples received (used or not).
    pub samples: u64,
    /// Samples per second over the recent window.
    pub rate_hz: f64,
    /// Age of the last sample (s); −1 when none yet.
    pub last_sample_age_s: f64,
    /// Bad or missing checksums (counted by the node's own driver of the sensor).
    pub bad_checksum: u64,
    /// Unusable data: samples failing validation, and what the node's own driver found unusable.
    pub invalid: u64,
    /// Not wind: other sentences and packets, duplicates, banners (the node's own driver).
    pub ignored: u64,
}

impl WindSourceStatus {
    /// Checks the origin, the length of the name and the numbers.
    pub fn validate(&self) -> Result<()> {
        check_len("source", &self.source, 4 * MAX_SHOWN_SOURCE_CHARS)?;
        check_origin("origin", &self.origin, false)?;
        if !self.rate_hz.is_finite() || self.rate_hz < 0.0 {
            return Err(Error::invalid(
                "rate_hz",
                "must be finite and >= 0",
                self.rate_hz,
            ));
        }
        if !self.last_sample_age_s.is_finite() {
            return Err(Error::invalid(
                "last_sample_age_s",
                "must be finite",
                self.last_sample_age_s,
            ));
        }
        Ok(())
    }
}

/// Checks that `origin` is `pad` or `site` (or empty, where `empty_ok`).
pub(crate) fn check_origin(field: &'static str, origin: &str, empty_ok: bool) -> Result<()> {
    if WIND_ORIGINS.contains(&origin) || (empty_ok && origin.is_empty()) {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            "must be \"pad\" or \"site\"",
            format!("{origin:?}"),
        ))
    }
}

impl NodeStatus {
    /// Checks names and numbers.
    pub fn validate(&self) -> Result<()> {
        self.stamp.validate("stamp")?;
        self.last_error_stamp.validate("last_error_stamp")?;
        keys::validate_name("site", &self.site)?;
        keys::validate_name("pad", &self.pad)?;
        for (field, v) in [
            ("uptime_s", self.uptime_s),
            ("advice_age_s", self.advice_age_s),
            ("wind_age_s", self.wind_age_s),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(field, "must be finite", v));
            }
        }
        check_len(
            "card_id",
            &self.card_id,
            crate::flight_card::MAX_CARD_ID_LEN,
        )?;
        if !(self.card_verdict.is_empty() || CARD_VERDICTS.contains(&self.card_verdict.as_str())) {
            return Err(Error::invalid(
                "card_verdict",
                "must be \"accepted\", \"refused\" or empty",
                format!("{:?}", self.card_verdict),
            ));
        }
        if self.wind_sources.len() > MAX_WIND_SOURCES {
            return Err(Error::invalid(
                "wind_sources",
                format!("must hold at most {MAX_WIND_SOURCES} sources"),
                self.wind_sources.len(),
            ));
        }
        for (i, w) in self.wind_sources.iter().enumerate() {
            w.validate().map_err(|e| {
                Error::invalid(
                    "wind_sources",
                    format!("source {i}: {e}"),
                    format!("{:?}", w.source),
                )
            })?;
        }
        if let Some(l) = self.site_wind_limit_mps
            && !(l.is_finite() && l > 0.0)
        {
            return Err(Error::invalid(
                "site_wind_limit_mps",
                "must be finite and > 0",
                l,
            ));
        }
        self.validate_field()
    }

    /// The field: a finite radius > 0, or 3 to [`MAX_FIELD_POINTS`] finite points with as many
    /// east as north, or nothing; not both a radius and points.
    fn validate_field(&self) -> Result<()> {
        let (east, north) = (&self.field_polygon_east_m, &self.field_polygon_north_m);
        if let Some(r) = self.field_radius_m
            && !(r.is_finite() && r > 0.0)
        {
            return Err(Error::invalid(
                "field_radius_m",
                "must be finite and > 0",
                r,
            ));
        }
        if east.len() != north.len() {
            return Err(Error::invalid(
                "field_polygon_north_m",
                format!(
                    "must have as many points as field_polygon_east_m ({})",
                    east.len()
                ),
                north.len(),
            ));
        }
        if !east.is_empty() {
            if self.field_radius_m.is_some() {
                return Err(Error::invalid(
                    "field_polygon_east_m",
                    "must be empty when field_radius_m is given",
                    east.len(),
                ));
            }
            if !(3..=MAX_FIELD_POINTS).contains(&east.len()) {
                return Err(Error::invalid(
                    "field_polygon_east_m",
                    format!("must have 3 to {MAX_FIELD_POINTS} points"),
                    east.len(),
                ));
            }
        }
        for (field, v) in [
            ("field_polygon_east_m", east),
            ("field_polygon_north_m", north),
        ] {
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(Error::invalid(field, "must be finite", *x));
            }
        }
        Ok(())
    }
}
