//! The flight-line record: every input and output of a run, as it happens, in one MCAP file.
//!
//! # The file
//! - One file per run, `tipoff-<site>-<pad>-<UTC start, YYYYMMDDTHHMMSSZ>.mcap` in the record
//!   folder (`tipoff run --record-dir DIR`, or `[record] dir`), profile `ros2`.
//! - Channels are the pad's ROS 2 topics
//!   (`/tipoff/<pad>/{wind,motor,rocket,advice,preview,status}`; `rocket` holds each flight card
//!   received, the rocket file's bytes in it), and the site's wind `/tipoff/wind` (the samples
//!   the node took from the site's key while the pad's own wind was not fresh; a replay feeds
//!   them to the advisor as site wind),
//!   message encoding `cdr`, with `ros2msg` schemas: the `.msg` text of
//!   `msgs/ros2/tipoff_msgs/msg/` followed by each type it uses (`MSG: builtin_interfaces/Time`,
//!   …), as rosbag2 writes them, so Foxglove and `ros2 bag` read the file. Payloads are the CDR
//!   of [`tipoff_msgs`] (the bytes a ROS 2 subscriber would get).
//! - Inputs that do not decode are kept raw on `/tipoff/<pad>/<topic>/undecodable` (no schema;
//!   a payload past its topic's size limit only by its first 4 KiB).
//! - `log_time` is when the node received an input or produced an output (ns since the epoch);
//!   `publish_time` is the message's own stamp. `sequence` numbers the messages of the file.
//! - Metadata `tipoff.setup` holds what a replay needs: the advisor's settings (JSON), the
//!   default motor and when the run started; attachments hold the rocket file (`rocket.toml`) and
//!   any extra thrust curves (`motors/<file>`).
//!
//! # Writing
//! [`RecordFile::create`] opens the file and starts a writer thread; the node's tasks hold
//! [`Recorder`]s (cheap clones) and hand it messages over a bounded channel
//! ([`QUEUE_CAPACITY`]): when the disk falls behind, the sender waits (back-pressure to the
//! node's input loop and from there to Zenoh, never unbounded memory and never a lost record).
//! The writer ends a chunk and flushes the file at least every [`FLUSH_PERIOD`], so a killed
//! node loses at most the last second; [`RecordFile::finish`] (the node's shutdown path, on
//! SIGINT and SIGTERM) writes the summary and footer and syncs the file.
//!
//! # Reading and replay
//! [`Record::read`] reads a file back; [`replay`] re-runs today's advisor over its inputs at their
//! receive times and lists every recorded advice that would now differ, and every recorded advice
//! that breaks a safety invariant ([`crate::safety`]). A file cut short (no footer: a node killed
//! with SIGKILL, the power lost; its last chunk torn, still with the writer's placeholder
//! lengths) is read up to its last whole record, the whole messages of the torn chunk included,
//! and [`Record::cut_short`] says how much was dropped (`tipoff replay` warns).

use std::borrow::Cow;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use tipoff_estimator::motor::Catalog;
use tipoff_estimator::rocket::Rocket;
use tipoff_msgs::{
    Encoding, FlightCard, LaunchAdvice, Message, MotorSelection, NodeStatus, Time, Topic,
    TrajectoryPreview, TrajectorySample, TrajectorySummary, WindSample, WindSourceStatus, keys,
    ros2,
};
use tracing::{info, warn};

use crate::advisor::{Advisor, AdvisorSettings, Update};
use crate::config::NodeConfig;
use crate::error::{Error, Result};
use crate::safety::WindOracle;
use crate::wind_source::WindOrigin;

/// Longest time between two flushes of the file (a chunk ends and the OS gets the bytes).
pub const FLUSH_PERIOD: Duration = Duration::from_secs(1);
/// Messages waiting for the writer at most; a sender waits beyond.
pub const QUEUE_CAPACITY: usize = 4096;
/// MCAP profile: the ROS 2 one, as rosbag2 writes.
pub const PROFILE: &str = "ros2";
/// Schema encoding of the channels.
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// Message encoding of the channels.
pub const MESSAGE_ENCODING: &str = "cdr";
/// Message encoding of the raw channels of undecodable input.
pub const RAW_ENCODING: &str = "application/octet-stream";
/// Name of the metadata record a replay reads.
pub const SETUP_METADATA: &str = "tipoff.setup";
/// Name of the rocket file's attachment.
pub const ROCKET_ATTACHMENT: &str = "rocket.toml";
/// Prefix of the extra thrust curves' attachments.
pub const MOTOR_ATTACHMENT_PREFIX: &str = "motors/";

/// The `builtin_interfaces/msg/Time` definition (ROS 2 Jazzy), which every stamped message uses.
const TIME_MSG: &str = "int32 sec\nuint32 nanosec\n";
/// The separator rosbag2 and Foxglove put between the definitions of a `ros2msg` schema.
const SCHEMA_SEPARATOR: &str =
    "================================================================================";

fn record_err(path: &Path, message: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        message: format!("record: {message}"),
    }
}

