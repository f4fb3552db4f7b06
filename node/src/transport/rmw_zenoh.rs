//! rmw_zenoh compatibility: the node's topics under the key layout of ROS 2's Zenoh middleware,
//! on the node's own Zenoh session (`[ros2] rmw_zenoh = true`).
//!
//! # What is published
//! - **Data keys** `<domain>/<topic without its leading slash>/<pkg>::msg::dds_::<Type>_/RIHS01_<hash>`,
//!   e.g. `0/tipoff/pad1/advice/tipoff_msgs::msg::dds_::LaunchAdvice_/RIHS01_e584…`, with the
//!   REP 2011 hash computed from our `.msg` files ([`tipoff_msgs::rihs`]). Outputs (advice, preview,
//!   status) are put there as CDR with rmw_zenoh's 33-byte attachment ([`attachment`]: sequence
//!   number, source timestamp, source GID); inputs (wind, motor, rocket) are taken from there and handed to
//!   the advisor like any other input.
//! - **Liveliness tokens** for the ROS graph (`ros2 node list`, `ros2 topic list`): a node token
//!   `@ros2_lv/<domain>/<zid>/0/0/NN/%/<ns>/<node>` and one `MP`/`MS` token per topic, with the
//!   type, the hash and the QoS in rmw_zenoh's compact form ([`qos_key`]).
//! - A **queryable** on each output data key that answers with the latest sample, for subscribers
//!   that fetch history by query.
//!
//! # What is not
//! rmw_zenoh's transient-local subscribers use zenoh-ext's advanced subscriber, whose history
//! protocol (`@adv` keys) is not implemented here; the heartbeat republishes advice and status
//! every `publish.heartbeat_s`, so a late subscriber has them within one period. Service keys
//! (parameters, type description) are not offered.

use std::sync::{Arc, Mutex};
use std::time::{SystemTime, UNIX_EPOCH};

use tokio::sync::watch;
use tokio::task::JoinHandle;
use tracing::{debug, info, warn};
use zenoh::Session;
use zenoh::bytes::ZBytes;
use zenoh::liveliness::LivelinessToken;

use tipoff_msgs::rihs::{TypeHash, type_hash};
use tipoff_msgs::ros2::{self as names, Durability, Qos, Reliability};
use tipoff_msgs::{
    Encoding, FlightCard, LaunchAdvice, Message, MotorSelection, NodeStatus, Topic,
    TrajectoryPreview, WindSample, keys,
};

use crate::config::NodeConfig;
use crate::error::{Error, Result};
use crate::transport::zenoh as zt;

/// The admin space of rmw_zenoh's liveliness tokens.
pub const ADMIN_SPACE: &str = "@ros2_lv";

/// A ROS name in a liveliness key: `/` → `%`, and the empty name is `%`.
pub fn mangle(name: &str) -> String {
    if name.is_empty() {
        "%".into()
    } else {
        name.replace('/', "%")
    }
}

/// The data key of topic `topic` (absolute ROS name) carrying `T`.
pub fn data_key<T: Message>(domain_id: u16, topic: &str) -> String {
    data_key_with_hash(
        domain_id,
        topic,
        &names::dds_type_name::<T>(),
        type_hash::<T>(),
    )
}

/// The data key for any DDS type name and hash.
pub fn data_key_with_hash(domain_id: u16, topic: &str, dds_type: &str, hash: TypeHash) -> String {
    format!("{domain_id}/{}/{dds_type}/{hash}", topic.trim_matches('/'))
}

/// rmw_zenoh's attachment: sequence number and source timestamp (ns since the epoch) as
/// little-endian `i64`, then the 16-byte GID with its length as a one-byte varint (`0x10`),
/// as the zenoh-ext serializer writes them: 33 bytes.
pub fn attachment(sequence_number: i64, source_timestamp_ns: i64, gid: [u8; 16]) -> Vec<u8> {
    let mut out = Vec::with_capacity(33);
    out.extend_from_slice(&sequence_number.to_le_bytes());
    out.extend_from_slice(&source_timestamp_ns.to_le_bytes());
    out.push(16);
    out.extend_from_slice(&gid);
    out
}

/// A QoS in rmw_zenoh's liveliness form
/// `<reliability>:<durability>:<history>,<depth>:<deadline>:<lifespan>:<liveliness>`, each value
/// left empty when it is rmw's default (reliable = 1, best effort = 2; transient local = 1,
/// volatile = 2; keep-last; no deadline, lifespan or lease; automatic liveliness).
pub fn qos_key(q: Qos) -> String {
    let reliability = match q.reliability {
        Reliability::Reliable => "",
        Reliability::BestEffort => "2",
    };
    let durability = match q.durability {
        Durability::TransientLocal => "1",
        Durability::Volatile => "",
    };
    format!("{reliability}:{durability}:,{}:,:,:,,", q.depth)
}

fn now_ns() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}

