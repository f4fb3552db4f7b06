//! The node over Zenoh, and the client side the harness commands, the demo and the tests use.
//!
//! One session per node, serving one pad or several ([`start_node_pads`]: `pads` in the config,
//! `tipoff run --pads`); each pad has its own declarations, tasks, advisor and record on that
//! session, as if it ran alone. Per pad, inputs: subscribers on `wind` (the pad's, and the site's
//! `tipoff/<site>/wind` unless the pad's own is fresh: [`crate::wind_source`]), `motor` and
//! `rocket` (flight cards), decoded by the encoding each sample carries (the configured one when
//! it carries none); a card payload past [`tipoff_msgs::flight_card::MAX_PAYLOAD_BYTES`] is
//! refused before decoding, and the card subscriber keeps only the latest [`CARD_QUEUE`] cards
//! (a flood cannot pile up megabytes). Outputs: publishers on `advice`,
//! `status` and `preview`, with the configured encoding told in the Zenoh encoding field (with
//! the ROS type name as schema, e.g. `application/cdr;tipoff_msgs/msg/LaunchAdvice`); queryables
//! on `advice` and `preview` answer a `get` with the latest at once. A heartbeat republishes
//! advice and status every `publish.heartbeat_s`, so a late subscriber has the advice within one
//! heartbeat. Multicast scouting is off unless asked.

use std::future::Future;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, SystemTime};

use tokio::sync::watch;
use tokio::task::JoinHandle;
use tracing::{debug, info, warn};
use zenoh::Session;
use zenoh::bytes::Encoding as ZEncoding;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Publisher;
use zenoh::qos::CongestionControl;
use zenoh::query::{Query, Queryable};
use zenoh::sample::Sample;

use tipoff_msgs::{
    Encoding, FlightCard, LaunchAdvice, Message, MotorSelection, NodeStatus, Time, Topic,
    TrajectoryPreview, WindSample, keys,
};

use crate::advisor::{Advisor, PreviewRequest, Update};
use crate::anemometer::{Driver, SharedStats};
use crate::card_state;
use crate::config::{
    DEFAULT_NODE_LISTEN, DEFAULT_NODE_LISTEN_TLS, NodeConfig, ZenohMode, ZenohSettings,
};
use crate::error::{Error, Result};
use crate::preview::{Previewer, preview_message};
use crate::record::{Entry, RecordFile, Recorder};
use crate::wind_source::{DriverCounts, WindOrigin, WindSelector};

/// Which defaults fill what neither the settings nor a json5 file say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A node: listens on [`DEFAULT_NODE_LISTEN`].
    Node,
    /// A client of a node (harness commands): connects to [`DEFAULT_NODE_LISTEN`], listens nowhere.
    Client,
}

fn json_list(items: &[String]) -> String {
    serde_json::to_string(items).expect("a list of strings serializes")
}

/// The endpoint a node listens on (and a client connects to) unless told: TCP, or TLS when
/// `settings` has the TLS files.
pub fn default_endpoint(settings: &ZenohSettings) -> &'static str {
    if settings.tls_on() {
        DEFAULT_NODE_LISTEN_TLS
    } else {
        DEFAULT_NODE_LISTEN
    }
}

/// The zenoh `Config` for `settings`: a json5 file if given, then the keys given over it, then the
/// role's defaults for what neither says. Multicast scouting is off unless `settings.scouting`
/// (or the json5 file turns it on). With the TLS files, every link is mutual TLS
/// ([`insert_tls`]) and listening on plain `tcp/` is refused.
pub fn zenoh_config(settings: &ZenohSettings, role: Role) -> Result<zenoh::Config> {
    let cfg_err = |e: zenoh::Error| Error::zenoh("config", e);
    let file = settings.config_file.is_some();
    let mut c = match &settings.config_file {
        Some(path) => zenoh::Config::from_file(path)
            .map_err(|e| Error::zenoh(&format!("reading {}", path.display()), e))?,
        None => zenoh::Config::default(),
    };
    let default_ep = default_endpoint(settings).to_string();
    let mode = settings
        .mode
        .or(if file { None } else { Some(ZenohMode::Peer) });
    if let Some(m) = mode {
        c.insert_json5("mode", &format!("\"{}\"", m.as_str()))
            .map_err(cfg_err)?;
    }
    if mode == Some(ZenohMode::Client) {
        // A client listens nowhere: the config's `listen` (config/node.toml's tcp/ one) is for
        // peer and router mode, and must not stop a TLS client (issue 23).
        c.insert_json5("listen/endpoints", "[]").map_err(cfg_err)?;
    } else if !settings.listen.is_empty() {
        c.insert_json5("listen/endpoints", &json_list(&settings.listen))
            .map_err(cfg_err)?;
    } else if !file {
        let default = match role {
            Role::Node => vec![default_ep.clone()],
            Role::Client => vec![],
        };
        c.insert_json5("listen/endpoints", &json_list(&default))
            .map_err(cfg_err)?;
    }
    if !settings.connect.is_empty() {
        c.insert_json5("connect/endpoints", &json_list(&settings.connect))
            .map_err(cfg_err)?;
    } else if !file && role == Role::Client {
        c.insert_json5("connect/endpoints", &json_list(&[default_ep]))
            .map_err(cfg_err)?;
    }
    if settings.scouting {
        c.insert_json5("scouting/multicast/enabled", "true")
            .map_err(cfg_err)?;
    } else if !file {
        c.insert_json5("scouting/multicast/enabled", "false")
            .map_err(cfg_err)?;
    }
    if let Some(files) = settings.tls_files().map_err(Error::Zenoh)? {
        insert_tls(&mut c, files)?;
        refuse_plain_tcp_listen(&c)?;
    }
    Ok(c)
}