/// The `ros2msg` schema of `T`: its `.msg` text, then every type it uses, each after a separator
/// line and `MSG: <package>/<Type>` (the layout rosbag2 writes into MCAP files).
pub fn ros2msg_schema<T: Message>() -> String {
    let mut text = T::DEFINITION.trim_end().to_string();
    text.push('\n');
    let mut deps: Vec<(&str, &str)> = Vec::new();
    let mut add = |name: &'static str, def: &'static str| {
        if !deps.iter().any(|(n, _)| *n == name) {
            deps.push((name, def));
        }
    };
    let mut visit = |fields: &[tipoff_msgs::Field]| {
        for (_, ty) in fields {
            let base = ty.split('[').next().unwrap_or(ty);
            match base {
                "builtin_interfaces/Time" => add("builtin_interfaces/Time", TIME_MSG),
                "TrajectorySummary" => {
                    add(
                        "tipoff_msgs/TrajectorySummary",
                        TrajectorySummary::DEFINITION,
                    );
                }
                "TrajectorySample" => {
                    add("tipoff_msgs/TrajectorySample", TrajectorySample::DEFINITION);
                }
                "WindSourceStatus" => {
                    add("tipoff_msgs/WindSourceStatus", WindSourceStatus::DEFINITION);
                }
                _ => {}
            }
        }
    };
    visit(T::FIELDS);
    if T::NAME == TrajectoryPreview::NAME {
        visit(TrajectorySummary::FIELDS);
        visit(TrajectorySample::FIELDS);
    }
    for (name, def) in deps {
        text.push_str(SCHEMA_SEPARATOR);
        text.push_str("\nMSG: ");
        text.push_str(name);
        text.push('\n');
        text.push_str(def.trim_end());
        text.push('\n');
    }
    text
}

/// Nanoseconds since the epoch of a stamp (zero before the epoch).
pub fn time_ns(t: Time) -> u64 {
    u64::try_from(t.sec).map_or(0, |s| s * 1_000_000_000 + u64::from(t.nanosec))
}

/// The last log time a record can hold (ns since the epoch): `i32::MAX` whole seconds, the end
/// of `builtin_interfaces/Time`. [`Record::from_bytes`] refuses later times rather than clamp
/// them (a clamped time would replay out of order).
pub const MAX_LOG_TIME_NS: u64 = i32::MAX as u64 * 1_000_000_000 + 999_999_999;

/// The stamp of nanoseconds since the epoch.
pub fn ns_time(ns: u64) -> Time {
    Time {
        sec: i32::try_from(ns / 1_000_000_000).unwrap_or(i32::MAX),
        nanosec: u32::try_from(ns % 1_000_000_000).expect("a remainder of 1e9 fits in u32"),
    }
}

/// `YYYYMMDDTHHMMSSZ` of a stamp (UTC), for file names.
pub fn utc_compact(t: Time) -> String {
    let secs = i64::from(t.sec).max(0);
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}T{:02}{:02}{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

// ---------------------------------------------------------------------------------------------
// Setup

/// What a replay needs to rebuild the advisor: [`AdvisorSettings`] (its fields inline in the
/// JSON), the default motor and the start of the run.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct RecordedSetup {
    /// `tipoff` version that wrote the record.
    pub tipoff_version: String,
    /// When the advisor started.
    pub started: Time,
    /// The rocket file's path as configured (for people; its text is the attachment).
    pub rocket_file: String,
    /// Default motor name as configured (none: the rocket file's own).
    pub motor: Option<String>,
    /// Its manufacturer.
    pub motor_manufacturer: Option<String>,
    /// The advisor's settings.
    #[serde(flatten)]
    pub settings: AdvisorSettings,
}

