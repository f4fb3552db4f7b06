//! End-to-end latency, wind sample → advice received, two processes on loopback.
//!
//! `cargo bench -p tipoff-node --bench latency [-- --samples N --rate-hz R]`
//!
//! Starts the `tipoff` binary as its own process (`tipoff run`, a config derived from
//! config/node.toml, listening on a free loopback port), connects to it as a Zenoh peer from this
//! process, publishes wind samples at 100 Hz, and measures for each sample the time from just
//! before `put` to the arrival of the advice computed from it. Prints p50, p90, p99 and max, the
//! samples without advice, and the node's resident memory (VmRSS, VmHWM from /proc) and CPU.
//!
//! Each sample has a distinct, increasing gust, so the window's maximum gust that the advice
//! carries names the newest sample in it, and the bench config's wind window is 1 ms long; the
//! window's length does not change the path measured (a mean over a 10 s window is
//! microseconds). The load average is printed: on a busy 2-core machine the tail is the
//! scheduler's.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use tipoff_msgs::{Encoding, LaunchAdvice, Topic, WindSample, keys};
use tipoff_node::config::{ZenohMode, ZenohSettings};
use tipoff_node::transport::zenoh::{self as zt, Role};

const SITE: &str = "field";
const PAD: &str = "bench";

fn arg(name: &str, default: f64) -> f64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn free_port() -> u16 {
    std::net::TcpListener::bind(("127.0.0.1", 0))
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free loopback port")
}

fn bench_config(repo: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo.join("config/node.toml")).expect("config/node.toml");
    let rocket = repo.join("config/rockets/report-validation.toml");
    let text = text
        .replace(
            "rocket = \"rockets/report-validation.toml\"",
            &format!("rocket = {:?}", rocket.display().to_string()),
        )
        .replace("span_s = 10.0", "span_s = 0.001");
    let path = std::env::temp_dir().join(format!("tipoff-bench-{}.toml", std::process::id()));
    std::fs::write(&path, text).expect("write the bench config");
    path
}