/// Mutual TLS on every link of `c`: `[ca, cert, key]` are the field CA's certificate and this
/// device's certificate and key (PEM files, checked readable here so a wrong path is named, not
/// reported by zenoh as a failed link). The same pair serves listening and connecting; a peer
/// without a certificate the CA signed, or with an expired one, is refused during the handshake;
/// a link is closed when the peer's certificate expires.
pub fn insert_tls(c: &mut zenoh::Config, [ca, cert, key]: [&std::path::Path; 3]) -> Result<()> {
    for (flag, path) in [("--tls-ca", ca), ("--tls-cert", cert), ("--tls-key", key)] {
        std::fs::File::open(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: format!("{flag}: {e}"),
        })?;
    }
    warn_if_key_readable_by_others(key);
    let path_str = |p: &std::path::Path| {
        serde_json::to_string(&p.to_string_lossy()).expect("a string serializes")
    };
    let cfg_err = |e: zenoh::Error| Error::zenoh("TLS config", e);
    for (k, v) in [
        ("root_ca_certificate", path_str(ca)),
        ("listen_certificate", path_str(cert)),
        ("listen_private_key", path_str(key)),
        ("connect_certificate", path_str(cert)),
        ("connect_private_key", path_str(key)),
        ("enable_mtls", "true".into()),
        ("verify_name_on_connect", "true".into()),
        ("close_link_on_expiration", "true".into()),
    ] {
        c.insert_json5(&format!("transport/link/tls/{k}"), &v)
            .map_err(cfg_err)?;
    }
    Ok(())
}

#[cfg(unix)]
fn warn_if_key_readable_by_others(key: &std::path::Path) {
    use std::os::unix::fs::PermissionsExt;
    if let Ok(m) = std::fs::metadata(key)
        && m.permissions().mode() & 0o077 != 0
    {
        warn!(
            key = %key.display(),
            mode = format!("{:o}", m.permissions().mode() & 0o777),
            "the TLS private key is readable by other users: chmod 600 it"
        );
    }
}

#[cfg(not(unix))]
fn warn_if_key_readable_by_others(_key: &std::path::Path) {}

/// With TLS on, a plain `tcp/` listener would let anyone in without a certificate: refused.
fn refuse_plain_tcp_listen(c: &zenoh::Config) -> Result<()> {
    let listen = c.get_json("listen/endpoints").unwrap_or_default();
    let mode = c.get_json("mode").unwrap_or_default();
    let mode = serde_json::from_str::<String>(&mode).unwrap_or_else(|_| "peer".into());
    if mode == "client" {
        return Ok(());
    }
    let endpoints: Vec<serde_json::Value> = match serde_json::from_str(&listen) {
        // A list, or one list per mode ({"router": [...], "peer": [...], "client": [...]}).
        Ok(serde_json::Value::Array(a)) => a,
        Ok(serde_json::Value::Object(o)) => o
            .get(&mode)
            .and_then(|v| v.as_array().cloned())
            .unwrap_or_default(),
        _ => vec![],
    };
    let endpoints: Vec<String> = endpoints
        .into_iter()
        .filter_map(|v| v.as_str().map(str::to_owned))
        .collect();
    match endpoints.iter().find(|e| !e.starts_with("tls/")) {
        Some(e) => Err(Error::Zenoh(format!(
            "listen endpoint {e} is not tls/ while mutual TLS is on: it would let peers in \
             without a certificate (use tls/HOST:PORT)"
        ))),
        None => Ok(()),
    }
}

/// Opens a session.
pub async fn open(settings: &ZenohSettings, role: Role) -> Result<Session> {
    let config = zenoh_config(settings, role)?;
    zenoh::open(config)
        .await
        .map_err(|e| Error::zenoh("opening the session", without_source_paths(&e.to_string())))
}

/// First wait between two attempts of [`open_retrying`] (s).
pub const RETRY_FIRST_S: f64 = 0.5;
/// Longest wait between two attempts of [`open_retrying`] (s).
pub const RETRY_MAX_S: f64 = 5.0;

/// Opens a session, and in client mode keeps trying until the router answers: a field's boot
/// order is not guaranteed, and zenoh gives up on a client's first failed connection. Each
/// failure is one log line, "router tls/… not reachable yet, retrying in 0.5 s", the wait
/// doubling up to [`RETRY_MAX_S`]. A bad config (a missing certificate file, a tcp/ listener
/// beside TLS) fails at once; in peer and router mode zenoh itself retries its connects in the
/// background, so this is [`open`] there.
pub async fn open_retrying(settings: &ZenohSettings, role: Role) -> Result<Session> {
    let config = zenoh_config(settings, role)?;
    let mode = config.get_json("mode").unwrap_or_default();
    if serde_json::from_str::<String>(&mode).ok().as_deref() != Some("client") {
        return zenoh::open(config).await.map_err(|e| {
            Error::zenoh("opening the session", without_source_paths(&e.to_string()))
        });
    }
    let connect = config.get_json("connect/endpoints").unwrap_or_default();
    let routers = serde_json::from_str::<Vec<String>>(&connect)
        .map(|v| v.join(", "))
        .unwrap_or(connect);
    let mut wait = Duration::from_secs_f64(RETRY_FIRST_S);
    let mut attempts = 0u32;
    loop {
        match zenoh::open(config.clone()).await {
            Ok(s) => {
                if attempts > 0 {
                    info!(router = %routers, attempts = attempts + 1, "router reached");
                }
                return Ok(s);
            }
            Err(e) => {
                attempts += 1;
                warn!(
                    "router {routers} not reachable yet, retrying in {:.1} s ({})",
                    wait.as_secs_f64(),
                    without_source_paths(&e.to_string())
                );
                tokio::time::sleep(wait).await;
                wait = (wait * 2).min(Duration::from_secs_f64(RETRY_MAX_S));
            }
        }
    }
}

/// A zenoh error's text without the source locations it carries (" at /…/orchestrator.rs:412."):
/// a log line for the range, not for zenoh's developers.
pub fn without_source_paths(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(" at ") {
        let tail = &rest[i + 4..];
        let end = tail.find(char::is_whitespace).unwrap_or(tail.len());
        let word = tail[..end].trim_end_matches('.');
        let is_location = word
            .rsplit_once(':')
            .is_some_and(|(file, line)| file.ends_with(".rs") && line.parse::<u32>().is_ok());
        if is_location {
            out.push_str(&rest[..i]);
            rest = &tail[end..];
        } else {
            out.push_str(&rest[..i + 4]);
            rest = tail;
        }
    }
    out.push_str(rest);
    out.trim_end().to_string()
}