impl RecordedSetup {
    /// The setup of a node with `config` whose advisor has `settings` and started at `started`.
    pub fn new(config: &NodeConfig, settings: &AdvisorSettings, started: Time) -> Self {
        Self {
            tipoff_version: env!("CARGO_PKG_VERSION").into(),
            started,
            rocket_file: config.rocket.display().to_string(),
            motor: config.motor.clone(),
            motor_manufacturer: config.motor_manufacturer.clone(),
            settings: settings.clone(),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Writing

/// One message for the record.
#[derive(Clone, Debug)]
pub enum Entry {
    /// A wind sample received on the pad's own key (`/tipoff/<pad>/wind` in the record).
    Wind(WindSample),
    /// A wind sample received on the site's key (`/tipoff/wind` in the record), taken while the
    /// pad's own wind was not fresh.
    SiteWind(WindSample),
    /// A motor selection received.
    Motor(MotorSelection),
    /// A flight card received.
    FlightCard(FlightCard),
    /// An input that did not decode: its topic and payload.
    Undecodable(Topic, Vec<u8>),
    /// Advice published.
    Advice(LaunchAdvice),
    /// Status published.
    Status(NodeStatus),
    /// A preview published.
    Preview(TrajectoryPreview),
}

enum Command {
    Write(Time, Box<Entry>),
    Finish,
}

/// A handle the node's tasks record through (clones share one writer). Sending never fails: after
/// the writer stopped (an I/O error, or the run finished) entries are dropped with a warning.
#[derive(Clone, Debug)]
pub struct Recorder {
    tx: SyncSender<Command>,
}

impl Recorder {
    /// Records `entry` as happening at `at`. Waits while the writer's queue is full.
    pub fn record(&self, at: Time, entry: Entry) {
        let cmd = Command::Write(at, Box::new(entry));
        let cmd = match self.tx.try_send(cmd) {
            Ok(()) => return,
            Err(TrySendError::Disconnected(_)) => return,
            Err(TrySendError::Full(cmd)) => cmd,
        };
        // The disk is behind: wait for it rather than lose the record or grow without bound.
        let _ = self.tx.send(cmd);
    }

    /// Records what an advisor event asks to publish (advice, then status).
    pub fn update(&self, at: Time, update: &Update) {
        if let Some(a) = &update.advice {
            self.record(at, Entry::Advice(a.clone()));
        }
        if let Some(s) = &update.status {
            self.record(at, Entry::Status(s.clone()));
        }
    }
}

/// Counts of a finished record.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RecordSummary {
    /// The file.
    pub path: PathBuf,
    /// Messages per topic (ROS 2 topic name).
    pub messages: BTreeMap<String, u64>,
    /// Flushes (chunk ends) while running.
    pub flushes: u64,
    /// Entries lost to a write error.
    pub lost: u64,
}

/// An open record file and its writer thread.
#[derive(Debug)]
pub struct RecordFile {
    recorder: Recorder,
    path: PathBuf,
    thread: Option<JoinHandle<RecordSummary>>,
}

/// A channel of the record: a topic's messages, a topic's undecodable payloads, or the site's
/// wind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Channel {
    Message(Topic),
    Undecodable(Topic),
    SiteWind,
}

struct Channels {
    ids: HashMap<Channel, (u16, String)>,
}

fn add_channel<T: Message>(
    w: &mut mcap::Writer<BufWriter<File>>,
    pad: &str,
    topic: Topic,
) -> mcap::McapResult<(u16, String)> {
    add_named_channel::<T>(w, ros2::topic(pad, topic))
}

fn add_named_channel<T: Message>(
    w: &mut mcap::Writer<BufWriter<File>>,
    name: String,
) -> mcap::McapResult<(u16, String)> {
    let schema = w.add_schema(
        T::TYPE_NAME,
        SCHEMA_ENCODING,
        ros2msg_schema::<T>().as_bytes(),
    )?;
    let id = w.add_channel(schema, &name, MESSAGE_ENCODING, &BTreeMap::new())?;
    Ok((id, name))
}

impl Channels {
    fn declare(w: &mut mcap::Writer<BufWriter<File>>, pad: &str) -> mcap::McapResult<Self> {
        let mut ids = HashMap::new();
        ids.insert(
            Channel::Message(Topic::Wind),
            add_channel::<WindSample>(w, pad, Topic::Wind)?,
        );
        ids.insert(
            Channel::Message(Topic::Motor),
            add_channel::<MotorSelection>(w, pad, Topic::Motor)?,
        );
        ids.insert(
            Channel::Message(Topic::Rocket),
            add_channel::<FlightCard>(w, pad, Topic::Rocket)?,
        );
        ids.insert(
            Channel::Message(Topic::Advice),
            add_channel::<LaunchAdvice>(w, pad, Topic::Advice)?,
        );
        ids.insert(
            Channel::Message(Topic::Preview),
            add_channel::<TrajectoryPreview>(w, pad, Topic::Preview)?,
        );
        ids.insert(
            Channel::Message(Topic::Status),
            add_channel::<NodeStatus>(w, pad, Topic::Status)?,
        );
        for topic in [Topic::Wind, Topic::Motor, Topic::Rocket] {
            let name = format!("{}/undecodable", ros2::topic(pad, topic));
            let id = w.add_channel(0, &name, RAW_ENCODING, &BTreeMap::new())?;
            ids.insert(Channel::Undecodable(topic), (id, name));
        }
        ids.insert(
            Channel::SiteWind,
            add_named_channel::<WindSample>(w, ros2::SITE_WIND_TOPIC.to_string())?,
        );
        Ok(Self { ids })
    }

    fn get(&self, channel: Channel) -> &(u16, String) {
        self.ids
            .get(&channel)
            .expect("every topic has a channel, and every input a raw one")
    }
}

fn encode_entry(entry: &Entry) -> tipoff_msgs::Result<(Channel, Time, Vec<u8>)> {
    let cdr = Encoding::Cdr;
    let msg = Channel::Message;
    Ok(match entry {
        Entry::Wind(m) => (msg(Topic::Wind), m.stamp, cdr.encode(m)?),
        Entry::SiteWind(m) => (Channel::SiteWind, m.stamp, cdr.encode(m)?),
        Entry::Motor(m) => (msg(Topic::Motor), m.stamp, cdr.encode(m)?),
        Entry::FlightCard(m) => (msg(Topic::Rocket), m.stamp, cdr.encode(m)?),
        Entry::Undecodable(t, bytes) => (Channel::Undecodable(*t), Time::ZERO, bytes.clone()),
        Entry::Advice(m) => (msg(Topic::Advice), m.stamp, cdr.encode(m)?),
        Entry::Status(m) => (msg(Topic::Status), m.stamp, cdr.encode(m)?),
        Entry::Preview(m) => (msg(Topic::Preview), m.stamp, cdr.encode(m)?),
    })
}

struct WriterState {
    writer: mcap::Writer<BufWriter<File>>,
    channels: Channels,
    sequence: u32,
    summary: RecordSummary,
    dirty: bool,
    failed: bool,
}

impl WriterState {
    fn write(&mut self, at: Time, entry: &Entry) {
        if self.failed {
            self.summary.lost += 1;
            return;
        }
        let (channel, stamp, data) = match encode_entry(entry) {
            Ok(x) => x,
            Err(e) => {
                warn!(error = %e, "record: a message does not encode; left out");
                self.summary.lost += 1;
                return;
            }
        };
        let (channel_id, name) = self.channels.get(channel);
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: *channel_id,
            sequence: self.sequence,
            log_time: time_ns(at),
            publish_time: time_ns(stamp),
        };
        match self.writer.write_to_known_channel(&header, &data) {
            Ok(()) => {
                *self.summary.messages.entry(name.clone()).or_default() += 1;
                self.dirty = true;
            }
            Err(e) => {
                warn!(error = %e, path = %self.summary.path.display(), "record: write failed; recording stops");
                self.failed = true;
                self.summary.lost += 1;
            }
        }
    }

    fn flush(&mut self) {
        if !self.dirty || self.failed {
            return;
        }
        self.dirty = false;
        self.summary.flushes += 1;
        if let Err(e) = self.writer.flush() {
            warn!(error = %e, "record: flush failed; recording stops");
            self.failed = true;
        }
    }
}

