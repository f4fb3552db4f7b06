//! The node's configuration: `config/node.toml`, every key documented there.
//!
//! Raw TOML ([`RawConfig`], `deny_unknown_fields`, a `DEFAULT_*` constant beside each default) →
//! validated [`NodeConfig`] in one step that reports every bad key at once. Precedence: defaults <
//! file < command-line flags (applied by the CLI on the validated config through
//! [`ZenohSettings::apply`] and the `site`/`pad` fields).

use serde::Deserialize;
use std::path::{Path, PathBuf};

use tipoff_estimator::advice::Limits;
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::field::Field;
use tipoff_estimator::landing::TiltPolicy;
use tipoff_estimator::sim::WindProfile;
use tipoff_estimator::sim::dispersion::DispersionConfig;
use tipoff_msgs::{Encoding, keys};
use tipoff_units::SpeedUnit;

use crate::advisor::GustMode;
use crate::error::{Error, Result};
pub use crate::transport::ros2::settings::{Ros2Settings, TransportKind};

/// Default site name (first key chunk after `tipoff`).
pub const DEFAULT_SITE: &str = "field";
/// Default pad name.
pub const DEFAULT_PAD: &str = "pad1";
/// Most pads one node serves (`pads`): each is a set of subscriptions, publishers and tasks.
pub const MAX_PADS: usize = 64;
/// Default launcher (rail or rod) length (m).
pub const DEFAULT_LAUNCHER_M: f64 = 1.0;
/// Default wind window span (s): tilt uses the mean, gust the max, over this span.
pub const DEFAULT_WIND_SPAN_S: f64 = 10.0;
/// Default age (s) of the newest wind sample after which the advice is NO-GO "wind data stale".
pub const DEFAULT_STALENESS_S: f64 = 10.0;
/// Default heartbeat period (s): advice and status are republished this often.
pub const DEFAULT_HEARTBEAT_S: f64 = 1.0;
/// Default for the 3DOF preview.
pub const DEFAULT_PREVIEW_ENABLED: bool = true;
/// Default highest preview rate (Hz).
pub const DEFAULT_PREVIEW_MAX_RATE_HZ: f64 = 1.0;
/// Default zenoh mode.
pub const DEFAULT_ZENOH_MODE: ZenohMode = ZenohMode::Peer;
/// Default endpoint the node listens on.
pub const DEFAULT_NODE_LISTEN: &str = "tcp/127.0.0.1:7447";
/// Default endpoint the node listens on with mutual TLS (`tls_ca`, `tls_cert`, `tls_key` set).
pub const DEFAULT_NODE_LISTEN_TLS: &str = "tls/127.0.0.1:7447";

/// Zenoh session mode.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ZenohMode {
    /// Peer: talks to peers and routers it connects to or that connect to it.
    Peer,
    /// Client: talks through one router.
    Client,
    /// Router: routes for clients and peers.
    Router,
}

impl ZenohMode {
    /// `"peer"`, `"client"` or `"router"`.
    pub fn as_str(self) -> &'static str {
        match self {
            ZenohMode::Peer => "peer",
            ZenohMode::Client => "client",
            ZenohMode::Router => "router",
        }
    }
}

/// The `[zenoh]` section, also filled by the zenoh flags (`--mode`, `--listen`, …).
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ZenohSettings {
    /// Session mode; default peer (or the json5 file's).
    #[serde(default)]
    pub mode: Option<ZenohMode>,
    /// Endpoints to listen on, e.g. `tcp/127.0.0.1:7447`.
    #[serde(default)]
    pub listen: Vec<String>,
    /// Endpoints to connect to, e.g. a router's `tcp/127.0.0.1:7447`.
    #[serde(default)]
    pub connect: Vec<String>,
    /// A zenoh json5 config file; the keys above override it.
    #[serde(default)]
    pub config_file: Option<PathBuf>,
    /// Multicast scouting (off unless asked).
    #[serde(default)]
    pub scouting: bool,
    /// Mutual TLS: the field CA's certificate (PEM) that signed every peer's certificate.
    #[serde(default)]
    pub tls_ca: Option<PathBuf>,
    /// Mutual TLS: this device's certificate (PEM), signed by `tls_ca`; its common name is the
    /// name the access control rules know this device by.
    #[serde(default)]
    pub tls_cert: Option<PathBuf>,
    /// Mutual TLS: this device's private key (PEM).
    #[serde(default)]
    pub tls_key: Option<PathBuf>,
}

impl ZenohSettings {
    /// Whether any of the TLS files is set (then all three must be: [`Self::tls_files`]).
    pub fn tls_on(&self) -> bool {
        self.tls_ca.is_some() || self.tls_cert.is_some() || self.tls_key.is_some()
    }

    /// The CA, certificate and key files, when TLS is on; an error naming the missing ones when
    /// only some are set (mutual TLS: every device shows a certificate and checks the other's).
    pub fn tls_files(&self) -> std::result::Result<Option<[&Path; 3]>, String> {
        match (&self.tls_ca, &self.tls_cert, &self.tls_key) {
            (None, None, None) => Ok(None),
            (Some(ca), Some(cert), Some(key)) => Ok(Some([ca, cert, key])),
            (ca, cert, key) => {
                let missing: Vec<&str> = [(ca, "tls_ca"), (cert, "tls_cert"), (key, "tls_key")]
                    .into_iter()
                    .filter(|(v, _)| v.is_none())
                    .map(|(_, k)| k)
                    .collect();
                Err(format!(
                    "mutual TLS needs tls_ca, tls_cert and tls_key (--tls-ca, --tls-cert, \
                     --tls-key) together; missing {}",
                    missing.join(", ")
                ))
            }
        }
    }

    /// Applies command-line flags over these settings: a flag given replaces the key. A json5
    /// file given by flag replaces the whole section (its mode and endpoints rule unless other
    /// flags are given too).
    pub fn apply(&mut self, flags: &ZenohSettings) {
        if flags.config_file.is_some() {
            *self = ZenohSettings {
                scouting: self.scouting,
                ..ZenohSettings::default()
            };
        }
        if flags.mode.is_some() {
            self.mode = flags.mode;
        }
        if !flags.listen.is_empty() {
            self.listen.clone_from(&flags.listen);
        }
        if !flags.connect.is_empty() {
            self.connect.clone_from(&flags.connect);
        }
        if flags.config_file.is_some() {
            self.config_file.clone_from(&flags.config_file);
        }
        for (mine, flag) in [
            (&mut self.tls_ca, &flags.tls_ca),
            (&mut self.tls_cert, &flags.tls_cert),
            (&mut self.tls_key, &flags.tls_key),
        ] {
            if flag.is_some() {
                mine.clone_from(flag);
            }
        }
        self.scouting |= flags.scouting;
    }
}