/// Settings for an in-process peer listening on `tcp/127.0.0.1:0` and connecting to `connect`.
pub fn loopback_peer(connect: &[String]) -> ZenohSettings {
    ZenohSettings {
        mode: Some(ZenohMode::Peer),
        listen: vec!["tcp/127.0.0.1:0".into()],
        connect: connect.to_vec(),
        ..ZenohSettings::default()
    }
}

/// `listen` with every `tcp/HOST:0` (or `tls/HOST:0`) replaced by `tcp/HOST:PORT`, a port the OS has just handed
/// out, so the caller knows where it listens. (Zenoh's `SessionInfo::locators` that would read
/// the bound port back is unstable and leaves out loopback addresses; the short window between
/// freeing the port and zenoh binding it is the usual price of this idiom.)
pub fn resolve_ephemeral_ports(listen: &[String]) -> Result<Vec<String>> {
    listen
        .iter()
        .map(|ep| {
            let (addr, suffix) = match ep.find(['#', '?']) {
                Some(i) => (&ep[..i], &ep[i..]),
                None => (ep.as_str(), ""),
            };
            let Some((proto, host_port)) = ["tcp/", "tls/"]
                .iter()
                .find_map(|p| addr.strip_prefix(p).map(|rest| (*p, rest)))
            else {
                return Ok(ep.clone());
            };
            let Some(host) = host_port.strip_suffix(":0") else {
                return Ok(ep.clone());
            };
            let listener = std::net::TcpListener::bind((host.trim_matches(['[', ']']), 0))
                .map_err(|e| Error::zenoh(&format!("finding a free port for {ep}"), e))?;
            let port = listener
                .local_addr()
                .map_err(|e| Error::zenoh(&format!("finding a free port for {ep}"), e))?
                .port();
            Ok(format!("{proto}{host}:{port}{suffix}"))
        })
        .collect()
}

/// The wall clock as a stamp.
pub fn now() -> Time {
    Time::from_system(SystemTime::now())
}

/// The Zenoh encoding of a message type in `encoding`, the ROS type name as schema.
pub fn zenoh_encoding<T: Message>(encoding: Encoding) -> ZEncoding {
    let base = match encoding {
        Encoding::Json => ZEncoding::APPLICATION_JSON,
        Encoding::Cdr => ZEncoding::APPLICATION_CDR,
    };
    base.with_schema(T::TYPE_NAME)
}

/// The tipoff encoding a Zenoh encoding names; `fallback` when it names none (`zenoh/bytes`,
/// the default of a publisher that sets none, `zenoh/string`, `text/plain`).
pub fn payload_encoding(z: &ZEncoding, fallback: Encoding) -> tipoff_msgs::Result<Encoding> {
    Encoding::from_payload_mime(&z.to_string(), fallback)
}

/// Decodes a sample's payload as `T` (no validation).
pub fn decode_sample<T: Message>(sample: &Sample, fallback: Encoding) -> tipoff_msgs::Result<T> {
    let enc = payload_encoding(sample.encoding(), fallback)?;
    enc.decode(&sample.payload().to_bytes())
}

/// Decodes a reply's or sample's payload as `T`, validated.
pub fn decode_valid_sample<T: Message>(
    sample: &Sample,
    fallback: Encoding,
) -> tipoff_msgs::Result<T> {
    let msg: T = decode_sample(sample, fallback)?;
    msg.validate()?;
    Ok(msg)
}

/// Encodes and puts one message on a publisher, logging failures (a publish error must not stop
/// the node).
pub async fn put<T: Message>(publisher: &Publisher<'_>, encoding: Encoding, msg: &T) -> bool {
    match encoding.encode(msg) {
        Ok(bytes) => match publisher.put(bytes).await {
            Ok(()) => true,
            Err(e) => {
                warn!(key = %publisher.key_expr(), error = %e, "publish failed");
                false
            }
        },
        Err(e) => {
            warn!(error = %e, "encode failed");
            false
        }
    }
}

/// Declares a publisher for `T` on `key` with its encoding, reliable (blocking on congestion) and
/// express (not batched: latency over throughput, a pad sends a few messages per second).
pub async fn declare_publisher<T: Message>(
    session: &Session,
    key: String,
    encoding: Encoding,
) -> Result<Publisher<'static>> {
    session
        .declare_publisher(key.clone())
        .encoding(zenoh_encoding::<T>(encoding))
        .congestion_control(CongestionControl::Block)
        .express(true)
        .await
        .map_err(|e| Error::zenoh(&format!("declaring publisher {key}"), e))
}

fn lock(advisor: &Mutex<Advisor>) -> MutexGuard<'_, Advisor> {
    // The advisor is pure and never panics while locked; a poisoned lock still holds valid state.
    advisor.lock().unwrap_or_else(|p| p.into_inner())
}

/// Options of a running node besides its config.
#[derive(Clone, Debug, Default)]
pub struct NodeOptions {
    /// The 3DOF previewer; none: previews are not computed and a `get` on `preview` is answered
    /// with an error.
    pub previewer: Option<Arc<dyn Previewer>>,
}

/// A running node: its session, tasks, pads and drivers.
#[derive(Debug)]
pub struct NodeHandle {
    session: Session,
    stop: watch::Sender<bool>,
    tasks: Vec<JoinHandle<()>>,
    locators: Vec<String>,
    pads: Vec<PadHandle>,
    anemometers: Vec<Driver>,
}

/// One pad of a running node: its advisor and its record.
#[derive(Debug)]
struct PadHandle {
    advisor: Arc<Mutex<Advisor>>,
    record: Option<RecordFile>,
}

impl NodeHandle {
    /// The endpoints the node listens on (with the port chosen when `:0` was asked); empty when
    /// only a json5 file says.
    pub fn locators(&self) -> &[String] {
        &self.locators
    }

    /// The node's session.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The advisor of the node's first pad, [`NodeConfig::pad`] (for inspection).
    pub fn advisor(&self) -> Arc<Mutex<Advisor>> {
        Arc::clone(&self.pads[0].advisor)
    }

    /// The pads this node serves, in the config's order.
    pub fn pads(&self) -> Vec<String> {
        self.pads
            .iter()
            .map(|p| lock(&p.advisor).settings().pad.clone())
            .collect()
    }