fn writer_loop(mut st: WriterState, rx: Receiver<Command>) -> RecordSummary {
    let mut next_flush = Instant::now() + FLUSH_PERIOD;
    loop {
        let wait = next_flush.saturating_duration_since(Instant::now());
        match rx.recv_timeout(wait) {
            Ok(Command::Write(at, entry)) => st.write(at, &entry),
            Ok(Command::Finish) | Err(RecvTimeoutError::Disconnected) => break,
            Err(RecvTimeoutError::Timeout) => {}
        }
        if Instant::now() >= next_flush {
            st.flush();
            next_flush = Instant::now() + FLUSH_PERIOD;
        }
    }
    // What was queued before the finish is written too.
    while let Ok(Command::Write(at, entry)) = rx.try_recv() {
        st.write(at, &entry);
    }
    let WriterState {
        mut writer,
        mut summary,
        failed,
        ..
    } = st;
    if !failed {
        match writer.finish() {
            Ok(_) => {
                let file = writer.into_inner();
                match file.into_inner() {
                    Ok(f) => {
                        if let Err(e) = f.sync_all() {
                            warn!(error = %e, "record: sync failed");
                        }
                    }
                    Err(e) => warn!(error = %e, "record: final write failed"),
                }
            }
            Err(e) => warn!(error = %e, "record: closing the file failed"),
        }
    }
    info!(path = %summary.path.display(), messages = summary.messages.values().sum::<u64>(), "record closed");
    summary.flushes += 1;
    summary
}

impl RecordFile {
    /// Opens a new record in `dir` (created if missing) for a node with `config` whose advisor
    /// has `settings` and started at `started`, and starts its writer.
    pub fn create(
        dir: &Path,
        config: &NodeConfig,
        settings: &AdvisorSettings,
        started: Time,
    ) -> Result<RecordFile> {
        std::fs::create_dir_all(dir).map_err(|e| record_err(dir, e))?;
        let stem = format!(
            "tipoff-{}-{}-{}",
            settings.site,
            settings.pad,
            utc_compact(started)
        );
        let mut path = dir.join(format!("{stem}.mcap"));
        let mut n = 1;
        let file = loop {
            match File::options().write(true).create_new(true).open(&path) {
                Ok(f) => break f,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1000 => {
                    path = dir.join(format!("{stem}-{n}.mcap"));
                    n += 1;
                }
                Err(e) => return Err(record_err(&path, e)),
            }
        };
        let setup = RecordedSetup::new(config, settings, started);
        // The rocket as flown, in our TOML (an .ork is kept as its import, so a replay sees the
        // same rocket without the importer).
        let rocket_text =
            crate::rocket_file::to_toml(&crate::rocket_file::load(&config.rocket)?.rocket)
                .into_bytes();
        let mut motor_files = Vec::new();
        if let Some(dir) = &config.motors_dir {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
                .map_err(|e| record_err(dir, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.extension()
                        .and_then(|e| e.to_str())
                        .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "eng" | "rse"))
                })
                .collect();
            entries.sort();
            for p in entries {
                let name = p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                motor_files.push((name, std::fs::read(&p).map_err(|e| record_err(&p, e))?));
            }
        }
        let io = |e: mcap::McapError| record_err(&path, e);
        let options = mcap::WriteOptions::new()
            .compression(None)
            .profile(PROFILE)
            .library(format!("tipoff {}", env!("CARGO_PKG_VERSION")));
        let mut writer = options.create(BufWriter::new(file)).map_err(io)?;
        let setup_json = serde_json::to_string(&setup).expect("the setup serializes");
        writer
            .write_metadata(&mcap::records::Metadata {
                name: SETUP_METADATA.into(),
                metadata: BTreeMap::from([("json".to_string(), setup_json)]),
            })
            .map_err(io)?;
        let at = time_ns(started);
        writer
            .attach(&mcap::Attachment {
                log_time: at,
                create_time: at,
                name: ROCKET_ATTACHMENT.into(),
                media_type: "application/toml".into(),
                data: Cow::Owned(rocket_text),
            })
            .map_err(io)?;
        for (name, data) in motor_files {
            writer
                .attach(&mcap::Attachment {
                    log_time: at,
                    create_time: at,
                    name: format!("{MOTOR_ATTACHMENT_PREFIX}{name}"),
                    media_type: "text/plain".into(),
                    data: Cow::Owned(data),
                })
                .map_err(io)?;
        }
        let channels = Channels::declare(&mut writer, &settings.pad).map_err(io)?;
        writer.flush().map_err(io)?;
        let state = WriterState {
            writer,
            channels,
            sequence: 0,
            summary: RecordSummary {
                path: path.clone(),
                ..RecordSummary::default()
            },
            dirty: false,
            failed: false,
        };
        let (tx, rx) = sync_channel(QUEUE_CAPACITY);
        let thread = std::thread::Builder::new()
            .name("tipoff-record".into())
            .spawn(move || writer_loop(state, rx))
            .map_err(|e| record_err(&path, e))?;
        info!(path = %path.display(), "recording");
        Ok(RecordFile {
            recorder: Recorder { tx },
            path,
            thread: Some(thread),
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A handle to record through.
    pub fn recorder(&self) -> Recorder {
        self.recorder.clone()
    }

    /// Writes what is queued, the summary and the footer, syncs the file and returns the counts.
    /// Blocks until the writer is done (call it from a blocking context or `spawn_blocking`).
    pub fn finish(mut self) -> RecordSummary {
        let _ = self.recorder.tx.send(Command::Finish);
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(summary)) => summary,
            _ => RecordSummary {
                path: self.path.clone(),
                ..RecordSummary::default()
            },
        }
    }
}

