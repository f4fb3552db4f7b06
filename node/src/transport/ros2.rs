//! The node on ROS 2: a ros2-client node over DDS (RustDDS), attached to the node's Zenoh
//! session so that one advisor serves Zenoh and ROS 2 alike.
//!
//! # Topics and types
//! `/tipoff/<pad>/{wind,motor,rocket}` and the site's wind `/tipoff/wind` (the field's
//! anemometer, for every pad; a fresh pad wind wins over it) in,
//! `/tipoff/<pad>/{advice,preview,status}` out (each renamable
//! with `[ros2] remap` or `--ros-args -r from:=to`), of types `tipoff_msgs/msg/<Name>` (DDS
//! `tipoff_msgs::msg::dds_::<Name>_` on `rt/tipoff/<pad>/<topic>`), CDR as rosidl lays it out.
//! Optionally a plain anemometer driver's `geometry_msgs/msg/Vector3Stamped` or
//! `std_msgs/msg/Float64` topic (see [`anemometer`]).
//!
//! # QoS
//! Writers use the named constructors of [`tipoff_msgs::ros2::Qos`] through [`writer_qos`]:
//! advice, preview and status reliable, transient-local, keep-last 1 (a dashboard that starts
//! late gets the last one at once); readers use [`reader_qos`]: wind best-effort keep-last 10,
//! motor and rocket (flight cards) reliable, all volatile, so any ordinary writer (`ros2 topic pub`'s reliable volatile
//! default, a best-effort sensor driver for wind) matches.
//!
//! # How it joins the advisor
//! The node's Zenoh session is its in-process bus. A ROS 2 input is re-encoded as CDR and put on
//! the pad's Zenoh input key, where the node's own subscriber hands it to the advisor exactly as
//! a Zenoh input; the node's outputs are taken from its Zenoh output keys and published on ROS 2.
//! With `transport = "ros2"` that session listens on an ephemeral loopback port only, so nothing
//! but DDS is visible from outside. An input that DDS cannot deserialize is reported to the
//! advisor directly (as undecodable, naming the topic).
//!
//! # Network
//! The DDS participant advertises and multicasts only on `[ros2] interfaces` (default
//! `127.0.0.1`); same-host peers are also found through RustDDS's loopback discovery.
//!
//! # Shutdown
//! [`Ros2Bridge::stop`] stops the tasks, drops the node (its spinner ends and peers see it
//! leave), then the context.

pub mod anemometer;
pub mod settings;

/// The ros2-client crate, at the version the node uses (for tools and tests of the ROS 2 side).
pub use ros2_client;

use std::net::IpAddr;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use ros2_client::dds::rustdds::{self, DomainParticipantBuilder};
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions as RosNodeOptions, Publisher,
    QosProfile, Subscription,
};
use serde::Serialize;
use serde::de::DeserializeOwned;
use tokio::sync::watch;
use tokio::task::JoinHandle;
use tracing::{debug, info, warn};
use zenoh::Session;

use tipoff_msgs::ros2::{self as names, Qos};
use tipoff_msgs::{
    Encoding, FlightCard, LaunchAdvice, Message, MotorSelection, NodeStatus, Topic,
    TrajectoryPreview, WindSample, keys,
};

use self::anemometer::{Float64, Vector3Stamped};
use self::settings::{AnemometerType, Ros2Settings};
use crate::advisor::Advisor;
use crate::config::NodeConfig;
use crate::error::{Error, Result};
use crate::transport::zenoh as zt;

/// How long a reliable publish waits for room in the send window.
pub const PUBLISH_WAIT: Duration = Duration::from_millis(100);
/// How long [`Ros2Bridge::stop`] waits for the spinner after the node is dropped.
pub const SPINNER_STOP_TIMEOUT: Duration = Duration::from_secs(2);

fn ros_err(doing: &str, e: impl std::fmt::Debug) -> Error {
    Error::Ros2(format!("{doing}: {e:?}"))
}

