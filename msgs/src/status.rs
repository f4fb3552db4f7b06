//! `NodeStatus`: the health of a node.

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::error::{Error, Result};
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
        Ok(())
    }
}
