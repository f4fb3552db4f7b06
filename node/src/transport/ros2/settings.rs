//! The `transport` key and the `[ros2]` section of the node config, and `--ros-args`.
//!
//! ```toml
//! transport = "both"              # "zenoh" (default), "ros2" or "both"
//! [ros2]
//! node_name = "tipoff_pad1"       # left out: tipoff_<pad>
//! namespace = "/"                 # the node's namespace
//! domain_id = 0                   # left out: ROS_DOMAIN_ID, else 0
//! interfaces = ["127.0.0.1"]      # IPv4 addresses DDS may use (default: loopback only)
//! rmw_zenoh = false               # also publish with rmw_zenoh's key layout on the Zenoh session
//! remap = { "/tipoff/pad1/wind" = "/pad1/wind" }   # topic renames, as -r from:=to
//! [ros2.anemometer]               # optional plain anemometer driver
//! topic = "/anemometer/wind"
//! type = "geometry_msgs/msg/Vector3Stamped"        # or "std_msgs/msg/Float64"
//! direction_from_deg = 270.0      # Float64 only: the fixed wind direction (FROM, deg from north)
//! ```
//!
//! Precedence: defaults < file < `--ros-args` (`-r __ns:=/pad2 -r __node:=tipoff_pad2`,
//! `-r from:=to`). The domain id is the file's `domain_id` when given, else `ROS_DOMAIN_ID`.

use std::collections::BTreeMap;
use std::net::Ipv4Addr;

use serde::Deserialize;

use crate::error::{Error, Result};

/// Highest ROS 2 domain id (the DDS port mapping of RTPS leaves room for 0..=232).
pub const MAX_DOMAIN_ID: u16 = 232;
/// Default DDS interfaces: loopback only, so nothing leaves the machine unless asked.
pub const DEFAULT_INTERFACES: [Ipv4Addr; 1] = [Ipv4Addr::LOCALHOST];
/// Default node namespace.
pub const DEFAULT_NAMESPACE: &str = "/";
/// Prefix of the default node name, `tipoff_<pad>`.
pub const DEFAULT_NODE_NAME_PREFIX: &str = "tipoff_";
/// `source` of the wind samples made from an anemometer topic.
pub const DEFAULT_ANEMOMETER_SOURCE: &str = "ros2-anemometer";

/// Which transports a node serves; one advisor serves them all.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TransportKind {
    /// Zenoh only (the default).
    #[default]
    Zenoh,
    /// ROS 2 (DDS) only; Zenoh is then an in-process bus on loopback.
    Ros2,
    /// Zenoh and ROS 2 at once.
    Both,
}

impl TransportKind {
    /// `true` for `ros2` and `both`.
    pub fn has_ros2(self) -> bool {
        matches!(self, TransportKind::Ros2 | TransportKind::Both)
    }
    /// `true` for `zenoh` and `both`.
    pub fn has_zenoh(self) -> bool {
        matches!(self, TransportKind::Zenoh | TransportKind::Both)
    }
}

/// The standard message types an anemometer driver may publish.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnemometerType {
    /// Wind velocity vector, ENU (x east, y north), where the air moves **to** (m/s).
    #[serde(rename = "geometry_msgs/msg/Vector3Stamped")]
    Vector3Stamped,
    /// Wind speed (m/s); the direction is the configured `direction_from_deg`.
    #[serde(rename = "std_msgs/msg/Float64")]
    Float64,
}

/// The `[ros2.anemometer]` section.
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AnemometerSettings {
    /// ROS 2 topic of the driver, e.g. `/anemometer/wind`.
    pub topic: String,
    /// Its message type.
    #[serde(rename = "type")]
    pub msg_type: AnemometerType,
    /// For `std_msgs/msg/Float64`: where the wind blows FROM, degrees clockwise from north.
    #[serde(default)]
    pub direction_from_deg: Option<f64>,
    /// `source` of the wind samples made from it.
    #[serde(default = "default_anemometer_source")]
    pub source: String,
}

fn default_anemometer_source() -> String {
    DEFAULT_ANEMOMETER_SOURCE.into()
}

fn default_namespace() -> String {
    DEFAULT_NAMESPACE.into()
}

fn default_interfaces() -> Vec<Ipv4Addr> {
    DEFAULT_INTERFACES.to_vec()
}

/// The `[ros2]` section (raw and validated alike: [`Ros2Settings::validate`] checks it).
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ros2Settings {
    /// Node base name; none: `tipoff_<pad>`.
    #[serde(default)]
    pub node_name: Option<String>,
    /// Node namespace, `/` or `/a/b`.
    #[serde(default = "default_namespace")]
    pub namespace: String,
    /// DDS domain; none: `ROS_DOMAIN_ID`, else 0.
    #[serde(default)]
    pub domain_id: Option<u16>,
    /// IPv4 addresses of the interfaces DDS may advertise and multicast on.
    #[serde(default = "default_interfaces")]
    pub interfaces: Vec<Ipv4Addr>,
    /// Also publish (and subscribe) with rmw_zenoh's key layout on the node's Zenoh session.
    #[serde(default)]
    pub rmw_zenoh: bool,
    /// Topic renames, absolute name → absolute name.
    #[serde(default)]
    pub remap: BTreeMap<String, String>,
    /// An anemometer driver's topic.
    #[serde(default)]
    pub anemometer: Option<AnemometerSettings>,
}