/// The ros2-client profile of one of our QoS choices (keep-last, no deadline or lifespan).
pub fn qos_profile(q: Qos) -> QosProfile {
    let reliability = match q.reliability {
        names::Reliability::Reliable => Reliability::Reliable {
            when_full: WhenFull::Wait(PUBLISH_WAIT),
        },
        names::Reliability::BestEffort => Reliability::BestEffort,
    };
    let durability = match q.durability {
        names::Durability::TransientLocal => Durability::TransientLocal,
        names::Durability::Volatile => Durability::Volatile,
    };
    QosProfile::subscription_default()
        .reliability(reliability)
        .durability(durability)
        .history(History::KeepLast {
            depth: q.depth as usize,
        })
}

/// QoS of the node's writer on `topic`: [`Qos::of`].
pub fn writer_qos(topic: Topic) -> QosProfile {
    qos_profile(Qos::of(topic))
}

/// QoS of the node's reader on `topic`: [`Qos::of`], volatile, so that no writer's durability is
/// too weak for it (DDS matches a reader only with writers offering at least what it requests).
pub fn reader_qos(topic: Topic) -> QosProfile {
    qos_profile(Qos::of(topic)).durability(Durability::Volatile)
}

/// QoS of the anemometer reader: sensor data, best effort, keep-last 10, volatile.
pub fn anemometer_qos() -> QosProfile {
    qos_profile(Qos::sensor())
}

/// A DDS context on `settings`' domain, restricted to `settings.interfaces`.
pub fn context(settings: &Ros2Settings) -> Result<Context> {
    let domain = settings.domain_id()?;
    let participant = DomainParticipantBuilder::new(domain)
        .with_only_networks(settings.interfaces.iter().copied().map(IpAddr::V4))
        .build()
        .map_err(|e| {
            ros_err(
                &format!("creating the DDS participant on domain {domain}"),
                e,
            )
        })?;
    Context::from_domain_participant(participant)
        .map_err(|e| ros_err("creating the ROS 2 context", e))
}

/// A DDS topic for a message of package `package`, type `type_name`, under its remapped name.
pub fn topic(
    node: &mut Node,
    settings: &Ros2Settings,
    name: &str,
    package: &str,
    type_name: &str,
    qos: &QosProfile,
) -> Result<rustdds::Topic> {
    let name = settings.remapped(name);
    let parsed = Name::parse(name).map_err(|e| ros_err(&format!("topic name {name}"), e))?;
    node.create_topic(&parsed, MessageTypeName::new(package, type_name), qos)
        .map_err(|e| ros_err(&format!("creating topic {name}"), e))
}

/// A ROS 2 node of its own context: the test side, or a tool (a publisher of wind, a viewer of
/// advice) talking to a tipoff node. Drop the node before the context.
pub fn new_node(context: &Context, namespace: &str, name: &str) -> Result<Node> {
    let node_name = NodeName::new(namespace, name)
        .map_err(|e| ros_err(&format!("node name {namespace} {name}"), e))?;
    context
        .new_node(node_name, RosNodeOptions::new())
        .map_err(|e| ros_err(&format!("creating node {name}"), e))
}

/// A publisher of a tipoff message on `/tipoff/<pad>/<topic>` with [`writer_qos`].
pub fn tipoff_publisher<T: Message>(
    node: &mut Node,
    settings: &Ros2Settings,
    pad: &str,
    t: Topic,
) -> Result<Publisher<T>> {
    let qos = writer_qos(t);
    let dds = topic(
        node,
        settings,
        &names::topic(pad, t),
        names::PACKAGE,
        T::NAME,
        &qos,
    )?;
    node.create_publisher::<T>(&dds, Some(qos))
        .map_err(|e| ros_err(&format!("creating the {t} publisher"), e))
}

/// The topic of `pad`'s wind: `/tipoff/<pad>/wind`, or the site's `/tipoff/wind` for none.
pub fn wind_topic(pad: Option<&str>) -> String {
    pad.map_or_else(
        || names::SITE_WIND_TOPIC.to_string(),
        |p| names::topic(p, Topic::Wind),
    )
}