impl Drop for RecordFile {
    fn drop(&mut self) {
        if let Some(thread) = self.thread.take() {
            let _ = self.recorder.tx.send(Command::Finish);
            let _ = thread.join();
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Reading

/// One recorded message, decoded.
#[derive(Clone, Debug)]
pub struct Event {
    /// When the node received or produced it.
    pub at: Time,
    /// What it was.
    pub entry: Entry,
}

/// A record read back.
#[derive(Clone, Debug)]
pub struct Record {
    /// The setup (none in files written by something else).
    pub setup: Option<RecordedSetup>,
    /// The rocket file's text.
    pub rocket_toml: Option<String>,
    /// Extra thrust curves: file name and text.
    pub motor_files: Vec<(String, String)>,
    /// Every message, in file order.
    pub events: Vec<Event>,
    /// Messages per topic.
    pub counts: BTreeMap<String, u64>,
    /// Set when the file was cut short (no footer: the node did not close it, e.g. killed with
    /// SIGKILL or the power lost): what was read and what was dropped.
    pub cut_short: Option<CutShort>,
}

/// What of a record cut short was read: every whole record up to the cut, and the whole
/// messages of a last chunk torn by it (an unfinished chunk still carries the writer's
/// placeholder lengths, `u64::MAX`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CutShort {
    /// Size of the file (bytes).
    pub file_bytes: u64,
    /// Bytes of whole records read (the magic included).
    pub read_bytes: u64,
    /// Bytes dropped at the end: a record, or a message of the torn chunk, that the cut tore.
    pub dropped_bytes: u64,
    /// Whole messages read from the torn last chunk (0: no chunk was torn).
    pub torn_chunk_messages: u64,
}

impl std::fmt::Display for CutShort {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the record was cut short (no footer: the node did not close it); read {} of its {} bytes",
            self.read_bytes, self.file_bytes
        )?;
        if self.torn_chunk_messages > 0 {
            write!(
                f,
                ", {} whole messages of its torn last chunk among them",
                self.torn_chunk_messages
            )?;
        }
        write!(f, "; dropped the last {} bytes", self.dropped_bytes)
    }
}

/// The MCAP magic, at both ends of a whole file.
const MCAP_MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";
/// MCAP opcodes the cut-short reader looks at.
const OP_FOOTER: u8 = 0x02;
const OP_MESSAGE: u8 = 0x05;
const OP_CHUNK: u8 = 0x06;

/// The length field of the record at `at` (opcode, u64 length, body), if its 9 bytes are there.
fn record_len(bytes: &[u8], at: usize) -> Option<u64> {
    let b = bytes.get(at.checked_add(1)?..at.checked_add(9)?)?;
    Some(u64::from_le_bytes(b.try_into().ok()?))
}

/// The end of the record at `at` when it is whole in `bytes[..end]`.
fn whole_record_end(bytes: &[u8], at: usize, end: usize) -> Option<usize> {
    let len = usize::try_from(record_len(bytes, at)?).ok()?;
    let stop = at.checked_add(9)?.checked_add(len)?;
    (stop <= end).then_some(stop)
}

/// A record cut short, made whole: `None` when `bytes` is not an MCAP file cut short (a whole
/// file, or one the MCAP reader must judge: another magic, a footer without the end magic).
/// Else the magic, every whole top-level record before the cut, the whole records of a torn
/// uncompressed last chunk (schemas, channels, messages, as records outside a chunk, which MCAP
/// allows), and a footer with no summary; with what was kept and dropped.
fn mend_cut_short(bytes: &[u8]) -> Option<(Vec<u8>, CutShort)> {
    if bytes.len() < MCAP_MAGIC.len() || bytes[..MCAP_MAGIC.len()] != MCAP_MAGIC[..] {
        return None;
    }
    let end = bytes.len();
    let mut at = MCAP_MAGIC.len();
    let mut mended = MCAP_MAGIC.to_vec();
    let mut read_to = at;
    let mut torn_chunk_messages = 0u64;
    while at < end {
        if let Some(stop) = whole_record_end(bytes, at, end) {
            if bytes[at] == OP_FOOTER {
                // A footer: whole when the end magic follows it at the very end; else (junk
                // after it, a broken end magic) the MCAP reader says what is wrong.
                return None;
            }
            mended.extend_from_slice(&bytes[at..stop]);
            at = stop;
            read_to = stop;
            continue;
        }
        if bytes[at] == OP_CHUNK {
            // The unfinished chunk: its header (start and end time, uncompressed size, CRC,
            // compression, compressed size), then its records while whole.
            let mut inner = at + 9 + 8 + 8 + 8 + 4;
            let name_len = bytes
                .get(inner..inner + 4)
                .and_then(|b| b.try_into().ok())
                .map(u32::from_le_bytes);
            if name_len == Some(0) {
                inner += 4 + 8;
                while inner < end {
                    let Some(stop) = whole_record_end(bytes, inner, end) else {
                        break;
                    };
                    if bytes[inner] == OP_MESSAGE {
                        torn_chunk_messages += 1;
                    }
                    mended.extend_from_slice(&bytes[inner..stop]);
                    inner = stop;
                    read_to = stop;
                }
            }
        }
        break;
    }
    // The footer: no summary section (offsets 0, CRC 0: not checked), then the end magic.
    mended.push(OP_FOOTER);
    mended.extend_from_slice(&20u64.to_le_bytes());
    mended.extend_from_slice(&[0u8; 20]);
    mended.extend_from_slice(MCAP_MAGIC);
    let cut = CutShort {
        file_bytes: end as u64,
        read_bytes: read_to as u64,
        dropped_bytes: (end - read_to) as u64,
        torn_chunk_messages,
    };
    Some((mended, cut))
}

