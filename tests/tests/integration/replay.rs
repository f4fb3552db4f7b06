//! `tipoff replay` on a record the binary wrote (`tipoff run --demo --record-dir`): unaltered it
//! replays with no difference and no violation; with one advice altered it reports that advice,
//! and only that one, as differing; with extreme or corrupt times it ends with a clear error (or
//! a report), never a panic; cut short (a node killed with SIGKILL, a torn last chunk) it replays
//! what is whole, with a warning naming what was dropped. The altered records are rewritten with the `mcap`
//! crate (`fuzz/record_harness.rs`, shared with the record reader's fuzz target).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

use serde_json::Value;
use tipoff_msgs::{Encoding, LaunchAdvice, Time};
use tipoff_node::record::MAX_LOG_TIME_NS;

use crate::common::{repo, tipoff_bin};
use crate::fuzz::record_harness::{McapBuilder, rewrite};

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("replay", name)
}

/// A record made by the binary, once per test run: `tipoff run --demo` for 4 s (the demo
/// anemometer sends wind every 0.5 s over loopback), recording, exit 0.
fn recorded() -> &'static [u8] {
    static RECORD: OnceLock<Vec<u8>> = OnceLock::new();
    RECORD.get_or_init(|| {
        let dir = scratch("made");
        let cfg = dir.join("node.toml");
        std::fs::write(
            &cfg,
            format!(
                "site = \"replay\"\npad = \"rpad\"\nrocket = {:?}\n[publish]\nheartbeat_s = 0.2\n[zenoh]\nmode = \"peer\"\nscouting = false\n",
                repo()
                    .join("config/rockets/report-validation.toml")
                    .display()
                    .to_string()
            ),
        )
        .expect("write config");
        let records = dir.join("records");
        let out = Command::new(tipoff_bin())
            .arg("run")
            .arg("--config")
            .arg(&cfg)
            .args(["--demo", "--duration-s", "4", "--record-dir"])
            .arg(&records)
            .stdin(Stdio::null())
            .output()
            .expect("tipoff runs");
        assert!(
            out.status.success(),
            "tipoff run --demo: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let files: Vec<PathBuf> = std::fs::read_dir(&records)
            .expect("record dir")
            .map(|e| e.expect("entry").path())
            .collect();
        assert_eq!(files.len(), 1, "one file per run: {files:?}");
        std::fs::read(&files[0]).expect("read the record")
    })
}

/// `tipoff replay FILE --json` on `bytes` written to `dir/name`.
fn replay(dir: &Path, name: &str, bytes: &[u8]) -> Output {
    let file = dir.join(name);
    std::fs::write(&file, bytes).expect("write the record");
    Command::new(tipoff_bin())
        .arg("replay")
        .arg(&file)
        .arg("--json")
        .output()
        .expect("tipoff replay runs")
}

fn report(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "one JSON object ({e}): {} / {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// A clear error: exit 1 (not a panic's 101), `error: reading the record …` naming `needle`.
fn assert_clear_error(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.starts_with("error: reading the record ") && stderr.contains(needle),
        "{stderr} (wanted {needle:?})"
    );
}

#[test]
fn replay_record_made_by_the_binary_no_difference_no_violation() {
    let dir = scratch("same");
    let out = replay(&dir, "same.mcap", recorded());
    let r = report(&out);
    assert_eq!(out.status.code(), Some(0), "{r:#}");
    assert_eq!(r["differences"], Value::Array(Vec::new()), "{r:#}");
    assert_eq!(r["violations"], Value::Array(Vec::new()), "{r:#}");
    let compared = r["advice_compared"].as_u64().expect("advice_compared");
    let inputs = r["inputs"].as_u64().expect("inputs");
    // 4 s of wind every 0.5 s, advice on each sample and on 0.2 s heartbeats.
    assert!(compared >= 5 && inputs >= 5, "{r:#}");
    assert_eq!(
        r["counts"]["/tipoff/rpad/advice"].as_u64(),
        Some(compared),
        "{r:#}"
    );
}

