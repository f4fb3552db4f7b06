//! Faults: a lost router, a vanished anemometer, a flood of wind, SIGTERM mid-stream, and a peer
//! that the access control refuses. Loopback only, multicast scouting off, every wait bounded.
//! The flood and the SIGTERM run the `tipoff` binary as its own process (RSS from /proc).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use tipoff_msgs::{Encoding, LaunchAdvice, MotorSelection, NodeStatus, Topic, WindSample, keys};
use tipoff_node::advisor::STALE_REASON;
use tipoff_node::config::{NodeConfig, ZenohMode, ZenohSettings};
use tipoff_node::daemon;
use tipoff_node::transport::zenoh::{self as zt, NodeHandle, NodeOptions, Role};
use zenoh::Session;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Subscriber;
use zenoh::sample::Sample;

use crate::common::{bounded, python_with, repo, scratch, tipoff_bin};

const WAIT: Duration = Duration::from_secs(10);
const SITE: &str = "field";

fn free_endpoint() -> String {
    zt::resolve_ephemeral_ports(&["tcp/127.0.0.1:0".to_string()])
        .expect("a free port")
        .remove(0)
}

fn config(pad: &str) -> NodeConfig {
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = pad.into();
    c.zenoh = zt::loopback_peer(&[]);
    c.publish.heartbeat_s = 0.2;
    c
}

fn settings(mode: ZenohMode, listen: &[String], connect: &[String]) -> ZenohSettings {
    ZenohSettings {
        mode: Some(mode),
        listen: listen.to_vec(),
        connect: connect.to_vec(),
        ..ZenohSettings::default()
    }
}

async fn open(s: &ZenohSettings) -> Session {
    bounded("a session", zt::open(s, Role::Client))
        .await
        .expect("session opens")
}

async fn start(c: &NodeConfig) -> NodeHandle {
    bounded("the node", daemon::start(c, NodeOptions::default()))
        .await
        .expect("node starts")
}

type Sub = Subscriber<FifoChannelHandler<Sample>>;