fn decode_entry(topic: &str, data: &[u8]) -> std::result::Result<Option<Entry>, String> {
    let parts: Vec<&str> = topic.trim_start_matches('/').split('/').collect();
    let cdr = Encoding::Cdr;
    let e = |e: tipoff_msgs::Error| e.to_string();
    Ok(match parts.as_slice() {
        ["tipoff", keys::SITE_WIND] => Some(Entry::SiteWind(cdr.decode(data).map_err(e)?)),
        ["tipoff", _, t] => match Topic::parse(t) {
            Some(Topic::Wind) => Some(Entry::Wind(cdr.decode(data).map_err(e)?)),
            Some(Topic::Motor) => Some(Entry::Motor(cdr.decode(data).map_err(e)?)),
            Some(Topic::Rocket) => Some(Entry::FlightCard(cdr.decode(data).map_err(e)?)),
            Some(Topic::Advice) => Some(Entry::Advice(cdr.decode(data).map_err(e)?)),
            Some(Topic::Status) => Some(Entry::Status(cdr.decode(data).map_err(e)?)),
            Some(Topic::Preview) => Some(Entry::Preview(cdr.decode(data).map_err(e)?)),
            None => None,
        },
        ["tipoff", _, t, "undecodable"] => {
            Topic::parse(t).map(|t| Entry::Undecodable(t, data.to_vec()))
        }
        _ => None,
    })
}

/// Checks that the records of an uncompressed chunk (opcode, u64 length, body) each fit inside
/// it; compressed chunks are left to the MCAP reader, which refuses them by name (this build
/// reads none). The error names the offset and lengths.
fn check_chunk_framing(
    header: &mcap::records::ChunkHeader,
    data: &[u8],
) -> std::result::Result<(), String> {
    if !header.compression.is_empty() {
        return Ok(());
    }
    let end = usize::try_from(header.compressed_size).map_or(data.len(), |n| n.min(data.len()));
    let mut at = 0usize;
    while at < end {
        let left = end - at;
        if left < 9 {
            return Err(format!(
                "chunk: {left} stray bytes at its end, too few for a record's opcode and length"
            ));
        }
        let len = u64::from_le_bytes(
            data[at + 1..at + 9]
                .try_into()
                .expect("a slice of 8 bytes is a [u8; 8]"),
        );
        let room = left - 9;
        match usize::try_from(len) {
            Ok(n) if n <= room => at += 9 + n,
            _ => {
                return Err(format!(
                    "chunk: a record of {len} bytes at offset {at} overruns the chunk ({room} bytes left)"
                ));
            }
        }
    }
    Ok(())
}

impl Record {
    /// Reads and decodes a record file (all of it into memory).
    pub fn read(path: &Path) -> Result<Record> {
        let bytes = std::fs::read(path).map_err(|e| record_err(path, e))?;
        Self::from_bytes(&bytes).map_err(|m| record_err(path, m))
    }

    /// Decodes a record from its bytes.
    ///
    /// A file cut short (no footer: a node killed with SIGKILL, the power lost) is read up to the
    /// last whole record, the whole messages of a torn last chunk included, and says so in
    /// [`Record::cut_short`]; any other damage is an error.
    pub fn from_bytes(bytes: &[u8]) -> std::result::Result<Record, String> {
        use mcap::records::Record as R;
        let mended = mend_cut_short(bytes);
        let (bytes, cut_short) = match &mended {
            Some((b, cut)) => (b.as_slice(), Some(cut.clone())),
            None => (bytes, None),
        };
        let mut record = Record {
            setup: None,
            rocket_toml: None,
            motor_files: Vec::new(),
            events: Vec::new(),
            counts: BTreeMap::new(),
            cut_short,
        };
        let mut topics: BTreeMap<u16, String> = BTreeMap::new();
        let mut take = |r: R<'_>| -> std::result::Result<(), String> {
            match r {
                R::Channel(c) => {
                    topics.insert(c.id, c.topic);
                }
                R::Metadata(m) if m.name == SETUP_METADATA => {
                    let json = m
                        .metadata
                        .get("json")
                        .ok_or("metadata tipoff.setup has no key json")?;
                    let setup: RecordedSetup = serde_json::from_str(json)
                        .map_err(|e| format!("metadata tipoff.setup: {e}"))?;
                    setup
                        .started
                        .validate("started")
                        .map_err(|e| format!("metadata tipoff.setup: {e}"))?;
                    record.setup = Some(setup);
                }
                R::Attachment { header, data, .. } => {
                    let text = String::from_utf8_lossy(&data).into_owned();
                    if header.name == ROCKET_ATTACHMENT {
                        record.rocket_toml = Some(text);
                    } else if let Some(name) = header.name.strip_prefix(MOTOR_ATTACHMENT_PREFIX) {
                        record.motor_files.push((name.to_string(), text));
                    }
                }
                R::Message { header, data } => {
                    let topic = topics.get(&header.channel_id).ok_or_else(|| {
                        format!("message on unknown channel {}", header.channel_id)
                    })?;
                    if header.log_time > MAX_LOG_TIME_NS {
                        return Err(format!(
                            "message {} on {topic}: log_time {} ns is past the last time a record \
                             can hold, {MAX_LOG_TIME_NS} ns (2038-01-19T03:14:07Z: the stamps \
                             are builtin_interfaces/Time, whole seconds in an i32)",
                            header.sequence, header.log_time
                        ));
                    }
                    *record.counts.entry(topic.clone()).or_default() += 1;
                    if let Some(entry) = decode_entry(topic, &data)
                        .map_err(|e| format!("message {} on {topic}: {e}", header.sequence))?
                    {
                        record.events.push(Event {
                            at: ns_time(header.log_time),
                            entry,
                        });
                    }
                }
                _ => {}
            }
            Ok(())
        };
        // Chunks are opened here rather than by mcap's ChunkFlattener, so that their framing is
        // checked first: mcap 0.26 subtracts an inner record's length from what is left of an
        // uncompressed chunk without checking it fits (an overflow panic in a debug build, a
        // misread in release; found by the `record_read` fuzz target).
        let reader = mcap::read::LinearReader::new(bytes).map_err(|e| e.to_string())?;
        for r in reader {
            match r.map_err(|e| e.to_string())? {
                R::Chunk { header, data } => {
                    check_chunk_framing(&header, &data)?;
                    let chunk = mcap::read::ChunkReader::new(header, &data)
                        .map_err(|e| format!("chunk: {e}"))?;
                    for inner in chunk {
                        take(inner.map_err(|e| format!("chunk: {e}"))?)?;
                    }
                }
                other => take(other)?,
            }
        }
        Ok(record)
    }

    /// The advisor the record's own setup describes, at the run's start.
    pub fn advisor(&self) -> Result<Advisor> {
        let setup = self.setup.as_ref().ok_or_else(|| Error::Io {
            path: PathBuf::from(SETUP_METADATA),
            message: "the record has no tipoff.setup metadata: pass --config".into(),
        })?;
        let rocket_text = self.rocket_toml.as_deref().ok_or_else(|| Error::Io {
            path: PathBuf::from(ROCKET_ATTACHMENT),
            message: "the record has no rocket.toml attachment: pass --config".into(),
        })?;
        let rocket = Rocket::from_toml_str(rocket_text, ROCKET_ATTACHMENT)?;
        let mut catalog = Catalog::bundled();
        if !self.motor_files.is_empty() {
            catalog.merge(Catalog::from_sources(self.motor_files.clone())?);
        }
        let motor = crate::daemon::default_motor(
            &rocket,
            &catalog,
            setup.motor.as_deref(),
            setup.motor_manufacturer.as_deref(),
        )?;
        Ok(Advisor::new(
            setup.settings.clone(),
            rocket,
            catalog,
            motor,
            setup.started,
        )?)
    }

    /// The first message's time (the run's start when the setup is missing).
    pub fn started(&self) -> Time {
        self.setup
            .as_ref()
            .map(|s| s.started)
            .or_else(|| self.events.first().map(|e| e.at))
            .unwrap_or(Time::ZERO)
    }
}

