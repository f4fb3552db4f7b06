//! The record reader and `tipoff replay` under fuzzing, shared by the cargo-fuzz target
//! `record_read` and the bounded proptest run of the test suite (`tests/tests/integration/fuzz.rs`
//! includes this file; `replay.rs` there uses [`rewrite`] and [`McapBuilder`] to alter records).
//!
//! - [`check_record_bytes`]: any bytes into [`Record::from_bytes`]: no panic; an error is a
//!   non-empty sentence; a record that reads is replayed (when it carries its setup) without a
//!   panic.
//! - [`fuzz_record`]: a byte stream becomes a well-formed MCAP with the validation rocket's setup
//!   and up to 64 messages whose log times include the extremes (0, `u64::MAX`, around the end
//!   of `i32` seconds, steps back in time) and whose payloads are valid wind, motor and advice
//!   messages with edge values, or garbage; then maybe a byte flipped or the file cut short. The
//!   reader must end with a record or a named error, and a replay of what it reads must end with
//!   a report, never a panic.
//!
//! Only `tipoff-*` crates, `mcap`, `serde_json` and `std` are used here.

#![allow(dead_code)]

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;

use mcap::records::{MessageHeader, Record as R};
use tipoff_estimator::advice::Limits;
use tipoff_estimator::atmosphere::Site;
use tipoff_msgs::{Encoding, LaunchAdvice, Message, MotorSelection, Time, Topic, WindSample, ros2};
use tipoff_node::advisor::AdvisorSettings;
use tipoff_node::record::{
    MAX_LOG_TIME_NS, MESSAGE_ENCODING, RAW_ENCODING, ROCKET_ATTACHMENT, Record, RecordedSetup,
    SCHEMA_ENCODING, SETUP_METADATA, replay, ros2msg_schema,
};

/// The validation rocket, the rocket every generated record carries.
pub const ROCKET_TOML: &str = include_str!("../config/rockets/report-validation.toml");

/// The pad of generated records.
pub const PAD: &str = "fuzz";

/// Copies the MCAP `bytes` record by record (schemas, channels, metadata, attachments,
/// messages, in file order) into a new MCAP, passing each message through `edit` with its topic
/// (`None` drops it). Panics on a file that does not read: it is for records known to be good.
pub fn rewrite(
    bytes: &[u8],
    mut edit: impl FnMut(&str, MessageHeader, Vec<u8>) -> Option<(MessageHeader, Vec<u8>)>,
) -> Vec<u8> {
    let mut w = mcap::Writer::with_options(
        Cursor::new(Vec::new()),
        mcap::WriteOptions::new().compression(None),
    )
    .expect("an MCAP writer in memory");
    let mut schemas: BTreeMap<u16, u16> = BTreeMap::from([(0, 0)]);
    let mut channels: BTreeMap<u16, (u16, String)> = BTreeMap::new();
    for r in mcap::read::ChunkFlattener::new(bytes).expect("the record reads") {
        match r.expect("the record reads") {
            R::Schema { header, data } => {
                let id = w
                    .add_schema(&header.name, &header.encoding, &data)
                    .expect("schema");
                schemas.insert(header.id, id);
            }
            R::Channel(c) => {
                let schema = schemas.get(&c.schema_id).copied().unwrap_or(0);
                let id = w
                    .add_channel(schema, &c.topic, &c.message_encoding, &c.metadata)
                    .expect("channel");
                channels.insert(c.id, (id, c.topic));
            }
            R::Metadata(m) => w.write_metadata(&m).expect("metadata"),
            R::Attachment { header, data, .. } => w
                .attach(&mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name,
                    media_type: header.media_type,
                    data: Cow::Borrowed(&data),
                })
                .expect("attachment"),
            R::Message { header, data } => {
                let (id, topic) = channels
                    .get(&header.channel_id)
                    .cloned()
                    .expect("a message on a declared channel");
                if let Some((mut h, d)) = edit(&topic, header, data.into_owned()) {
                    h.channel_id = id;
                    w.write_to_known_channel(&h, &d).expect("message");
                }
            }
            _ => {}
        }
    }
    w.finish().expect("finish");
    w.into_inner().into_inner()
}

/// An MCAP laid out as the node writes one: the setup metadata, the rocket attachment, a
/// channel per topic; messages appended with any log time.
pub struct McapBuilder {
    w: mcap::Writer<Cursor<Vec<u8>>>,
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
}