/// The rmw_zenoh side of a running node.
#[derive(Debug)]
pub struct RmwZenohBridge {
    stop: watch::Sender<bool>,
    tasks: Vec<JoinHandle<()>>,
    tokens: Vec<LivelinessToken>,
    keys: Vec<String>,
}

impl RmwZenohBridge {
    /// The data keys in use (outputs then inputs).
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// Stops the tasks and undeclares the liveliness tokens.
    pub async fn stop(mut self) {
        let _ = self.stop.send(true);
        for task in self.tasks.drain(..) {
            if let Err(e) = task.await {
                warn!(error = %e, "an rmw_zenoh task failed");
            }
        }
        for token in self.tokens.drain(..) {
            if let Err(e) = token.undeclare().await {
                warn!(error = %e, "undeclaring a liveliness token failed");
            }
        }
    }
}

struct Ids {
    domain_id: u16,
    zid: String,
    zid_bytes: [u8; 16],
    namespace: String,
    node: String,
}

impl Ids {
    fn node_token(&self) -> String {
        format!(
            "{ADMIN_SPACE}/{}/{}/0/0/NN/%/{}/{}",
            self.domain_id,
            self.zid,
            mangle(&self.namespace),
            mangle(&self.node)
        )
    }

    fn entity_token<T: Message>(&self, entity_id: u32, kind: &str, topic: &str, q: Qos) -> String {
        format!(
            "{ADMIN_SPACE}/{}/{}/0/{entity_id}/{kind}/%/{}/{}/{}/{}/{}/{}",
            self.domain_id,
            self.zid,
            mangle(&self.namespace),
            mangle(&self.node),
            mangle(topic),
            names::dds_type_name::<T>(),
            type_hash::<T>(),
            qos_key(q)
        )
    }

    /// A GID unique to this session and entity.
    fn gid(&self, entity_id: u32) -> [u8; 16] {
        let mut gid = self.zid_bytes;
        for (g, e) in gid[12..].iter_mut().zip(entity_id.to_be_bytes()) {
            *g ^= e;
        }
        gid
    }
}

/// Starts the rmw_zenoh side on the node's session `session`.
pub async fn start(config: &NodeConfig, session: &Session) -> Result<RmwZenohBridge> {
    let s = &config.ros2;
    let (site, pad) = (config.site.as_str(), config.pad.as_str());
    let zid = session.zid();
    let ids = Ids {
        domain_id: s.domain_id()?,
        zid: zid.to_string(),
        zid_bytes: zid.to_le_bytes(),
        namespace: s.namespace.clone(),
        node: s.node_name(pad),
    };
    let ros_topic = |t: Topic| s.remapped(&names::topic(pad, t)).to_string();
    let (stop, stop_rx) = watch::channel(false);
    let mut tokens = Vec::new();
    let mut tasks = Vec::new();
    let mut data_keys = Vec::new();
    let declare_token = |key: String| async move {
        session
            .liveliness()
            .declare_token(key.clone())
            .await
            .map_err(|e| Error::zenoh(&format!("declaring liveliness token {key}"), e))
    };
    tokens.push(declare_token(ids.node_token()).await?);

    macro_rules! output {
        ($ty:ty, $topic:expr, $eid:expr) => {{
            let t = ros_topic($topic);
            let key = data_key::<$ty>(ids.domain_id, &t);
            tokens.push(
                declare_token(ids.entity_token::<$ty>($eid, "MP", &t, Qos::of($topic))).await?,
            );
            tasks.push(
                spawn_output::<$ty>(
                    session,
                    keys::key(site, pad, $topic),
                    key.clone(),
                    ids.gid($eid),
                    stop_rx.clone(),
                )
                .await?,
            );
            data_keys.push(key);
        }};
    }
    output!(LaunchAdvice, Topic::Advice, 1);
    output!(TrajectoryPreview, Topic::Preview, 2);
    output!(NodeStatus, Topic::Status, 3);

    macro_rules! input {
        ($ty:ty, $topic:expr, $eid:expr) => {{
            let t = ros_topic($topic);
            let key = data_key::<$ty>(ids.domain_id, &t);
            tokens.push(
                declare_token(ids.entity_token::<$ty>($eid, "MS", &t, Qos::of($topic))).await?,
            );
            tasks.push(
                spawn_input::<$ty>(
                    session,
                    key.clone(),
                    keys::key(site, pad, $topic),
                    stop_rx.clone(),
                )
                .await?,
            );
            data_keys.push(key);
        }};
    }
    input!(WindSample, Topic::Wind, 4);
    input!(MotorSelection, Topic::Motor, 5);
    input!(FlightCard, Topic::Rocket, 6);

    info!(zid = %ids.zid, keys = ?data_keys, "rmw_zenoh keys declared");
    Ok(RmwZenohBridge {
        stop,
        tasks,
        tokens,
        keys: data_keys,
    })
}

/// The latest CDR payload of an output and its attachment, for the queryable.
type Latest = Arc<Mutex<Option<(Vec<u8>, Vec<u8>)>>>;

