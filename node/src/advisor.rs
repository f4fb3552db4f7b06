//! The advisor: a pure state machine from wind, motor and flight-card inputs to launch advice.
//!
//! No async, no clock, no I/O: every event carries `now` (a wall-clock [`Time`]) and returns an
//! [`Update`] saying what to publish. The transport feeds it and publishes what it returns.
//!
//! - **Wind window** ([`tipoff_estimator::wind_window`]): samples are kept for `span_s` after
//!   they are received (the newest is always kept); the estimate's wind is the window's mean
//!   speed, the direction of its mean wind vector and its gust by `[wind] gust` ([`GustMode`]:
//!   WMO's 3-second running mean, the default, or the highest single sample). Memory is bounded
//!   ([`WINDOW_SLOTS`]). [`Advisor::on_wind_batch`] takes a burst at once and recomputes once
//!   (the transport's latest-value path).
//! - **Ages** are measured from when the node received a sample, not from the sample's own stamp,
//!   so an anemometer with a wrong clock cannot make data look fresh or stale.
//! - **Staleness.** When the newest wind sample is older than `staleness_s`, the advice turns NO-GO
//!   with the reason "wind data stale" (through the estimator's `reassess`).
//! - **A young window.** GO needs the window to hold at least
//!   [`MIN_GO_WIND_SAMPLES`](tipoff_estimator::advice::MIN_GO_WIND_SAMPLES) samples over at least
//!   [`MIN_GO_WIND_COVER_S`](tipoff_estimator::advice::MIN_GO_WIND_COVER_S) (WMO's 3-s gust): the
//!   first sample after a start or an outage longer than the span is not a gust.
//! - **Bad input** (undecodable, invalid field, unknown motor, estimator refusal): a named error
//!   kept as `last_error`, counters incremented, state `error`; the last good advice is kept and
//!   repeated by the heartbeat with its growing `age_s`.
//! - **Flight cards** ([`Advisor::on_flight_card`]): a card brings the next flight's rocket file
//!   (TOML or .ork), its motor and delay, and the flyer's name. It is accepted only from
//!   `allowed_card_sources` (when any are named), and only whole: the file must load, the motor
//!   must be in the catalog and fit the rocket and its motor mount (diameter, and length with
//!   the overhang: `[motor_mount]`, an .ork's mount tube), a delay it names must be one a motor can have
//!   (0 to [`MAX_DELAY_S`] s, or `P`); else a named error and nothing changes. A delay the
//!   motor's data does not list is accepted with a warning naming the listed ones (a flyer
//!   drills or adjusts a reload's delay). The status names the verdict on each card (its
//!   `card_id`, `card_verdict`) and keeps a refusal in `card_error` until a card is accepted.
//! - **Preview.** After each recompute that changed the advice, [`Update::preview`] carries what a
//!   3DOF needs; the transport runs it off this thread at a bounded rate (see `crate::preview`).

use std::sync::Arc;

use tipoff_estimator::advice::{Estimate, Limits, PadModel, WindHeld};
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::conditions::Conditions;
use tipoff_estimator::landing::TiltPolicy;
use tipoff_estimator::motor::{Catalog, ListedDelay, Motor, ejection_delay_from_name};
use tipoff_estimator::rocket::Rocket;
use tipoff_estimator::sim::dispersion::{
    DispersionConfig, EllipseShape, LandingEllipse, MIN_LANDED,
};
use tipoff_estimator::sim::{LandingOptions, WindProfile};
pub use tipoff_estimator::wind_window::{GustMode, WINDOW_SLOTS, WMO_GUST_MAX_ENTRIES, WMO_GUST_S};
use tipoff_estimator::wind_window::{ReceiveTime, WindWindow};
use tipoff_msgs::{
    FlightCard, LaunchAdvice, MotorSelection, NodeState, NodeStatus, Time, Topic,
    TrajectoryPreview, WindSample,
};

use crate::wind_source::{DriverCounts, WindOrigin, WindSources};

/// Reason the estimator's verdict gives for old wind, as the issue asks.
pub const STALE_REASON: &str = "wind data stale";

/// What the advisor needs besides the rocket and the motors (also the flight-line record's
/// setup, `record::RecordedSetup`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdvisorSettings {
    /// Site name.
    pub site: String,
    /// Pad name.
    pub pad: String,
    /// Wind window span (s).
    pub span_s: f64,
    /// Staleness limit (s).
    pub staleness_s: f64,
    /// Launcher length (m).
    pub launcher_m: f64,
    /// Airframe error (rad); none: the estimator's default.
    pub airframe_error_rad: Option<f64>,
    /// Thrust misalignment (rad); none: the estimator's default for the motor.
    pub thrust_misalignment_rad: Option<f64>,
    /// Pad atmosphere.
    pub atmosphere: Site,
    /// GO/NO-GO limits.
    pub limits: Limits,
    /// Whether to ask for previews.
    pub preview: bool,
    /// `source` names a motor selection must carry to be accepted; empty: any.
    pub allowed_motor_sources: Vec<String>,
    /// `source` names a flight card must carry to be accepted; empty: any.
    #[serde(default)]
    pub allowed_card_sources: Vec<String>,
    /// The flight to the ground: wind profile, ejection delay.
    #[serde(default)]
    pub landing: LandingSettings,
    /// How the gust is formed from the samples.
    #[serde(default)]
    pub gust: GustMode,
}

/// The node's settings for the flight to the ground.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct LandingSettings {
    /// The wind's change with height above the anemometer.
    pub wind_profile: WindProfile,
    /// Ejection delay of the configured default motor (s): from its name (`C6-5`), else the
    /// rocket file's reference motor's; a selected motor's comes from the selection's name.
    pub default_delay_s: Option<f64>,
    /// The recovery field (`[field]`); none: no field check.
    pub field: Option<tipoff_estimator::field::Field>,
    /// The landing ellipse's Monte Carlo (`[dispersion]`), run with each preview.
    pub dispersion: DispersionConfig,
    /// How the tilt is chosen (`tilt_policy`).
    pub tilt_policy: TiltPolicy,
}

/// Counters reported in [`NodeStatus`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Wind samples received, good and bad.
    pub wind_received: u64,
    /// Motor selections received, good and bad.
    pub motor_received: u64,
    /// Flight cards received, good and bad.
    pub card_received: u64,
    /// Bad inputs (undecodable, invalid, unknown motor).
    pub bad_inputs: u64,
    /// Inputs the estimator refused.
    pub estimate_errors: u64,
    /// Advice handed out for publishing.
    pub advice_published: u64,
    /// Previews published (counted by the transport through [`Advisor::preview_published`]).
    pub preview_published: u64,
}

/// What a 3DOF preview needs: the inputs of one advice.
#[derive(Clone, Debug)]
pub struct PreviewRequest {
    /// `seq` of the advice.
    pub advice_seq: u64,
    /// Site name.
    pub site: String,
    /// Pad name.
    pub pad: String,
    /// The rocket.
    pub rocket: Arc<Rocket>,
    /// The motor.
    pub motor: Arc<Motor>,
    /// The conditions of the advice.
    pub conditions: Conditions,
    /// The limits.
    pub limits: Limits,
    /// The estimate (tilt, azimuth and the rest).
    pub estimate: Estimate,
    /// Wind profile and ejection delay of the flight to the ground.
    pub landing: LandingOptions,
    /// Circular standard deviation of the window's wind direction (deg), for the dispersion.
    pub wind_from_spread_deg: f64,
    /// The landing ellipse's Monte Carlo; none: no ellipse wanted (no field configured).
    pub dispersion: Option<DispersionConfig>,
    /// The tilt policy; under `recovery` the previewer searches the tilt.
    pub tilt_policy: TiltPolicy,
    /// The altitude policy's tilt from vertical (deg) and azimuth (deg): the estimate's.
    pub altitude_tilt_deg: (f64, f64),
    /// The recovery field, for the recovery search.
    pub field: Option<tipoff_estimator::field::Field>,
    /// The latest landing ellipse with the landing it was computed about (its shape).
    pub shape: Option<EllipseShape>,
    /// The recovery tilt in force, signed along the wind's axis (deg, + downwind, − upwind):
    /// the previewer holds it unless another tilt beats it
    /// ([`tipoff_estimator::landing::recovery_tilt_held`]); none before the first search.
    pub recovery_in_force: Option<f64>,
}

/// What to publish after an event.
#[derive(Clone, Debug, Default)]
pub struct Update {
    /// Advice to publish now.
    pub advice: Option<LaunchAdvice>,
    /// Status to publish now (on errors and state changes, and with each heartbeat).
    pub status: Option<NodeStatus>,
    /// A preview to compute.
    pub preview: Option<PreviewRequest>,
}

/// A receive time as the wind window measures it (the node's wall clock).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Received(Time);

impl ReceiveTime for Received {
    fn seconds_since(self, earlier: Self) -> f64 {
        self.0.seconds_since(earlier.0)
    }
}

#[derive(Clone, Debug)]
struct ActiveMotor {
    motor: Arc<Motor>,
    /// The estimator's wind-independent part for this rocket and motor.
    model: Arc<PadModel>,
    /// When the selection arrived; none for the configured default.
    selected_at: Option<Time>,
    /// Ejection delay (s) from the motor's name, if it carries one.
    delay_s: Option<f64>,
    /// The delay as named, for the advice's `motor_delay` (`5`, `P`; empty: none named).
    delay_label: String,
}

/// Longest ejection delay a motor's name may carry (s); past it the name is refused (the
/// longest delays sold are some 20 s; `H669N-99` is a typo or a plugged motor meant as `-P`).
pub const MAX_DELAY_S: f64 = 60.0;