/// A publisher of wind on [`wind_topic`] (sensor QoS: best effort, keep-last 10), as
/// `tipoff anemometer --transport ros2` publishes.
pub fn wind_publisher(
    node: &mut Node,
    settings: &Ros2Settings,
    pad: Option<&str>,
) -> Result<Publisher<WindSample>> {
    let qos = writer_qos(Topic::Wind);
    let dds = topic(
        node,
        settings,
        &wind_topic(pad),
        names::PACKAGE,
        WindSample::NAME,
        &qos,
    )?;
    node.create_publisher::<WindSample>(&dds, Some(qos))
        .map_err(|e| ros_err("creating the wind publisher", e))
}

/// A subscription to a tipoff message on `/tipoff/<pad>/<topic>` with QoS `qos`.
pub fn tipoff_subscription<T: Message>(
    node: &mut Node,
    settings: &Ros2Settings,
    pad: &str,
    t: Topic,
    qos: QosProfile,
) -> Result<Subscription<T>> {
    let dds = topic(
        node,
        settings,
        &names::topic(pad, t),
        names::PACKAGE,
        T::NAME,
        &qos,
    )?;
    node.create_subscription::<T>(&dds, Some(qos))
        .map_err(|e| ros_err(&format!("creating the {t} subscription"), e))
}

/// The spinner of `node`, spawned on the runtime (it runs until the node is dropped).
pub fn spawn_spinner(node: &mut Node) -> Result<JoinHandle<()>> {
    let spinner = node
        .spinner()
        .map_err(|e| ros_err("creating the spinner", e))?;
    Ok(tokio::spawn(async move {
        if let Err(e) = spinner.spin().await {
            warn!(error = ?e, "ROS 2 spinner stopped with an error");
        }
    }))
}

fn lock(advisor: &Mutex<Advisor>) -> std::sync::MutexGuard<'_, Advisor> {
    // The advisor is pure and never panics while locked; a poisoned lock still holds valid state.
    advisor.lock().unwrap_or_else(|p| p.into_inner())
}

/// The ROS 2 side of a running node.
pub struct Ros2Bridge {
    stop: watch::Sender<bool>,
    tasks: Vec<JoinHandle<()>>,
    spinner: JoinHandle<()>,
    node: Option<Node>,
    context: Option<Context>,
    fully_qualified_name: String,
    domain_id: u16,
}

impl std::fmt::Debug for Ros2Bridge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ros2Bridge")
            .field("node", &self.fully_qualified_name)
            .field("domain_id", &self.domain_id)
            .field("tasks", &self.tasks.len())
            .finish_non_exhaustive()
    }
}

impl Ros2Bridge {
    /// The node's fully qualified name, e.g. `/tipoff_pad1`.
    pub fn fully_qualified_name(&self) -> &str {
        &self.fully_qualified_name
    }

    /// The DDS domain.
    pub fn domain_id(&self) -> u16 {
        self.domain_id
    }

    /// Stops the tasks, then drops the node (peers see it leave) and the context.
    pub async fn stop(mut self) {
        let _ = self.stop.send(true);
        for task in self.tasks.drain(..) {
            if let Err(e) = task.await {
                warn!(error = %e, "a ROS 2 task failed");
            }
        }
        drop(self.node.take());
        if tokio::time::timeout(SPINNER_STOP_TIMEOUT, &mut self.spinner)
            .await
            .is_err()
        {
            warn!("the ROS 2 spinner did not stop in time; aborting it");
            self.spinner.abort();
        }
        drop(self.context.take());
        info!(node = %self.fully_qualified_name, "ROS 2 node stopped");
    }
}