impl Default for Ros2Settings {
    fn default() -> Self {
        Self {
            node_name: None,
            namespace: default_namespace(),
            domain_id: None,
            interfaces: default_interfaces(),
            rmw_zenoh: false,
            remap: BTreeMap::new(),
            anemometer: None,
        }
    }
}

/// `true` for a ROS 2 name token: `[A-Za-z_][A-Za-z0-9_]*`, no `__`.
fn is_token(s: &str) -> bool {
    s.chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !s.contains("__")
}

/// `true` for an absolute ROS 2 name `/a/b` (or `/` when `root_ok`).
fn is_absolute_name(s: &str, root_ok: bool) -> bool {
    match s.strip_prefix('/') {
        Some("") => root_ok,
        Some(rest) => rest.split('/').all(is_token),
        None => false,
    }
}

impl Ros2Settings {
    /// The node's base name for `pad`.
    pub fn node_name(&self, pad: &str) -> String {
        self.node_name
            .clone()
            .unwrap_or_else(|| format!("{DEFAULT_NODE_NAME_PREFIX}{pad}"))
    }

    /// The domain id: the file's, else `ROS_DOMAIN_ID`, else 0.
    pub fn domain_id(&self) -> Result<u16> {
        if let Some(d) = self.domain_id {
            return Ok(d);
        }
        match std::env::var("ROS_DOMAIN_ID") {
            Ok(v) if !v.trim().is_empty() => match v.trim().parse::<u16>() {
                Ok(d) if d <= MAX_DOMAIN_ID => Ok(d),
                _ => Err(Error::Ros2(format!(
                    "ROS_DOMAIN_ID must be an integer 0..={MAX_DOMAIN_ID}, got {v:?}"
                ))),
            },
            _ => Ok(0),
        }
    }

    /// The topic `name` after the remaps.
    pub fn remapped<'a>(&'a self, name: &'a str) -> &'a str {
        self.remap.get(name).map_or(name, String::as_str)
    }

    /// Checks every key, pushing one message per bad key (prefixed `ros2.`).
    pub fn validate(&self, errors: &mut Vec<String>) {
        if let Some(n) = &self.node_name
            && !is_token(n)
        {
            errors.push(format!(
                "ros2.node_name must be a ROS 2 name token ([A-Za-z_][A-Za-z0-9_]*), got {n:?}"
            ));
        }
        if !is_absolute_name(&self.namespace, true) {
            errors.push(format!(
                "ros2.namespace must be \"/\" or an absolute name such as \"/pad2\", got {:?}",
                self.namespace
            ));
        }
        if let Some(d) = self.domain_id
            && d > MAX_DOMAIN_ID
        {
            errors.push(format!(
                "ros2.domain_id must be <= {MAX_DOMAIN_ID}, got {d}"
            ));
        }
        if self.interfaces.is_empty() {
            errors.push("ros2.interfaces must list at least one IPv4 address".into());
        }
        for (from, to) in &self.remap {
            for (which, name) in [("from", from), ("to", to)] {
                if !is_absolute_name(name, false) {
                    errors.push(format!(
                        "ros2.remap {which} must be an absolute topic name such as \
                         \"/tipoff/pad1/wind\", got {name:?}"
                    ));
                }
            }
        }
        if let Some(a) = &self.anemometer {
            if !is_absolute_name(&a.topic, false) {
                errors.push(format!(
                    "ros2.anemometer.topic must be an absolute topic name, got {:?}",
                    a.topic
                ));
            }
            match (a.msg_type, a.direction_from_deg) {
                (AnemometerType::Float64, None) => errors.push(
                    "ros2.anemometer.direction_from_deg is required for std_msgs/msg/Float64"
                        .into(),
                ),
                (AnemometerType::Float64, Some(d))
                    if !(d.is_finite() && (0.0..=360.0).contains(&d)) =>
                {
                    errors.push(format!(
                        "ros2.anemometer.direction_from_deg must be within 0..=360 deg, got {d}"
                    ));
                }
                (AnemometerType::Vector3Stamped, Some(_)) => errors.push(
                    "ros2.anemometer.direction_from_deg is only for std_msgs/msg/Float64 \
                     (a Vector3Stamped carries its direction)"
                        .into(),
                ),
                _ => {}
            }
        }
    }