/// The `[launch]` section.
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LaunchSection {
    /// Launcher length (m).
    #[serde(default = "default_launcher_m")]
    pub launcher_m: f64,
    /// Airframe (fin) misalignment (deg); none: the estimator's default.
    #[serde(default)]
    pub airframe_error_deg: Option<f64>,
    /// Thrust misalignment (deg); none: the estimator's default.
    #[serde(default)]
    pub thrust_misalignment_deg: Option<f64>,
}

impl Default for LaunchSection {
    fn default() -> Self {
        Self {
            launcher_m: DEFAULT_LAUNCHER_M,
            airframe_error_deg: None,
            thrust_misalignment_deg: None,
        }
    }
}

fn default_launcher_m() -> f64 {
    DEFAULT_LAUNCHER_M
}

/// The `[limits]` section as written: the estimator's [`Limits`], each speed in m/s or in the
/// unit a US safety code states it in (`site_wind_limit_mph = 20`, `min_tip_off_fps = 45`),
/// exactly one of the two keys; neither: the default.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawLimits {
    /// Largest angle of attack (deg).
    #[serde(default)]
    pub alpha_max_deg: Option<f64>,
    /// Largest launcher tilt (deg).
    #[serde(default)]
    pub max_tilt_deg: Option<f64>,
    /// Site wind limit (m/s).
    #[serde(default)]
    pub site_wind_limit_mps: Option<f64>,
    /// Site wind limit (mph), instead of `site_wind_limit_mps`.
    #[serde(default)]
    pub site_wind_limit_mph: Option<f64>,
    /// Least tip-off velocity (m/s).
    #[serde(default)]
    pub min_tip_off_mps: Option<f64>,
    /// Least tip-off velocity (ft/s), instead of `min_tip_off_mps`.
    #[serde(default)]
    pub min_tip_off_fps: Option<f64>,
}

/// A speed given under `<key>_mps` or under `<key>_<us>` (one of them): in m/s, with the unit
/// it came in; neither: `default_mps` in m/s. Both: an error naming the two keys and values.
fn speed_either(
    errors: &mut Vec<String>,
    key: &str,
    mps: Option<f64>,
    (us_unit, us): (SpeedUnit, Option<f64>),
    default_mps: f64,
) -> (f64, SpeedUnit) {
    match (mps, us) {
        (Some(v), None) => (v, SpeedUnit::Mps),
        (None, Some(v)) => (us_unit.to_mps(v), us_unit),
        (None, None) => (default_mps, SpeedUnit::Mps),
        (Some(a), Some(b)) => {
            errors.push(format!(
                "give {key}_mps or {key}_{}, not both (got {a} m/s and {b} {})",
                us_unit.key_suffix(),
                us_unit.symbol()
            ));
            (a, SpeedUnit::Mps)
        }
    }
}

impl RawLimits {
    /// The limits in SI and the unit the site wind limit was given in; a key given twice (in
    /// m/s and in its US unit) is reported in `errors`. The values are checked by
    /// [`Limits::validate`] (the key names follow the unit given).
    pub fn resolve(&self, errors: &mut Vec<String>) -> (Limits, SpeedUnit) {
        let d = Limits::default();
        let (site_wind_limit_mps, unit) = speed_either(
            errors,
            "limits.site_wind_limit",
            self.site_wind_limit_mps,
            (SpeedUnit::Mph, self.site_wind_limit_mph),
            d.site_wind_limit_mps,
        );
        let (min_tip_off_mps, tip_unit) = speed_either(
            errors,
            "limits.min_tip_off",
            self.min_tip_off_mps,
            (SpeedUnit::Fps, self.min_tip_off_fps),
            d.min_tip_off_mps,
        );
        let limits = Limits {
            alpha_max_deg: self.alpha_max_deg.unwrap_or(d.alpha_max_deg),
            max_tilt_deg: self.max_tilt_deg.unwrap_or(d.max_tilt_deg),
            site_wind_limit_mps,
            min_tip_off_mps,
        };
        if let Err(e) = limits.validate() {
            let mut m = e.to_string();
            // Name the key as written too, with its value in its own unit.
            for (si, u, given) in [
                ("limits.site_wind_limit_mps", unit, self.site_wind_limit_mph),
                ("limits.min_tip_off_mps", tip_unit, self.min_tip_off_fps),
            ] {
                if let Some(v) = given
                    && u != SpeedUnit::Mps
                    && m.starts_with(si)
                {
                    let key = format!("{}_{}", si.trim_end_matches("_mps"), u.key_suffix());
                    m = format!("{m} (given as {key} = {v})");
                }
            }
            errors.push(m);
        }
        (limits, unit)
    }
}

/// The `[wind]` section.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindSection {
    /// Window span (s).
    #[serde(default = "default_span_s")]
    pub span_s: f64,
    /// Staleness limit (s).
    #[serde(default = "default_staleness_s")]
    pub staleness_s: f64,
    /// How the gust is formed: `"wmo3s"` (the highest 3-second running mean, WMO) or `"peak"`.
    #[serde(default)]
    pub gust: GustMode,
}

impl Default for WindSection {
    fn default() -> Self {
        Self {
            span_s: DEFAULT_WIND_SPAN_S,
            staleness_s: DEFAULT_STALENESS_S,
            gust: GustMode::default(),
        }
    }
}

fn default_span_s() -> f64 {
    DEFAULT_WIND_SPAN_S
}
fn default_staleness_s() -> f64 {
    DEFAULT_STALENESS_S
}

/// The `[publish]` section.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PublishSection {
    /// Heartbeat period (s).
    #[serde(default = "default_heartbeat_s")]
    pub heartbeat_s: f64,
}

impl Default for PublishSection {
    fn default() -> Self {
        Self {
            heartbeat_s: DEFAULT_HEARTBEAT_S,
        }
    }
}

fn default_heartbeat_s() -> f64 {
    DEFAULT_HEARTBEAT_S
}

/// The `[encoding]` section: the encoding of each topic (`"json"` or `"cdr"`). Inputs are
/// decoded by the encoding their sample carries; the configured one is used when a sample
/// carries none.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EncodingSection {
    /// Wind samples in.
    #[serde(default)]
    pub wind: Encoding,
    /// Motor selections in.
    #[serde(default)]
    pub motor: Encoding,
    /// Flight cards in.
    #[serde(default)]
    pub rocket: Encoding,
    /// Advice out.
    #[serde(default)]
    pub advice: Encoding,
    /// Preview out.
    #[serde(default)]
    pub preview: Encoding,
    /// Status out.
    #[serde(default)]
    pub status: Encoding,
}

