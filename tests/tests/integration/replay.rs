//! `tipoff replay` on a record the binary wrote (`tipoff run --demo --record-dir`): unaltered it
//! replays with no difference and no violation; with one advice altered it reports that advice,
//! and only that one, as differing; with extreme or corrupt times, or cut short, it ends with a
//! clear error (or a report), never a panic. The altered records are rewritten with the `mcap`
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
    // Cut short mid-file, and the header's magic broken: the MCAP reader's error.
    let whole = recorded();
    let out = replay(&dir, "cut.mcap", &whole[..whole.len() / 2]);
    assert_clear_error(&out, "cut.mcap");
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