#[test]
fn replay_altered_advice_reported_as_differing() {
    let dir = scratch("altered");
    let mut n = 0;
    let mut altered: Option<(u64, f64)> = None;
    let bytes = rewrite(recorded(), |topic, header, data| {
        if topic.ends_with("/advice") {
            n += 1;
            if n == 3 {
                let mut a: LaunchAdvice = Encoding::Cdr.decode(&data).expect("advice decodes");
                let recorded_tilt = a.tilt_deg;
                a.tilt_deg += 1.5;
                altered = Some((a.seq, recorded_tilt));
                return Some((header, Encoding::Cdr.encode(&a).expect("encodes")));
            }
        }
        Some((header, data))
    });
    let (seq, tilt) = altered.expect("the record has a third advice");
    let out = replay(&dir, "altered.mcap", &bytes);
    let r = report(&out);
    assert_eq!(out.status.code(), Some(1), "a difference exits 1: {r:#}");
    let diffs = r["differences"].as_array().expect("differences");
    assert_eq!(diffs.len(), 1, "only the altered advice: {r:#}");
    assert_eq!(diffs[0]["seq"].as_u64(), Some(seq), "{r:#}");
    let fields = diffs[0]["fields"].as_array().expect("fields");
    assert_eq!(fields.len(), 1, "{r:#}");
    assert_eq!(fields[0]["field"], "tilt_deg");
    assert_eq!(fields[0]["recorded"], (tilt + 1.5).to_string());
    assert_eq!(fields[0]["replayed"], tilt.to_string());
    assert_eq!(r["violations"], Value::Array(Vec::new()), "{r:#}");
}

#[test]
fn replay_extreme_or_corrupt_times_clear_error_never_a_panic() {
    let dir = scratch("times");
    // A log time past the end of i32 seconds, on the fourth message.
    let mut n = 0;
    let late = rewrite(recorded(), |_, mut header, data| {
        n += 1;
        if n == 4 {
            header.log_time = u64::MAX;
        }
        Some((header, data))
    });
    let out = replay(&dir, "late.mcap", &late);
    assert_clear_error(&out, &format!("log_time {} ns is past", u64::MAX));
    let just_past = rewrite(recorded(), |_, mut header, data| {
        header.log_time = MAX_LOG_TIME_NS + 1;
        Some((header, data))
    });
    let out = replay(&dir, "just-past.mcap", &just_past);
    assert_clear_error(&out, "log_time 2147483648000000000 ns is past");
    // The header's magic broken: the MCAP reader's error (a file cut short replays: below).
    let whole = recorded();
    let mut broken = whole.to_vec();
    broken[3] ^= 0xff;
    let out = replay(&dir, "magic.mcap", &broken);
    assert_clear_error(&out, "magic.mcap");
    // A setup stamp with nanoseconds out of range.
    let bad_start = McapBuilder::new(Time {
        sec: 0,
        nanosec: 2_000_000_000,
    })
    .finish();
    let out = replay(&dir, "bad-start.mcap", &bad_start);
    assert_clear_error(&out, "nanosec must be < 1000000000");
    // The extremes a record can hold replay to a report: a run "started" at i32::MIN s, wind at
    // 0 ns, at the last nanosecond of i32 seconds and back at 5 ns, and an advice (an empty one,
    // which differs from the advisor's) at that last nanosecond, 2³² s after the start: its
    // time since the start once overflowed `Time::seconds_since` (a panic in a debug build).
    let mut b = McapBuilder::new(Time {
        sec: i32::MIN,
        nanosec: 0,
    });
    let wind = Encoding::Cdr
        .encode(&tipoff_msgs::WindSample::new(3.0, 270.0))
        .expect("encodes");
    b.message("wind", 0, &wind);
    b.message("wind", MAX_LOG_TIME_NS, &wind);
    b.message("wind", 5, &wind);
    let advice = Encoding::Cdr
        .encode(&LaunchAdvice::default())
        .expect("encodes");
    b.message("advice", MAX_LOG_TIME_NS, &advice);
    let out = replay(&dir, "extremes.mcap", &b.finish());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "a difference: {stderr}");
    let r = report(&out);
    assert_eq!(r["inputs"].as_u64(), Some(3), "{r:#}");
    assert_eq!(r["advice_compared"].as_u64(), Some(1), "{r:#}");
    let t_s = r["differences"][0]["t_s"].as_f64().expect("t_s");
    let want = 2f64.powi(32) - 1e-9;
    assert!(
        ((t_s - want) / want).abs() < 1e-12,
        "t_s {t_s}, want {want}"
    );
}