/// Starts the ROS 2 side of a node: its DDS node, and the tasks that carry inputs to the Zenoh
/// session `session` (the node's) and outputs from it.
pub async fn start(
    config: &NodeConfig,
    session: &Session,
    advisor: Arc<Mutex<Advisor>>,
) -> Result<Ros2Bridge> {
    let s = &config.ros2;
    let (site, pad) = (config.site.as_str(), config.pad.as_str());
    let domain_id = s.domain_id()?;
    let context = context(s)?;
    let mut node = new_node(&context, &s.namespace, &s.node_name(pad))?;
    let fully_qualified_name = node.fully_qualified_name();

    let wind_sub =
        tipoff_subscription::<WindSample>(&mut node, s, pad, Topic::Wind, reader_qos(Topic::Wind))?;
    let site_wind_sub = {
        let qos = reader_qos(Topic::Wind);
        let dds = topic(
            &mut node,
            s,
            names::SITE_WIND_TOPIC,
            names::PACKAGE,
            WindSample::NAME,
            &qos,
        )?;
        node.create_subscription::<WindSample>(&dds, Some(qos))
            .map_err(|e| ros_err("creating the site wind subscription", e))?
    };
    let motor_sub = tipoff_subscription::<MotorSelection>(
        &mut node,
        s,
        pad,
        Topic::Motor,
        reader_qos(Topic::Motor),
    )?;
    let card_sub = tipoff_subscription::<FlightCard>(
        &mut node,
        s,
        pad,
        Topic::Rocket,
        reader_qos(Topic::Rocket),
    )?;
    let advice_pub = tipoff_publisher::<LaunchAdvice>(&mut node, s, pad, Topic::Advice)?;
    let preview_pub = tipoff_publisher::<TrajectoryPreview>(&mut node, s, pad, Topic::Preview)?;
    let status_pub = tipoff_publisher::<NodeStatus>(&mut node, s, pad, Topic::Status)?;

    let (stop, stop_rx) = watch::channel(false);
    let wind_key = keys::key(site, pad, Topic::Wind);
    let motor_key = keys::key(site, pad, Topic::Motor);
    let wind_zpub =
        zt::declare_publisher::<WindSample>(session, wind_key.clone(), Encoding::Cdr).await?;
    let wind_zpub = Arc::new(wind_zpub);
    let motor_zpub =
        zt::declare_publisher::<MotorSelection>(session, motor_key, Encoding::Cdr).await?;
    let site_wind_zpub =
        zt::declare_publisher::<WindSample>(session, keys::site_wind(site), Encoding::Cdr).await?;
    let card_zpub = zt::declare_publisher::<FlightCard>(
        session,
        keys::key(site, pad, Topic::Rocket),
        Encoding::Cdr,
    )
    .await?;

    let mut tasks = vec![
        spawn_input(
            wind_sub,
            Arc::clone(&wind_zpub),
            stop_rx.clone(),
            Arc::clone(&advisor),
            Topic::Wind,
            |w| w,
        ),
        // The site's wind onto the site key: the node's selector takes it while its pad's own
        // wind is not fresh.
        spawn_input(
            site_wind_sub,
            Arc::new(site_wind_zpub),
            stop_rx.clone(),
            Arc::clone(&advisor),
            Topic::Wind,
            |w| w,
        ),
        spawn_input(
            motor_sub,
            Arc::new(motor_zpub),
            stop_rx.clone(),
            Arc::clone(&advisor),
            Topic::Motor,
            |m| m,
        ),
        spawn_input(
            card_sub,
            Arc::new(card_zpub),
            stop_rx.clone(),
            Arc::clone(&advisor),
            Topic::Rocket,
            |c| c,
        ),
    ];

    if let Some(a) = &s.anemometer {
        let qos = anemometer_qos();
        let source = a.source.clone();
        let task = match a.msg_type {
            AnemometerType::Vector3Stamped => {
                let t = topic(
                    &mut node,
                    s,
                    &a.topic,
                    "geometry_msgs",
                    "Vector3Stamped",
                    &qos,
                )?;
                let sub = node
                    .create_subscription::<Vector3Stamped>(&t, Some(qos))
                    .map_err(|e| ros_err("creating the anemometer subscription", e))?;
                spawn_input(
                    sub,
                    Arc::clone(&wind_zpub),
                    stop_rx.clone(),
                    Arc::clone(&advisor),
                    Topic::Wind,
                    move |v| anemometer::from_vector3_stamped(&v, &source),
                )
            }
            AnemometerType::Float64 => {
                let direction = a
                    .direction_from_deg
                    .expect("validated: Float64 anemometers have a direction");
                let t = topic(&mut node, s, &a.topic, "std_msgs", "Float64", &qos)?;
                let sub = node
                    .create_subscription::<Float64>(&t, Some(qos))
                    .map_err(|e| ros_err("creating the anemometer subscription", e))?;
                spawn_input(
                    sub,
                    Arc::clone(&wind_zpub),
                    stop_rx.clone(),
                    Arc::clone(&advisor),
                    Topic::Wind,
                    move |f| anemometer::from_float64(&f, direction, &source),
                )
            }
        };
        tasks.push(task);
        info!(topic = %a.topic, msg_type = ?a.msg_type, "anemometer topic subscribed");
    }

    tasks.push(
        spawn_output(
            session,
            keys::key(site, pad, Topic::Advice),
            advice_pub,
            stop_rx.clone(),
        )
        .await?,
    );
    tasks.push(
        spawn_output(
            session,
            keys::key(site, pad, Topic::Preview),
            preview_pub,
            stop_rx.clone(),
        )
        .await?,
    );
    tasks.push(
        spawn_output(
            session,
            keys::key(site, pad, Topic::Status),
            status_pub,
            stop_rx.clone(),
        )
        .await?,
    );

    let spinner = spawn_spinner(&mut node)?;
    info!(node = %fully_qualified_name, domain_id, interfaces = ?s.interfaces, "ROS 2 node running");
    Ok(Ros2Bridge {
        stop,
        tasks,
        spinner,
        node: Some(node),
        context: Some(context),
        fully_qualified_name,
        domain_id,
    })
}

