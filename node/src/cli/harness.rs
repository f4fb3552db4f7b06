//! Harness commands: `tipoff pub wind|motor|rocket`, `tipoff echo advice|status|preview`,
//! `tipoff get advice|preview`. Each opens its own Zenoh session (peer, connecting to
//! `tcp/127.0.0.1:7447` unless told, multicast scouting off) and closes it when done;
//! `tipoff pub rocket --transport ros2` publishes on the pad's ROS 2 topic instead.
//!
//! `tipoff pub rocket` then waits for the node's verdict on its card: the node's status names
//! the card by the `card_id` this command set, with `card_verdict` (`accepted`, `refused`) and
//! `card_error`. A refusal, or no verdict within `--verdict-timeout-s`, exits non-zero with the
//! node's error.

use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, Subcommand, ValueEnum};
use tipoff_msgs::{
    Encoding, FlightCard, LaunchAdvice, Message, MotorSelection, NodeStatus, Topic,
    TrajectoryPreview, WindSample, keys,
};
use zenoh::Session;
use zenoh::sample::Sample;

use super::anemometer::{Transport, parse_transport};
use super::common::{ZenohArgs, parse_encoding};
use crate::transport::ros2::{self, settings::Ros2Settings};
use crate::transport::zenoh::{self as zt, Role};

/// How long `tipoff pub rocket --transport ros2` keeps its DDS writer after the publish, so that
/// a lost fragment is still resent (ros2-client has no wait for acknowledgements).
const ROS2_LINGER: Duration = Duration::from_secs(1);

/// `tipoff pub …`.
#[derive(Subcommand, Debug)]
pub enum PubCommand {
    /// Publish a wind sample (direction is where the wind blows FROM).
    Wind(PubWindArgs),
    /// Publish a motor selection.
    Motor(PubMotorArgs),
    /// Publish a flight card: the next flight's rocket file (our TOML or an OpenRocket .ork),
    /// its motor with the delay, and the flyer's name.
    Rocket(PubRocketArgs),
}