/// The `[preview]` section.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PreviewSection {
    /// Compute and publish 3DOF previews.
    #[serde(default = "default_preview_enabled")]
    pub enabled: bool,
    /// Highest preview rate (Hz).
    #[serde(default = "default_preview_rate")]
    pub max_rate_hz: f64,
}

impl Default for PreviewSection {
    fn default() -> Self {
        Self {
            enabled: DEFAULT_PREVIEW_ENABLED,
            max_rate_hz: DEFAULT_PREVIEW_MAX_RATE_HZ,
        }
    }
}

fn default_preview_enabled() -> bool {
    DEFAULT_PREVIEW_ENABLED
}
fn default_preview_rate() -> f64 {
    DEFAULT_PREVIEW_MAX_RATE_HZ
}

/// The `[motor_selection]` section: who may change the motor. (Not `[motor]`: the top-level
/// `motor` key already names the default motor, and TOML cannot have both.)
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorSelectionSection {
    /// `source` names a selection must carry to be accepted, e.g. `["range-safety"]`; empty
    /// (the default): any source. A refused selection is a status error; the advice is unchanged.
    #[serde(default)]
    pub allowed_sources: Vec<String>,
}

/// The `[motors]` section: the motor folders a flyer brings.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorsSection {
    /// Folders of thrust-curve files (`.eng`, `.rasp`, `.rse`), read recursively once at start,
    /// relative to the config file's folder; with thrustcurve.org's metadata where a folder has
    /// it. A file that cannot be used is skipped and named in the log; it never stops the node.
    #[serde(default)]
    pub dirs: Vec<PathBuf>,
}

/// The `[flight_card]` section: who may send the next flight's rocket and motor.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FlightCardSection {
    /// `source` names a card must carry to be accepted, e.g. `["range-safety"]`; empty (the
    /// default): those of `[motor_selection] allowed_sources` (a card selects the motor too),
    /// and when that is empty as well, any source. A refused card is a status error; the rocket,
    /// the motor and the advice are unchanged.
    #[serde(default)]
    pub allowed_sources: Vec<String>,
    /// Folder where the accepted card is kept (`card-<pad>.json`) and read back at start, so a
    /// restarted node advises for the day's card (relative to the config file's folder); none
    /// (the default): not kept. `tipoff run --state-dir DIR` overrides it.
    #[serde(default)]
    pub state_dir: Option<PathBuf>,
}

impl FlightCardSection {
    /// The sources a card is accepted from: this section's, else the motor selection's.
    pub fn effective_sources(&self, motor_selection: &MotorSelectionSection) -> Vec<String> {
        if self.allowed_sources.is_empty() {
            motor_selection.allowed_sources.clone()
        } else {
            self.allowed_sources.clone()
        }
    }
}

/// The `[record]` section: the flight-line record (MCAP, see `crate::record`).
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RecordSection {
    /// Folder for one MCAP file per run (relative to the config file's folder); none: no record.
    /// `tipoff run --record-dir DIR` overrides it.
    #[serde(default)]
    pub dir: Option<PathBuf>,
}

/// One `[[anemometer]]` section: a field anemometer the node reads itself (a small field runs
/// one laptop). The same driver as `tipoff anemometer` ([`crate::anemometer`]); exactly one of
/// `nmea`, `gill`, `tempest`, `ecowitt`.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawAnemometer {
    /// NMEA 0183: a serial device, `tcp:HOST:PORT` or `udp:ADDR:PORT`.
    #[serde(default)]
    pub nmea: Option<String>,
    /// Gill polar continuous on a serial device.
    #[serde(default)]
    pub gill: Option<String>,
    /// WeatherFlow Tempest broadcasts, `udp:ADDR:PORT` (`udp:0.0.0.0:50222`).
    #[serde(default)]
    pub tempest: Option<String>,
    /// Ecowitt custom-server uploads, `http:ADDR:PORT`.
    #[serde(default)]
    pub ecowitt: Option<String>,
    /// Serial baud, 8N1; default 4800 (NMEA), 9600 (Gill).
    #[serde(default)]
    pub baud: Option<u32>,
    /// NMEA: accept sentences without a checksum.
    #[serde(default)]
    pub allow_no_checksum: bool,
    /// Tempest: only this station (`ST-…`).
    #[serde(default)]
    pub serial: Option<String>,
    /// Bearing of the sensor's north mark from true north (deg, clockwise).
    #[serde(default)]
    pub north_offset_deg: f64,
    /// Magnetic declination, east positive (deg).
    #[serde(default)]
    pub declination_deg: f64,
    /// Sensor height above the ground (m).
    #[serde(default)]
    pub height_m: Option<f64>,
    /// `source` of its samples; default `anemometer-<n>` (1-based).
    #[serde(default)]
    pub source: Option<String>,
    /// Publish on this pad's own wind key instead of the site's `tipoff/<site>/wind`.
    #[serde(default)]
    pub pad_only: bool,
}

/// A validated `[[anemometer]]`.
#[derive(Clone, Debug)]
pub struct NodeAnemometer {
    /// Input, decoder options, mounting, source name.
    pub spec: crate::anemometer::SensorSpec,
    /// On the pad's key instead of the site's.
    pub pad_only: bool,
}