    /// The advisor of `pad`, if this node serves it.
    pub fn advisor_of(&self, pad: &str) -> Option<Arc<Mutex<Advisor>>> {
        self.pads
            .iter()
            .find(|p| lock(&p.advisor).settings().pad == pad)
            .map(|p| Arc::clone(&p.advisor))
    }

    /// The flight-line record of the first pad being written, if any.
    pub fn record_path(&self) -> Option<&std::path::Path> {
        self.pads[0].record.as_ref().map(RecordFile::path)
    }

    /// Every pad's record being written (one file per pad).
    pub fn record_paths(&self) -> Vec<&std::path::Path> {
        self.pads
            .iter()
            .filter_map(|p| p.record.as_ref().map(RecordFile::path))
            .collect()
    }

    /// The node's own anemometers (`[[anemometer]]`), with their counters.
    pub fn anemometers(&self) -> &[Driver] {
        &self.anemometers
    }

    /// Stops every task, awaits them, closes the records, and closes the session.
    pub async fn stop(self) -> Result<()> {
        let _ = self.stop.send(true);
        // The drivers first: their publishing tasks end when the drivers' channels close.
        for d in self.anemometers {
            d.stop().await;
        }
        for task in self.tasks {
            if let Err(e) = task.await {
                warn!(error = %e, "a node task failed");
            }
        }
        for record in self.pads.into_iter().filter_map(|p| p.record) {
            match tokio::task::spawn_blocking(move || record.finish()).await {
                Ok(s) => info!(path = %s.path.display(), messages = ?s.messages, "record finished"),
                Err(e) => warn!(error = %e, "finishing the record failed"),
            }
        }
        self.session
            .close()
            .await
            .map_err(|e| Error::zenoh("closing the session", e))?;
        info!("node stopped");
        Ok(())
    }
}

/// Starts a node with `advisor` (its one pad) on a new session; returns once every
/// declaration is made.
pub async fn start_node(
    config: &NodeConfig,
    advisor: Advisor,
    options: NodeOptions,
) -> Result<NodeHandle> {
    start_node_pads(config, vec![advisor], options).await
}

/// Starts a node serving one pad per advisor (each advisor's `pad` names its keys) on one new
/// session: a wind sample from the site reaches every pad through one session and one process
/// (issue 13's field of pads), while each pad keeps its own subscriptions, publishers, tasks,
/// flight card and record as if it ran alone. The node's own anemometers start once, after the
/// pads. Returns once every declaration is made.
pub async fn start_node_pads(
    config: &NodeConfig,
    advisors: Vec<Advisor>,
    options: NodeOptions,
) -> Result<NodeHandle> {
    if advisors.is_empty() {
        return Err(Error::Config {
            file: "pads".into(),
            message: "a node needs at least one pad".into(),
        });
    }
    let mut settings = config.zenoh.clone();
    if settings.mode == Some(ZenohMode::Client) {
        settings.listen.clear();
    }
    if settings.listen.is_empty()
        && settings.config_file.is_none()
        && settings.mode != Some(ZenohMode::Client)
    {
        settings.listen = vec![default_endpoint(&settings).to_string()];
    }
    settings.listen = resolve_ephemeral_ports(&settings.listen)?;
    let session = open_retrying(&settings, Role::Node).await?;
    let (stop_tx, stop_rx) = watch::channel(false);
    let mut tasks = Vec::new();
    // The node's own drivers' counters, read into every pad's status with its heartbeat.
    let own_drivers: OwnDrivers = Arc::default();
    let mut pads = Vec::with_capacity(advisors.len());
    let mut failed = None;
    for advisor in advisors {
        let mut pad_config = config.clone();
        pad_config.pad = advisor.settings().pad.clone();
        match start_pad(
            &session,
            &pad_config,
            advisor,
            &options,
            &stop_rx,
            &own_drivers,
            &mut tasks,
        )
        .await
        {
            Ok(p) => pads.push(p),
            Err(e) => {
                failed = Some(e);
                break;
            }
        }
    }
    let anemometers = match failed {
        Some(e) => Err(e),
        None => match start_anemometers(&session, config, &mut tasks).await {
            Ok(d) => {
                let mut own = own_drivers.lock().unwrap_or_else(|p| p.into_inner());
                for (driver, a) in d.iter().zip(&config.anemometers) {
                    let origin = if a.pad_only {
                        WindOrigin::Pad
                    } else {
                        WindOrigin::Site
                    };
                    own.push((origin, driver.source.clone(), driver.stats.clone()));
                }
                Ok(d)
            }
            Err(e) => Err(e),
        },
    };
    let anemometers = match anemometers {
        Ok(d) => d,
        Err(e) => {
            let _ = stop_tx.send(true);
            for t in tasks {
                let _ = t.await;
            }
            let _ = session.close().await;
            return Err(e);
        }
    };
    if client_mode(&settings) {
        tasks.push(tokio::spawn(check_echo(
            settings.clone(),
            config.site.clone(),
            config.served_pads(),
            stop_rx.clone(),
        )));
    }
    let locators = settings.listen.clone();
    info!(
        site = %config.site,
        pads = ?config.served_pads(),
        ?locators,
        anemometers = anemometers.len(),
        "node running"
    );
    Ok(NodeHandle {
        session,
        stop: stop_tx,
        tasks,
        locators,
        pads,
        anemometers,
    })
}

/// How long a client-mode node waits for each pad's status to come back through the router
/// ([`check_echo`]) (s): five heartbeats at the default 1 s.
pub const ECHO_CHECK_S: f64 = 5.0;

/// Whether `settings` (or its json5 file) make a client session.
fn client_mode(settings: &ZenohSettings) -> bool {
    match settings.mode {
        Some(m) => m == ZenohMode::Client,
        None => zenoh_config(settings, Role::Node)
            .ok()
            .and_then(|c| c.get_json("mode").ok())
            .and_then(|m| serde_json::from_str::<String>(&m).ok())
            .is_some_and(|m| m == "client"),
    }
}