/// A delay as a motor's name carries it, after its last `-` (`C6-5`, `H669N-P`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NamedDelay {
    /// No delay named (`C6`, or the designation itself, `G80-SK`, `B6-0`).
    None,
    /// Seconds after burnout.
    Seconds(f64),
    /// Plugged (`P`): no ejection charge.
    Plugged,
}

impl NamedDelay {
    /// The delay `name` carries for `motor` (which the catalog resolved `name` to), or why it is
    /// not one a motor can have (the error names the motor as given and the value).
    pub fn of(name: &str, motor: &Motor) -> Result<NamedDelay, String> {
        let name = name.trim();
        if name.eq_ignore_ascii_case(&motor.designation)
            || name.eq_ignore_ascii_case(&motor.common_name)
        {
            return Ok(NamedDelay::None);
        }
        let Some((_, suffix)) = name.rsplit_once('-') else {
            return Ok(NamedDelay::None);
        };
        if suffix.eq_ignore_ascii_case("p") {
            return Ok(NamedDelay::Plugged);
        }
        let digits: String = suffix
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        if digits.is_empty() {
            // Letters: part of the designation (`G80-SK`), not a delay.
            return Ok(NamedDelay::None);
        }
        match digits.parse::<f64>() {
            Ok(d) if d.is_finite() && (0.0..=MAX_DELAY_S).contains(&d) => {
                Ok(NamedDelay::Seconds(d))
            }
            _ => Err(format!(
                "motor {name:?}: a delay of {digits} s is not one a motor has (0 to {MAX_DELAY_S} \
                 s after burnout, or P for plugged; {} lists {})",
                motor.designation,
                listed_text(motor)
            )),
        }
    }

    /// The advice's `motor_delay`: `5`, `P`, or empty.
    pub fn label(self) -> String {
        match self {
            NamedDelay::None => String::new(),
            NamedDelay::Seconds(d) => ListedDelay::Seconds(d).to_string(),
            NamedDelay::Plugged => "P".into(),
        }
    }

    /// A warning when `motor`'s data does not list this delay (none when it does, or none was
    /// named).
    pub fn warning(self, motor: &Motor) -> Option<String> {
        let listed = motor.listed_delays();
        let found = match self {
            NamedDelay::None => return None,
            NamedDelay::Seconds(d) => listed
                .iter()
                .any(|l| matches!(l, ListedDelay::Seconds(x) if (x - d).abs() < 1e-6)),
            NamedDelay::Plugged => listed.contains(&ListedDelay::Plugged),
        };
        (!found).then(|| {
            let what = match self {
                NamedDelay::Plugged => "plugged (P)".to_string(),
                _ => format!("a delay of {} s", self.label()),
            };
            format!(
                "motor {}: {what} is not among the delays its data lists ({}); accepted, as a \
                 flyer may drill or adjust a delay",
                motor.designation,
                listed_text(motor)
            )
        })
    }
}

/// The delays `motor`'s data lists, `0-3-5-7`, or `none`.
fn listed_text(motor: &Motor) -> String {
    let listed = motor.listed_delays();
    if listed.is_empty() {
        "none".into()
    } else {
        listed
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("-")
    }
}

/// The verdict on the last flight card judged, as the status shows it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CardVerdict {
    /// The card's `card_id` (empty when it had none or could not be decoded).
    pub card_id: String,
    /// `accepted` or `refused`; empty before the first card.
    pub verdict: &'static str,
    /// Why the last card was refused; cleared by an accepted card.
    pub error: String,
    /// What the card in force was accepted despite.
    pub warning: String,
}

/// The recovery policy's latest choice (from a preview).
#[derive(Clone, Copy, Debug)]
struct RecoveryChoice {
    tilt_deg: f64,
    tilt_azimuth_deg: f64,
    /// The tilt signed along the wind's axis (deg, + downwind, − upwind).
    signed_tilt_deg: f64,
    /// 3DOF apogee lost against the altitude policy's tilt (m).
    altitude_cost_m: f64,
}

/// The flight card in force: whose flight, which file, sent by whom and when.
#[derive(Clone, Debug, PartialEq)]
pub struct CardInForce {
    /// The flyer's name (shown escaped: `{:?}` in logs, `textContent` on the dashboard).
    pub flyer: String,
    /// The rocket file's name.
    pub rocket_file: String,
    /// Who sent the card.
    pub source: String,
    /// When it was accepted.
    pub accepted_at: Time,
    /// The card itself, as it came (what `crate::card_state` keeps across a restart).
    pub card: Arc<FlightCard>,
}

/// Longest rocket name a flight card may bring (bytes): it travels in every advice.
pub const MAX_CARD_ROCKET_NAME_LEN: usize = 128;

#[derive(Clone, Debug)]
struct Current {
    advice: LaunchAdvice,
    estimate: Estimate,
    computed_at: Time,
    stale: bool,
}

/// The advisor state machine. See the module docs.
#[derive(Debug)]
pub struct Advisor {
    settings: AdvisorSettings,
    rocket: Arc<Rocket>,
    catalog: Catalog,
    motor: Option<ActiveMotor>,
    card: Option<CardInForce>,
    verdict: CardVerdict,
    wind: WindWindow<Received>,
    current: Option<Current>,
    seq: u64,
    started: Time,
    last_error: Option<(Time, String)>,
    input_bad: bool,
    counters: Counters,
    /// The latest landing ellipse of the motor in force, with the landing it was computed about
    /// (its shape is carried with the landing point until the next one).
    ellipse: Option<EllipseShape>,
    /// The recovery policy's latest tilt, for the motor in force.
    recovery: Option<RecoveryChoice>,
    /// Advice up to this seq belong to an earlier motor (their previews' ellipses are not used).
    motor_seq: u64,
    /// Every wind source heard, for the status; the newest used, for the advice.
    wind_sources: WindSources,
    /// The latest preview's landing point for the motor in force: the advice's landing when no
    /// field is configured (the in-line flight is then not flown).
    preview_landing: Option<tipoff_estimator::field::LandingPoint>,
}

impl Advisor {
    /// A new advisor at `now`; `motor` is the configured default (none: wait for a selection).
    /// Fails when the estimator refuses the configuration (limits, launcher, site) with it.
    pub fn new(
        settings: AdvisorSettings,
        rocket: Rocket,
        catalog: Catalog,
        motor: Option<Motor>,
        now: Time,
    ) -> tipoff_estimator::Result<Self> {
        let wind = WindWindow::new(settings.span_s, settings.staleness_s, settings.gust);
        let mut advisor = Self {
            settings,
            rocket: Arc::new(rocket),
            catalog,
            motor: None,
            card: None,
            verdict: CardVerdict::default(),
            wind,
            current: None,
            seq: 0,
            started: now,
            last_error: None,
            input_bad: false,
            counters: Counters::default(),
            ellipse: None,
            recovery: None,
            motor_seq: 0,
            wind_sources: WindSources::default(),
            preview_landing: None,
        };
        if let Some(m) = motor {
            let delay = advisor.settings.landing.default_delay_s;
            let label = delay
                .map(|d| NamedDelay::Seconds(d).label())
                .unwrap_or_default();
            advisor.motor = Some(advisor.activate(&advisor.rocket, m, None, delay, label)?);
        }
        Ok(advisor)
    }

    /// The conditions of the pad without wind.
    fn calm_conditions(&self) -> Conditions {
        Conditions {
            launcher_m: self.settings.launcher_m,
            airframe_error_rad: self.settings.airframe_error_rad,
            thrust_misalignment_rad: self.settings.thrust_misalignment_rad,
            site: self.settings.atmosphere,
            ..Conditions::default()
        }
    }