async fn next<T: tipoff_msgs::Message>(
    sub: &Sub,
    within: Duration,
    pred: impl Fn(&T) -> bool,
) -> T {
    tokio::time::timeout(within, async {
        loop {
            let s = sub.recv_async().await.expect("subscriber open");
            if let Ok(m) = zt::decode_valid_sample::<T>(&s, Encoding::Json)
                && pred(&m)
            {
                return m;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no matching {} within {within:?}", T::NAME))
}

async fn put<T: tipoff_msgs::Message>(session: &Session, pad: &str, topic: Topic, msg: &T) {
    session
        .put(
            keys::key(SITE, pad, topic),
            Encoding::Json.encode(msg).expect("encodes"),
        )
        .encoding(zt::zenoh_encoding::<T>(Encoding::Json))
        .congestion_control(zenoh::qos::CongestionControl::Block)
        .await
        .expect("put");
}

async fn sub(session: &Session, pad: &str, topic: Topic) -> Sub {
    session
        .declare_subscriber(keys::key(SITE, pad, topic))
        .await
        .expect("subscriber")
}

/// Puts `wind` every 300 ms until the first advice arrives (discovery may lose the first puts).
async fn wind_until_advice(session: &Session, pad: &str, wind: &WindSample, advice: &Sub) {
    bounded("the first advice", async {
        loop {
            put(session, pad, Topic::Wind, wind).await;
            if tokio::time::timeout(Duration::from_millis(300), advice.recv_async())
                .await
                .is_ok()
            {
                break;
            }
        }
    })
    .await;
}

/// Puts `wind` every 250 ms until a GO advice arrives: GO needs the window to hold 3 samples
/// over 3 s (`docs/physics.md`, "Pad advice").
async fn wind_until_go(
    session: &Session,
    pad: &str,
    wind: &WindSample,
    advice: &Sub,
) -> LaunchAdvice {
    bounded("a GO advice", async {
        loop {
            put(session, pad, Topic::Wind, wind).await;
            if let Ok(Ok(s)) =
                tokio::time::timeout(Duration::from_millis(250), advice.recv_async()).await
                && let Ok(a) = zt::decode_valid_sample::<LaunchAdvice>(&s, Encoding::Json)
                && a.go
            {
                return a;
            }
        }
    })
    .await
}

async fn router(endpoint: &str) -> Session {
    open(&settings(ZenohMode::Router, &[endpoint.to_string()], &[])).await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn client_node_router_restarted_advice_again_within_5s() {
    let ep = free_endpoint();
    let r = router(&ep).await;
    let mut c = config("rpad");
    c.zenoh = settings(ZenohMode::Client, &[], std::slice::from_ref(&ep));
    let node = start(&c).await;
    let dash = open(&settings(ZenohMode::Client, &[], std::slice::from_ref(&ep))).await;
    let advice = sub(&dash, "rpad", Topic::Advice).await;
    wind_until_advice(&dash, "rpad", &WindSample::new(2.0, 90.0), &advice).await;
    drop(advice);
    bounded("close dashboard", dash.close())
        .await
        .expect("close");

    bounded("router stops", r.close())
        .await
        .expect("router closes");
    tokio::time::sleep(Duration::from_secs(1)).await;
    let r = router(&ep).await;
    let restarted = Instant::now();
    let dash = open(&settings(ZenohMode::Client, &[], std::slice::from_ref(&ep))).await;
    let advice = sub(&dash, "rpad", Topic::Advice).await;
    let a: LaunchAdvice = next(&advice, Duration::from_secs(5), |_| true).await;
    let after_s = restarted.elapsed().as_secs_f64();
    assert!(
        after_s < 5.0,
        "advice {after_s:.2} s after the router came back"
    );
    assert_eq!(a.wind_speed_mps, 2.0);
    // And the node takes input again through the new router.
    bounded("new wind accepted", async {
        loop {
            put(&dash, "rpad", Topic::Wind, &WindSample::new(6.0, 180.0)).await;
            let got = tokio::time::timeout(
                Duration::from_millis(500),
                next::<LaunchAdvice>(&advice, Duration::from_secs(5), |a| a.wind_speed_mps > 2.0),
            )
            .await;
            if got.is_ok() {
                break;
            }
        }
    })
    .await;
    eprintln!("router restart: advice again {after_s:.2} s after the router came back");
    drop(advice);
    bounded("close", dash.close()).await.expect("close");
    bounded("node stops", node.stop())
        .await
        .expect("clean stop");
    bounded("router", r.close()).await.expect("close");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn wind_publisher_vanishes_advice_no_go_stale() {
    let mut c = config("vpad");
    c.wind.staleness_s = 1.0;
    let node = start(&c).await;
    let dash = open(&settings(ZenohMode::Peer, &[], node.locators())).await;
    let advice = sub(&dash, "vpad", Topic::Advice).await;
    let anemometer = open(&settings(ZenohMode::Peer, &[], node.locators())).await;
    wind_until_advice(&anemometer, "vpad", &WindSample::new(1.0, 270.0), &advice).await;
    let go = wind_until_go(&anemometer, "vpad", &WindSample::new(1.0, 270.0), &advice).await;
    assert!(go.go, "a light breeze is GO for the validation rocket");
    bounded("anemometer vanishes", anemometer.close())
        .await
        .expect("close");
    let gone = Instant::now();
    let stale: LaunchAdvice = next::<LaunchAdvice>(&advice, Duration::from_secs(4), |a| {
        !a.go && a.reasons.iter().any(|r| r == STALE_REASON)
    })
    .await;
    assert!(stale.wind_age_s > c.wind.staleness_s, "{stale:?}");
    eprintln!(
        "vanished anemometer: NO-GO \"{STALE_REASON}\" {:.2} s later",
        gone.elapsed().as_secs_f64()
    );
    drop(advice);
    bounded("close", dash.close()).await.expect("close");
    bounded("node stops", node.stop())
        .await
        .expect("clean stop");
}

/// The node as its own process, with a config written for it.
struct NodeProcess {
    child: Child,
    endpoint: String,
    log: PathBuf,
}

impl NodeProcess {
    fn spawn(dir: &Path, pad: &str, extra_toml: &str, args: &[&str]) -> NodeProcess {
        let bin = tipoff_bin();
        let endpoint = free_endpoint();
        let rocket = repo().join("config/rockets/report-validation.toml");
        let cfg = dir.join("node.toml");
        std::fs::write(
            &cfg,
            format!(
                "site = \"{SITE}\"\npad = \"{pad}\"\nrocket = {:?}\n{extra_toml}\n[publish]\nheartbeat_s = 0.2\n[zenoh]\nmode = \"peer\"\nlisten = [\"{endpoint}\"]\nscouting = false\n",
                rocket.display().to_string()
            ),
        )
        .expect("write config");
        let log = dir.join("node.log");
        let child = Command::new(bin)
            .arg("run")
            .arg("--config")
            .arg(&cfg)
            .args(args)
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&log).expect("log file"))
            .spawn()
            .expect("tipoff runs");
        NodeProcess {
            child,
            endpoint,
            log,
        }
    }

    fn rss_kb(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id()))
            .expect("/proc/<pid>/status");
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .expect("VmRSS")
    }

    fn signal(&self, sig: &str) {
        let ok = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(self.child.id().to_string())
            .status()
            .expect("kill runs")
            .success();
        assert!(ok, "kill -{sig}");
    }

    /// Waits for the exit (bounded); the exit code.
    fn wait(&mut self, within: Duration) -> Option<i32> {
        let deadline = Instant::now() + within;
        loop {
            if let Some(s) = self.child.try_wait().expect("try_wait") {
                return s.code();
            }
            if Instant::now() > deadline {
                let _ = self.child.kill();
                let _ = self.child.wait();
                panic!(
                    "the node did not exit within {within:?}: {}",
                    std::fs::read_to_string(&self.log).unwrap_or_default()
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for NodeProcess {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

async fn connected_client(node: &NodeProcess, pad: &str) -> (Session, Sub, Sub) {
    let s = open(&settings(
        ZenohMode::Peer,
        &[],
        std::slice::from_ref(&node.endpoint),
    ))
    .await;
    let advice = sub(&s, pad, Topic::Advice).await;
    let status = sub(&s, pad, Topic::Status).await;
    // The node's heartbeat status proves both directions work.
    let _: NodeStatus = next(&status, WAIT, |_| true).await;
    (s, advice, status)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn wind_flood_10k_per_s_for_10s_memory_flat_advice_current() {
    const RATE_HZ: u64 = 10_000;
    const SECONDS: u64 = 10;
    let dir = scratch("faults", "flood");
    // No previews: a preview's trajectory is a bounded transient (one at a time, latest wins)
    // that under the whole suite was seen held for a whole 2 s span (13 MB), which is not the
    // wind path's queue that the floors below test.
    let node = NodeProcess::spawn(&dir, "fpad", "[preview]\nenabled = false", &[]);
    let (client, advice, status) = connected_client(&node, "fpad").await;
    let wind = zt::declare_publisher::<WindSample>(
        &client,
        keys::key(SITE, "fpad", Topic::Wind),
        Encoding::Json,
    )
    .await
    .expect("wind publisher");
    assert!(zt::wait_for_subscriber(&wind, WAIT).await);
    let start_kb = node.rss_kb();
    let started = Instant::now();
    let mut rss = Vec::new();
    let mut heap = Vec::new();
    let mut sent: u64 = 0;
    let mut advice_seen = 0u64;
    let mut next_rss = Duration::from_millis(500);
    while sent < RATE_HZ * SECONDS {
        let due = (started.elapsed().as_secs_f64() * RATE_HZ as f64) as u64;
        while sent < due.min(RATE_HZ * SECONDS) {
            let speed = 2.0 + (sent % 200) as f64 * 0.01;
            let sample = WindSample {
                gust_mps: Some(speed + 1.0),
                ..WindSample::new(speed, (sent % 360) as f64)
            };
            zt::put(&wind, Encoding::Json, &sample).await;
            sent += 1;
        }
        while let Ok(Some(_)) = advice.try_recv() {
            advice_seen += 1;
        }
        while let Ok(Some(s)) = status.try_recv() {
            if let Ok(st) = zt::decode_valid_sample::<NodeStatus>(&s, Encoding::Json) {
                heap.push((started.elapsed().as_secs_f64(), st.heap_live_bytes / 1024));
            }
        }
        if started.elapsed() >= next_rss {
            rss.push((started.elapsed().as_secs_f64(), node.rss_kb()));
            next_rss += Duration::from_millis(500);
        }
        tokio::time::sleep(Duration::from_micros(500)).await;
        assert!(
            started.elapsed() < Duration::from_secs(SECONDS + 10),
            "could not publish {RATE_HZ} Hz: {sent} sent in {:?}",
            started.elapsed()
        );
    }
    let burst_s = started.elapsed().as_secs_f64();
    let ended = Instant::now();
    // Current: the node has taken every sample within a second of the last being sent.
    let done =
        next::<NodeStatus>(&status, Duration::from_secs(3), |s| s.wind_received >= sent).await;
    let caught_up_s = ended.elapsed().as_secs_f64();
    let last: LaunchAdvice = next(&advice, Duration::from_secs(2), |_| true).await;
    let end_kb = node.rss_kb();
    let at_3s =
        |v: &[(f64, u64)], or: u64| v.iter().find(|(t, _)| *t >= 3.0).map_or(or, |(_, kb)| *kb);
    let mid_kb = at_3s(&rss, start_kb);
    let max_kb = rss.iter().map(|(_, kb)| *kb).max().unwrap_or(end_kb);
    let end_heap_kb = done.heap_live_bytes / 1024;
    // The heap once the window has filled: the least report between 2 and 4 s (one report may
    // be a peak of samples in flight).
    let heap_3s_kb = heap
        .iter()
        .filter(|(t, _)| (2.0..=4.0).contains(t))
        .map(|(_, kb)| *kb)
        .min()
        .unwrap_or(end_heap_kb);
    let heap_max_kb = heap.iter().map(|(_, kb)| *kb).max().unwrap_or(end_heap_kb);
    eprintln!(
        "flood: {sent} samples in {burst_s:.2} s ({:.0} Hz); node caught up {caught_up_s:.2} s after; \
         {advice_seen} advice seen; heap at 3 s {heap_3s_kb} kB, max {heap_max_kb} kB, end \
         {end_heap_kb} kB; RSS start {start_kb} kB, at 3 s {mid_kb} kB, max {max_kb} kB, end \
         {end_kb} kB; window {} samples",
        sent as f64 / burst_s,
        last.wind_samples
    );
    assert!(
        sent as f64 / burst_s > 0.9 * RATE_HZ as f64,
        "rate {:.0} Hz",
        sent as f64 / burst_s
    );
    assert_eq!(done.bad_inputs, 0);
    assert!(
        caught_up_s < 1.5,
        "the node lagged {caught_up_s:.2} s behind the flood"
    );
    assert!(
        advice_seen > 10,
        "advice kept flowing during the flood ({advice_seen})"
    );
    assert!(last.age_s < 1.0, "the last advice is current: {last:?}");
    // Flat: the heap the node holds (its counting allocator, exact) stops growing once the
    // wind window has filled its slots. What it holds for good is the floor of the status
    // reports: ≈ 0.6–1.1 MB at 2–4 s and at the end. Above the floor are the samples in flight:
    // a full subscriber queue holds Zenoh's receive batches, ≈ 13 MB at most (the highest
    // report of every run). Under the whole suite the node was seen busy enough for the queue
    // to stay full through a whole 2 s span (floors of 0.8, 6.8, 0.8, 5.8 MB) while it still
    // caught up 0.1 s after the flood: a bounded queue, full for a while, that empties again.
    // What a leak does instead (≥ 100 bytes kept for every sample, ≥ 2 MB per 2 s span at
    // 10 kHz) is raise every later floor and the end, never to come back; a queue that grows
    // without bound lags, which the catch-up and current-advice checks above refuse. So:
    // the lowest floor of the 2 s spans after 3 s within 1 MB of the 3 s heap, the end within
    // 1 MB, the peak under 64 MB.
    assert!(
        end_heap_kb > 0 && heap.len() > 20,
        "the binary counts its heap: {heap:?}"
    );
    let floors: Vec<(f64, u64)> = [3.0, 5.0, 7.0, 9.0]
        .iter()
        .filter_map(|&from| {
            heap.iter()
                .filter(|(t, _)| (from..from + 2.0).contains(t))
                .map(|(_, kb)| *kb)
                .min()
                .map(|kb| (from, kb))
        })
        .collect();
    let lowest_floor_kb = floors
        .iter()
        .skip(1)
        .map(|(_, kb)| *kb)
        .min()
        .unwrap_or(u64::MAX);
    assert!(
        floors.len() >= 3
            && lowest_floor_kb.saturating_sub(heap_3s_kb) < 1024
            && end_heap_kb.saturating_sub(heap_3s_kb) < 1024
            && heap_max_kb < 64 * 1024,
        "the node's heap grew from {heap_3s_kb} kB (3 s) to floors {floors:?} (2 s spans), a \
         peak of {heap_max_kb} kB, {end_heap_kb} kB at the end: {heap:?}"
    );
    // RSS also steps up with glibc's arenas when the machine is busy (22 → 48 MB measured with
    // the whole test suite beside it, flat at 26 MB otherwise): bounded, loosely.
    assert!(
        max_kb < start_kb + 64 * 1024,
        "RSS grew from {start_kb} kB to {max_kb} kB: {rss:?}"
    );
    drop((wind, advice, status));
    bounded("close", client.close()).await.expect("close");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_mid_stream_mcap_complete_for_the_python_reader() {
    signal_mid_stream_record_complete("TERM", "spad").await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigint_mid_stream_mcap_complete_for_the_python_reader() {
    signal_mid_stream_record_complete("INT", "ipad").await;
}

/// The node as its own process, recording, gets `sig` while wind arrives at 200 Hz: it exits 0
/// and the record is complete for our reader and for PyPI's `mcap`.
async fn signal_mid_stream_record_complete(sig: &str, pad: &str) {
    let dir = scratch("faults", &format!("sig{sig}"));
    let records = dir.join("records");
    let mut node = NodeProcess::spawn(
        &dir,
        pad,
        "",
        &["--record-dir", records.to_str().expect("utf-8 path")],
    );
    let (client, advice, status) = connected_client(&node, pad).await;
    let mut sent = 0u64;
    let mut last_status_wind = 0u64;
    let started = Instant::now();
    // 200 Hz; the signal after 300 samples, while still sending.
    while started.elapsed() < Duration::from_millis(2500) {
        put(
            &client,
            pad,
            Topic::Wind,
            &WindSample::new(3.0 + (sent % 10) as f64 * 0.1, 250.0),
        )
        .await;
        sent += 1;
        if sent == 300 {
            put(
                &client,
                pad,
                Topic::Motor,
                &MotorSelection::new("A8").from_source("test"),
            )
            .await;
            node.signal(sig);
        }
        while let Ok(Some(s)) = status.try_recv() {
            if let Ok(st) = zt::decode_valid_sample::<NodeStatus>(&s, Encoding::Json) {
                last_status_wind = last_status_wind.max(st.wind_received);
            }
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    let code = node.wait(Duration::from_secs(10));
    assert_eq!(
        code,
        Some(0),
        "clean exit: {}",
        std::fs::read_to_string(&node.log).unwrap_or_default()
    );
    drop((advice, status));
    bounded("close", client.close()).await.expect("close");
    let files: Vec<PathBuf> = std::fs::read_dir(&records)
        .expect("record dir")
        .map(|e| e.expect("entry").path())
        .collect();
    assert_eq!(files.len(), 1, "one file per run: {files:?}");
    let file = &files[0];
    // Our own reader: every message decodes.
    let record = tipoff_node::record::Record::read(file).expect("record reads");
    let wind_topic = format!("/tipoff/{pad}/wind");
    let wind_n = record.counts.get(&wind_topic).copied().unwrap_or(0);
    assert!(
        wind_n >= last_status_wind && wind_n <= sent,
        "{wind_n} wind recorded, {last_status_wind} reported, {sent} sent"
    );
    assert!(wind_n > 100, "{wind_n}");
    let status_n = record
        .counts
        .get(&format!("/tipoff/{pad}/status"))
        .copied()
        .unwrap_or(0);
    assert!(status_n > 0 && record.counts.contains_key(&format!("/tipoff/{pad}/advice")));
    // The reference reader from PyPI.
    let test = format!("faults: {sig} mid-stream, the PyPI mcap reader");
    if let Some(py) = python_with(&test, &["mcap", "mcap_ros2"]) {
        let out = Command::new(py)
            .arg(repo().join("tests/python/mcap_check.py"))
            .arg(file)
            .arg("--expect-topic")
            .arg(format!("{wind_topic}={wind_n}"))
            .arg("--min-topic")
            .arg(format!("/tipoff/{pad}/advice=1"))
            .output()
            .expect("python runs");
        let report = String::from_utf8_lossy(&out.stdout);
        eprintln!("mcap_check: {report}");
        assert!(
            out.status.success(),
            "mcap_check failed: {report} {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_str(&report).expect("one JSON object");
        assert_eq!(v["complete"], true);
        assert_eq!(v["profile"], "ros2");
        let total: u64 = record.counts.values().sum();
        assert_eq!(v["summary_message_count"].as_u64(), Some(total));
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn acl_peer_not_allowed_cannot_change_the_motor() {
    let mut c = config("apad");
    c.zenoh = ZenohSettings {
        mode: None,
        listen: vec![free_endpoint()],
        connect: vec![],
        config_file: Some(repo().join("config/zenoh/acl.json5")),
        ..ZenohSettings::default()
    };
    let node = start(&c).await;
    let as_zid = |zid: &str| {
        let mut z = zt::zenoh_config(
            &settings(ZenohMode::Peer, &[], &c.zenoh.listen),
            Role::Client,
        )
        .expect("config");
        z.insert_json5("id", &format!("\"{zid}\"")).expect("id");
        z
    };
    let intruder = bounded("intruder session", zenoh::open(as_zid("c0c0c0c0c0c0c0c0")))
        .await
        .expect("open");
    let station = bounded("station session", zenoh::open(as_zid("b0b0b0b0b0b0b0b0")))
        .await
        .expect("open");
    let anemometer = bounded(
        "anemometer session",
        zenoh::open(as_zid("a0a0a0a0a0a0a0a0")),
    )
    .await
    .expect("open");
    let advice = sub(&intruder, "apad", Topic::Advice).await;
    wind_until_advice(&anemometer, "apad", &WindSample::new(2.0, 90.0), &advice).await;
    let before: LaunchAdvice = next(&advice, WAIT, |_| true).await;
    // The intruder names the right source, and sends wind too: the ACL drops both on the way in.
    for _ in 0..10 {
        put(
            &intruder,
            "apad",
            Topic::Motor,
            &MotorSelection::new("A8").from_source("range-safety"),
        )
        .await;
        put(&intruder, "apad", Topic::Wind, &WindSample::new(9.0, 0.0)).await;
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let after: LaunchAdvice = next(&advice, WAIT, |_| true).await;
    assert_eq!(after.motor, before.motor, "the intruder changed the motor");
    assert_eq!(after.wind_speed_mps, 2.0, "the intruder's wind got in");
    let counters = node.advisor().lock().expect("advisor").counters();
    assert_eq!(
        counters.motor_received, 0,
        "no motor selection reached the advisor"
    );
    // The range-safety station can (so the refusal above is the ACL's).
    let changed: LaunchAdvice = bounded("the station's selection", async {
        loop {
            put(
                &station,
                "apad",
                Topic::Motor,
                &MotorSelection::new("A8").from_source("range-safety"),
            )
            .await;
            if let Ok(a) = tokio::time::timeout(
                Duration::from_millis(500),
                next::<LaunchAdvice>(&advice, WAIT, |a| a.motor.starts_with("A8")),
            )
            .await
            {
                break a;
            }
        }
    })
    .await;
    assert_ne!(changed.motor, before.motor);
    drop(advice);
    for s in [intruder, station, anemometer] {
        bounded("close", s.close()).await.expect("close");
    }
    bounded("node stops", node.stop())
        .await
        .expect("clean stop");
}

#[test]
fn every_shipped_zenoh_config_parses() {
    // acl.json5 is exercised above, field-acl.json5 and usrpwd*.json5 in tls.rs; tls.json5's
    // certificate paths are examples, but zenoh checks its keys and values on loading.
    let dir = repo().join("config/zenoh");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("config/zenoh") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "json5") {
            zenoh::Config::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert!(n >= 8, "{n} configs in {}", dir.display());
}