/// A client-mode node's check that the router passes its puts on: Zenoh does not tell a
/// publisher that a router's access control dropped its puts (a node serving `--pads pad1,pad2`
/// with `node-pad1`'s certificate loses pad2's advice silently), so a second session with the
/// same settings listens for every served pad's status coming back through the router. A pad
/// not heard back within [`ECHO_CHECK_S`] is a warning naming the pad and the certificate.
async fn check_echo(
    settings: ZenohSettings,
    site: String,
    pads: Vec<String>,
    mut stop: watch::Receiver<bool>,
) {
    let cert = settings.tls_cert.as_ref().map(|p| {
        crate::certs::CertInfo::from_file(p)
            .map(|i| format!("certificate {:?}", i.common_name))
            .unwrap_or_else(|_| format!("certificate {}", p.display()))
    });
    let session = match open(&settings, Role::Node).await {
        Ok(s) => s,
        Err(e) => {
            warn!(error = %e, "the router check could not open its session");
            return;
        }
    };
    let sub = match session
        .declare_subscriber(format!("{}/{site}/*/status", keys::ROOT))
        .await
    {
        Ok(s) => s,
        Err(e) => {
            warn!(error = %e, "the router check could not subscribe");
            let _ = session.close().await;
            return;
        }
    };
    let mut heard: Vec<String> = Vec::new();
    let deadline = tokio::time::sleep(Duration::from_secs_f64(ECHO_CHECK_S));
    tokio::pin!(deadline);
    let stopped = loop {
        if pads.iter().all(|p| heard.contains(p)) {
            break false;
        }
        tokio::select! {
            _ = &mut deadline => break false,
            _ = stop.changed() => break true,
            s = sub.recv_async() => match s {
                Ok(s) => {
                    if let Some(pad) = s.key_expr().as_str().split('/').nth(2)
                        && pads.iter().any(|p| p == pad)
                        && !heard.iter().any(|p| p == pad)
                    {
                        heard.push(pad.to_string());
                    }
                }
                Err(_) => break true,
            },
        }
    };
    if !stopped {
        let who = cert.as_deref().unwrap_or("this node");
        for pad in pads.iter().filter(|p| !heard.contains(p)) {
            warn!(
                pad = %pad,
                "{pad}: its status did not come back through the router within {ECHO_CHECK_S} s: \
                 the router's access control may refuse {who} for {pad} (with \
                 config/zenoh/field-acl.json5, a node serving several pads needs a name allowed \
                 every pad, such as node-range)"
            );
        }
        if !heard.is_empty() {
            info!(pads = ?heard, "status comes back through the router");
        }
    }
    drop(sub);
    let _ = session.close().await;
}