impl RawAnemometer {
    /// The sensor this section describes; the error names the section and the key.
    pub fn validate(&self, index: usize) -> std::result::Result<NodeAnemometer, String> {
        use crate::anemometer::{DEFAULT_GILL_BAUD, DEFAULT_NMEA_BAUD, Input, SensorSpec};
        let at = format!("anemometer[{index}]");
        let given: Vec<&str> = [
            ("nmea", &self.nmea),
            ("gill", &self.gill),
            ("tempest", &self.tempest),
            ("ecowitt", &self.ecowitt),
        ]
        .into_iter()
        .filter(|(_, v)| v.is_some())
        .map(|(k, _)| k)
        .collect();
        if given.len() != 1 {
            return Err(format!(
                "{at} needs exactly one of nmea, gill, tempest, ecowitt, got {}",
                if given.is_empty() {
                    "none".to_string()
                } else {
                    given.join(", ")
                }
            ));
        }
        // The driver's messages name the command's flags (`--nmea`); here the key (`nmea`).
        let e = |e: crate::Error| match e {
            crate::Error::Anemometer(m) => format!("{at}: {}", m.replacen("--", "", 1)),
            other => format!("{at}: {other}"),
        };
        let input = if let Some(n) = &self.nmea {
            Input::nmea(n, self.baud.unwrap_or(DEFAULT_NMEA_BAUD)).map_err(e)?
        } else if let Some(g) = &self.gill {
            Input::gill(g, self.baud.unwrap_or(DEFAULT_GILL_BAUD)).map_err(e)?
        } else if let Some(t) = &self.tempest {
            Input::tempest(t, self.serial.clone()).map_err(e)?
        } else if let Some(h) = &self.ecowitt {
            Input::ecowitt(h).map_err(e)?
        } else {
            unreachable!("one input is given (checked above)")
        };
        if self.serial.is_some() && self.tempest.is_none() {
            return Err(format!("{at}: serial is for tempest only"));
        }
        let source = self
            .source
            .clone()
            .unwrap_or_else(|| format!("anemometer-{}", index + 1));
        tipoff_msgs::WindSample {
            source: source.clone(),
            ..tipoff_msgs::WindSample::default()
        }
        .validate()
        .map_err(|x| format!("{at}: {x}"))?;
        let mounting = tipoff_sensors::Mounting::new(
            self.north_offset_deg,
            self.declination_deg,
            self.height_m,
        )
        .map_err(|x| format!("{at}: {x}"))?;
        Ok(NodeAnemometer {
            spec: SensorSpec {
                input,
                allow_no_checksum: self.allow_no_checksum,
                mounting,
                source,
            },
            pad_only: self.pad_only,
        })
    }
}

fn default_site() -> String {
    DEFAULT_SITE.into()
}

/// `config/node.toml` as written.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawConfig {
    /// Site name.
    #[serde(default = "default_site")]
    pub site: String,
    /// Pad name (default "pad1"); give `pad` or `pads`, not both.
    #[serde(default)]
    pub pad: Option<String>,
    /// Every pad this one node serves (a range on one machine): each has its own keys, advisor,
    /// flight card and record, all with this file's rocket and settings until a flight card
    /// says otherwise; empty: the one `pad`.
    #[serde(default)]
    pub pads: Vec<String>,
    /// Rocket file, relative to the config file's folder.
    pub rocket: PathBuf,
    /// Default motor (catalog name) until a selection arrives; none: the rocket's own.
    #[serde(default)]
    pub motor: Option<String>,
    /// Manufacturer of the default motor.
    #[serde(default)]
    pub motor_manufacturer: Option<String>,
    /// Extra thrust curves (`.eng`, `.rse`), relative to the config file's folder (one folder;
    /// `[motors] dirs` takes several).
    #[serde(default)]
    pub motors_dir: Option<PathBuf>,
    /// Motor folders.
    #[serde(default)]
    pub motors: MotorsSection,
    /// Launcher and misalignments.
    #[serde(default)]
    pub launch: LaunchSection,
    /// Pad atmosphere (elevation, measured temperature and pressure).
    #[serde(default)]
    pub atmosphere: Site,
    /// GO/NO-GO limits, speeds in SI or US units.
    #[serde(default)]
    pub limits: RawLimits,
    /// Wind window.
    #[serde(default)]
    pub wind: WindSection,
    /// The wind's change with height above the anemometer (the 3DOF's; the closed-form
    /// estimate keeps the report's uniform wind).
    #[serde(default)]
    pub wind_profile: WindProfile,
    /// The recovery field (`[field]`: `radius_m` or `polygon_m`); none: no field check.
    #[serde(default)]
    pub field: Option<Field>,
    /// The landing ellipse's Monte Carlo (`[dispersion]`), run with each preview when a field
    /// is configured.
    #[serde(default)]
    pub dispersion: DispersionConfig,
    /// How the tilt is chosen: `altitude` (default) or `recovery`.
    #[serde(default)]
    pub tilt_policy: TiltPolicy,
    /// Heartbeat.
    #[serde(default)]
    pub publish: PublishSection,
    /// Encodings per topic.
    #[serde(default)]
    pub encoding: EncodingSection,
    /// 3DOF preview.
    #[serde(default)]
    pub preview: PreviewSection,
    /// Zenoh session.
    #[serde(default)]
    pub zenoh: ZenohSettings,
    /// Transports served: "zenoh" (default), "ros2" or "both".
    #[serde(default)]
    pub transport: TransportKind,
    /// ROS 2 node (used when `transport` is "ros2" or "both", or `rmw_zenoh` is on).
    #[serde(default)]
    pub ros2: Ros2Settings,
    /// Who may select the motor.
    #[serde(default)]
    pub motor_selection: MotorSelectionSection,
    /// Who may send flight cards.
    #[serde(default)]
    pub flight_card: FlightCardSection,
    /// Flight-line record.
    #[serde(default)]
    pub record: RecordSection,
    /// Field anemometers the node reads itself (`[[anemometer]]`).
    #[serde(default)]
    pub anemometer: Vec<RawAnemometer>,
}

/// A validated node configuration. Paths are resolved (relative to the config file's folder).
#[derive(Clone, Debug)]
pub struct NodeConfig {
    /// Site name (a valid key chunk).
    pub site: String,
    /// Pad name (a valid key chunk); with several [`pads`](Self::pads), the first of them.
    pub pad: String,
    /// Every pad this node serves when it serves several (`pad` is the first); empty: `pad`
    /// alone. See [`NodeConfig::served_pads`].
    pub pads: Vec<String>,
    /// Rocket file.
    pub rocket: PathBuf,
    /// Default motor name.
    pub motor: Option<String>,
    /// Manufacturer of the default motor.
    pub motor_manufacturer: Option<String>,
    /// Extra thrust curves (the `motors_dir` key; the record keeps its files).
    pub motors_dir: Option<PathBuf>,
    /// Every motor folder the node reads, resolved: `motors_dir`, then `[motors] dirs`, then
    /// `tipoff run --motor-dir`.
    pub motor_dirs: Vec<PathBuf>,
    /// Launcher and misalignments.
    pub launch: LaunchSection,
    /// Pad atmosphere.
    pub atmosphere: Site,
    /// GO/NO-GO limits.
    pub limits: Limits,
    /// The unit `limits.site_wind_limit_*` was given in (m/s or mph), for a range page that
    /// reads "20 mph limit" where the site's limit came in mph.
    pub site_wind_limit_unit: SpeedUnit,
    /// Wind window.
    pub wind: WindSection,
    /// Wind profile of the 3DOF.
    pub wind_profile: WindProfile,
    /// The recovery field.
    pub field: Option<Field>,
    /// The landing ellipse's Monte Carlo.
    pub dispersion: DispersionConfig,
    /// How the tilt is chosen.
    pub tilt_policy: TiltPolicy,
    /// Heartbeat.
    pub publish: PublishSection,
    /// Encodings per topic.
    pub encoding: EncodingSection,
    /// 3DOF preview.
    pub preview: PreviewSection,
    /// Zenoh session.
    pub zenoh: ZenohSettings,
    /// Transports served.
    pub transport: TransportKind,
    /// ROS 2 node.
    pub ros2: Ros2Settings,
    /// Who may select the motor.
    pub motor_selection: MotorSelectionSection,
    /// Who may send flight cards.
    pub flight_card: FlightCardSection,
    /// Flight-line record (the folder resolved).
    pub record: RecordSection,
    /// Field anemometers read by the node (`[[anemometer]]`), publishing on the site's key.
    pub anemometers: Vec<NodeAnemometer>,
}