/// The node's output on `from` (its own key) → CDR with attachment on the rmw_zenoh key `to`, and
/// a queryable on `to` answering with the latest.
async fn spawn_output<T: Message>(
    session: &Session,
    from: String,
    to: String,
    gid: [u8; 16],
    mut stop: watch::Receiver<bool>,
) -> Result<JoinHandle<()>> {
    let sub = session
        .declare_subscriber(from.clone())
        .await
        .map_err(|e| Error::zenoh(&format!("declaring the rmw_zenoh subscriber on {from}"), e))?;
    let publisher = session
        .declare_publisher(to.clone())
        .express(true)
        .await
        .map_err(|e| Error::zenoh(&format!("declaring the rmw_zenoh publisher on {to}"), e))?;
    let queryable = session
        .declare_queryable(to.clone())
        .complete(false)
        .await
        .map_err(|e| Error::zenoh(&format!("declaring the rmw_zenoh queryable on {to}"), e))?;
    let latest: Latest = Arc::new(Mutex::new(None));
    Ok(tokio::spawn(async move {
        let mut seq: i64 = 0;
        loop {
            tokio::select! {
                _ = stop.changed() => break,
                s = sub.recv_async() => {
                    let Ok(sample) = s else { break };
                    let bytes = match zt::decode_sample::<T>(&sample, Encoding::Json).and_then(|m| Encoding::Cdr.encode(&m)) {
                        Ok(b) => b,
                        Err(e) => {
                            warn!(key = %from, error = %e, "output not bridged to rmw_zenoh");
                            continue;
                        }
                    };
                    seq += 1;
                    let att = attachment(seq, now_ns(), gid);
                    *latest.lock().unwrap_or_else(|p| p.into_inner()) = Some((bytes.clone(), att.clone()));
                    if let Err(e) = publisher.put(bytes).attachment(ZBytes::from(att)).await {
                        warn!(key = %to, error = %e, "rmw_zenoh put failed");
                    }
                }
                q = queryable.recv_async() => {
                    let Ok(query) = q else { break };
                    let last = latest.lock().unwrap_or_else(|p| p.into_inner()).clone();
                    if let Some((bytes, att)) = last
                        && let Err(e) = query.reply(to.clone(), bytes).attachment(ZBytes::from(att)).await
                    {
                        warn!(key = %to, error = %e, "rmw_zenoh reply failed");
                    }
                }
            }
        }
        drop((sub, publisher, queryable));
    }))
}

/// CDR on the rmw_zenoh key `from` → the node's input key `to`.
async fn spawn_input<T: Message>(
    session: &Session,
    from: String,
    to: String,
    mut stop: watch::Receiver<bool>,
) -> Result<JoinHandle<()>> {
    let sub = session
        .declare_subscriber(from.clone())
        .await
        .map_err(|e| Error::zenoh(&format!("declaring the rmw_zenoh subscriber on {from}"), e))?;
    let publisher = zt::declare_publisher::<T>(session, to, Encoding::Cdr).await?;
    Ok(tokio::spawn(async move {
        loop {
            let sample = tokio::select! {
                _ = stop.changed() => break,
                s = sub.recv_async() => match s { Ok(s) => s, Err(_) => break },
            };
            debug!(key = %from, "rmw_zenoh input");
            // Passed on as CDR unchanged: the node's subscriber decodes and validates it.
            if let Err(e) = publisher.put(sample.payload().clone()).await {
                warn!(key = %from, error = %e, "rmw_zenoh input not passed on");
            }
        }
        drop((sub, publisher));
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_key_layout_and_hash() {
        let key = data_key::<LaunchAdvice>(0, "/tipoff/pad1/advice");
        assert!(
            key.starts_with("0/tipoff/pad1/advice/tipoff_msgs::msg::dds_::LaunchAdvice_/RIHS01_"),
            "{key}"
        );
        assert_eq!(key.len() - key.rfind('/').expect("slash") - 1, 7 + 64);
        let string_hash = TypeHash::parse(
            "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18",
        )
        .expect("hash");
        assert_eq!(
            data_key_with_hash(0, "/chatter", "std_msgs::msg::dds_::String_", string_hash),
            "0/chatter/std_msgs::msg::dds_::String_/RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
        );
    }

    #[test]
    fn attachment_is_33_bytes_in_order() {
        let a = attachment(1, 2, [7; 16]);
        assert_eq!(a.len(), 33);
        assert_eq!(&a[..8], &1i64.to_le_bytes());
        assert_eq!(&a[8..16], &2i64.to_le_bytes());
        assert_eq!(a[16], 16);
        assert!(a[17..].iter().all(|b| *b == 7));
    }

    #[test]
    fn qos_keys_of_our_topics() {
        assert_eq!(qos_key(Qos::advice()), ":1:,1:,:,:,,");
        assert_eq!(qos_key(Qos::sensor()), "2::,10:,:,:,,");
        assert_eq!(mangle("/tipoff/pad1/advice"), "%tipoff%pad1%advice");
        assert_eq!(mangle(""), "%");
    }
}