const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The top-level records of an MCAP file: (opcode, offset of the record, end of the record).
fn top_level(bytes: &[u8]) -> Vec<(u8, usize, usize)> {
    let mut out = Vec::new();
    let mut at = MCAP_MAGIC.len();
    while at + 9 <= bytes.len() {
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().expect("8 bytes")) as usize;
        let end = at + 9 + len;
        assert!(end <= bytes.len(), "a whole file's records fit");
        out.push((bytes[at], at, end));
        at = end;
        if out.last().is_some_and(|r| r.0 == 0x02) {
            break;
        }
    }
    out
}

/// The records inside an uncompressed chunk record at `at..end`: (opcode, offset, end).
fn chunk_records(bytes: &[u8], at: usize, end: usize) -> Vec<(u8, usize, usize)> {
    // Opcode and length, start and end time, uncompressed size and CRC, compression, size.
    let name = u32::from_le_bytes(bytes[at + 37..at + 41].try_into().expect("4 bytes")) as usize;
    assert_eq!(name, 0, "the node writes uncompressed chunks");
    let mut inner = at + 41 + 8;
    let mut out = Vec::new();
    while inner < end {
        let len =
            u64::from_le_bytes(bytes[inner + 1..inner + 9].try_into().expect("8 bytes")) as usize;
        out.push((bytes[inner], inner, inner + 9 + len));
        inner += 9 + len;
    }
    assert_eq!(inner, end, "the chunk's records fill it");
    out
}

#[test]
fn replay_a_record_with_a_torn_last_chunk_reads_its_whole_messages_with_a_warning() {
    let dir = scratch("torn");
    let whole = recorded();
    let total: u64 = report(&replay(&dir, "whole.mcap", whole))["counts"]
        .as_object()
        .expect("counts")
        .values()
        .map(|v| v.as_u64().expect("a count"))
        .sum();
    // The chunk with the most messages, made as the writer leaves a chunk it has not finished
    // (placeholder lengths: the record's, the uncompressed size and CRC, the compressed size),
    // and the file cut in the middle of that chunk's last message.
    let (at, end, inner) = top_level(whole)
        .into_iter()
        .filter(|r| r.0 == 0x06)
        .map(|(_, at, end)| (at, end, chunk_records(whole, at, end)))
        .max_by_key(|(_, _, inner)| inner.iter().filter(|r| r.0 == 0x05).count())
        .expect("the record has chunks");
    let messages = inner.iter().filter(|r| r.0 == 0x05).count() as u64;
    assert!(messages >= 2, "a chunk of several messages: {messages}");
    let last = *inner.iter().rev().find(|r| r.0 == 0x05).expect("a message");
    let cut = last.1 + (last.2 - last.1) / 2;
    let mut torn = whole[..cut].to_vec();
    torn[at + 1..at + 9].copy_from_slice(&u64::MAX.to_le_bytes());
    torn[at + 25..at + 33].copy_from_slice(&u64::MAX.to_le_bytes());
    torn[at + 33..at + 37].copy_from_slice(&u32::MAX.to_le_bytes());
    torn[at + 41..at + 49].copy_from_slice(&u64::MAX.to_le_bytes());
    assert!(end > cut);
    let out = replay(&dir, "torn.mcap", &torn);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let r = report(&out);
    assert!(
        stderr.starts_with("warning: ") && stderr.contains("cut short"),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!("dropped the last {} bytes", cut - last.1)),
        "{stderr}"
    );
    assert_eq!(
        r["cut_short"]["dropped_bytes"].as_u64(),
        Some((cut - last.1) as u64)
    );
    assert_eq!(r["cut_short"]["file_bytes"].as_u64(), Some(cut as u64));
    assert_eq!(
        r["cut_short"]["torn_chunk_messages"].as_u64(),
        Some(messages - 1),
        "{r:#}"
    );
    // Every message before the torn one, and no other: the chunks before it and the torn
    // chunk's whole messages (the messages after that chunk are cut off with it).
    let later: u64 = top_level(whole)
        .into_iter()
        .filter(|r| r.0 == 0x06 && r.1 > at)
        .map(|(_, a, e)| {
            chunk_records(whole, a, e)
                .iter()
                .filter(|r| r.0 == 0x05)
                .count() as u64
        })
        .sum();
    let read: u64 = r["counts"]
        .as_object()
        .expect("counts")
        .values()
        .map(|v| v.as_u64().expect("a count"))
        .sum();
    assert_eq!(read, total - later - 1, "{r:#}");
    assert_eq!(r["violations"], Value::Array(Vec::new()), "{r:#}");
    assert_eq!(r["differences"], Value::Array(Vec::new()), "{r:#}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    // A whole file says nothing of the kind.
    let out = replay(&dir, "whole.mcap", whole);
    assert!(String::from_utf8_lossy(&out.stderr).is_empty());
    assert_eq!(report(&out)["cut_short"], Value::Null);
}