/// Declares one pad's subscriptions, publishers and queryables on `session` and spawns its
/// tasks (inputs and heartbeat, the two queryables, previews) into `tasks`; they end when
/// `stop_rx` turns true.
async fn start_pad(
    session: &Session,
    config: &NodeConfig,
    advisor: Advisor,
    options: &NodeOptions,
    stop_rx: &watch::Receiver<bool>,
    own_drivers: &OwnDrivers,
    tasks: &mut Vec<JoinHandle<()>>,
) -> Result<PadHandle> {
    let (site, pad) = (config.site.as_str(), config.pad.as_str());
    let enc = config.encoding;
    let key = |t| keys::key(site, pad, t);
    let declare_err = |what: &str, e: zenoh::Error| Error::zenoh(&format!("declaring {what}"), e);

    let wind = session
        .declare_subscriber(key(Topic::Wind))
        .await
        .map_err(|e| declare_err("wind", e))?;
    let site_wind = session
        .declare_subscriber(keys::site_wind(site))
        .await
        .map_err(|e| declare_err("site wind", e))?;
    let motor = session
        .declare_subscriber(key(Topic::Motor))
        .await
        .map_err(|e| declare_err("motor", e))?;
    let rocket = session
        .declare_subscriber(key(Topic::Rocket))
        .with(zenoh::handlers::RingChannel::new(CARD_QUEUE))
        .await
        .map_err(|e| declare_err("rocket", e))?;
    let advice_pub =
        declare_publisher::<LaunchAdvice>(session, key(Topic::Advice), enc.advice).await?;
    let status_pub =
        declare_publisher::<NodeStatus>(session, key(Topic::Status), enc.status).await?;
    let preview_pub =
        declare_publisher::<TrajectoryPreview>(session, key(Topic::Preview), enc.preview).await?;
    let advice_q = session
        .declare_queryable(key(Topic::Advice))
        .await
        .map_err(|e| declare_err("advice queryable", e))?;
    let preview_q = session
        .declare_queryable(key(Topic::Preview))
        .await
        .map_err(|e| declare_err("preview queryable", e))?;

    let record = match &config.record.dir {
        Some(dir) => Some(RecordFile::create(dir, config, advisor.settings(), now())?),
        None => None,
    };
    let span = tracing::info_span!("pad", pad = %config.pad);
    let recorder = record.as_ref().map(RecordFile::recorder);
    let mut advisor = advisor;
    let state_dir = config.flight_card.state_dir.clone();
    let mut kept_at = None;
    if let Some(dir) = &state_dir {
        kept_at = restore_card(&mut advisor, dir, pad, recorder.as_ref());
    }
    let advisor = Arc::new(Mutex::new(advisor));
    let latest_preview: Arc<Mutex<Option<TrajectoryPreview>>> = Arc::new(Mutex::new(None));
    let (preview_tx, preview_rx) = watch::channel::<Option<PreviewRequest>>(None);
    // Previews back to the inputs task (latest wins): their landing ellipse enters the advice
    // there, in order with the other events.
    let (computed_tx, mut computed_rx) = watch::channel::<Option<TrajectoryPreview>>(None);
    let heartbeat = Duration::from_secs_f64(config.publish.heartbeat_s);

    // Inputs and heartbeat: one task, so the advisor sees events in order.
    {
        let advisor = Arc::clone(&advisor);
        let mut stop = stop_rx.clone();
        let previews_on = options.previewer.is_some();
        let rec = recorder.clone();
        // Held here so that `changed` waits (never errs) when no previewer runs.
        let computed_keep = computed_tx.clone();
        let mut selector = WindSelector::new(lock(&advisor).settings().staleness_s);
        let own_drivers = Arc::clone(own_drivers);
        tasks.push(tokio::spawn(tracing::Instrument::instrument(async move {
            let _computed_keep = computed_keep;
            let mut tick = tokio::time::interval(heartbeat);
            tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
            loop {
                let update = tokio::select! {
                    _ = stop.changed() => break,
                    s = wind.recv_async() => match s {
                        Ok(s) => on_wind_burst(&advisor, s, &wind, enc.wind, rec.as_ref(), WindOrigin::Pad, &mut selector),
                        Err(_) => break,
                    },
                    s = site_wind.recv_async() => match s {
                        Ok(s) => on_wind_burst(&advisor, s, &site_wind, enc.wind, rec.as_ref(), WindOrigin::Site, &mut selector),
                        Err(_) => break,
                    },
                    s = motor.recv_async() => match s {
                        Ok(s) => on_sample::<MotorSelection>(&advisor, &s, enc.motor, Topic::Motor, rec.as_ref()),
                        Err(_) => break,
                    },
                    s = rocket.recv_async() => match s {
                        Ok(s) => {
                            let update = on_sample::<FlightCard>(&advisor, &s, enc.rocket, Topic::Rocket, rec.as_ref());
                            if let Some(dir) = &state_dir {
                                keep_card(&advisor, dir, &mut kept_at);
                            }
                            update
                        }
                        Err(_) => break,
                    },
                    _ = tick.tick() => {
                        let mut a = lock(&advisor);
                        for (origin, source, stats) in own_drivers.lock().unwrap_or_else(|p| p.into_inner()).iter() {
                            a.driver_counts(*origin, source, driver_counts(&stats.snapshot()));
                        }
                        a.tick(now())
                    }
                    r = computed_rx.changed() => match r {
                        Ok(()) => match computed_rx.borrow_and_update().clone() {
                            Some(p) => lock(&advisor).on_preview(now(), &p),
                            None => continue,
                        },
                        Err(_) => continue,
                    },
                };
                if let Some(r) = &rec {
                    r.update(now(), &update);
                }
                if let Some(a) = &update.advice {
                    debug!(
                        seq = a.seq,
                        tilt_deg = a.tilt_deg,
                        azimuth_deg = a.tilt_azimuth_deg,
                        go = a.go,
                        "advice"
                    );
                    put(&advice_pub, enc.advice, a).await;
                }
                if let Some(s) = &update.status {
                    put(&status_pub, enc.status, s).await;
                }
                if previews_on && let Some(p) = update.preview {
                    let _ = preview_tx.send(Some(p));
                }
            }
            drop((wind, site_wind, motor, rocket, advice_pub, status_pub));
        }, span.clone())));
    }

    // get on advice: the latest at once.
    {
        let advisor = Arc::clone(&advisor);
        tasks.push(serve_latest::<LaunchAdvice>(
            advice_q,
            stop_rx.clone(),
            key(Topic::Advice),
            enc.advice,
            span.clone(),
            move || {
                lock(&advisor)
                    .advice(now())
                    .ok_or("no advice yet: waiting for wind (and a motor)")
            },
        ));
    }

    // get on preview: the latest preview.
    {
        let latest = Arc::clone(&latest_preview);
        let available = options.previewer.is_some();
        tasks.push(serve_latest::<TrajectoryPreview>(
            preview_q,
            stop_rx.clone(),
            key(Topic::Preview),
            enc.preview,
            span.clone(),
            move || {
                let held = latest.lock().unwrap_or_else(|p| p.into_inner()).clone();
                held.ok_or(if available {
                    "no preview yet: waiting for the first advice"
                } else {
                    "preview not available: this node runs without a 3DOF"
                })
            },
        ));
    }

    // Previews: latest request wins, at most max_rate_hz, computed on a blocking thread.
    if let Some(previewer) = options.previewer.clone() {
        let advisor = Arc::clone(&advisor);
        let latest = Arc::clone(&latest_preview);
        let mut stop = stop_rx.clone();
        let mut requests = preview_rx;
        let period = Duration::from_secs_f64(1.0 / config.preview.max_rate_hz);
        let rec = recorder.clone();
        tasks.push(tokio::spawn(tracing::Instrument::instrument(
            async move {
                loop {
                    tokio::select! {
                        _ = stop.changed() => break,
                        r = requests.changed() => if r.is_err() { break },
                    }
                    let Some(request) = requests.borrow_and_update().clone() else {
                        continue;
                    };
                    let started = tokio::time::Instant::now();
                    let p = Arc::clone(&previewer);
                    let result = tokio::task::spawn_blocking(move || {
                        let out = p.preview(&request);
                        (request, out)
                    })
                    .await;
                    match result {
                        Ok((request, Ok((summary, samples)))) => {
                            let msg = preview_message(&request, now(), summary, samples);
                            *latest.lock().unwrap_or_else(|p| p.into_inner()) = Some(msg.clone());
                            if let Some(r) = &rec {
                                r.record(now(), Entry::Preview(msg.clone()));
                            }
                            if put(&preview_pub, enc.preview, &msg).await {
                                lock(&advisor).preview_published();
                            }
                            let _ = computed_tx.send(Some(msg));
                        }
                        Ok((_, Err(e))) => {
                            warn!(error = %e, "preview failed");
                            lock(&advisor).preview_failed(now(), &e);
                        }
                        Err(e) => warn!(error = %e, "preview task failed"),
                    }
                    tokio::select! {
                        _ = stop.changed() => break,
                        _ = tokio::time::sleep_until(started + period) => {}
                    }
                }
            },
            span.clone(),
        )));
    }

    Ok(PadHandle { advisor, record })
}

/// A task answering every `get` on `queryable` with what `latest` holds at that moment, encoded
/// in `encoding` on `key`, or with the error `latest` names when it holds nothing yet; until
/// `stop` turns true.
fn serve_latest<T: Message>(
    queryable: Queryable<FifoChannelHandler<Query>>,
    mut stop: watch::Receiver<bool>,
    key: String,
    encoding: Encoding,
    span: tracing::Span,
    latest: impl Fn() -> std::result::Result<T, &'static str> + Send + 'static,
) -> JoinHandle<()> {
    tokio::spawn(tracing::Instrument::instrument(
        async move {
            loop {
                let query = tokio::select! {
                    _ = stop.changed() => break,
                    q = queryable.recv_async() => match q { Ok(q) => q, Err(_) => break },
                };
                let result = match latest().map(|m| encoding.encode(&m)) {
                    Ok(Ok(bytes)) => {
                        query
                            .reply(key.clone(), bytes)
                            .encoding(zenoh_encoding::<T>(encoding))
                            .await
                    }
                    Ok(Err(e)) => query.reply_err(e.to_string()).await,
                    Err(nothing) => query.reply_err(nothing).await,
                };
                if let Err(e) = result {
                    warn!(key = %key, error = %e, "reply failed");
                }
            }
        },
        span,
    ))
}