    /// Applies ROS 2 command-line arguments, the tokens after `--ros-args` (up to `--`):
    /// `-r`/`--remap` `__ns:=/ns`, `__node:=name` (or `__name:=`), `from:=to`, each optionally
    /// prefixed `node_name:` to apply to this node only. `-p`/`--param`, `--params-file`,
    /// `--log-level`, `-e`/`--enclave` and the `--enable-*`/`--disable-*` logging flags are
    /// accepted and ignored (the node has no ROS parameters; logging follows `RUST_LOG`).
    pub fn apply_ros_args(&mut self, args: &[String], pad: &str) -> Result<()> {
        let err = |m: String| Error::Ros2(format!("--ros-args: {m}"));
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            match arg.as_str() {
                "--" => break,
                "--ros-args" => {}
                "-r" | "--remap" => {
                    let rule = it
                        .next()
                        .ok_or_else(|| err(format!("{arg} needs a from:=to rule")))?;
                    let (lhs, to) = rule.split_once(":=").ok_or_else(|| {
                        err(format!("remap rule must read from:=to, got {rule:?}"))
                    })?;
                    // `node:from:=to` applies only to the node of that name.
                    let from = match lhs.rsplit_once(':') {
                        Some((node, from)) if node == self.node_name(pad) => from,
                        Some(_) => continue,
                        None => lhs,
                    };
                    match from {
                        "__ns" => self.namespace = to.to_string(),
                        "__node" | "__name" => self.node_name = Some(to.to_string()),
                        _ => {
                            self.remap.insert(from.to_string(), to.to_string());
                        }
                    }
                }
                "-p" | "--param" | "--params-file" | "--log-level" | "-e" | "--enclave" => {
                    let value = it
                        .next()
                        .ok_or_else(|| err(format!("{arg} needs a value")))?;
                    tracing::warn!(arg = %arg, value = %value, "ROS 2 argument ignored");
                }
                flag if flag.starts_with("--enable-") || flag.starts_with("--disable-") => {
                    tracing::debug!(flag, "ROS 2 logging flag ignored");
                }
                other => return Err(err(format!("unsupported argument {other:?}"))),
            }
        }
        let mut errors = Vec::new();
        self.validate(&mut errors);
        if errors.is_empty() {
            Ok(())
        } else {
            Err(err(errors.join("; ")))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn ros_args_namespace_node_and_topic_remaps() {
        let mut s = Ros2Settings::default();
        s.apply_ros_args(
            &args(
                "--ros-args -r __ns:=/pad2 -r __node:=tipoff_pad2 \
                 --remap /tipoff/pad1/wind:=/pad2/wind -p a:=1 --params-file x.yaml",
            ),
            "pad1",
        )
        .expect("valid");
        assert_eq!(s.namespace, "/pad2");
        assert_eq!(s.node_name("pad1"), "tipoff_pad2");
        assert_eq!(s.remapped("/tipoff/pad1/wind"), "/pad2/wind");
        assert_eq!(s.remapped("/tipoff/pad1/motor"), "/tipoff/pad1/motor");
    }

    #[test]
    fn ros_args_node_prefixed_rules_apply_to_this_node_only() {
        let mut s = Ros2Settings::default();
        s.apply_ros_args(
            &args("-r other:__ns:=/x -r tipoff_pad1:__ns:=/mine"),
            "pad1",
        )
        .expect("valid");
        assert_eq!(s.namespace, "/mine");
    }

    #[test]
    fn ros_args_bad_rules_named_errors() {
        for (a, needle) in [
            ("-r", "needs a from:=to"),
            ("-r __ns/pad2", "must read from:=to"),
            ("-r __ns:=pad2", "ros2.namespace"),
            ("-r __node:=tip-off", "ros2.node_name"),
            ("--frobnicate", "unsupported argument"),
        ] {
            let e = Ros2Settings::default()
                .apply_ros_args(&args(a), "pad1")
                .expect_err(a)
                .to_string();
            assert!(e.contains(needle), "{a}: {e}");
        }
    }

    #[test]
    fn validate_reports_every_bad_key() {
        let s = Ros2Settings {
            node_name: Some("9x".into()),
            namespace: "pad".into(),
            domain_id: Some(300),
            interfaces: vec![],
            remap: [("wind".to_string(), "/w".to_string())].into(),
            anemometer: Some(AnemometerSettings {
                topic: "/a".into(),
                msg_type: AnemometerType::Float64,
                direction_from_deg: None,
                source: "x".into(),
            }),
            ..Ros2Settings::default()
        };
        let mut errors = Vec::new();
        s.validate(&mut errors);
        let all = errors.join("\n");
        for part in [
            "ros2.node_name",
            "ros2.namespace",
            "ros2.domain_id must be <= 232, got 300",
            "ros2.interfaces",
            "ros2.remap from",
            "ros2.anemometer.direction_from_deg is required",
        ] {
            assert!(all.contains(part), "{part} missing in {all}");
        }
    }

    #[test]
    fn anemometer_section_parses() {
        let s: Ros2Settings = toml::from_str(
            "[anemometer]\ntopic = \"/anemometer/wind\"\ntype = \"geometry_msgs/msg/Vector3Stamped\"\n",
        )
        .expect("parses");
        let a = s.anemometer.expect("anemometer");
        assert_eq!(a.msg_type, AnemometerType::Vector3Stamped);
        assert_eq!(a.source, DEFAULT_ANEMOMETER_SOURCE);
        assert!(
            toml::from_str::<Ros2Settings>(
                "[anemometer]\ntopic = \"/a\"\ntype = \"std_msgs/msg/String\"\n"
            )
            .is_err()
        );
    }
}