#[test]
fn replay_the_record_of_a_node_killed_with_sigkill() {
    let dir = scratch("killed");
    let cfg = dir.join("node.toml");
    std::fs::write(
        &cfg,
        format!(
            "site = \"replay\"\npad = \"kpad\"\nrocket = {:?}\n[publish]\nheartbeat_s = 0.2\n[zenoh]\nmode = \"peer\"\nscouting = false\nlisten = [\"tcp/127.0.0.1:{}\"]\n",
            repo()
                .join("config/rockets/report-validation.toml")
                .display()
                .to_string(),
            crate::common::free_port(false)
        ),
    )
    .expect("write config");
    let records = dir.join("records");
    let mut node = Command::new(tipoff_bin())
        .arg("run")
        .arg("--config")
        .arg(&cfg)
        .arg("--demo")
        .arg("--record-dir")
        .arg(&records)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("tipoff runs");
    // Until the record holds a few flushed seconds (a chunk is flushed every second), bounded.
    let started = std::time::Instant::now();
    let file = loop {
        let found = std::fs::read_dir(&records).ok().and_then(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .find(|p| p.extension().is_some_and(|e| e == "mcap"))
        });
        if let Some(f) = &found
            && started.elapsed() > std::time::Duration::from_secs(4)
            && std::fs::metadata(f).is_ok_and(|m| m.len() > 20_000)
        {
            break f.clone();
        }
        assert!(
            started.elapsed() < std::time::Duration::from_secs(60),
            "no record grew in 60 s: {found:?}"
        );
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    // SIGKILL: no shutdown path, no summary, no footer.
    node.kill().expect("SIGKILL");
    let status = node.wait().expect("the node ends");
    assert!(status.code().is_none(), "killed by a signal: {status:?}");
    let bytes = std::fs::read(&file).expect("the record");
    assert_ne!(&bytes[bytes.len() - 8..], MCAP_MAGIC, "no end magic");
    let out = Command::new(tipoff_bin())
        .arg("replay")
        .arg(&file)
        .arg("--json")
        .output()
        .expect("tipoff replay runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let r = report(&out);
    assert!(
        stderr.starts_with("warning: ") && stderr.contains("cut short"),
        "{stderr}"
    );
    let cut = &r["cut_short"];
    assert_eq!(
        cut["file_bytes"].as_u64(),
        Some(bytes.len() as u64),
        "{r:#}"
    );
    let dropped = cut["dropped_bytes"].as_u64().expect("dropped_bytes");
    assert_eq!(
        cut["read_bytes"].as_u64().expect("read_bytes") + dropped,
        bytes.len() as u64
    );
    // Over 4 s of wind every 0.5 s and heartbeats every 0.2 s, the advice of at least 3 s.
    let compared = r["advice_compared"].as_u64().expect("advice_compared");
    assert!(compared >= 10, "{r:#}");
    assert_eq!(r["violations"], Value::Array(Vec::new()), "{r:#}");
    assert_eq!(r["differences"], Value::Array(Vec::new()), "{r:#}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}