/// The node's own drivers: the key they publish on, their source name and counters.
type OwnDrivers = Arc<Mutex<Vec<(WindOrigin, String, SharedStats)>>>;

/// A driver's reject counts as the status lists them.
pub fn driver_counts(s: &tipoff_sensors::StatsSnapshot) -> DriverCounts {
    DriverCounts {
        bad_checksum: s.bad_checksum,
        invalid: s.invalid,
        ignored: s.ignored,
    }
}

/// Starts the node's own anemometers (`[[anemometer]]`): each driver's samples are published on
/// the site's wind key (or, with `pad_only`, the pad's), which this node's subscribers receive
/// as they would another process's, and every other pad of the site too. A driver that cannot
/// start (a UDP port or HTTP address taken) stops the others and fails the start.
async fn start_anemometers(
    session: &Session,
    config: &NodeConfig,
    tasks: &mut Vec<JoinHandle<()>>,
) -> Result<Vec<Driver>> {
    let mut drivers: Vec<Driver> = Vec::new();
    for a in &config.anemometers {
        let key = if a.pad_only {
            keys::key(&config.site, &config.pad, Topic::Wind)
        } else {
            keys::site_wind(&config.site)
        };
        let enc = config.encoding.wind;
        let publisher = match declare_publisher::<WindSample>(session, key.clone(), enc).await {
            Ok(p) => p,
            Err(e) => {
                for d in drivers {
                    d.stop().await;
                }
                return Err(e);
            }
        };
        let (tx, mut rx) = tokio::sync::mpsc::channel::<WindSample>(64);
        let driver = match Driver::start(a.spec.clone(), tx).await {
            Ok(d) => d,
            Err(e) => {
                for d in drivers {
                    d.stop().await;
                }
                return Err(e);
            }
        };
        info!(key = %key, source = %driver.source, "anemometer publishing");
        tasks.push(tokio::spawn(async move {
            while let Some(sample) = rx.recv().await {
                if !put(&publisher, enc, &sample).await {
                    warn!(key = %key, "wind sample not published");
                }
            }
        }));
        drivers.push(driver);
    }
    Ok(drivers)
}

fn on_sample<T: Message + Input>(
    advisor: &Mutex<Advisor>,
    sample: &Sample,
    fallback: Encoding,
    topic: Topic,
    rec: Option<&Recorder>,
) -> Update {
    let now = now();
    let size = sample.payload().len();
    if size > T::MAX_PAYLOAD_BYTES {
        let error = format!(
            "payload of {size} bytes is larger than the {}-byte limit of a {}",
            T::MAX_PAYLOAD_BYTES,
            T::NAME
        );
        if let Some(r) = rec {
            // Only its head: the record must not take what the node refused to decode.
            let head = sample
                .payload()
                .to_bytes()
                .iter()
                .take(UNDECODABLE_HEAD_BYTES)
                .copied()
                .collect();
            r.record(now, Entry::Undecodable(topic, head));
        }
        warn!(topic = %topic, %error, "oversized input");
        return lock(advisor).on_undecodable(now, topic, &error);
    }
    let decoded = decode_sample::<T>(sample, fallback);
    if let Some(r) = rec {
        let entry = match &decoded {
            Ok(msg) => msg.entry(),
            Err(_) => Entry::Undecodable(topic, sample.payload().to_bytes().into_owned()),
        };
        r.record(now, entry);
    }
    match decoded {
        Ok(msg) => {
            let mut a = lock(advisor);
            let update = msg.apply(&mut a, now);
            if update
                .status
                .as_ref()
                .is_some_and(|s| s.state == tipoff_msgs::NodeState::Error)
            {
                warn!(topic = %topic, error = a.last_error().unwrap_or(""), "bad input");
            }
            update
        }
        Err(e) => {
            warn!(topic = %topic, error = %e, "undecodable input");
            lock(advisor).on_undecodable(now, topic, &e.to_string())
        }
    }
}

/// Reads the card kept in `dir` for `pad` ([`card_state`]) and hands it to `advisor` as a card
/// arriving now (recorded, so a replay sees it). Returns when it was accepted; a missing file is
/// nothing, a bad one or a refused card is a warning naming the file, and is ignored.
fn restore_card(
    advisor: &mut Advisor,
    dir: &std::path::Path,
    pad: &str,
    rec: Option<&Recorder>,
) -> Option<Time> {
    let file = card_state::path(dir, pad);
    let card = match card_state::load(&file) {
        Ok(Some(card)) => card,
        Ok(None) => return None,
        Err(e) => {
            warn!(error = %e, "the kept flight card is ignored");
            return None;
        }
    };
    let t = now();
    if let Some(r) = rec {
        r.record(t, Entry::FlightCard(card.clone()));
    }
    let update = advisor.on_flight_card(t, card);
    if let Some(r) = rec {
        r.update(t, &update);
    }
    match advisor.flight_card() {
        Some(c) if c.accepted_at == t => {
            info!(
                file = %file.display(),
                flyer = ?c.flyer,
                rocket = ?advisor.rocket().name,
                card_id = ?advisor.card_verdict().card_id,
                "kept flight card restored"
            );
            Some(t)
        }
        _ => {
            warn!(
                file = %file.display(),
                error = %advisor.card_verdict().error,
                "the kept flight card is refused, and ignored"
            );
            None
        }
    }
}