    /// Prepares the estimator's model for `rocket` with `motor`: the wind-independent part of the
    /// advice, computed once per motor, so each wind sample costs only the wind's share.
    fn activate(
        &self,
        rocket: &Rocket,
        motor: Motor,
        selected_at: Option<Time>,
        delay_s: Option<f64>,
        delay_label: String,
    ) -> tipoff_estimator::Result<ActiveMotor> {
        let cond = self.calm_conditions();
        let limits = self.settings.limits;
        let model = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            PadModel::new(rocket, &motor, &cond, &limits)
        }))
        .unwrap_or_else(|_| {
            Err(tipoff_estimator::Error::invalid(
                "motor",
                "the estimator panicked on this motor",
            ))
        })?;
        Ok(ActiveMotor {
            motor: Arc::new(motor),
            model: Arc::new(model),
            selected_at,
            delay_s,
            delay_label,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &AdvisorSettings {
        &self.settings
    }

    /// The rocket.
    pub fn rocket(&self) -> &Rocket {
        &self.rocket
    }

    /// The motor catalog selections are looked up in.
    pub fn catalog(&self) -> &Catalog {
        &self.catalog
    }

    /// The motor in force (none before a selection when no default is configured).
    pub fn motor(&self) -> Option<&Motor> {
        self.motor.as_ref().map(|m| m.motor.as_ref())
    }

    /// The flight card in force (none before the first accepted card).
    pub fn flight_card(&self) -> Option<&CardInForce> {
        self.card.as_ref()
    }

    /// The verdict on the last flight card judged.
    pub fn card_verdict(&self) -> &CardVerdict {
        &self.verdict
    }

    /// The counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The last error, if any.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_ref().map(|(_, e)| e.as_str())
    }

    /// A wind sample arrived on the pad's own key (already decoded; validated here).
    pub fn on_wind(&mut self, now: Time, sample: WindSample) -> Update {
        self.on_wind_from(now, sample, WindOrigin::Pad)
    }

    /// A wind sample arrived from `origin` (already decoded and chosen by the transport's
    /// [`WindSelector`](crate::wind_source::WindSelector); validated here).
    pub fn on_wind_from(&mut self, now: Time, sample: WindSample, origin: WindOrigin) -> Update {
        self.counters.wind_received += 1;
        let valid = sample.validate();
        self.wind_sources
            .heard(origin, &sample.source, now, valid.is_ok());
        if let Err(e) = valid {
            return self.bad_input(now, Topic::Wind, &e.to_string());
        }
        self.wind_sources.used(origin, &sample.source);
        self.push_wind(now, &sample);
        self.prune(now);
        self.input_bad = false;
        self.recompute(now)
    }

    /// Several wind samples that arrived together (a burst drained at once): each is validated
    /// and enters the window as [`Advisor::on_wind`] would, then the advice is recomputed once.
    pub fn on_wind_batch(&mut self, now: Time, samples: Vec<WindSample>) -> Update {
        self.on_wind_batch_from(now, samples, WindOrigin::Pad)
    }

    /// [`Advisor::on_wind_batch`] for samples from `origin`.
    pub fn on_wind_batch_from(
        &mut self,
        now: Time,
        samples: Vec<WindSample>,
        origin: WindOrigin,
    ) -> Update {
        let mut status = None;
        let mut good = false;
        for sample in samples {
            self.counters.wind_received += 1;
            let valid = sample.validate();
            self.wind_sources
                .heard(origin, &sample.source, now, valid.is_ok());
            if let Err(e) = valid {
                status = self.bad_input(now, Topic::Wind, &e.to_string()).status;
                continue;
            }
            self.wind_sources.used(origin, &sample.source);
            self.push_wind(now, &sample);
            self.input_bad = false;
            good = true;
        }
        if !good {
            return Update {
                status,
                ..Update::default()
            };
        }
        self.prune(now);
        let mut update = self.recompute(now);
        if update.status.is_none() {
            update.status = status;
        }
        update
    }

    /// A site sample the transport's selector set aside (the pad's own wind is fresh): listed
    /// in the status's wind sources, nothing else.
    pub fn on_wind_unused(&mut self, now: Time, sample: &WindSample, origin: WindOrigin) {
        let valid = sample.validate().is_ok();
        self.wind_sources.heard(origin, &sample.source, now, valid);
    }

    /// The counts of this node's own driver of the sensor `source` publishing on `origin`'s key
    /// (bad checksums, unusable and ignored input), for the status.
    pub fn driver_counts(&mut self, origin: WindOrigin, source: &str, counts: DriverCounts) {
        self.wind_sources.driver(origin, source, counts);
    }

    /// Adds a valid sample to the window ([`WindWindow::push`]).
    fn push_wind(&mut self, now: Time, sample: &WindSample) {
        self.wind.push(
            Received(now),
            sample.speed_mps,
            sample.direction_from_deg,
            sample.gust_mps,
        );
    }

    /// Samples in the window.
    fn wind_count(&self) -> u32 {
        self.wind.count()
    }

    /// What the window holds, for the verdict's least samples and cover before GO.
    fn wind_held(&self) -> Option<WindHeld> {
        Some(WindHeld {
            samples: self.wind.count(),
            covered_s: self.wind.covered_s().unwrap_or(0.0),
        })
    }

    /// A motor selection arrived (already decoded; validated and looked up here).
    pub fn on_motor(&mut self, now: Time, selection: MotorSelection) -> Update {
        self.counters.motor_received += 1;
        if let Err(e) = selection.validate() {
            return self.bad_input(now, Topic::Motor, &e.to_string());
        }
        let allowed = &self.settings.allowed_motor_sources;
        if !allowed.is_empty() && !allowed.contains(&selection.source) {
            let msg = format!(
                "source {:?} may not select the motor (allowed: {})",
                selection.source,
                allowed.join(", ")
            );
            return self.bad_input(now, Topic::Motor, &msg);
        }
        if selection.count != 1 {
            let msg = format!(
                "count must be 1 (clusters are not supported), got {}",
                selection.count
            );
            return self.bad_input(now, Topic::Motor, &msg);
        }
        let found = self
            .catalog
            .find(&selection.motor, selection.manufacturer.as_deref())
            .cloned();
        let active = found.map_err(|e| e.to_string()).and_then(|motor| {
            let name = motor.designation.clone();
            let (delay, named) = delay_of(&selection.motor, &motor)?;
            if let Some(mount) = self.rocket.motor_mount {
                mount
                    .check(&motor.designation, motor.diameter_m, motor.length_m)
                    .map_err(|e| format!("motor: {e} of rocket {:?}", self.rocket.name))?;
            }
            self.activate(&self.rocket, motor, Some(now), delay, named.label())
                .map_err(|e| format!("motor: {name} does not fit this rocket: {e}"))
        });
        match active {
            Ok(active) => {
                self.motor = Some(active);
                self.ellipse = None;
                self.preview_landing = None;
                self.recovery = None;
                self.motor_seq = self.seq;
                self.input_bad = false;
                self.recompute(now)
            }
            Err(e) => self.bad_input(now, Topic::Motor, &e),
        }
    }

    /// A flight card arrived (already decoded; validated, loaded and looked up here). Accepted
    /// whole or not at all: a refused card leaves rocket, motor and advice as they were.
    pub fn on_flight_card(&mut self, now: Time, card: FlightCard) -> Update {
        self.counters.card_received += 1;
        // The id as sent, when it is one the status may carry (else the card is refused below).
        let card_id = if card.card_id.len() <= tipoff_msgs::flight_card::MAX_CARD_ID_LEN
            && !card.card_id.chars().any(char::is_control)
        {
            card.card_id.clone()
        } else {
            String::new()
        };
        match self.load_card(now, &card) {
            Ok((rocket, active, warnings)) => {
                self.rocket = Arc::new(rocket);
                self.motor = Some(active);
                // As for a new motor: the ellipse and the recovery tilt of the old flight no
                // longer apply.
                self.ellipse = None;
                self.preview_landing = None;
                self.recovery = None;
                self.motor_seq = self.seq;
                self.card = Some(CardInForce {
                    flyer: card.flyer.clone(),
                    rocket_file: card.rocket_file.clone(),
                    source: card.source.clone(),
                    accepted_at: now,
                    card: Arc::new(card),
                });
                self.verdict = CardVerdict {
                    card_id,
                    verdict: "accepted",
                    error: String::new(),
                    warning: warnings.join("; "),
                };
                // A card's refusal is no longer the news once a card is accepted.
                if self
                    .last_error
                    .as_ref()
                    .is_some_and(|(_, e)| e.starts_with(&format!("{}: ", Topic::Rocket)))
                {
                    self.last_error = None;
                }
                self.input_bad = false;
                let mut update = self.recompute(now);
                // The verdict at once, for the sender waiting on it.
                if update.status.is_none() {
                    update.status = Some(self.status(now));
                }
                update
            }
            Err(e) => self.refuse_card(now, card_id, &e),
        }
    }

    /// A card refused with `error`: the status names it (until a card is accepted).
    fn refuse_card(&mut self, now: Time, card_id: String, error: &str) -> Update {
        self.verdict = CardVerdict {
            card_id,
            verdict: "refused",
            error: error.to_string(),
            // The warning of the card in force stays with it.
            warning: std::mem::take(&mut self.verdict.warning),
        };
        self.bad_input(now, Topic::Rocket, error)
    }

    /// The rocket and the active motor of a card, or what is wrong with it (texts from the card
    /// escaped with `{:?}`).
    fn load_card(
        &self,
        now: Time,
        card: &FlightCard,
    ) -> Result<(Rocket, ActiveMotor, Vec<String>), String> {
        card.validate().map_err(|e| e.to_string())?;
        let allowed = &self.settings.allowed_card_sources;
        if !allowed.is_empty() && !allowed.contains(&card.source) {
            return Err(format!(
                "source {:?} may not send a flight card (allowed: {})",
                card.source,
                allowed.join(", ")
            ));
        }
        // The importer is fuzzed and returns errors; a bug must still not take the node down.
        let loaded = std::panic::catch_unwind(|| {
            crate::rocket_file::from_bytes(&card.rocket, &card.rocket_file)
        })
        .unwrap_or_else(|_| {
            Err(crate::error::Error::Config {
                file: card.rocket_file.clone(),
                message: "the rocket file's importer panicked".into(),
            })
        })
        .map_err(|e| format!("rocket_file {:?}: {e}", card.rocket_file))?;
        let rocket = loaded.rocket;
        if rocket.name.len() > MAX_CARD_ROCKET_NAME_LEN || rocket.name.chars().any(char::is_control)
        {
            return Err(format!(
                "rocket_file {:?}: the rocket's name must be at most {MAX_CARD_ROCKET_NAME_LEN}                  bytes without control characters, got {:?}",
                card.rocket_file, rocket.name
            ));
        }
        let (motor, delay, named) = if card.motor.trim().is_empty() {
            let own = rocket
                .reference_motor(&self.catalog)
                .map_err(|e| format!("motor: the rocket file's motor: {e}"))?
                .ok_or_else(|| {
                    format!(
                        "motor: the card names none and rocket_file {:?} pins none in the catalog                          (name one, e.g. C6-5)",
                        card.rocket_file
                    )
                })?;
            let delay = rocket.reference_delay_s();
            (
                own,
                delay,
                delay.map_or(NamedDelay::None, NamedDelay::Seconds),
            )
        } else {
            let found = self
                .catalog
                .find(&card.motor, card.motor_manufacturer.as_deref())
                .map_err(|e| format!("motor: {e}"))?
                .clone();
            let (delay, named) = delay_of(&card.motor, &found)?;
            (found, delay, named)
        };
        let mut warnings: Vec<String> = named.warning(&motor).into_iter().collect();
        match rocket.motor_mount {
            Some(mount) => {
                match mount.check(&motor.designation, motor.diameter_m, motor.length_m) {
                    Ok(w) => warnings.extend(w),
                    Err(e) => {
                        return Err(format!(
                            "motor: {e} of rocket {:?} (rocket_file {:?})",
                            rocket.name, card.rocket_file
                        ));
                    }
                }
            }
            None => warnings.push(format!(
                "rocket_file {:?} names no motor mount: the motor's size is not checked",
                card.rocket_file
            )),
        }
        let name = motor.designation.clone();
        let active = self
            .activate(&rocket, motor, Some(now), delay, named.label())
            .map_err(|e| format!("motor: {name} does not fit rocket {:?}: {e}", rocket.name))?;
        Ok((rocket, active, warnings))
    }

    /// A payload on `topic` could not be decoded.
    pub fn on_undecodable(&mut self, now: Time, topic: Topic, error: &str) -> Update {
        match topic {
            Topic::Wind => self.counters.wind_received += 1,
            Topic::Motor => self.counters.motor_received += 1,
            Topic::Rocket => {
                self.counters.card_received += 1;
                return self.refuse_card(now, String::new(), error);
            }
            _ => {}
        }
        self.bad_input(now, topic, error)
    }

    /// A preview was computed (by the transport's previewer, off this thread, at a bounded
    /// rate; or read back from a record): its landing ellipse, when it has one and belongs to
    /// the motor in force, becomes the field check's, and the advice is recomputed with it.
    pub fn on_preview(&mut self, now: Time, preview: &TrajectoryPreview) -> Update {
        let s = &preview.summary;
        let ellipse = LandingEllipse {
            east_m: s.ellipse_east_m,
            north_m: s.ellipse_north_m,
            semi_major_m: s.ellipse_semi_major_m,
            semi_minor_m: s.ellipse_semi_minor_m,
            major_bearing_deg: s.ellipse_major_bearing_deg,
            scale: 0.0,
            flights: s.ellipse_flights as usize,
            landed: s.ellipse_landed as usize,
        };
        let finite = [
            ellipse.east_m,
            ellipse.north_m,
            ellipse.semi_major_m,
            ellipse.semi_minor_m,
            ellipse.major_bearing_deg,
            s.landing_east_m,
            s.landing_north_m,
        ]
        .iter()
        .all(|v| v.is_finite());
        let ours = preview.advice_seq > self.motor_seq && preview.advice_seq <= self.seq;
        if ours
            && s.outcome == "landed"
            && [
                s.landing_distance_m,
                s.landing_bearing_deg,
                s.landing_east_m,
                s.landing_north_m,
            ]
            .iter()
            .all(|v| v.is_finite())
        {
            self.preview_landing = Some(tipoff_estimator::field::LandingPoint {
                east_m: s.landing_east_m,
                north_m: s.landing_north_m,
                distance_m: s.landing_distance_m,
                bearing_deg: s.landing_bearing_deg,
            });
        }
        let usable = finite
            && ellipse.landed >= MIN_LANDED
            && ellipse.semi_major_m >= 0.0
            && ellipse.semi_minor_m >= 0.0
            && s.outcome == "landed"
            && preview.advice_seq > self.motor_seq
            && preview.advice_seq <= self.seq;
        if !usable {
            return Update::default();
        }
        self.ellipse = Some(EllipseShape {
            ellipse,
            nominal_east_m: s.landing_east_m,
            nominal_north_m: s.landing_north_m,
        });
        self.take_recovery_choice(preview);
        self.recompute(now)
    }

    /// Keeps the recovery policy's tilt from a preview that searched it.
    fn take_recovery_choice(&mut self, preview: &TrajectoryPreview) {
        let s = &preview.summary;
        let finite = [
            s.recovery_tilt_deg,
            s.recovery_tilt_azimuth_deg,
            s.altitude_tilt_apogee_m,
            s.apogee_m,
        ]
        .iter()
        .all(|v| v.is_finite());
        if self.settings.landing.tilt_policy == TiltPolicy::Recovery
            && s.tilt_policy == TiltPolicy::Recovery.name()
            && finite
            && (0.0..=self.settings.limits.max_tilt_deg).contains(&s.recovery_tilt_deg)
        {
            // Which side of the wind it leans to: the azimuth is the wind heading or where the
            // wind comes from of the preview's window, which the current one is close to.
            let from = self.wind_summary().map_or(0.0, |(_, from, _)| from);
            let side = tipoff_estimator::landing::downwind_sign(from, s.recovery_tilt_azimuth_deg);
            self.recovery = Some(RecoveryChoice {
                tilt_deg: s.recovery_tilt_deg,
                tilt_azimuth_deg: s.recovery_tilt_azimuth_deg.rem_euclid(360.0),
                signed_tilt_deg: side * s.recovery_tilt_deg,
                altitude_cost_m: s.altitude_tilt_apogee_m - s.apogee_m,
            });
        }
    }

    /// The heartbeat: prune the window, turn stale advice NO-GO, and repeat advice and status.
    pub fn tick(&mut self, now: Time) -> Update {
        self.prune(now);
        let mut update = Update::default();
        if self.current.as_ref().is_some_and(|c| !c.stale) && self.wind_stale(now) {
            update.advice = self.mark_stale(now);
        }
        if update.advice.is_none() {
            update.advice = self.advice(now);
            if update.advice.is_some() {
                self.counters.advice_published += 1;
            }
        }
        update.status = Some(self.status(now));
        update
    }

    /// `on_wind` and then the advice at `now` (tests).
    #[cfg(test)]
    fn advice_after(&mut self, now: Time, sample: WindSample) -> LaunchAdvice {
        self.on_wind(now, sample);
        self.advice(now).expect("an advice")
    }

    /// The current advice with its age at `now` (what a `get` returns); none before the first.
    /// Between two heartbeats the wind may have gone stale: then the answer is already NO-GO
    /// "wind data stale", decided by the estimator's verdict like the heartbeat's.
    pub fn advice(&self, now: Time) -> Option<LaunchAdvice> {
        self.current.as_ref().map(|c| {
            let mut a = c.advice.clone();
            a.age_s = now.seconds_since(c.computed_at).max(0.0);
            if !c.stale && self.wind_stale(now) {
                let mut e = c.estimate.clone();
                e.reassess_held(&self.settings.limits, true, self.wind_held());
                a.go = e.go;
                a.reasons = e.reasons;
            }
            a
        })
    }

    /// The node's state (the status's `state`), without building the whole status.
    fn state(&self) -> NodeState {
        match &self.current {
            _ if self.input_bad => NodeState::Error,
            None => NodeState::Waiting,
            Some(c) if c.stale => NodeState::Stale,
            Some(_) => NodeState::Ok,
        }
    }

    /// The status at `now`.
    pub fn status(&self, now: Time) -> NodeStatus {
        let state = self.state();
        let (last_error_stamp, last_error) = self.last_error.clone().unwrap_or_default();
        let field = self.settings.landing.field.as_ref();
        let polygon = field
            .and_then(|f| f.polygon_m.as_deref())
            .unwrap_or_default();
        NodeStatus {
            stamp: now,
            site: self.settings.site.clone(),
            pad: self.settings.pad.clone(),
            state,
            last_error,
            last_error_stamp,
            uptime_s: now.seconds_since(self.started).max(0.0),
            advice_age_s: self
                .current
                .as_ref()
                .map_or(-1.0, |c| now.seconds_since(c.computed_at).max(0.0)),
            wind_age_s: self.wind_age_s(now).unwrap_or(-1.0),
            motor: self
                .motor
                .as_ref()
                .map(|m| m.motor.designation.clone())
                .unwrap_or_default(),
            wind_received: self.counters.wind_received,
            motor_received: self.counters.motor_received,
            bad_inputs: self.counters.bad_inputs,
            estimate_errors: self.counters.estimate_errors,
            advice_published: self.counters.advice_published,
            preview_published: self.counters.preview_published,
            // Process-wide figures, read here so both transports report them; they never
            // enter the advice.
            heap_live_bytes: crate::memory::heap_live_bytes(),
            rss_bytes: crate::memory::rss_bytes(),
            wind_sources: self.wind_sources.status(now),
            // The pad's own field, so a dashboard draws and judges each pad by its own.
            field_radius_m: field.and_then(|f| f.radius_m),
            field_polygon_east_m: polygon.iter().map(|p| p[0]).collect(),
            field_polygon_north_m: polygon.iter().map(|p| p[1]).collect(),
            site_wind_limit_mps: Some(self.settings.limits.site_wind_limit_mps),
            rocket: self.rocket.name.clone(),
            card_id: self.verdict.card_id.clone(),
            card_verdict: self.verdict.verdict.to_string(),
            card_error: self.verdict.error.clone(),
            card_warning: self.verdict.warning.clone(),
        }
    }

    /// The transport published a preview.
    pub fn preview_published(&mut self) {
        self.counters.preview_published += 1;
    }

    /// The previewer failed: kept as the last error; the advice and the state are not touched.
    pub fn preview_failed(&mut self, now: Time, error: &str) {
        self.last_error = Some((now, format!("preview: {error}")));
    }

    fn bad_input(&mut self, now: Time, topic: Topic, error: &str) -> Update {
        self.counters.bad_inputs += 1;
        self.input_bad = true;
        self.last_error = Some((now, format!("{topic}: {error}")));
        Update {
            status: Some(self.status(now)),
            ..Update::default()
        }
    }

    fn wind_age_s(&self, now: Time) -> Option<f64> {
        self.wind.age_s(Received(now))
    }

    fn wind_stale(&self, now: Time) -> bool {
        self.wind.is_stale(Received(now))
    }

    /// Drops samples received more than `span_s` ago, always keeping the newest.
    fn prune(&mut self, now: Time) {
        self.wind.prune(Received(now));
    }

    /// Mean speed, mean-vector direction (from, deg) and gust of the window ([`GustMode`]).
    fn wind_summary(&self) -> Option<(f64, f64, f64)> {
        let w = self.wind.summary()?;
        Some((w.speed_mps, w.from_deg, w.gust_mps))
    }

    /// Circular standard deviation of the window's wind direction (deg).
    fn wind_from_spread_deg(&self) -> f64 {
        self.wind.from_spread_deg()
    }

    fn recompute(&mut self, now: Time) -> Update {
        // The window as of `now` (a motor, card or preview recomputes too): its mean, gust and
        // sample count are those of the samples within the span.
        self.prune(now);
        let mut update = Update::default();
        let (Some(active), Some((speed, from_deg, gust))) =
            (self.motor.clone(), self.wind_summary())
        else {
            update.status = Some(self.status(now));
            return update;
        };
        let conditions = Conditions {
            wind_speed_mps: speed,
            wind_from_deg: from_deg,
            gust_mps: gust,
            ..self.calm_conditions()
        };
        let stale = self.wind_stale(now);
        let limits = self.settings.limits;
        // The estimator returns errors, never panics by contract; a bug must still not take the
        // pad's advice down with it, so a panic is one more estimate error.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            active.model.advise(speed, from_deg, gust)
        }));
        let mut est = match result {
            Ok(Ok(e)) => e,
            Ok(Err(e)) => return self.estimate_error(now, &e.to_string()),
            Err(_) => return self.estimate_error(now, "the estimator panicked on these inputs"),
        };
        let altitude_tilt_deg = (est.tilt_deg, est.tilt_azimuth_deg);
        // Under the recovery policy, its latest tilt (the previewer searches it at the preview's
        // rate); the landing below is flown from it, so the field check judges the tilt advised.
        if self.settings.landing.tilt_policy == TiltPolicy::Recovery
            && let Some(r) = &self.recovery
        {
            est.tilt_deg = r.tilt_deg;
            est.tilt_azimuth_deg = r.tilt_azimuth_deg;
        }
        self.predict_landing(&mut est, &active, &conditions);
        est.reassess_held(&limits, stale, self.wind_held());
        let advice = self.to_advice(now, &est, &active);
        if let Err(e) = tipoff_msgs::Message::validate(&advice) {
            return self.estimate_error(now, &format!("estimate gave {e}"));
        }
        if let Some(c) = &mut self.current
            && same_content(&c.advice, &advice)
        {
            // Same advice: keep its seq, but it is fresh again; the heartbeat repeats it.
            c.computed_at = now;
            c.advice.stamp = now;
            c.advice.wind_age_s = advice.wind_age_s;
            c.advice.motor_age_s = advice.motor_age_s;
            c.advice.wind_samples = advice.wind_samples;
            return update;
        }
        let state_before = self.state();
        self.seq += 1;
        let mut advice = advice;
        advice.seq = self.seq;
        if self.settings.preview {
            update.preview = Some(PreviewRequest {
                advice_seq: self.seq,
                site: self.settings.site.clone(),
                pad: self.settings.pad.clone(),
                rocket: Arc::clone(&self.rocket),
                motor: Arc::clone(&active.motor),
                conditions: conditions.clone(),
                limits,
                estimate: est.clone(),
                landing: LandingOptions {
                    wind_profile: self.settings.landing.wind_profile.clone(),
                    ejection_delay_s: active.delay_s,
                },
                wind_from_spread_deg: self.wind_from_spread_deg(),
                tilt_policy: self.settings.landing.tilt_policy,
                altitude_tilt_deg,
                field: self.settings.landing.field.clone(),
                shape: self.ellipse,
                recovery_in_force: self.recovery.map(|r| r.signed_tilt_deg),
                dispersion: self
                    .settings
                    .landing
                    .field
                    .as_ref()
                    .map(|_| self.settings.landing.dispersion),
            });
        }
        self.current = Some(Current {
            advice: advice.clone(),
            estimate: est,
            computed_at: now,
            stale,
        });
        self.counters.advice_published += 1;
        update.advice = Some(advice);
        let state_after = self.state();
        if state_after != state_before {
            update.status = Some(self.status(now));
        }
        update
    }

    /// Turns the current advice NO-GO "wind data stale" without calling the estimator: the
    /// stored estimate is re-assessed, so an estimator failure cannot leave a stale GO standing.
    fn mark_stale(&mut self, now: Time) -> Option<LaunchAdvice> {
        let limits = self.settings.limits;
        let held = self.wind_held();
        let cur = self.current.as_mut()?;
        cur.estimate.reassess_held(&limits, true, held);
        cur.stale = true;
        cur.computed_at = now;
        self.seq += 1;
        let a = &mut cur.advice;
        a.seq = self.seq;
        a.stamp = now;
        a.go = cur.estimate.go;
        a.reasons.clone_from(&cur.estimate.reasons);
        a.wind_age_s = self.wind.age_s(Received(now)).unwrap_or(0.0);
        self.counters.advice_published += 1;
        Some(a.clone())
    }

    fn estimate_error(&mut self, now: Time, error: &str) -> Update {
        self.counters.estimate_errors += 1;
        self.input_bad = true;
        self.last_error = Some((now, format!("estimate: {error}")));
        Update {
            status: Some(self.status(now)),
            ..Update::default()
        }
    }

    /// The 3DOF to the ground from the advised tilt in the mean wind: the landing point, and
    /// the field check when a field is configured (the verdict reads it). A failed flight (or a
    /// panic) predicts no landing, which the field check counts as outside.
    fn predict_landing(&self, est: &mut Estimate, active: &ActiveMotor, cond: &Conditions) {
        // Without a field the landing cannot change the verdict (there is no field check), so
        // the flight to the ground (≈ 0.8 ms in release, nearly all of a recompute; 24 pads on
        // 2 cores serialise it) is not flown in line: the advice carries the latest preview's
        // landing (the previewer flies the same flight at its bounded rate, for an earlier
        // advice's wind), none before the first preview. With a field it is flown at every
        // recompute, for the current wind and tilt.
        if self.settings.landing.field.is_none() {
            est.landing = self.preview_landing;
            est.landing_ellipse = None;
            est.field = None;
            return;
        }
        let options = LandingOptions {
            wind_profile: self.settings.landing.wind_profile.clone(),
            ejection_delay_s: active.delay_s,
        };
        let flown = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            tipoff_estimator::landing::predict_landing(
                &self.rocket,
                &active.motor,
                cond,
                est.tilt_deg,
                est.tilt_azimuth_deg,
                &options,
            )
        }));
        let (point, apogee) = match flown {
            Ok(Ok(x)) => x,
            _ => (None, est.apogee_m),
        };
        est.landing = point;
        // The latest ellipse, moved with the predicted landing since it was computed.
        est.landing_ellipse = match (&self.ellipse, &point) {
            (Some(k), Some(p)) => Some(k.about(p.east_m, p.north_m)),
            _ => None,
        };
        est.field = self.settings.landing.field.as_ref().map(|f| {
            tipoff_estimator::landing::check_field(
                f,
                point.as_ref(),
                est.landing_ellipse.as_ref(),
                &active.motor,
                apogee,
            )
        });
    }

    fn to_advice(&self, now: Time, e: &Estimate, active: &ActiveMotor) -> LaunchAdvice {
        LaunchAdvice {
            stamp: now,
            site: self.settings.site.clone(),
            pad: self.settings.pad.clone(),
            seq: 0,
            age_s: 0.0,
            rocket: self.rocket.name.clone(),
            motor: active.motor.designation.clone(),
            motor_manufacturer: active.motor.manufacturer.clone(),
            motor_delay: active.delay_label.clone(),
            launcher_m: e.launcher_m,
            wind_speed_mps: e.wind_speed_mps,
            wind_from_deg: e.wind_from_deg,
            gust_mps: e.gust_mps,
            wind_samples: self.wind_count(),
            wind_span_s: self.settings.span_s,
            wind_age_s: self.wind_age_s(now).unwrap_or(0.0),
            wind_source: self
                .wind_sources
                .in_use()
                .map(|(s, _)| s.to_string())
                .unwrap_or_default(),
            wind_origin: self
                .wind_sources
                .in_use()
                .map(|(_, o)| o.as_str().to_string())
                .unwrap_or_default(),
            motor_age_s: active
                .selected_at
                .map_or(-1.0, |t| now.seconds_since(t).max(0.0)),
            v_tip_mps: e.v_tip_mps,
            v_burnout_mps: e.v_burnout_mps,
            apogee_m: e.apogee_m,
            time_to_apogee_s: e.time_to_apogee_s,
            natural_freq_rad_s: e.natural_freq_rad_s,
            damping_ratio: e.damping_ratio,
            alpha_wind_rad: e.alpha_wind_rad,
            alpha_peak_rad: e.alpha_peak_rad,
            gamma_wind_rad: e.gamma_wind_rad,
            gamma_rad: e.gamma_rad,
            turn_loss_m: e.turn_loss_m,
            ymax_m: e.ymax_m,
            ymax_tilted_m: e.ymax_tilted_m,
            tilt_deg: e.tilt_deg,
            tilt_azimuth_deg: e.tilt_azimuth_deg,
            critical_wind_mps: e.critical_wind_mps,
            static_margin_cal: e.static_margin_cal,
            landing_east_m: e.landing.map_or(0.0, |p| p.east_m),
            landing_north_m: e.landing.map_or(0.0, |p| p.north_m),
            landing_distance_m: e.landing.map_or(0.0, |p| p.distance_m),
            landing_bearing_deg: e.landing.map_or(0.0, |p| p.bearing_deg),
            landing_inside_field: e.field.is_some_and(|f| f.landing_inside()),
            landing_ellipse_east_m: e.landing_ellipse.map_or(0.0, |l| l.east_m),
            landing_ellipse_north_m: e.landing_ellipse.map_or(0.0, |l| l.north_m),
            landing_ellipse_semi_major_m: e.landing_ellipse.map_or(0.0, |l| l.semi_major_m),
            landing_ellipse_semi_minor_m: e.landing_ellipse.map_or(0.0, |l| l.semi_minor_m),
            landing_ellipse_bearing_deg: e.landing_ellipse.map_or(0.0, |l| l.major_bearing_deg),
            tilt_policy: self.settings.landing.tilt_policy.name().to_string(),
            altitude_cost_m: match (self.settings.landing.tilt_policy, &self.recovery) {
                (TiltPolicy::Recovery, Some(r)) => r.altitude_cost_m,
                _ => 0.0,
            },
            go: e.go,
            reasons: e.reasons.clone(),
        }
    }
}