/// ROS 2 input → `convert` → CDR on the pad's Zenoh input key (the node's own bus).
fn spawn_input<M, T>(
    sub: Subscription<M>,
    zpub: Arc<zenoh::pubsub::Publisher<'static>>,
    mut stop: watch::Receiver<bool>,
    advisor: Arc<Mutex<Advisor>>,
    t: Topic,
    convert: impl Fn(M) -> T + Send + 'static,
) -> JoinHandle<()>
where
    M: DeserializeOwned + Send + Sync + 'static,
    T: Message,
{
    tokio::spawn(async move {
        loop {
            let taken = tokio::select! {
                _ = stop.changed() => break,
                r = sub.async_take() => r,
            };
            match taken {
                Ok((msg, _info)) => {
                    let msg = convert(msg);
                    debug!(topic = %t, "ROS 2 input");
                    zt::put(&zpub, Encoding::Cdr, &msg).await;
                }
                Err(e) => {
                    let error = format!("undecodable ROS 2 sample: {e:?}");
                    warn!(topic = %t, %error, "bad ROS 2 input");
                    lock(&advisor).on_undecodable(zt::now(), t, &error);
                }
            }
        }
    })
}

/// The node's output on Zenoh key `key` → the ROS 2 publisher.
async fn spawn_output<T: Message + Serialize>(
    session: &Session,
    key: String,
    publisher: Publisher<T>,
    mut stop: watch::Receiver<bool>,
) -> Result<JoinHandle<()>> {
    let sub = session.declare_subscriber(key.clone()).await.map_err(|e| {
        Error::zenoh(
            &format!("declaring the ROS 2 bridge's subscriber on {key}"),
            e,
        )
    })?;
    Ok(tokio::spawn(async move {
        loop {
            let sample = tokio::select! {
                _ = stop.changed() => break,
                s = sub.recv_async() => match s { Ok(s) => s, Err(_) => break },
            };
            match zt::decode_sample::<T>(&sample, Encoding::Json) {
                Ok(msg) => {
                    if let Err(e) = publisher.async_publish(msg).await {
                        warn!(type_name = T::TYPE_NAME, error = ?e, "ROS 2 publish failed");
                    }
                }
                Err(e) => warn!(%key, error = %e, "output not bridged to ROS 2"),
            }
        }
        drop(sub);
    }))
}