/// Arguments of `tipoff pub rocket`.
#[derive(Args, Debug)]
pub struct PubRocketArgs {
    /// The rocket file: our TOML or an OpenRocket .ork (zip, gzip or XML), at most 2 MiB. It is
    /// loaded here first, so a file the node would refuse is refused before it is sent.
    pub file: std::path::PathBuf,
    /// Motor with its ejection delay, e.g. C6-5 (default: the file's own motor and delay).
    #[arg(long)]
    pub motor: Option<String>,
    /// Manufacturer of the motor, when the name is ambiguous.
    #[arg(long)]
    pub manufacturer: Option<String>,
    /// The flyer's name.
    #[arg(long, default_value = "anonymous")]
    pub flyer: String,
    /// Source name carried in the card (a node may accept only some, `[flight_card]
    /// allowed_sources`).
    #[arg(long, default_value = "tipoff-cli")]
    pub source: String,
    /// Payload encoding: json or cdr.
    #[arg(long, default_value = "json", value_parser = parse_encoding)]
    pub encoding: Encoding,
    /// How long to wait for the node's subscriber (s).
    #[arg(long, default_value_t = 5.0)]
    pub wait_s: f64,
    /// How long to wait, after sending, for the node's verdict on the card (s): accepted, or the
    /// error it refused it with. No verdict in that time exits non-zero.
    #[arg(long, value_name = "S", default_value_t = 5.0)]
    pub verdict_timeout_s: f64,
    /// The card's id, which the node's status names with its verdict (default: one made of
    /// this process's id and the time).
    #[arg(long, value_name = "ID")]
    pub card_id: Option<String>,
    /// Where to publish: zenoh (key `tipoff/<site>/<pad>/rocket`), or ros2 (DDS, topic
    /// `/tipoff/<pad>/rocket`; `--encoding` and the Zenoh flags but `--pad` then do not apply).
    #[arg(long, default_value = "zenoh", value_parser = parse_transport)]
    pub transport: Transport,
    /// ROS 2: the DDS domain [default: ROS_DOMAIN_ID, else 0].
    #[arg(long, value_name = "ID")]
    pub ros_domain_id: Option<u16>,
    /// ROS 2: an interface address DDS may use (repeatable) [default: 127.0.0.1].
    #[arg(long = "ros-interface", value_name = "IPV4")]
    pub ros_interfaces: Vec<std::net::Ipv4Addr>,
    /// Zenoh flags.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// Publishes `card` on the pad's ROS 2 rocket topic, after waiting for the node's reader.
async fn publish_ros2_card(a: &PubRocketArgs, card: FlightCard) -> anyhow::Result<()> {
    let pad = a.zenoh.pad()?;
    let wait = seconds("--wait-s", a.wait_s)?;
    let mut settings = Ros2Settings {
        domain_id: a.ros_domain_id,
        ..Ros2Settings::default()
    };
    if !a.ros_interfaces.is_empty() {
        settings.interfaces = a.ros_interfaces.clone();
    }
    let topic = tipoff_msgs::ros2::topic(&pad, Topic::Rocket);
    let context = ros2::context(&settings)?;
    let mut node = ros2::new_node(&context, "/", "tipoff_pub_rocket")?;
    let publisher =
        ros2::tipoff_publisher::<FlightCard>(&mut node, &settings, &pad, Topic::Rocket)?;
    let status = ros2::tipoff_subscription::<NodeStatus>(
        &mut node,
        &settings,
        &pad,
        Topic::Status,
        ros2::reader_qos(Topic::Status),
    )?;
    let spinner = ros2::spawn_spinner(&mut node)?;
    let card_id = card.card_id.clone();
    let matched = tokio::time::timeout(wait, publisher.wait_for_subscription(&node))
        .await
        .is_ok();
    let result = if matched {
        match publisher.async_publish(card).await {
            Ok(()) => {
                eprintln!(
                    "published 1 {} on ROS 2 topic {topic} (domain {})",
                    FlightCard::NAME,
                    settings.domain_id()?
                );
                let status_topic = tipoff_msgs::ros2::topic(&pad, Topic::Status);
                // The writer stays while the verdict is awaited (a lost fragment is resent),
                // at least ROS2_LINGER.
                let linger = tokio::time::sleep(ROS2_LINGER);
                let verdict = await_verdict(&card_id, &status_topic, a.verdict_timeout_s, || {
                    let status = &status;
                    let status_topic = &status_topic;
                    async move {
                        match status.async_take().await {
                            Ok((s, _)) => Some(s),
                            Err(e) => {
                                eprintln!("undecodable status on {status_topic}: {e:?}");
                                None
                            }
                        }
                    }
                })
                .await;
                linger.await;
                verdict
            }
            Err(e) => Err(anyhow::anyhow!("publishing on ROS 2 topic {topic}: {e:?}")),
        }
    } else {
        Err(anyhow::anyhow!(
            "no subscriber on ROS 2 topic {topic} within {} s: is a node running on this DDS \
             domain, and reachable on --ros-interface?",
            a.wait_s
        ))
    };
    drop((publisher, status));
    drop(node);
    let _ = tokio::time::timeout(ros2::SPINNER_STOP_TIMEOUT, spinner).await;
    drop(context);
    result
}

/// The flight card of `tipoff pub rocket`, checked as the node would check its fields and its
/// rocket file (the motor is the node's catalog's business).
pub fn flight_card(a: &PubRocketArgs) -> anyhow::Result<FlightCard> {
    let path = &a.file;
    let bytes = crate::rocket_file::read_bounded(path)?;
    if bytes.len() > tipoff_msgs::flight_card::MAX_ROCKET_BYTES {
        anyhow::bail!(
            "{}: {} bytes is larger than the {}-byte limit of a flight card's rocket file",
            path.display(),
            bytes.len(),
            tipoff_msgs::flight_card::MAX_ROCKET_BYTES
        );
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    let loaded = crate::rocket_file::from_bytes(&bytes, &name)?;
    let card = FlightCard {
        stamp: zt::now(),
        flyer: a.flyer.clone(),
        rocket_file: name,
        rocket: bytes,
        motor: a.motor.clone().unwrap_or_default(),
        motor_manufacturer: a.manufacturer.clone(),
        source: a.source.clone(),
        card_id: a.card_id.clone().unwrap_or_else(new_card_id),
    };
    card.validate()?;
    eprintln!(
        "flight card: {:?} flies {:?} ({} bytes of {}) on {}",
        card.flyer,
        loaded.rocket.name,
        card.rocket.len(),
        if loaded.import.is_some() {
            ".ork"
        } else {
            "TOML"
        },
        if card.motor.is_empty() {
            "the file's own motor".to_string()
        } else {
            format!("{:?}", card.motor)
        }
    );
    Ok(card)
}

/// A card id no other sender is likely to pick: this process's id and the time (ns).
fn new_card_id() -> String {
    let t = zt::now();
    format!("pub-{}-{}{:09}", std::process::id(), t.sec, t.nanosec)
}

/// Waits up to `timeout_s` for a status naming `card_id` with a verdict, taking statuses from
/// `next` (none: an undecodable one, skipped). Accepted: Ok, printed with what the node now
/// flies; refused: the node's error; no verdict: an error naming the wait and any card error
/// the node's status showed meanwhile.
async fn await_verdict<F, Fut>(
    card_id: &str,
    status_key: &str,
    timeout_s: f64,
    mut next: F,
) -> anyhow::Result<()>
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = Option<NodeStatus>>,
{
    let wait = seconds("--verdict-timeout-s", timeout_s)?;
    let deadline = tokio::time::Instant::now() + wait;
    let mut heard: Option<NodeStatus> = None;
    loop {
        let s = match tokio::time::timeout_at(deadline, next()).await {
            Ok(Some(s)) => s,
            Ok(None) => continue,
            Err(_) => break,
        };
        if s.validate().is_err() {
            continue;
        }
        if s.card_id == card_id && !s.card_verdict.is_empty() {
            if s.card_verdict == "accepted" {
                eprintln!(
                    "card {card_id} accepted by {}/{}: rocket {:?}, motor {}",
                    s.site, s.pad, s.rocket, s.motor
                );
                if !s.card_warning.is_empty() {
                    eprintln!("warning: {}", s.card_warning);
                }
                return Ok(());
            }
            anyhow::bail!(
                "the node {}/{} refused card {card_id}: {}",
                s.site,
                s.pad,
                s.card_error
            );
        }
        heard = Some(s);
    }
    let seen = match &heard {
        None => format!("no status at all on {status_key}"),
        Some(s) if !s.card_error.is_empty() => format!(
            "its status names card {:?} ({}): {}",
            s.card_id, s.card_verdict, s.card_error
        ),
        Some(s) if s.card_verdict.is_empty() => {
            "its status shows no card verdict (a node from before verdicts?)".to_string()
        }
        Some(s) => format!("its status names card {:?} ({})", s.card_id, s.card_verdict),
    };
    anyhow::bail!("no verdict on card {card_id} within {timeout_s} s: {seen}")
}

/// Publishes `card` on the pad's Zenoh key and waits for the node's verdict on it.
async fn publish_zenoh_card(a: &PubRocketArgs, card: FlightCard) -> anyhow::Result<()> {
    let status_key = keys::key(&a.zenoh.site()?, &a.zenoh.pad()?, Topic::Status);
    let session = open_client(&a.zenoh).await?;
    // Declared before the card goes out, so the verdict cannot pass unseen.
    let status = session
        .declare_subscriber(status_key.clone())
        .await
        .map_err(|e| anyhow::anyhow!("subscribing to {status_key}: {e}"))?;
    let card_id = card.card_id.clone();
    let sent = publish_on(
        &session,
        &a.zenoh,
        Topic::Rocket,
        a.encoding,
        a.wait_s,
        vec![card],
        Duration::ZERO,
    )
    .await;
    let result = match sent {
        Ok(()) => {
            await_verdict(&card_id, &status_key, a.verdict_timeout_s, || {
                let status = &status;
                let status_key = &status_key;
                async move {
                    let sample = status.recv_async().await.ok()?;
                    match zt::decode_valid_sample::<NodeStatus>(&sample, Encoding::Json) {
                        Ok(s) => Some(s),
                        Err(e) => {
                            eprintln!("undecodable status on {status_key}: {e}");
                            None
                        }
                    }
                }
            })
            .await
        }
        Err(e) => Err(e),
    };
    drop(status);
    close(session).await?;
    result
}

/// Arguments of `tipoff pub wind`.
#[derive(Args, Debug)]
pub struct PubWindArgs {
    /// Mean wind speed (m/s).
    #[arg(long, value_name = "MPS", allow_hyphen_values = true)]
    pub speed: f64,
    /// Wind direction, where it blows FROM, degrees clockwise from north.
    #[arg(long = "from", value_name = "DEG", allow_hyphen_values = true)]
    pub from_deg: f64,
    /// Gust speed (m/s).
    #[arg(long, value_name = "MPS", allow_hyphen_values = true)]
    pub gust: Option<f64>,
    /// Source name carried in the sample.
    #[arg(long, default_value = "tipoff-cli")]
    pub source: String,
    /// Payload encoding: json or cdr.
    #[arg(long, default_value = "json", value_parser = parse_encoding)]
    pub encoding: Encoding,
    /// Publish this many samples.
    #[arg(long, default_value_t = 1)]
    pub repeat: u32,
    /// Rate of repeated samples (Hz).
    #[arg(long, default_value_t = 10.0)]
    pub rate_hz: f64,
    /// How long to wait for the node's subscriber (s).
    #[arg(long, default_value_t = 5.0)]
    pub wait_s: f64,
    /// Zenoh flags.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// Arguments of `tipoff pub motor`.
#[derive(Args, Debug)]
pub struct PubMotorArgs {
    /// Motor common name or designation, e.g. C6 or C6-5.
    pub name: String,
    /// Manufacturer, when the name is ambiguous.
    #[arg(long)]
    pub manufacturer: Option<String>,
    /// Motors in the cluster.
    #[arg(long, default_value_t = 1)]
    pub count: u8,
    /// Source name carried in the selection (a node may accept only some, `allowed_sources`).
    #[arg(long, default_value = "tipoff-cli")]
    pub source: String,
    /// Payload encoding: json or cdr.
    #[arg(long, default_value = "json", value_parser = parse_encoding)]
    pub encoding: Encoding,
    /// How long to wait for the node's subscriber (s).
    #[arg(long, default_value_t = 5.0)]
    pub wait_s: f64,
    /// Zenoh flags.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// What `echo` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum EchoTopic {
    /// Launch advice.
    Advice,
    /// Node status.
    Status,
    /// 3DOF previews.
    Preview,
}

/// Arguments of `tipoff echo`.
#[derive(Args, Debug)]
pub struct EchoArgs {
    /// The topic.
    #[arg(value_enum)]
    pub topic: EchoTopic,
    /// Print each message as one line of JSON.
    #[arg(long)]
    pub json: bool,
    /// Every pad of the site (`tipoff/<site>/*/<topic>`).
    #[arg(long)]
    pub all_pads: bool,
    /// Exit after this many messages.
    #[arg(long, value_name = "N")]
    pub count: Option<u64>,
    /// Give up after this many seconds (an error when --count was not reached).
    #[arg(long, value_name = "SECONDS")]
    pub timeout_s: Option<f64>,
    /// Zenoh flags.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// What `get` asks for.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GetTopic {
    /// The latest launch advice.
    Advice,
    /// The latest 3DOF preview.
    Preview,
}

/// Arguments of `tipoff get`.
#[derive(Args, Debug)]
pub struct GetArgs {
    /// The topic.
    #[arg(value_enum)]
    pub topic: GetTopic,
    /// Print each reply as one line of JSON.
    #[arg(long)]
    pub json: bool,
    /// Every pad of the site.
    #[arg(long)]
    pub all_pads: bool,
    /// How long to wait for replies (s).
    #[arg(long, default_value_t = 3.0)]
    pub timeout_s: f64,
    /// Zenoh flags.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

fn seconds(flag: &str, v: f64) -> anyhow::Result<Duration> {
    if v.is_finite() && v > 0.0 {
        Ok(Duration::from_secs_f64(v))
    } else {
        anyhow::bail!("{flag} must be > 0 s, got {v}")
    }
}

async fn open_client(z: &ZenohArgs) -> anyhow::Result<Session> {
    Ok(zt::open(&z.settings(), Role::Client).await?)
}

async fn close(session: Session) -> anyhow::Result<()> {
    session
        .close()
        .await
        .map_err(|e| anyhow::anyhow!("closing the session: {e}"))
}

/// Publishes `msgs` on `key`, after waiting for a subscriber.
async fn publish<T: Message>(
    z: &ZenohArgs,
    topic: Topic,
    encoding: Encoding,
    wait_s: f64,
    msgs: Vec<T>,
    period: Duration,
) -> anyhow::Result<()> {
    let session = open_client(z).await?;
    let sent = publish_on(&session, z, topic, encoding, wait_s, msgs, period).await;
    close(session).await?;
    sent
}

/// [`publish`] on an open session.
async fn publish_on<T: Message>(
    session: &Session,
    z: &ZenohArgs,
    topic: Topic,
    encoding: Encoding,
    wait_s: f64,
    msgs: Vec<T>,
    period: Duration,
) -> anyhow::Result<()> {
    let key = keys::key(&z.site()?, &z.pad()?, topic);
    let wait = seconds("--wait-s", wait_s)?;
    let publisher = zt::declare_publisher::<T>(session, key.clone(), encoding).await?;
    if !zt::wait_for_subscriber(&publisher, wait).await {
        anyhow::bail!(
            "no subscriber on {key} within {wait_s} s: is a node running, and reachable with --connect?"
        );
    }
    let n = msgs.len();
    for (i, m) in msgs.into_iter().enumerate() {
        let bytes = encoding.encode(&m)?;
        publisher
            .put(bytes)
            .await
            .map_err(|e| anyhow::anyhow!("publishing on {key}: {e}"))?;
        if i + 1 < n {
            tokio::time::sleep(period).await;
        }
    }
    eprintln!("published {n} {} on {key} as {encoding}", T::NAME);
    Ok(())
}

/// Runs `tipoff pub …`.
pub fn run_pub(cmd: PubCommand) -> anyhow::Result<ExitCode> {
    super::runtime()?.block_on(async move {
        match cmd {
            PubCommand::Wind(a) => {
                let period =
                    Duration::from_secs_f64(1.0 / seconds("--rate-hz", a.rate_hz)?.as_secs_f64());
                let msgs = (0..a.repeat.max(1))
                    .map(|_| WindSample {
                        stamp: zt::now(),
                        speed_mps: a.speed,
                        direction_from_deg: a.from_deg,
                        gust_mps: a.gust,
                        source: a.source.clone(),
                    })
                    .collect();
                publish(&a.zenoh, Topic::Wind, a.encoding, a.wait_s, msgs, period).await
            }
            PubCommand::Rocket(a) => {
                let card = flight_card(&a)?;
                if a.transport == Transport::Ros2 {
                    return publish_ros2_card(&a, card).await;
                }
                publish_zenoh_card(&a, card).await
            }
            PubCommand::Motor(a) => {
                let m = MotorSelection {
                    stamp: zt::now(),
                    motor: a.name,
                    manufacturer: a.manufacturer,
                    count: a.count,
                    source: a.source,
                };
                publish(
                    &a.zenoh,
                    Topic::Motor,
                    a.encoding,
                    a.wait_s,
                    vec![m],
                    Duration::ZERO,
                )
                .await
            }
        }
    })?;
    Ok(ExitCode::SUCCESS)
}

/// A one-line summary of an advice.
pub fn advice_line(a: &LaunchAdvice) -> String {
    format!(
        "{}/{} #{} {} tilt {:.2} deg toward {:.1} deg | wind {:.2} m/s from {:.1} deg, gust {:.2} m/s ({} samples, {:.1} s old) | critical {:.2} m/s | motor {} | age {:.1} s{}",
        a.site,
        a.pad,
        a.seq,
        if a.go { "GO" } else { "NO-GO" },
        a.tilt_deg,
        a.tilt_azimuth_deg,
        a.wind_speed_mps,
        a.wind_from_deg,
        a.gust_mps,
        a.wind_samples,
        a.wind_age_s,
        a.critical_wind_mps,
        motor_with_delay(a),
        a.age_s,
        if a.reasons.is_empty() {
            String::new()
        } else {
            format!(" | {}", a.reasons.join("; "))
        }
    )
}

/// An age of the status in words: the message's -1 (or any negative or non-finite value) is
/// "no WHAT yet", not an age.
fn age_words(age_s: f64, what: &str) -> String {
    if age_s.is_finite() && age_s >= 0.0 {
        format!("{what} age {age_s:.1} s")
    } else {
        format!("no {what} yet")
    }
}

/// The advice's motor as a flyer names it, with its delay: `C6-5`, `H669N-P`, `C6`.
pub fn motor_with_delay(a: &LaunchAdvice) -> String {
    if a.motor_delay.is_empty() {
        a.motor.clone()
    } else {
        format!("{}-{}", a.motor, a.motor_delay)
    }
}

/// A one-line summary of a status.
pub fn status_line(s: &NodeStatus) -> String {
    format!(
        "{}/{} {} | motor {} | {} | {} | wind {} motor {} bad {} estimate errors {} advice {} preview {} | heap {:.1} MiB rss {:.1} MiB{}",
        s.site,
        s.pad,
        s.state,
        s.motor,
        age_words(s.wind_age_s, "wind"),
        age_words(s.advice_age_s, "advice"),
        s.wind_received,
        s.motor_received,
        s.bad_inputs,
        s.estimate_errors,
        s.advice_published,
        s.preview_published,
        s.heap_live_bytes as f64 / 1_048_576.0,
        s.rss_bytes as f64 / 1_048_576.0,
        if s.last_error.is_empty() {
            String::new()
        } else {
            format!(" | last error: {}", s.last_error)
        }
    ) + &card_verdict_text(s)
}

/// The status's verdict on the last flight card, ` | card ID accepted` or ` | card ID refused:
/// ERROR`; empty before the first card.
fn card_verdict_text(s: &NodeStatus) -> String {
    if s.card_verdict.is_empty() {
        return String::new();
    }
    let mut t = format!(" | card {:?} {}", s.card_id, s.card_verdict);
    if !s.card_error.is_empty() {
        t += &format!(": {}", s.card_error);
    }
    if !s.card_warning.is_empty() {
        t += &format!(" (warning: {})", s.card_warning);
    }
    t
}

/// A one-line summary of a preview.
pub fn preview_line(p: &TrajectoryPreview) -> String {
    let s = &p.summary;
    format!(
        "{}/{} preview of #{} | tilt {:.2} deg toward {:.1} deg | apogee {:.1} m at {:.2} s, {:.1} m downrange | tip-off {:.2} m/s | peak alpha {:.2} deg | {} samples, {}",
        p.site,
        p.pad,
        p.advice_seq,
        p.tilt_deg,
        p.tilt_azimuth_deg,
        s.apogee_m,
        s.time_to_apogee_s,
        s.downrange_m,
        s.v_tip_mps,
        s.alpha_peak_rad.to_degrees(),
        p.samples.len(),
        s.outcome
    )
}

/// Decodes a sample as `T` and renders it as a line (JSON or summary).
fn render<T: Message>(
    sample: &Sample,
    json: bool,
    line: fn(&T) -> String,
) -> Result<String, String> {
    let msg: T = zt::decode_valid_sample(sample, Encoding::Json).map_err(|e| e.to_string())?;
    if json {
        serde_json::to_string(&msg).map_err(|e| e.to_string())
    } else {
        Ok(line(&msg))
    }
}

fn render_topic(topic: EchoTopic, sample: &Sample, json: bool) -> Result<String, String> {
    match topic {
        EchoTopic::Advice => render::<LaunchAdvice>(sample, json, advice_line),
        EchoTopic::Status => render::<NodeStatus>(sample, json, status_line),
        EchoTopic::Preview => render::<TrajectoryPreview>(sample, json, preview_line),
    }
}

fn topic_key(z: &ZenohArgs, all_pads: bool, topic: Topic) -> anyhow::Result<String> {
    let site = z.site()?;
    Ok(if all_pads {
        keys::all_pads(&site, topic)
    } else {
        keys::key(&site, &z.pad()?, topic)
    })
}

/// Runs `tipoff echo …`.
pub fn run_echo(a: EchoArgs) -> anyhow::Result<ExitCode> {
    let topic = match a.topic {
        EchoTopic::Advice => Topic::Advice,
        EchoTopic::Status => Topic::Status,
        EchoTopic::Preview => Topic::Preview,
    };
    let key = topic_key(&a.zenoh, a.all_pads, topic)?;
    let timeout = a.timeout_s.map(|t| seconds("--timeout-s", t)).transpose()?;
    super::runtime()?.block_on(async move {
        let session = open_client(&a.zenoh).await?;
        let sub = session
            .declare_subscriber(key.clone())
            .await
            .map_err(|e| anyhow::anyhow!("subscribing to {key}: {e}"))?;
        eprintln!("listening on {key}");
        let deadline = timeout.map(|t| tokio::time::Instant::now() + t);
        let mut seen = 0u64;
        let stop = super::common::shutdown_signal(None);
        tokio::pin!(stop);
        let outcome = loop {
            if a.count.is_some_and(|n| seen >= n) {
                break Ok(());
            }
            let sleep = async {
                match deadline {
                    Some(d) => tokio::time::sleep_until(d).await,
                    None => std::future::pending().await,
                }
            };
            tokio::select! {
                _ = &mut stop => break Ok(()),
                _ = sleep => break match a.count {
                    Some(n) => Err(anyhow::anyhow!("timed out after {seen} of {n} messages on {key}")),
                    None => Ok(()),
                },
                s = sub.recv_async() => {
                    let Ok(s) = s else { break Ok(()) };
                    seen += 1;
                    match render_topic(a.topic, &s, a.json) {
                        Ok(line) => println!("{line}"),
                        Err(e) => eprintln!("{}: {e}", s.key_expr()),
                    }
                }
            }
        };
        drop(sub);
        close(session).await?;
        outcome
    })?;
    Ok(ExitCode::SUCCESS)
}

/// Runs `tipoff get …`: prints every reply; fails when none is a message.
pub fn run_get(a: GetArgs) -> anyhow::Result<ExitCode> {
    let topic = match a.topic {
        GetTopic::Advice => Topic::Advice,
        GetTopic::Preview => Topic::Preview,
    };
    let echo_topic = match a.topic {
        GetTopic::Advice => EchoTopic::Advice,
        GetTopic::Preview => EchoTopic::Preview,
    };
    let key = topic_key(&a.zenoh, a.all_pads, topic)?;
    let timeout = seconds("--timeout-s", a.timeout_s)?;
    let query_key = key.clone();
    let ok = super::runtime()?.block_on(async move {
        let key = query_key;
        let session = open_client(&a.zenoh).await?;
        // Wait until a route to the key exists (the session has just connected).
        let deadline = tokio::time::Instant::now() + timeout;
        let mut ok = 0;
        let mut errors = Vec::new();
        while ok == 0 && tokio::time::Instant::now() < deadline {
            let replies = session
                .get(key.clone())
                .timeout(deadline.saturating_duration_since(tokio::time::Instant::now()))
                .await
                .map_err(|e| anyhow::anyhow!("querying {key}: {e}"))?;
            let mut any = false;
            while let Ok(reply) = replies.recv_async().await {
                any = true;
                match reply.result() {
                    Ok(sample) => match render_topic(echo_topic, sample, a.json) {
                        Ok(line) => {
                            println!("{line}");
                            ok += 1;
                        }
                        Err(e) => errors.push(format!("{}: {e}", sample.key_expr())),
                    },
                    Err(e) => {
                        errors.push(String::from_utf8_lossy(&e.payload().to_bytes()).into_owned())
                    }
                }
            }
            if any {
                break;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        for e in &errors {
            eprintln!("{key}: {e}");
        }
        close(session).await?;
        anyhow::Ok(ok)
    })?;
    if ok == 0 {
        anyhow::bail!(
            "no {} from {key}",
            match a.topic {
                GetTopic::Advice => "advice",
                GetTopic::Preview => "preview",
            }
        );
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_line_says_no_wind_yet_instead_of_a_negative_age() {
        let waiting = NodeStatus {
            site: "field".into(),
            pad: "pad1".into(),
            wind_age_s: -1.0,
            advice_age_s: -1.0,
            ..NodeStatus::default()
        };
        let line = status_line(&waiting);
        assert!(line.contains("| no wind yet |"), "{line}");
        assert!(line.contains("| no advice yet |"), "{line}");
        assert!(!line.contains("-1.0"), "{line}");
        let fresh = NodeStatus {
            wind_age_s: 0.3,
            advice_age_s: 0.0,
            ..waiting
        };
        let line = status_line(&fresh);
        assert!(
            line.contains("| wind age 0.3 s | advice age 0.0 s |"),
            "{line}"
        );
    }
}