/// The ejection delay (s, for the flight to the ground) and its label that `name` carries for
/// `motor`, or why it is not a delay (prefixed `motor: `). A name that is the designation itself
/// (`B6-0`) keeps the delay its digits give, as before, with no label.
fn delay_of(name: &str, motor: &Motor) -> Result<(Option<f64>, NamedDelay), String> {
    let named = NamedDelay::of(name, motor).map_err(|e| format!("motor: {e}"))?;
    Ok(match named {
        NamedDelay::None => (ejection_delay_from_name(name), named),
        NamedDelay::Seconds(d) => (Some(d), named),
        NamedDelay::Plugged => (None, named),
    })
}

/// Equal advice, ignoring stamp, seq and ages.
fn same_content(a: &LaunchAdvice, b: &LaunchAdvice) -> bool {
    let strip = |x: &LaunchAdvice| LaunchAdvice {
        stamp: Time::ZERO,
        seq: 0,
        age_s: 0.0,
        wind_age_s: 0.0,
        motor_age_s: 0.0,
        ..x.clone()
    };
    strip(a) == strip(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preview::Previewer;
    use tipoff_msgs::{NodeState, TrajectorySummary};

    const ROCKET: &str = include_str!("../../config/rockets/report-validation.toml");

    fn t(s: f64) -> Time {
        Time::from_secs_f64(1_000.0 + s)
    }

    fn settings() -> AdvisorSettings {
        AdvisorSettings {
            site: "field".into(),
            pad: "pad1".into(),
            span_s: 10.0,
            staleness_s: 5.0,
            launcher_m: 1.0,
            airframe_error_rad: None,
            thrust_misalignment_rad: None,
            atmosphere: Site::default(),
            limits: Limits::default(),
            preview: true,
            allowed_motor_sources: Vec::new(),
            allowed_card_sources: Vec::new(),
            landing: LandingSettings::default(),
            gust: GustMode::default(),
        }
    }

    fn advisor_with(settings: AdvisorSettings) -> Advisor {
        let rocket = Rocket::from_toml_str(ROCKET, "report-validation.toml").expect("rocket");
        let catalog = Catalog::bundled();
        let motor = rocket
            .reference_motor(&catalog)
            .expect("motor")
            .expect("the file pins a motor");
        Advisor::new(settings, rocket, catalog, Some(motor), t(0.0)).expect("advisor")
    }

    fn advisor() -> Advisor {
        advisor_with(settings())
    }

    fn wind(speed: f64, from: f64, gust: Option<f64>) -> WindSample {
        WindSample {
            gust_mps: gust,
            ..WindSample::new(speed, from)
        }
    }

    /// `sample` received every second from `at − 3` s to `at` s: a window old enough for GO
    /// (3 s, 4 samples); the update of the last.
    fn settled(a: &mut Advisor, at: f64, sample: WindSample) -> Update {
        for dt in [3.0, 2.0, 1.0] {
            a.on_wind(t(at - dt), sample.clone());
        }
        a.on_wind(t(at), sample)
    }

    #[test]
    fn the_first_samples_after_a_start_or_an_outage_are_no_go_until_3_over_3_s() {
        let mut a = advisor();
        let young = |adv: &LaunchAdvice| {
            adv.reasons
                .iter()
                .any(|r| r.starts_with("wind window too young for a gust"))
        };
        // One sample: its gust is itself: NO-GO, with the reason.
        let first = a.advice_after(t(1.0), wind(2.0, 90.0, None));
        assert!(!first.go && young(&first), "{:?}", first.reasons);
        assert_eq!(
            first.reasons,
            ["wind window too young for a gust: 1 samples over 0.0 s (GO needs 3 over 3 s)"]
        );
        // 1 Hz: at 3 s, four samples over 3 s: GO (and not before).
        let at2 = a.advice_after(t(3.0), wind(2.0, 90.0, None));
        assert!(
            !at2.go && young(&at2),
            "2 samples over 2 s: {:?}",
            at2.reasons
        );
        let at3 = a.advice_after(t(3.5), wind(2.0, 90.0, None));
        assert!(
            !at3.go && young(&at3),
            "3 samples over 2.5 s: {:?}",
            at3.reasons
        );
        let at4 = a.advice_after(t(4.0), wind(2.0, 90.0, None));
        assert!(at4.go, "4 samples over 3 s: {:?}", at4.reasons);
        // The wind stops for longer than the span (10 s): stale; the first sample back holds
        // the window alone (the older ones aged out): NO-GO until 3 s more have come in.
        assert!(!a.tick(t(20.0)).advice.expect("stale").go);
        let back = a.advice_after(t(30.0), wind(2.0, 90.0, Some(2.5)));
        assert!(!back.go && young(&back), "{:?}", back.reasons);
        assert_eq!(back.wind_samples, 1);
        for s in [31.0, 32.0] {
            assert!(!a.advice_after(t(s), wind(2.0, 90.0, None)).go);
        }
        let again = a.advice_after(t(33.0), wind(2.0, 90.0, None));
        assert!(again.go, "{:?}", again.reasons);
    }

    #[test]
    fn no_wind_no_advice_waiting() {
        let mut a = advisor();
        assert!(a.advice(t(1.0)).is_none());
        let u = a.tick(t(1.0));
        assert!(u.advice.is_none());
        assert_eq!(u.status.expect("status").state, NodeState::Waiting);
    }

    #[test]
    fn wind_advice_tilts_downwind() {
        for (from, toward) in [(270.0, 90.0), (350.0, 170.0), (10.0, 190.0), (180.0, 0.0)] {
            let mut a = advisor();
            let u = a.on_wind(t(1.0), wind(3.0, from, None));
            let adv = u.advice.expect("advice on the first sample");
            assert!(adv.tilt_deg > 0.0, "tilt {}", adv.tilt_deg);
            assert!(
                (adv.tilt_azimuth_deg - toward).abs() < 1e-9,
                "from {from}: toward {}",
                adv.tilt_azimuth_deg
            );
            assert_eq!(adv.seq, 1);
            assert_eq!((adv.wind_speed_mps, adv.wind_samples), (3.0, 1));
            assert!(u.preview.is_some());
            assert_eq!(u.status.expect("state changed").state, NodeState::Ok);
        }
    }

    #[test]
    fn stronger_wind_more_tilt() {
        let mut a = advisor();
        let t1 = a
            .on_wind(t(1.0), wind(1.0, 0.0, None))
            .advice
            .expect("a")
            .tilt_deg;
        let mut b = advisor();
        let t3 = b
            .on_wind(t(1.0), wind(3.0, 0.0, None))
            .advice
            .expect("a")
            .tilt_deg;
        assert!(t3 > t1, "{t3} > {t1}");
    }

    #[test]
    fn window_mean_speed_vector_direction_max_gust() {
        let mut a = advisor();
        a.on_wind(t(1.0), wind(2.0, 350.0, Some(5.0)));
        let adv = a
            .on_wind(t(2.0), wind(4.0, 10.0, None))
            .advice
            .expect("advice");
        assert!((adv.wind_speed_mps - 3.0).abs() < 1e-12);
        // speed-weighted mean of 350° (2 m/s) and 10° (4 m/s): a little east of north
        let expect = (4.0 * 10f64.to_radians().sin() + 2.0 * 350f64.to_radians().sin())
            .atan2(4.0 * 10f64.to_radians().cos() + 2.0 * 350f64.to_radians().cos())
            .to_degrees();
        assert!(
            (adv.wind_from_deg - expect).abs() < 1e-9,
            "{} vs {expect}",
            adv.wind_from_deg
        );
        assert!(adv.wind_from_deg > 0.0 && adv.wind_from_deg < 10.0);
        assert_eq!(adv.gust_mps, 5.0);
        assert_eq!(adv.wind_samples, 2);
        // at 11.5 s the first sample (10.5 s old) has left the 10 s window, the second has not
        let adv = a
            .on_wind(t(11.5), wind(4.0, 10.0, None))
            .advice
            .expect("advice");
        assert_eq!((adv.wind_samples, adv.gust_mps), (2, 4.0));
    }

    #[test]
    fn advice_names_the_newest_sources_and_status_lists_every_source() {
        let mut a = advisor();
        let named = |speed: f64, source: &str| WindSample {
            source: source.into(),
            ..wind(speed, 270.0, None)
        };
        let adv = a
            .on_wind_from(t(0.0), named(2.0, "mast"), WindOrigin::Site)
            .advice
            .expect("advice");
        assert_eq!(
            (adv.wind_source.as_str(), adv.wind_origin.as_str()),
            ("mast", "site")
        );
        let adv = a
            .on_wind_from(t(0.5), named(3.0, "vane"), WindOrigin::Pad)
            .advice
            .expect("advice");
        assert_eq!(
            (adv.wind_source.as_str(), adv.wind_origin.as_str()),
            ("vane", "pad")
        );
        // A site sample set aside by the selector: listed, not used.
        a.on_wind_unused(t(0.75), &named(9.0, "mast"), WindOrigin::Site);
        // An invalid one: counted for its source, the advice unchanged.
        let u = a.on_wind_from(t(0.8), named(f64::NAN, "vane"), WindOrigin::Pad);
        assert!(u.advice.is_none());
        assert_eq!(a.advice(t(0.8)).expect("kept").wind_source, "vane");
        a.driver_counts(
            WindOrigin::Site,
            "mast",
            DriverCounts {
                bad_checksum: 4,
                ..DriverCounts::default()
            },
        );
        let st = a.status(t(1.0));
        let by = |name: &str| {
            st.wind_sources
                .iter()
                .find(|s| s.source == name)
                .unwrap_or_else(|| panic!("{name} in {st:?}"))
                .clone()
        };
        let (mast, vane) = (by("mast"), by("vane"));
        assert_eq!(
            (mast.origin.as_str(), mast.samples, mast.bad_checksum),
            ("site", 2, 4)
        );
        assert!(!mast.in_use && vane.in_use);
        assert_eq!((vane.samples, vane.invalid), (2, 1));
        assert!((mast.last_sample_age_s - 0.25).abs() < 1e-6, "{mast:?}");
        st.validate().expect("a valid status");
    }

    #[test]
    fn stale_wind_turns_no_go_then_recovers() {
        let mut a = advisor();
        let first = a
            .on_wind(t(0.0), wind(2.0, 90.0, None))
            .advice
            .expect("advice");
        assert!(!first.reasons.iter().any(|r| r == STALE_REASON));
        let u = a.tick(t(4.0));
        assert_eq!(u.advice.expect("heartbeat").seq, first.seq, "not stale yet");
        let u = a.tick(t(6.0));
        let stale = u.advice.expect("stale advice");
        assert!(!stale.go);
        assert!(
            stale.reasons.iter().any(|r| r == STALE_REASON),
            "{:?}",
            stale.reasons
        );
        assert_eq!(stale.seq, first.seq + 1);
        assert_eq!(u.status.expect("status").state, NodeState::Stale);
        // stays stale, no new seq
        assert_eq!(a.tick(t(7.0)).advice.expect("hb").seq, stale.seq);
        // fresh wind: recomputed, the stale reason is gone
        let fresh = a
            .on_wind(t(8.0), wind(2.0, 90.0, None))
            .advice
            .expect("advice");
        assert!(!fresh.reasons.iter().any(|r| r == STALE_REASON));
        assert_eq!(a.status(t(8.0)).state, NodeState::Ok);
    }

    #[test]
    fn bad_wind_named_error_advice_kept_with_age() {
        let mut a = advisor();
        let good = a
            .on_wind(t(1.0), wind(2.0, 90.0, None))
            .advice
            .expect("advice");
        for (bad, field) in [
            (
                wind(f64::NAN, 90.0, None),
                "wind: speed_mps must be finite and >= 0, got NaN",
            ),
            (
                wind(-1.0, 90.0, None),
                "wind: speed_mps must be finite and >= 0, got -1",
            ),
            (
                wind(2.0, 400.0, None),
                "wind: direction_from_deg must be <= 360 deg, got 400",
            ),
            (
                wind(2.0, 90.0, Some(f64::INFINITY)),
                "wind: gust_mps must be finite and >= 0, got inf",
            ),
        ] {
            let u = a.on_wind(t(2.0), bad);
            assert!(u.advice.is_none());
            let s = u.status.expect("status on error");
            assert_eq!(s.state, NodeState::Error);
            assert_eq!(s.last_error, field);
        }
        let c = a.counters();
        assert_eq!((c.wind_received, c.bad_inputs), (5, 4));
        let kept = a.advice(t(3.5)).expect("kept");
        assert_eq!(kept.seq, good.seq);
        assert!((kept.age_s - 2.5).abs() < 1e-6, "age {}", kept.age_s);
        assert_eq!(kept.wind_speed_mps, good.wind_speed_mps);
    }

    #[test]
    fn undecodable_counts_and_names_topic() {
        let mut a = advisor();
        let s = a
            .on_undecodable(t(1.0), Topic::Wind, "cannot decode")
            .status
            .expect("status");
        assert_eq!(s.last_error, "wind: cannot decode");
        assert_eq!((s.wind_received, s.bad_inputs), (1, 1));
    }

    #[test]
    fn motor_change_recomputes_unknown_motor_refused() {
        let mut a = advisor();
        let first = a
            .on_wind(t(1.0), wind(2.0, 90.0, None))
            .advice
            .expect("advice");
        let u = a.on_motor(t(2.0), MotorSelection::new("A8"));
        let second = u
            .advice
            .unwrap_or_else(|| panic!("recompute: {:?}", a.last_error()));
        assert_eq!(second.seq, first.seq + 1);
        assert_ne!(second.motor, first.motor);
        assert!(second.motor.starts_with("A8"), "{}", second.motor);
        assert!((second.motor_age_s - 0.0).abs() < 1e-9);
        assert!(second.v_tip_mps != first.v_tip_mps);
        let u = a.on_motor(t(3.0), MotorSelection::new("Z999"));
        assert!(u.advice.is_none());
        let s = u.status.expect("status");
        assert!(s.last_error.starts_with("motor: "), "{}", s.last_error);
        assert!(s.last_error.contains("Z999"), "{}", s.last_error);
        let u = a.on_motor(
            t(3.0),
            MotorSelection {
                count: 3,
                ..MotorSelection::new("A8")
            },
        );
        assert_eq!(
            u.status.expect("status").last_error,
            "motor: count must be 1 (clusters are not supported), got 3"
        );
        assert_eq!(a.advice(t(4.0)).expect("kept").seq, second.seq);
        assert_eq!(a.counters().bad_inputs, 2);
    }

    #[test]
    fn estimator_refusing_the_config_is_a_named_error() {
        let mut s = settings();
        s.limits.alpha_max_deg = 120.0; // the estimator refuses it
        let rocket = Rocket::from_toml_str(ROCKET, "r.toml").expect("rocket");
        let catalog = Catalog::bundled();
        let motor = rocket.reference_motor(&catalog).expect("motor");
        let e = Advisor::new(s, rocket, catalog, motor, t(0.0)).expect_err("refused");
        assert!(e.to_string().contains("alpha_max_deg"), "{e}");
    }

    #[test]
    fn same_wind_again_no_new_advice() {
        let mut a = advisor_with(AdvisorSettings {
            span_s: 0.5,
            ..settings()
        });
        let first = a
            .on_wind(t(1.0), wind(2.0, 90.0, None))
            .advice
            .expect("advice");
        let u = a.on_wind(t(2.0), wind(2.0, 90.0, None));
        assert!(
            u.advice.is_none(),
            "unchanged advice is left to the heartbeat"
        );
        assert_eq!(a.advice(t(2.0)).expect("a").seq, first.seq);
        assert_eq!(a.advice(t(2.0)).expect("a").age_s, 0.0, "but it is fresh");
    }

    #[test]
    fn landing_in_the_advice_and_a_small_field_is_no_go() {
        let mut a = advisor();
        let u = a.on_wind(t(1.0), wind(4.0, 270.0, None));
        // No field: no flight in line, the landing comes with the preview.
        assert_eq!(u.advice.expect("advice").landing_distance_m, 0.0);
        let request = u.preview.expect("preview");
        let (summary, samples) = crate::preview::SimPreviewer
            .preview(&request)
            .expect("preview");
        let msg = crate::preview::preview_message(&request, t(1.2), summary.clone(), samples);
        a.on_preview(t(1.2), &msg);
        let adv = a
            .on_wind(t(1.5), wind(4.0, 270.0, Some(4.5)))
            .advice
            .expect("advice");
        assert_eq!(adv.landing_distance_m, summary.landing_distance_m);
        // The validation rocket's streamer drifts east; no field: nothing checked.
        assert!(adv.landing_distance_m > 20.0, "{adv:?}");
        assert!(
            (adv.landing_bearing_deg - 90.0).abs() < 5.0,
            "{}",
            adv.landing_bearing_deg
        );
        assert!(!adv.landing_inside_field);
        let drift = adv.landing_distance_m;
        for (radius, inside) in [(0.5 * drift, false), (drift + 200.0, true)] {
            let mut s = settings();
            s.landing.field = Some(tipoff_estimator::field::Field::circle(radius));
            let mut b = advisor_with(s);
            let adv = b
                .on_wind(t(1.0), wind(4.0, 270.0, None))
                .advice
                .expect("advice");
            assert_eq!(adv.landing_inside_field, inside, "radius {radius}");
            let outside = adv
                .reasons
                .iter()
                .any(|r| r.starts_with("predicted landing outside the field"));
            assert_eq!(outside, !inside, "{:?}", adv.reasons);
            if !inside {
                assert!(!adv.go);
            }
        }
    }

    #[test]
    fn the_landing_ellipse_comes_back_with_the_preview_and_enters_the_field_check() {
        let mut s = settings();
        s.landing.field = Some(tipoff_estimator::field::Field::circle(2000.0));
        s.landing.dispersion.flights = 30;
        let mut a = advisor_with(s);
        let u = settled(&mut a, 1.0, wind(4.0, 270.0, Some(6.0)));
        let adv = u.advice.expect("advice");
        // No ellipse yet: NO-GO until the dispersion is in, whatever the point's margin.
        assert!(!adv.go);
        assert!(
            adv.reasons
                .contains(&tipoff_estimator::advice::LANDING_ELLIPSE_PENDING_REASON.to_string()),
            "{:?}",
            adv.reasons
        );
        assert_eq!(adv.landing_ellipse_semi_major_m, 0.0);
        // The preview the transport would run on this request, with its ellipse.
        let request = u.preview.expect("a preview is asked for");
        let d = request.dispersion.expect("a field asks for the ellipse");
        assert_eq!(d.flights, 30);
        let (summary, samples) = crate::preview::SimPreviewer
            .preview(&request)
            .expect("preview");
        assert_eq!(summary.ellipse_flights, 30);
        assert_eq!(summary.ellipse_landed, 30);
        assert!(summary.ellipse_semi_major_m > summary.ellipse_semi_minor_m);
        assert!(summary.ellipse_semi_major_m > 5.0, "{summary:?}");
        let msg = crate::preview::preview_message(&request, t(1.5), summary.clone(), samples);
        let u = a.on_preview(t(1.5), &msg);
        let adv = u.advice.expect("the advice changes with the ellipse");
        assert!(adv.go, "{:?}", adv.reasons);
        assert!(adv.landing_inside_field);
        assert_eq!(
            adv.landing_ellipse_semi_major_m,
            summary.ellipse_semi_major_m
        );
        // Same wind, same nominal landing: the ellipse is where the preview put it.
        assert!((adv.landing_ellipse_east_m - summary.ellipse_east_m).abs() < 1e-6);
        // A field that holds the point but not the ellipse: NO-GO, ellipse included.
        let tight = adv.landing_distance_m + 0.5 * summary.ellipse_semi_major_m;
        let mut s = settings();
        s.landing.field = Some(tipoff_estimator::field::Field::circle(tight));
        let mut b = advisor_with(s);
        let u = b.on_wind(t(1.0), wind(4.0, 270.0, Some(6.0)));
        let msg = TrajectoryPreview {
            advice_seq: u.advice.expect("advice").seq,
            ..msg
        };
        let adv = b.on_preview(t(1.5), &msg).advice.expect("advice");
        assert!(!adv.go);
        assert!(!adv.landing_inside_field);
        assert!(
            adv.reasons
                .iter()
                .any(|r| r.starts_with("predicted landing outside the field (ellipse included")),
            "{:?}",
            adv.reasons
        );
        // A preview of another motor's advice, or without an ellipse, is not used.
        let mut c = advisor_with(settings());
        assert!(
            c.on_preview(t(2.0), &msg).advice.is_none(),
            "no advice of that seq"
        );
        let none = TrajectoryPreview {
            summary: TrajectorySummary {
                ellipse_landed: 0,
                ..msg.summary.clone()
            },
            ..msg.clone()
        };
        assert!(b.on_preview(t(2.0), &none).advice.is_none());
    }

    #[test]
    fn recovery_policy_takes_the_previewers_tilt_and_reports_its_altitude_cost() {
        let mut s = settings();
        s.landing.field = Some(tipoff_estimator::field::Field::circle(2000.0));
        s.landing.dispersion.flights = 20;
        s.landing.tilt_policy = TiltPolicy::Recovery;
        let mut a = advisor_with(s);
        let u = settled(&mut a, 1.0, wind(4.0, 270.0, Some(5.0)));
        let first = u.advice.expect("advice");
        // Until the first search: the altitude tilt, downwind.
        assert_eq!(first.tilt_policy, "recovery");
        assert_eq!(first.tilt_azimuth_deg, 90.0);
        assert_eq!(first.altitude_cost_m, 0.0);
        let request = u.preview.expect("preview");
        assert_eq!(request.tilt_policy, TiltPolicy::Recovery);
        let (summary, samples) = crate::preview::SimPreviewer
            .preview(&request)
            .expect("preview");
        assert_eq!(summary.tilt_policy, "recovery");
        // The streamer drifts east: the most margin in a circle about the pad is the landing
        // nearest the pad, nearer than the altitude tilt's (this rocket weathercocks hard into
        // the wind: the search lands it nearest from close to vertical).
        assert!(
            summary.landing_distance_m < first.landing_distance_m,
            "{summary:?} {first:?}"
        );
        assert!(summary.recovery_tilt_deg < first.tilt_deg, "{summary:?}");
        let msg = crate::preview::preview_message(&request, t(1.5), summary.clone(), samples);
        assert_eq!(msg.tilt_deg, summary.recovery_tilt_deg);
        let adv = a.on_preview(t(1.5), &msg).advice.expect("advice");
        assert_eq!(adv.tilt_deg, summary.recovery_tilt_deg);
        assert_eq!(adv.tilt_azimuth_deg, summary.recovery_tilt_azimuth_deg);
        // The advisor flies the advised (recovery) tilt in-line: the preview's landing.
        assert!(
            (adv.landing_distance_m - summary.landing_distance_m).abs() < 1.0,
            "{adv:?}"
        );
        assert!(
            adv.altitude_cost_m > 0.0
                && adv.altitude_cost_m == summary.altitude_tilt_apogee_m - summary.apogee_m,
            "{adv:?}"
        );
        assert!(adv.go, "{:?}", adv.reasons);
    }

    #[test]
    fn strong_gust_no_go_with_reason() {
        let mut a = advisor();
        let adv = a
            .on_wind(t(1.0), wind(3.0, 90.0, Some(12.0)))
            .advice
            .expect("advice");
        assert!(!adv.go);
        assert!(
            adv.reasons.iter().any(|r| r.contains("gust")),
            "{:?}",
            adv.reasons
        );
    }

    /// 4 Hz samples of `speeds` (m/s, from 090) starting at `t0`; the last update's advice.
    fn feed_4hz(a: &mut Advisor, t0: f64, speeds: &[f64]) -> Option<LaunchAdvice> {
        let mut last = None;
        for (i, v) in speeds.iter().enumerate() {
            let u = a.on_wind(t(t0 + 0.25 * i as f64), wind(*v, 90.0, None));
            last = u.advice.or(last);
        }
        last.or_else(|| a.advice(t(t0 + 0.25 * (speeds.len() - 1) as f64)))
    }

    #[test]
    fn wmo_gust_is_the_highest_3s_running_mean_not_a_spike() {
        // 10 s window at 4 Hz: 2 m/s with one 0.25 s spike to 8 m/s.
        let mut speeds = vec![2.0; 40];
        speeds[20] = 8.0;
        let gust = |mode| {
            let mut a = advisor_with(AdvisorSettings {
                gust: mode,
                ..settings()
            });
            feed_4hz(&mut a, 1.0, &speeds).expect("advice").gust_mps
        };
        assert_eq!(gust(GustMode::Peak), 8.0);
        // The spike's 3-s mean: 11 samples at 2 m/s and itself (12 samples in 3 s at 4 Hz).
        let wmo = gust(GustMode::Wmo3s);
        let want = (11.0 * 2.0 + 8.0) / 12.0;
        assert!((wmo - want).abs() < 1e-12, "{wmo} vs {want}");

        // A gust held for 3 s counts in full.
        let mut held = vec![2.0; 40];
        held[16..28].fill(6.0);
        let mut a = advisor();
        let adv = feed_4hz(&mut a, 1.0, &held).expect("advice");
        assert!((adv.gust_mps - 6.0).abs() < 1e-12, "{}", adv.gust_mps);
        assert!(adv.gust_mps >= adv.wind_speed_mps);
    }

    #[test]
    fn wmo_gust_keeps_a_station_gust_and_slow_samples_count_whole() {
        // A station's own gust (Tempest obs_st, Ecowitt) is taken as it is.
        let mut a = advisor();
        let adv = a
            .on_wind(t(1.0), wind(2.0, 90.0, Some(4.5)))
            .advice
            .expect("advice");
        assert_eq!(adv.gust_mps, 4.5);
        // One sample every 3 s or slower averages with nothing: its speed is its gust.
        let mut a = advisor();
        a.on_wind(t(1.0), wind(2.0, 90.0, None));
        a.on_wind(t(4.0), wind(5.0, 90.0, None));
        let adv = a.advice(t(4.0)).expect("advice");
        assert_eq!(adv.gust_mps, 5.0);
        // Never below the window's mean, even for a window shorter than 3 s.
        let mut a = advisor_with(AdvisorSettings {
            span_s: 0.5,
            ..settings()
        });
        let mut speeds = vec![1.0; 12];
        speeds.extend([6.0; 2]);
        let adv = feed_4hz(&mut a, 1.0, &speeds).expect("advice");
        assert!(adv.gust_mps >= adv.wind_speed_mps, "{adv:?}");
    }
}