/// (VmRSS, VmHWM) in kB.
fn memory_kb(pid: u32) -> (u64, u64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find(|l| l.starts_with(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// User + system CPU time of a process (s).
fn cpu_s(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // fields 14 and 15 of stat (utime, stime) are 11 and 12 after the ')'; 100 ticks/s on Linux
    (ticks(11) + ticks(12)) / 100.0
}

/// The 1-minute load average.
fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn stop(mut node: Child) {
    let _ = Command::new("kill")
        .arg("-TERM")
        .arg(node.id().to_string())
        .status();
    let deadline = Instant::now() + Duration::from_secs(10);
    while Instant::now() < deadline {
        if let Ok(Some(status)) = node.try_wait() {
            println!("node exit: {status}");
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = node.kill();
    println!("node did not stop on SIGTERM within 10 s: killed");
}

fn main() {
    let samples = arg("--samples", 2000.0) as usize;
    let rate_hz = arg("--rate-hz", 100.0);
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let config = bench_config(&repo);
    let endpoint = format!("tcp/127.0.0.1:{}", free_port());
    let node = Command::new(env!("CARGO_BIN_EXE_tipoff"))
        .args(["run", "--config"])
        .arg(&config)
        .args(["--listen", &endpoint, "--site", SITE, "--pad", PAD])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .spawn()
        .expect("start tipoff");
    let pid = node.id();
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    let result = rt.block_on(async {
        let settings = ZenohSettings {
            mode: Some(ZenohMode::Peer),
            listen: vec![],
            connect: vec![endpoint.clone()],
            ..ZenohSettings::default()
        };
        let session = zt::open(&settings, Role::Client).await.expect("session");
        let wind = zt::declare_publisher::<WindSample>(
            &session,
            keys::key(SITE, PAD, Topic::Wind),
            Encoding::Json,
        )
        .await
        .expect("publisher");
        let received: Arc<Mutex<HashMap<u64, Instant>>> = Arc::default();
        let rx = Arc::clone(&received);
        let _advice = session
            .declare_subscriber(keys::key(SITE, PAD, Topic::Advice))
            .callback(move |s| {
                let at = Instant::now();
                if let Ok(a) = zt::decode_sample::<LaunchAdvice>(&s, Encoding::Json) {
                    rx.lock()
                        .expect("lock")
                        .entry(a.gust_mps.to_bits())
                        .or_insert(at);
                }
            })
            .await
            .expect("subscriber");
        assert!(
            zt::wait_for_subscriber(&wind, Duration::from_secs(30)).await,
            "the node subscribes to wind within 30 s"
        );
        // warm-up: routes, allocations, the estimator's caches
        for i in 0..100 {
            zt::put(
                &wind,
                Encoding::Json,
                &WindSample::new(1.0 + f64::from(i) * 1e-3, 270.0),
            )
            .await;
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        tokio::time::sleep(Duration::from_millis(500)).await;
        let (rss_idle, _) = memory_kb(pid);
        let cpu0 = cpu_s(pid);
        let started = Instant::now();
        let mut sent: Vec<(u64, Instant)> = Vec::with_capacity(samples);
        let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / rate_hz));
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        for i in 0..samples {
            tick.tick().await;
            let speed = 2.0 + i as f64 * 1e-4;
            let sample = WindSample {
                gust_mps: Some(speed + 0.5),
                ..WindSample::new(speed, 270.0)
            };
            let bytes = Encoding::Json.encode(&sample).expect("encode");
            let t0 = Instant::now();
            wind.put(bytes).await.expect("put");
            sent.push(((speed + 0.5).to_bits(), t0));
        }
        tokio::time::sleep(Duration::from_millis(500)).await;
        let elapsed = started.elapsed().as_secs_f64();
        let cpu = cpu_s(pid) - cpu0;
        let (rss, hwm) = memory_kb(pid);
        let got = received.lock().expect("lock").clone();
        drop(wind);
        session.close().await.expect("close");
        (sent, got, elapsed, cpu, rss_idle, rss, hwm)
    });
    stop(node);
    let _ = std::fs::remove_file(&config);
    let (sent, got, elapsed, cpu, rss_idle, rss, hwm) = result;
    let mut lat_us: Vec<f64> = sent
        .iter()
        .filter_map(|(k, t0)| {
            got.get(k)
                .map(|t1| t1.duration_since(*t0).as_secs_f64() * 1e6)
        })
        .collect();
    lat_us.sort_by(f64::total_cmp);
    let lost = sent.len() - lat_us.len();
    let lost_at: Vec<usize> = sent
        .iter()
        .enumerate()
        .filter(|(_, (k, _))| !got.contains_key(k))
        .map(|(i, _)| i)
        .take(12)
        .collect();
    if lost > 0 {
        println!("first samples without advice: {lost_at:?}");
    }
    assert!(!lat_us.is_empty(), "no advice received");
    println!(
        "tipoff latency bench: wind sample -> advice received, two processes on loopback (tcp)"
    );
    println!(
        "samples {} at {rate_hz} Hz over {elapsed:.1} s, {lost} without advice; load average {} on {} cores",
        sent.len(),
        loadavg(),
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    println!(
        "latency us: p50 {:.0}  p90 {:.0}  p99 {:.0}  max {:.0}",
        percentile(&lat_us, 50.0),
        percentile(&lat_us, 90.0),
        percentile(&lat_us, 99.0),
        lat_us[lat_us.len() - 1]
    );
    println!(
        "node: RSS {:.1} MiB after warm-up, {:.1} MiB at the end, peak {:.1} MiB; CPU {:.1} % of one core",
        rss_idle as f64 / 1024.0,
        rss as f64 / 1024.0,
        hwm as f64 / 1024.0,
        100.0 * cpu / elapsed
    );
}