/// Keeps the card in force in `dir` when it was accepted after `kept_at` (the last kept).
fn keep_card(advisor: &Mutex<Advisor>, dir: &std::path::Path, kept_at: &mut Option<Time>) {
    let (card, pad, at) = {
        let a = lock(advisor);
        match a.flight_card() {
            Some(c) if Some(c.accepted_at) != *kept_at => {
                (Arc::clone(&c.card), a.settings().pad.clone(), c.accepted_at)
            }
            _ => return,
        }
    };
    *kept_at = Some(at);
    match card_state::save(dir, &pad, &card) {
        Ok(file) => debug!(file = %file.display(), "flight card kept"),
        Err(e) => warn!(error = %e, "keeping the flight card failed"),
    }
}

/// Flight cards the subscriber holds at most (the oldest is dropped beyond): each may be
/// megabytes, and only the latest card matters.
pub const CARD_QUEUE: usize = 4;
/// Bytes of an oversized input kept in the record (its head, for a look at what it was).
pub const UNDECODABLE_HEAD_BYTES: usize = 4096;

/// Most wind samples taken from the subscriber's queue at once.
pub const MAX_WIND_BURST: usize = 256;

/// A wind sample from `origin` and whatever else is already queued behind it (up to
/// [`MAX_WIND_BURST`]). When the selector takes them (always from the pad's key; from the site's
/// only while the pad's own wind is not fresh) each is recorded and enters the window, and the
/// advice is recomputed once: under a flood the advice so stays current (latest value) while
/// the queue stays bounded. Set-aside site samples are only listed in the status's sources.
fn on_wind_burst(
    advisor: &Mutex<Advisor>,
    first: Sample,
    queue: &zenoh::pubsub::Subscriber<zenoh::handlers::FifoChannelHandler<Sample>>,
    fallback: Encoding,
    rec: Option<&Recorder>,
    origin: WindOrigin,
    selector: &mut WindSelector,
) -> Update {
    let mut burst = vec![first];
    while burst.len() < MAX_WIND_BURST {
        match queue.try_recv() {
            Ok(Some(s)) => burst.push(s),
            _ => break,
        }
    }
    let now = now();
    if !selector.accept(origin, now) {
        let mut a = lock(advisor);
        for sample in &burst {
            if let Ok(w) = decode_sample::<WindSample>(sample, fallback) {
                a.on_wind_unused(now, &w, origin);
            }
        }
        return Update::default();
    }
    let mut good = Vec::with_capacity(burst.len());
    let mut status = None;
    for sample in &burst {
        match decode_sample::<WindSample>(sample, fallback) {
            Ok(w) => {
                if let Some(r) = rec {
                    r.record(
                        now,
                        match origin {
                            WindOrigin::Pad => Entry::Wind(w.clone()),
                            WindOrigin::Site => Entry::SiteWind(w.clone()),
                        },
                    );
                }
                good.push(w);
            }
            Err(e) => {
                if let Some(r) = rec {
                    r.record(
                        now,
                        Entry::Undecodable(Topic::Wind, sample.payload().to_bytes().into_owned()),
                    );
                }
                warn!(topic = %Topic::Wind, error = %e, "undecodable input");
                status = lock(advisor)
                    .on_undecodable(now, Topic::Wind, &e.to_string())
                    .status;
            }
        }
    }
    if burst.len() > 1 {
        debug!(samples = burst.len(), "wind burst");
    }
    let mut a = lock(advisor);
    let errors = a.counters().bad_inputs;
    let mut update = a.on_wind_batch_from(now, good, origin);
    if a.counters().bad_inputs > errors {
        warn!(topic = %Topic::Wind, %origin, error = a.last_error().unwrap_or(""), "bad input");
    }
    if update.status.is_none() {
        update.status = status;
    }
    update
}

/// An input message: which advisor event it is.
trait Input {
    /// Largest payload decoded (bytes); larger is refused unread.
    const MAX_PAYLOAD_BYTES: usize = usize::MAX;
    fn apply(self, advisor: &mut Advisor, now: Time) -> Update;
    /// The input as a record entry.
    fn entry(&self) -> Entry;
}

impl Input for MotorSelection {
    fn apply(self, advisor: &mut Advisor, now: Time) -> Update {
        advisor.on_motor(now, self)
    }
    fn entry(&self) -> Entry {
        Entry::Motor(self.clone())
    }
}

impl Input for FlightCard {
    const MAX_PAYLOAD_BYTES: usize = tipoff_msgs::flight_card::MAX_PAYLOAD_BYTES;
    fn apply(self, advisor: &mut Advisor, now: Time) -> Update {
        let (flyer, file, source, motor) = (
            self.flyer.clone(),
            self.rocket_file.clone(),
            self.source.clone(),
            self.motor.clone(),
        );
        let update = advisor.on_flight_card(now, self);
        if advisor.flight_card().is_some_and(|c| c.accepted_at == now) {
            // Texts from the card are logged escaped (`?`: Debug quoting).
            info!(
                flyer = ?flyer,
                rocket_file = ?file,
                rocket = ?advisor.rocket().name,
                motor = ?advisor.motor().map(|m| m.designation.as_str()),
                card_motor = ?motor,
                source = ?source,
                card_id = ?advisor.card_verdict().card_id,
                "flight card accepted"
            );
            let warning = &advisor.card_verdict().warning;
            if !warning.is_empty() {
                warn!(card_id = ?advisor.card_verdict().card_id, %warning, "flight card accepted with a warning");
            }
        }
        update
    }
    fn entry(&self) -> Entry {
        Entry::FlightCard(self.clone())
    }
}

/// Runs a node serving one pad per advisor until `shutdown` resolves, then stops it cleanly.
pub async fn run_until(
    config: &NodeConfig,
    advisors: Vec<Advisor>,
    options: NodeOptions,
    shutdown: impl Future<Output = ()>,
) -> Result<()> {
    let node = start_node_pads(config, advisors, options).await?;
    shutdown.await;
    info!("shutting down");
    node.stop().await
}

/// Waits until `publisher` has a matching subscriber, at most `timeout`; `true` when it has.
pub async fn wait_for_subscriber(publisher: &Publisher<'_>, timeout: Duration) -> bool {
    let deadline = tokio::time::Instant::now() + timeout;
    loop {
        if publisher
            .matching_status()
            .await
            .map(|s| s.matching())
            .unwrap_or(false)
        {
            return true;
        }
        if tokio::time::Instant::now() >= deadline {
            return false;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}