impl std::fmt::Debug for McapBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapBuilder")
            .field("sequence", &self.sequence)
            .finish_non_exhaustive()
    }
}

/// The advisor settings of generated records.
pub fn settings() -> AdvisorSettings {
    AdvisorSettings {
        site: "field".into(),
        pad: PAD.into(),
        span_s: 2.0,
        staleness_s: 5.0,
        launcher_m: 0.914,
        airframe_error_rad: None,
        thrust_misalignment_rad: None,
        atmosphere: Site::default(),
        limits: Limits::default(),
        preview: false,
        allowed_motor_sources: Vec::new(),
        allowed_card_sources: Vec::new(),
        landing: Default::default(),
        gust: Default::default(),
    }
}

impl McapBuilder {
    /// A record of a run that started at `started`.
    pub fn new(started: Time) -> Self {
        let mut w = mcap::Writer::with_options(
            Cursor::new(Vec::new()),
            mcap::WriteOptions::new().compression(None),
        )
        .expect("an MCAP writer in memory");
        let setup = RecordedSetup {
            tipoff_version: "fuzz".into(),
            started,
            rocket_file: "report-validation.toml".into(),
            motor: None,
            motor_manufacturer: None,
            settings: settings(),
        };
        w.write_metadata(&mcap::records::Metadata {
            name: SETUP_METADATA.into(),
            metadata: BTreeMap::from([(
                "json".to_string(),
                serde_json::to_string(&setup).expect("the setup serializes"),
            )]),
        })
        .expect("metadata");
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: ROCKET_ATTACHMENT.into(),
            media_type: "application/toml".into(),
            data: Cow::Borrowed(ROCKET_TOML.as_bytes()),
        })
        .expect("attachment");
        let mut channels = BTreeMap::new();
        let mut typed = |w: &mut mcap::Writer<_>, key: &'static str, name: &str, schema: String| {
            let s = w
                .add_schema(name, SCHEMA_ENCODING, schema.as_bytes())
                .expect("schema");
            let topic = ros2::topic(PAD, Topic::parse(key).expect("a topic"));
            let id = w
                .add_channel(s, &topic, MESSAGE_ENCODING, &BTreeMap::new())
                .expect("channel");
            channels.insert(key, id);
        };
        typed(
            &mut w,
            "wind",
            WindSample::TYPE_NAME,
            ros2msg_schema::<WindSample>(),
        );
        typed(
            &mut w,
            "motor",
            MotorSelection::TYPE_NAME,
            ros2msg_schema::<MotorSelection>(),
        );
        typed(
            &mut w,
            "advice",
            LaunchAdvice::TYPE_NAME,
            ros2msg_schema::<LaunchAdvice>(),
        );
        let raw = format!("{}/undecodable", ros2::topic(PAD, Topic::Wind));
        let id = w
            .add_channel(0, &raw, RAW_ENCODING, &BTreeMap::new())
            .expect("channel");
        channels.insert("wind/undecodable", id);
        Self {
            w,
            channels,
            sequence: 0,
        }
    }

    /// Appends `data` on `channel` ("wind", "motor", "advice", "wind/undecodable") at
    /// `log_time_ns`.
    pub fn message(&mut self, channel: &str, log_time_ns: u64, data: &[u8]) {
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id: self.channels[channel],
            sequence: self.sequence,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        };
        self.w
            .write_to_known_channel(&header, data)
            .expect("message");
    }

    /// The file's bytes.
    pub fn finish(mut self) -> Vec<u8> {
        self.w.finish().expect("finish");
        self.w.into_inner().into_inner()
    }
}

/// Any bytes as a record file: no panic; an error is a sentence; what reads is replayed.
pub fn check_record_bytes(bytes: &[u8]) {
    match Record::from_bytes(bytes) {
        Err(e) => assert!(!e.trim().is_empty(), "an empty error"),
        Ok(record) => {
            if let Ok(advisor) = record.advisor() {
                let report = replay(&record, advisor);
                assert!(report.advice_compared as usize <= record.events.len());
                for d in &report.differences {
                    assert!(d.t_s.is_finite(), "{d:?}");
                }
            }
        }
    }
}

/// A reader of fuzz bytes (zero once they run out).
struct Take<'a>(&'a [u8]);