// ---------------------------------------------------------------------------------------------
// Replay

/// One field that differs between a recorded and a replayed advice.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FieldDiff {
    /// The field, as in `LaunchAdvice.msg`.
    pub field: &'static str,
    /// Recorded value.
    pub recorded: String,
    /// Value the advisor gives now.
    pub replayed: String,
}

/// A recorded advice that the advisor would now give differently.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AdviceDiff {
    /// When it was published (s since the start of the run).
    pub t_s: f64,
    /// Its `seq` in the record.
    pub seq: u64,
    /// Recorded GO/NO-GO.
    pub recorded_go: bool,
    /// GO/NO-GO now (none: the advisor now gives no advice at that point).
    pub replayed_go: Option<bool>,
    /// The fields that differ.
    pub fields: Vec<FieldDiff>,
}

/// A recorded advice that breaks a safety invariant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// When (s since the start of the run).
    pub t_s: f64,
    /// Its `seq`.
    pub seq: u64,
    /// What is wrong.
    pub what: Vec<String>,
}

/// What a replay found.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ReplayReport {
    /// Messages per topic in the record.
    pub counts: BTreeMap<String, u64>,
    /// Inputs fed to the advisor.
    pub inputs: u64,
    /// Recorded advice compared.
    pub advice_compared: u64,
    /// Recorded advice the advisor would now give differently.
    pub differences: Vec<AdviceDiff>,
    /// Recorded advice that breaks a safety invariant.
    pub violations: Vec<Violation>,
    /// The record was cut short (no footer): what of it was read (null: the whole file).
    pub cut_short: Option<CutShort>,
}

/// Relative tolerance of the comparison of numbers.
pub const REPLAY_REL_TOL: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= REPLAY_REL_TOL * a.abs().max(b.abs()).max(1e-12)
}

/// The fields of two advices that differ, ignoring stamp, seq and the ages.
pub fn advice_diff(recorded: &LaunchAdvice, replayed: &LaunchAdvice) -> Vec<FieldDiff> {
    let mut out = Vec::new();
    let mut text = |field: &'static str, a: String, b: String| {
        if a != b {
            out.push(FieldDiff {
                field,
                recorded: a,
                replayed: b,
            });
        }
    };
    text("go", recorded.go.to_string(), replayed.go.to_string());
    text(
        "reasons",
        format!("{:?}", recorded.reasons),
        format!("{:?}", replayed.reasons),
    );
    text("rocket", recorded.rocket.clone(), replayed.rocket.clone());
    text("motor", recorded.motor.clone(), replayed.motor.clone());
    text(
        "wind_samples",
        recorded.wind_samples.to_string(),
        replayed.wind_samples.to_string(),
    );
    type Field = (&'static str, fn(&LaunchAdvice) -> f64);
    let numbers: [Field; 22] = [
        ("launcher_m", |a| a.launcher_m),
        ("wind_speed_mps", |a| a.wind_speed_mps),
        ("wind_from_deg", |a| a.wind_from_deg),
        ("gust_mps", |a| a.gust_mps),
        ("wind_span_s", |a| a.wind_span_s),
        ("v_tip_mps", |a| a.v_tip_mps),
        ("v_burnout_mps", |a| a.v_burnout_mps),
        ("apogee_m", |a| a.apogee_m),
        ("time_to_apogee_s", |a| a.time_to_apogee_s),
        ("natural_freq_rad_s", |a| a.natural_freq_rad_s),
        ("damping_ratio", |a| a.damping_ratio),
        ("alpha_wind_rad", |a| a.alpha_wind_rad),
        ("alpha_peak_rad", |a| a.alpha_peak_rad),
        ("gamma_wind_rad", |a| a.gamma_wind_rad),
        ("gamma_rad", |a| a.gamma_rad),
        ("turn_loss_m", |a| a.turn_loss_m),
        ("ymax_m", |a| a.ymax_m),
        ("ymax_tilted_m", |a| a.ymax_tilted_m),
        ("tilt_deg", |a| a.tilt_deg),
        ("tilt_azimuth_deg", |a| a.tilt_azimuth_deg),
        ("critical_wind_mps", |a| a.critical_wind_mps),
        ("static_margin_cal", |a| a.static_margin_cal),
    ];
    for (field, get) in numbers {
        let (a, b) = (get(recorded), get(replayed));
        if !close(a, b) {
            out.push(FieldDiff {
                field,
                recorded: a.to_string(),
                replayed: b.to_string(),
            });
        }
    }
    out
}