fn check_positive(errors: &mut Vec<String>, key: &str, v: f64, unit: &str) {
    if !(v.is_finite() && v > 0.0) {
        errors.push(format!("{key} must be > 0 {unit}, got {v}"));
    }
}

impl NodeConfig {
    /// Reads, parses and validates a config file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(&text, &path.display().to_string(), base)
    }

    /// Parses and validates a config text; relative paths are resolved against `base_dir`.
    pub fn from_toml_str(text: &str, file_name: &str, base_dir: &Path) -> Result<Self> {
        let raw: RawConfig = toml::from_str(text).map_err(|e| Error::Config {
            file: file_name.into(),
            message: e.message().trim().into(),
        })?;
        Self::from_raw(raw, base_dir).map_err(|errs| Error::Config {
            file: file_name.into(),
            message: errs.join("; "),
        })
    }

    /// Validates a raw config, reporting every bad key at once.
    pub fn from_raw(raw: RawConfig, base_dir: &Path) -> std::result::Result<Self, Vec<String>> {
        let mut errors = Vec::new();
        if let Err(e) = keys::validate_name("site", &raw.site) {
            errors.push(e.to_string());
        }
        let pad = match (&raw.pad, raw.pads.first()) {
            (Some(_), Some(_)) => {
                errors.push(
                    "give `pad` (the one pad this node serves) or `pads` (several), not both"
                        .into(),
                );
                DEFAULT_PAD.to_string()
            }
            (Some(p), None) => p.clone(),
            (None, Some(p)) => p.clone(),
            (None, None) => DEFAULT_PAD.to_string(),
        };
        if let Err(e) = keys::validate_name("pad", &pad) {
            errors.push(e.to_string());
        }
        let (limits, site_wind_limit_unit) = raw.limits.resolve(&mut errors);
        check_positive(&mut errors, "launch.launcher_m", raw.launch.launcher_m, "m");
        for (key, v) in [
            ("launch.airframe_error_deg", raw.launch.airframe_error_deg),
            (
                "launch.thrust_misalignment_deg",
                raw.launch.thrust_misalignment_deg,
            ),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v.abs() <= 10.0)
            {
                errors.push(format!("{key} must be finite and within ±10 deg, got {v}"));
            }
        }
        if let Err(e) = raw.atmosphere.validate() {
            errors.push(format!("atmosphere: {e}"));
        }
        check_positive(&mut errors, "wind.span_s", raw.wind.span_s, "s");
        // GO needs the window to hold samples over 3 s: a shorter window could never say GO.
        let least = tipoff_estimator::advice::MIN_GO_WIND_COVER_S;
        if raw.wind.span_s.is_finite() && raw.wind.span_s > 0.0 && raw.wind.span_s < least {
            errors.push(format!(
                "wind.span_s must be >= {least} s (GO needs the window to hold {} samples over {least} s), got {}",
                tipoff_estimator::advice::MIN_GO_WIND_SAMPLES,
                raw.wind.span_s
            ));
        }
        check_positive(&mut errors, "wind.staleness_s", raw.wind.staleness_s, "s");
        if let Err(e) = raw.wind_profile.validate() {
            errors.push(e.to_string());
        }
        if let Some(Err(e)) = raw.field.as_ref().map(Field::validate) {
            errors.push(e.to_string());
        }
        if let Err(e) = raw.dispersion.validate() {
            errors.push(e.to_string());
        }
        if raw.tilt_policy == TiltPolicy::Recovery && !raw.preview.enabled {
            errors.push(
                "tilt_policy = \"recovery\" needs [preview] enabled = true: the recovery tilt is \
                 searched with the preview"
                    .into(),
            );
        }
        if raw.field.is_some() && !raw.preview.enabled {
            errors.push(
                "[field] needs [preview] enabled = true: the landing ellipse the field check \
                 uses is computed with the preview"
                    .into(),
            );
        }
        check_positive(
            &mut errors,
            "publish.heartbeat_s",
            raw.publish.heartbeat_s,
            "s",
        );
        check_positive(
            &mut errors,
            "preview.max_rate_hz",
            raw.preview.max_rate_hz,
            "Hz",
        );
        if let Some(m) = &raw.motor
            && m.trim().is_empty()
        {
            errors.push("motor must not be empty when given".into());
        }
        for (i, d) in raw.motors.dirs.iter().enumerate() {
            if d.as_os_str().is_empty() {
                errors.push(format!("motors.dirs[{i}] must not be empty"));
            }
        }
        raw.ros2.validate(&mut errors);
        if let Err(e) = raw.zenoh.tls_files() {
            errors.push(format!("zenoh: {e}"));
        }
        for (key, sources) in [
            (
                "motor_selection.allowed_sources",
                &raw.motor_selection.allowed_sources,
            ),
            (
                "flight_card.allowed_sources",
                &raw.flight_card.allowed_sources,
            ),
        ] {
            for s in sources {
                if s.trim().is_empty() || s.len() > tipoff_msgs::motor::MAX_SOURCE_LEN {
                    errors.push(format!(
                        "{key} entries must be 1 to {} bytes and not blank, got {s:?}",
                        tipoff_msgs::motor::MAX_SOURCE_LEN
                    ));
                }
            }
        }
        let mut anemometers = Vec::new();
        for (i, a) in raw.anemometer.iter().enumerate() {
            match a.validate(i) {
                Ok(a) => anemometers.push(a),
                Err(e) => errors.push(e),
            }
        }
        let mut sources: Vec<&str> = anemometers.iter().map(|a| a.spec.source.as_str()).collect();
        sources.sort_unstable();
        if let Some(w) = sources.windows(2).find(|w| w[0] == w[1]) {
            errors.push(format!(
                "anemometer sources must differ, {:?} is given twice",
                w[0]
            ));
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        let resolve = |p: PathBuf| if p.is_absolute() { p } else { base_dir.join(p) };
        let mut zenoh = raw.zenoh;
        zenoh.config_file = zenoh.config_file.map(resolve);
        zenoh.tls_ca = zenoh.tls_ca.map(resolve);
        zenoh.tls_cert = zenoh.tls_cert.map(resolve);
        zenoh.tls_key = zenoh.tls_key.map(resolve);
        let config = NodeConfig {
            site: raw.site,
            pad,
            pads: raw.pads,
            rocket: resolve(raw.rocket),
            motor: raw.motor,
            motor_manufacturer: raw.motor_manufacturer,
            motor_dirs: raw
                .motors_dir
                .iter()
                .cloned()
                .chain(raw.motors.dirs)
                .map(resolve)
                .collect(),
            motors_dir: raw.motors_dir.map(resolve),
            launch: raw.launch,
            atmosphere: raw.atmosphere,
            limits,
            site_wind_limit_unit,
            wind: raw.wind,
            wind_profile: raw.wind_profile,
            field: raw.field,
            dispersion: raw.dispersion,
            tilt_policy: raw.tilt_policy,
            publish: raw.publish,
            encoding: raw.encoding,
            preview: raw.preview,
            zenoh,
            transport: raw.transport,
            ros2: raw.ros2,
            motor_selection: raw.motor_selection,
            flight_card: FlightCardSection {
                state_dir: raw.flight_card.state_dir.clone().map(&resolve),
                ..raw.flight_card
            },
            record: RecordSection {
                dir: raw.record.dir.map(resolve),
            },
            anemometers,
        };
        config.check_pads().map_err(|e| vec![e])?;
        Ok(config)
    }

    /// Every pad this node serves, the first being [`pad`](Self::pad).
    pub fn served_pads(&self) -> Vec<String> {
        if self.pads.is_empty() {
            vec![self.pad.clone()]
        } else {
            self.pads.clone()
        }
    }

    /// Checks `pads` (from the file or `--pads`): at most [`MAX_PADS`], each a valid key chunk,
    /// none twice, `pad` the first; several pads only on Zenoh, and no `pad_only` anemometer
    /// (whose pad would it be?).
    pub fn check_pads(&self) -> std::result::Result<(), String> {
        if self.pads.is_empty() {
            return Ok(());
        }
        if self.pads.len() > MAX_PADS {
            return Err(format!(
                "pads: at most {MAX_PADS} pads per node, got {}",
                self.pads.len()
            ));
        }
        for p in &self.pads {
            keys::validate_name("pads", p).map_err(|e| e.to_string())?;
        }
        let mut sorted: Vec<&str> = self.pads.iter().map(String::as_str).collect();
        sorted.sort_unstable();
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!("pads: {:?} is given twice", w[0]));
        }
        if self.pads[0] != self.pad {
            return Err(format!(
                "pads: the first pad is {:?} but pad is {:?}",
                self.pads[0], self.pad
            ));
        }
        if self.pads.len() > 1 {
            if self.transport != TransportKind::Zenoh || self.ros2.rmw_zenoh {
                return Err(format!(
                    "pads: a node serving {} pads runs on Zenoh only (transport = \"zenoh\", \
                     ros2.rmw_zenoh = false); run one node per pad for ROS 2",
                    self.pads.len()
                ));
            }
            if let Some(a) = self.anemometers.iter().find(|a| a.pad_only) {
                return Err(format!(
                    "pads: anemometer {:?} has pad_only = true, but this node serves {} pads; \
                     publish it on the site's key (pad_only = false)",
                    a.spec.source,
                    self.pads.len()
                ));
            }
        }
        Ok(())
    }

    /// A config with every default, for `rocket` (tests and embedding).
    pub fn with_rocket(rocket: impl Into<PathBuf>) -> Self {
        NodeConfig {
            site: DEFAULT_SITE.into(),
            pad: DEFAULT_PAD.into(),
            pads: Vec::new(),
            rocket: rocket.into(),
            motor: None,
            motor_manufacturer: None,
            motors_dir: None,
            motor_dirs: Vec::new(),
            launch: LaunchSection::default(),
            atmosphere: Site::default(),
            limits: Limits::default(),
            site_wind_limit_unit: SpeedUnit::Mps,
            wind: WindSection::default(),
            wind_profile: WindProfile::default(),
            field: None,
            dispersion: DispersionConfig::default(),
            tilt_policy: TiltPolicy::default(),
            publish: PublishSection::default(),
            encoding: EncodingSection::default(),
            preview: PreviewSection::default(),
            zenoh: ZenohSettings::default(),
            transport: TransportKind::default(),
            ros2: Ros2Settings::default(),
            motor_selection: MotorSelectionSection::default(),
            flight_card: FlightCardSection::default(),
            record: RecordSection::default(),
            anemometers: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn repo_root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    #[test]
    fn node_toml_parses_with_documented_values() {
        let path = repo_root().join("config/node.toml");
        let c = NodeConfig::from_file(&path).expect("config/node.toml is valid");
        assert_eq!(
            (c.site.as_str(), c.pad.as_str()),
            (DEFAULT_SITE, DEFAULT_PAD)
        );
        assert!(
            c.rocket.exists(),
            "rocket file {} exists",
            c.rocket.display()
        );
        assert_eq!(c.wind, WindSection::default());
        assert_eq!(c.publish, PublishSection::default());
        assert_eq!(c.preview, PreviewSection::default());
        assert_eq!(c.zenoh.listen, vec![DEFAULT_NODE_LISTEN.to_string()]);
        assert_eq!(c.zenoh.mode, Some(DEFAULT_ZENOH_MODE));
        assert!(!c.zenoh.scouting);
    }

    /// The commented `[[anemometer]]` examples at the end of `config/node.toml`, uncommented.
    #[test]
    fn node_toml_anemometer_examples_parse() {
        use crate::anemometer::Input;
        let path = repo_root().join("config/node.toml");
        let text = std::fs::read_to_string(&path).expect("config/node.toml");
        let start = text
            .find("# [[anemometer]]")
            .expect("the [[anemometer]] examples");
        let mut uncommented = text[..start].to_string();
        for line in text[start..].lines() {
            uncommented.push_str(line.strip_prefix("# ").expect("only examples follow"));
            uncommented.push('\n');
        }
        let c = NodeConfig::from_toml_str(&uncommented, "node.toml", path.parent().expect("dir"))
            .expect("the examples are valid");
        let a = &c.anemometers;
        assert_eq!(a.len(), 4);
        assert_eq!(
            a[0].spec.input,
            Input::NmeaSerial {
                path: "/dev/ttyUSB0".into(),
                baud: 4800
            }
        );
        assert_eq!(a[0].spec.source, "mast");
        assert_eq!(a[0].spec.mounting.height_m, Some(3.0));
        assert!(!a[0].pad_only && !a[0].spec.allow_no_checksum);
        assert_eq!(
            a[1].spec.input,
            Input::Tempest {
                addr: "0.0.0.0:50222".parse().expect("addr"),
                serial: Some("ST-00055227".into())
            }
        );
        assert_eq!(a[1].spec.source, "anemometer-2");
        assert_eq!(
            a[2].spec.input,
            Input::GillSerial {
                path: "/dev/ttyUSB1".into(),
                baud: 9600
            }
        );
        assert_eq!(
            a[3].spec.input,
            Input::Ecowitt("0.0.0.0:8080".parse().expect("addr"))
        );
        // As shipped (commented out): none.
        assert!(
            NodeConfig::from_file(&path)
                .expect("valid")
                .anemometers
                .is_empty()
        );
    }

    #[test]
    fn bad_anemometer_sections_named() {
        let text = r#"
            rocket = "r.toml"
            [[anemometer]]
            nmea = "tcp:nohost"
            [[anemometer]]
            gill = "/dev/ttyUSB0"
            tempest = "udp:0.0.0.0:50222"
            [[anemometer]]
            ecowitt = "http:0.0.0.0:8080"
            north_offset_deg = 400.0
            [[anemometer]]
            tempest = "udp:0.0.0.0:50222"
            source = "a"
            [[anemometer]]
            tempest = "udp:0.0.0.0:50223"
            source = "a"
        "#;
        let e = NodeConfig::from_toml_str(text, "t.toml", Path::new("."))
            .expect_err("bad")
            .to_string();
        for part in [
            "anemometer[0]: nmea must be tcp:HOST:PORT, got \"tcp:nohost\"",
            "anemometer[1] needs exactly one of nmea, gill, tempest, ecowitt, got gill, tempest",
            "anemometer[2]: north_offset_deg",
            "\"a\" is given twice",
        ] {
            assert!(e.contains(part), "{part} missing in {e}");
        }
    }

    #[test]
    fn node_field_toml_parses_with_its_field_and_policy() {
        let path = repo_root().join("config/node-field.toml");
        let c = NodeConfig::from_file(&path).expect("config/node-field.toml is valid");
        assert!(c.rocket.exists(), "{}", c.rocket.display());
        assert_eq!(c.tilt_policy, TiltPolicy::Recovery);
        assert_eq!(c.dispersion.flights, 200);
        let motor = c.motor.as_deref().expect("a motor");
        tipoff_estimator::motor::Catalog::bundled()
            .find(motor, None)
            .expect("the bundled catalog has it");
        let f = c.field.expect("a field");
        assert_eq!(f.polygon_m.as_ref().map(Vec::len), Some(4));
        // 300 m across at its narrowest; the pad 150 m from the west and south edges.
        assert!((f.min_dimension_m() - 300.0).abs() < 1e-9);
        assert!((f.margin_m(0.0, 0.0) - 150.0).abs() < 1e-9);
        // The field needs the preview (the ellipse is computed with it).
        let text = std::fs::read_to_string(&path).expect("read");
        let off = format!("{text}\n[preview]\nenabled = false\n");
        let err = NodeConfig::from_toml_str(&off, "x.toml", &repo_root().join("config"))
            .expect_err("a field without previews");
        assert!(err.to_string().contains("[field] needs [preview]"), "{err}");
        assert!(err.to_string().contains("tilt_policy"), "{err}");
    }

    #[test]
    fn zenoh_json5_examples_parse() {
        for entry in std::fs::read_dir(repo_root().join("config/zenoh")).expect("config/zenoh") {
            let path = entry.expect("entry").path();
            zenoh::Config::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }

    #[test]
    fn bad_keys_all_reported_at_once() {
        let text = r#"
            site = "my site"
            rocket = "r.toml"
            [wind]
            span_s = -1
            staleness_s = 0
            [publish]
            heartbeat_s = nan
        "#;
        let e = NodeConfig::from_toml_str(text, "t.toml", Path::new("."))
            .expect_err("bad")
            .to_string();
        for part in [
            "site \"my site\"",
            "wind.span_s must be > 0 s, got -1",
            "wind.staleness_s",
            "publish.heartbeat_s",
        ] {
            assert!(e.contains(part), "{part} missing in {e}");
        }
    }

    #[test]
    fn a_wind_window_shorter_than_a_gust_is_refused() {
        // GO needs 3 samples over 3 s: a 2 s window could never say GO (issue 23).
        let parse = |span: &str| {
            NodeConfig::from_toml_str(
                &format!("rocket = \"r.toml\"\n[wind]\nspan_s = {span}\n"),
                "t.toml",
                Path::new("."),
            )
        };
        let e = parse("2.5").expect_err("too short").to_string();
        assert!(
            e.contains("wind.span_s must be >= 3 s (GO needs the window to hold 3 samples over 3 s), got 2.5"),
            "{e}"
        );
        assert!(parse("3.0").is_ok());
    }

    #[test]
    fn pads_one_node_serves_several() {
        let parse = |extra: &str| {
            NodeConfig::from_toml_str(
                &format!("rocket = \"r.toml\"\n{extra}"),
                "t.toml",
                Path::new("."),
            )
        };
        let c = parse("pads = [\"pad01\", \"pad02\", \"pad03\"]\n").expect("three pads");
        assert_eq!(c.pad, "pad01", "the first pad is `pad`");
        assert_eq!(c.served_pads(), ["pad01", "pad02", "pad03"]);
        let one = parse("pad = \"east\"\n").expect("one pad");
        assert_eq!(one.served_pads(), ["east"]);
        assert_eq!(parse("").expect("default").served_pads(), [DEFAULT_PAD]);
        for (extra, part) in [
            (
                "pad = \"a\"\npads = [\"a\", \"b\"]\n",
                "give `pad` (the one pad this node serves) or `pads`",
            ),
            (
                "pads = [\"a\", \"b\", \"a\"]\n",
                "pads: \"a\" is given twice",
            ),
            ("pads = [\"a\", \"no way\"]\n", "\"no way\""),
            (
                "pads = [\"a\", \"b\"]\ntransport = \"both\"\n",
                "a node serving 2 pads runs on Zenoh only",
            ),
            (
                "pads = [\"a\", \"b\"]\n[[anemometer]]\nnmea = \"udp:127.0.0.1:10110\"\nsource = \"mast\"\npad_only = true\n",
                "anemometer \"mast\" has pad_only = true, but this node serves 2 pads",
            ),
        ] {
            let e = parse(extra).expect_err(extra).to_string();
            assert!(e.contains(part), "{part} missing in {e}");
        }
        let many: Vec<String> = (0..=MAX_PADS).map(|i| format!("\"p{i}\"")).collect();
        let e = parse(&format!("pads = [{}]\n", many.join(", ")))
            .expect_err("too many")
            .to_string();
        assert!(e.contains(&format!("at most {MAX_PADS} pads")), "{e}");
        // One pad in `pads` may be pad_only's pad, and any transport.
        parse("pads = [\"a\"]\ntransport = \"both\"\n").expect("one pad in pads");
    }

    #[test]
    fn unknown_key_refused() {
        let e = NodeConfig::from_toml_str(
            "rocket = \"r.toml\"\n[wind]\nspan = 3\n",
            "t.toml",
            Path::new("."),
        )
        .expect_err("unknown key")
        .to_string();
        assert!(e.contains("span"), "{e}");
    }

    fn limits_of(text: &str) -> std::result::Result<NodeConfig, String> {
        NodeConfig::from_toml_str(
            &format!("rocket = \"r.toml\"\n[limits]\n{text}"),
            "t.toml",
            Path::new("."),
        )
        .map_err(|e| e.to_string())
    }

    #[test]
    fn limits_in_mph_give_the_same_verdict_as_in_mps() {
        use tipoff_estimator::advice::{VerdictInputs, verdict};
        // The NAR/Tripoli 20 mph wind limit and a 45 ft/s rail exit speed, and the same in SI
        // as a flyer would copy them from a conversion table.
        let us = limits_of("site_wind_limit_mph = 20\nmin_tip_off_fps = 45").expect("us");
        let si = limits_of("site_wind_limit_mps = 8.9408\nmin_tip_off_mps = 13.716").expect("si");
        assert_eq!(us.site_wind_limit_unit, SpeedUnit::Mph);
        assert_eq!(si.site_wind_limit_unit, SpeedUnit::Mps);
        let (a, b) = (us.limits.site_wind_limit_mps, si.limits.site_wind_limit_mps);
        assert!((a - b).abs() <= 1e-15 * b, "{a} vs {b}");
        let mut checked = 0;
        for wind_mph in [0.0, 5.0, 12.5, 19.9, 20.0, 20.1, 30.0] {
            for gust_extra_mph in [0.0, 0.2, 4.0] {
                for v_tip_fps in [30.0, 44.9, 45.0, 60.0] {
                    let v = VerdictInputs {
                        wind_mps: SpeedUnit::Mph.to_mps(wind_mph),
                        gust_mps: SpeedUnit::Mph.to_mps(wind_mph + gust_extra_mph),
                        critical_wind_mps: 15.0,
                        v_tip_mps: SpeedUnit::Fps.to_mps(v_tip_fps),
                        static_margin_cal: 1.5,
                        tilt_needed_deg: 3.0,
                        wind_stale: false,
                        motor_selected: true,
                        field: None,
                        wind_held: None,
                    };
                    assert_eq!(
                        verdict(&v, &us.limits),
                        verdict(&v, &si.limits),
                        "{wind_mph} mph gust +{gust_extra_mph} tip-off {v_tip_fps} ft/s"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 84);
        // The limit itself is NO-GO in either: a 20 mph wind reaches a 20 mph limit.
        let at = VerdictInputs {
            wind_mps: SpeedUnit::Mph.to_mps(20.0),
            gust_mps: SpeedUnit::Mph.to_mps(20.0),
            critical_wind_mps: 15.0,
            v_tip_mps: 20.0,
            static_margin_cal: 1.5,
            tilt_needed_deg: 3.0,
            wind_stale: false,
            motor_selected: true,
            field: None,
            wind_held: None,
        };
        assert!(!verdict(&at, &us.limits).0);
        assert!(!verdict(&at, &si.limits).0);
    }

    #[test]
    fn limits_in_both_units_or_out_of_range_are_named() {
        let e =
            limits_of("site_wind_limit_mps = 8.94\nsite_wind_limit_mph = 20").expect_err("both");
        assert!(
            e.contains(
                "give limits.site_wind_limit_mps or limits.site_wind_limit_mph, not both (got 8.94 m/s and 20 mph)"
            ),
            "{e}"
        );
        let e = limits_of("site_wind_limit_mph = -20").expect_err("negative");
        assert!(
            e.contains("limits.site_wind_limit_mps must be > 0 m/s, got -8.9408")
                && e.contains("(given as limits.site_wind_limit_mph = -20)"),
            "{e}"
        );
        let e = limits_of("min_tip_off_fps = 1\nmin_tip_off_mps = 1").expect_err("both");
        assert!(e.contains("limits.min_tip_off_fps"), "{e}");
        let e = limits_of("site_wind_limit_kmh = 30").expect_err("unknown key");
        assert!(e.contains("site_wind_limit_kmh"), "{e}");
        let d = limits_of("").expect("defaults");
        assert_eq!(d.limits, Limits::default());
    }

    #[test]
    fn flags_override_file() {
        let mut z = ZenohSettings {
            listen: vec!["tcp/127.0.0.1:7447".into()],
            ..Default::default()
        };
        z.apply(&ZenohSettings {
            mode: Some(ZenohMode::Client),
            connect: vec!["tcp/127.0.0.1:9".into()],
            ..Default::default()
        });
        assert_eq!(z.mode, Some(ZenohMode::Client));
        assert_eq!(z.listen, vec!["tcp/127.0.0.1:7447".to_string()]);
        assert_eq!(z.connect, vec!["tcp/127.0.0.1:9".to_string()]);
        z.apply(&ZenohSettings {
            config_file: Some("c.json5".into()),
            ..Default::default()
        });
        assert_eq!((z.mode, z.listen.len(), z.connect.len()), (None, 0, 0));
    }
}