impl Take<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    fn f64_edge(&mut self, hi: f64) -> f64 {
        match self.u8() % 8 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1.0,
            3 => f64::MAX,
            4 => hi,
            _ => hi * f64::from(self.u8()) / 255.0,
        }
    }
}

/// A stamp: ordinary, zero, or an extreme.
fn stamp(t: &mut Take<'_>, base: Time) -> Time {
    match t.u8() % 6 {
        0 => Time::ZERO,
        1 => Time {
            sec: i32::MAX,
            nanosec: 999_999_999,
        },
        2 => Time {
            sec: i32::MIN,
            nanosec: 0,
        },
        3 => Time {
            sec: t.u32() as i32,
            nanosec: t.u32(),
        },
        _ => base,
    }
}

/// A well-formed record from `data` with extreme times and edge values, maybe corrupted; read
/// and replayed (see the module docs).
pub fn fuzz_record(data: &[u8]) {
    let mut t = Take(data);
    let start_ns: u64 = match t.u8() % 5 {
        0 => 0,
        1 => MAX_LOG_TIME_NS,
        2 => 1_700_000_000_000_000_000,
        3 => t.u64() % (MAX_LOG_TIME_NS + 1),
        _ => t.u64(),
    };
    let started = match t.u8() % 4 {
        0 => tipoff_node::record::ns_time(start_ns),
        1 => Time {
            sec: i32::MIN,
            nanosec: 0,
        },
        2 => Time {
            sec: t.u32() as i32,
            nanosec: t.u32(),
        },
        _ => Time {
            sec: i32::MAX,
            nanosec: 999_999_999,
        },
    };
    let mut b = McapBuilder::new(started);
    let mut now = start_ns;
    let n = usize::from(t.u8() % 64);
    for _ in 0..n {
        now = match t.u8() % 8 {
            0 => 0,
            1 => u64::MAX,
            2 => MAX_LOG_TIME_NS,
            3 => MAX_LOG_TIME_NS + 1,
            4 => now.saturating_sub(u64::from(t.u32())),
            _ => now.saturating_add(u64::from(t.u32()) * 1000),
        };
        let base = tipoff_node::record::ns_time(now.min(MAX_LOG_TIME_NS));
        match t.u8() % 5 {
            0 | 1 => {
                let mut w = WindSample::new(t.f64_edge(30.0), t.f64_edge(360.0));
                w.gust_mps = (t.u8() % 2 == 0).then(|| t.f64_edge(40.0));
                w.stamp = stamp(&mut t, base);
                if let Ok(bytes) = Encoding::Cdr.encode(&w) {
                    b.message("wind", now, &bytes);
                }
            }
            2 => {
                let names = ["1/2A3T", "A8", "C6", "nope", ""];
                let mut m = MotorSelection::new(names[usize::from(t.u8()) % names.len()]);
                m.stamp = stamp(&mut t, base);
                if let Ok(bytes) = Encoding::Cdr.encode(&m) {
                    b.message("motor", now, &bytes);
                }
            }
            3 => {
                let a = LaunchAdvice {
                    stamp: stamp(&mut t, base),
                    go: t.u8() % 2 == 0,
                    gust_mps: t.f64_edge(20.0),
                    critical_wind_mps: t.f64_edge(20.0),
                    static_margin_cal: t.f64_edge(2.0) - 0.5,
                    v_tip_mps: t.f64_edge(40.0),
                    wind_age_s: t.f64_edge(100.0),
                    ..LaunchAdvice::default()
                };
                if let Ok(bytes) = Encoding::Cdr.encode(&a) {
                    b.message("advice", now, &bytes);
                }
            }
            _ => {
                let len = usize::from(t.u8() % 32);
                let junk: Vec<u8> = (0..len).map(|_| t.u8()).collect();
                let channel = if t.u8() % 2 == 0 {
                    "wind"
                } else {
                    "wind/undecodable"
                };
                b.message(channel, now, &junk);
            }
        }
    }
    let mut bytes = b.finish();
    match t.u8() % 4 {
        0 if !bytes.is_empty() => {
            let at = (t.u32() as usize) % bytes.len();
            bytes[at] ^= t.u8() | 1;
        }
        1 => bytes.truncate((t.u32() as usize) % (bytes.len() + 1)),
        _ => {}
    }
    check_record_bytes(&bytes);
}