/// Re-runs `advisor` over the record's inputs at their receive times. At each recorded advice the
/// heartbeat is run at that time (it turns stale wind NO-GO, as the node's does) and the advice
/// it then holds is compared with the recorded one. Each recorded advice is also checked against
/// the safety invariants under the limits it was given under.
pub fn replay(record: &Record, mut advisor: Advisor) -> ReplayReport {
    // Recorded advice is judged by the limits it was given under (the record's own setup).
    let settings = record
        .setup
        .as_ref()
        .map_or_else(|| advisor.settings().clone(), |s| s.settings.clone());
    // The oracle's own physics judges each GO for the recorded rocket (the record's attachment;
    // the advisor's when it has none) on the recorded launcher, with every motor the advice may
    // be for: the advisor's, the record's default, and each one a selection names.
    let pad_rocket = record
        .rocket_toml
        .as_deref()
        .and_then(|t| Rocket::from_toml_str(t, ROCKET_ATTACHMENT).ok())
        .unwrap_or_else(|| advisor.rocket().clone());
    // And the recovery field the advisor was given, if any: a GO must land inside it.
    let mut oracle = WindOracle::new(settings.limits, settings.span_s, settings.staleness_s)
        .with_pad(&pad_rocket, settings.launcher_m)
        .with_field(settings.landing.field.clone());
    if settings.gust == crate::advisor::GustMode::Wmo3s {
        oracle = oracle.with_wmo_gust();
    }
    if let Some(m) = advisor.motor() {
        oracle.motor(m);
    }
    if let Some(setup) = &record.setup
        && let Ok(Some(m)) = crate::daemon::default_motor(
            &pad_rocket,
            advisor.catalog(),
            setup.motor.as_deref(),
            setup.motor_manufacturer.as_deref(),
        )
    {
        oracle.motor(&m);
    }
    let started = record.started();
    let t_s = |at: Time| at.seconds_since(started);
    let mut report = ReplayReport {
        counts: record.counts.clone(),
        cut_short: record.cut_short.clone(),
        ..ReplayReport::default()
    };
    for ev in &record.events {
        let now = ev.at;
        oracle.clock(now);
        match &ev.entry {
            Entry::Wind(w) => {
                report.inputs += 1;
                oracle.wind(now, w);
                advisor.on_wind_from(now, w.clone(), WindOrigin::Pad);
            }
            Entry::SiteWind(w) => {
                report.inputs += 1;
                oracle.wind(now, w);
                advisor.on_wind_from(now, w.clone(), WindOrigin::Site);
            }
            Entry::Motor(m) => {
                report.inputs += 1;
                if let Ok(found) = advisor.catalog().find(&m.motor, m.manufacturer.as_deref()) {
                    let found = found.clone();
                    oracle.motor(&found);
                }
                advisor.on_motor(now, m.clone());
            }
            Entry::FlightCard(card) => {
                report.inputs += 1;
                advisor.on_flight_card(now, card.clone());
                // An accepted card changes the rocket: the oracle's physics follows it, for the
                // motor now in force.
                if advisor.flight_card().is_some_and(|c| c.accepted_at == now) {
                    oracle.rocket(advisor.rocket());
                    if let Some(m) = advisor.motor() {
                        oracle.motor(m);
                    }
                }
            }
            Entry::Undecodable(topic, _) => {
                report.inputs += 1;
                advisor.on_undecodable(now, *topic, "undecodable (recorded)");
            }
            Entry::Advice(recorded) => {
                report.advice_compared += 1;
                let what = oracle.check(now, recorded);
                if !what.is_empty() {
                    report.violations.push(Violation {
                        t_s: t_s(now),
                        seq: recorded.seq,
                        what,
                    });
                }
                let replayed = advisor.tick(now).advice.or_else(|| advisor.advice(now));
                match replayed {
                    Some(r) => {
                        let fields = advice_diff(recorded, &r);
                        if !fields.is_empty() {
                            report.differences.push(AdviceDiff {
                                t_s: t_s(now),
                                seq: recorded.seq,
                                recorded_go: recorded.go,
                                replayed_go: Some(r.go),
                                fields,
                            });
                        }
                    }
                    None => report.differences.push(AdviceDiff {
                        t_s: t_s(now),
                        seq: recorded.seq,
                        recorded_go: recorded.go,
                        replayed_go: None,
                        fields: Vec::new(),
                    }),
                }
            }
            // A preview's landing ellipse entered the live advisor (the field check): so here.
            Entry::Preview(p) => {
                advisor.on_preview(now, p);
            }
            Entry::Status(_) => {}
        }
    }
    report
}
