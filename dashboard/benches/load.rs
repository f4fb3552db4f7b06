//! Load on the dashboard (a bench, not a timed test): 50 WebSocket clients of the range view,
//! 3 pads with wind at 10 Hz each, published from a Zenoh peer of its own over loopback TCP.
//! Prints the latency from `put` of a wind sample to its arrival in each client's push (p50,
//! p99, max), the pushes coalesced away (latest-value channel), and the dashboard's RSS; one more
//! client completes the WebSocket handshake and then never reads, to show it delays no one and
//! grows no memory.
//!
//! Three processes, so that what is timed is the dashboard and not the bench: this one (the
//! wind publisher), the dashboard (this bench re-run with `--serve`, its RSS read from
//! `/proc/<child>/status` alone) and the 51 clients (re-run with `--clients`). Each sample's
//! `source` carries the wall-clock time of its `put` in nanoseconds; the clients read the same
//! clock of the same host when a push arrives, before they look at it, and find the sources with
//! a plain substring scan (no JSON tree: a client's own work must not queue the next client's
//! read on two cores). The wall clock rather than `CLOCK_MONOTONIC` (`Instant` cannot cross a
//! process; reading the monotonic clock by its number takes `nix`'s `time` feature or `unsafe`,
//! and a new feature of `nix` would rebuild the ROS 2 chain in every test build): NTP's slew is
//! at most 500 ppm, under 3 ns of a 5 ms latency, and a step of the clock during a run shows as
//! a negative latency, which is counted and printed.
//!
//! `cargo bench -p tipoff-dashboard --bench load [-- SECONDS]` (default 20 s).

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use futures_util::StreamExt;
use tipoff_dashboard::{Limits, Settings};
use tipoff_msgs::{Encoding, Topic, WindSample, keys};

const SITE: &str = "bench";
const PADS: [&str; 3] = ["pad1", "pad2", "pad3"];
const CLIENTS: usize = 50;
const RATE_HZ: f64 = 10.0;

/// The wall clock in nanoseconds since 1970: one clock for every process of the bench.
fn clock_ns() -> i64 {
    let d = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .expect("a clock after 1970");
    i64::try_from(d.as_nanos()).expect("nanoseconds fit in i64 until 2262")
}

/// A field of `/proc/<pid>/status` in bytes (`VmRSS`, `VmHWM`: the peak), 0 if unreadable.
fn status_bytes(pid: u32, field: &str) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix(field)?.strip_prefix(':').map(str::to_owned))
        })
        .and_then(|v| v.split_whitespace().next()?.parse::<u64>().ok())
        .map_or(0, |kib| kib * 1024)
}

/// CPU time of a process so far (user + system, s), from `/proc/<pid>/stat` (in ticks of
/// USER_HZ, which Linux fixes at 100 for /proc); 0 if unreadable.
fn cpu_s(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    // Fields after the command name (which is in parentheses and may hold spaces): state is
    // field 3, utime 14, stime 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0);
    (tick(11) + tick(12)) as f64 / 100.0
}

fn mib(b: u64) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

fn peer(listen: &[String], connect: &[String]) -> zenoh::Config {
    let mut c = zenoh::Config::default();
    let list = |v: &[String]| serde_json::to_string(v).expect("json");
    c.insert_json5("mode", "\"peer\"").expect("mode");
    c.insert_json5("listen/endpoints", &list(listen))
        .expect("listen");
    c.insert_json5("connect/endpoints", &list(connect))
        .expect("connect");
    c.insert_json5("scouting/multicast/enabled", "false")
        .expect("scouting");
    c
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

/// The `source` of sample `n` of pad `i`, put at `t_ns` ([`clock_ns`]).
fn source_tag(n: u64, i: usize, t_ns: i64) -> String {
    format!("b{n}-{i}-{t_ns}")
}

/// Every `(n, i, t_ns)` tagged in a push: the wind sources of its pads.
fn tags(push: &str) -> impl Iterator<Item = (u64, usize, i64)> + '_ {
    const KEY: &str = "\"source\":\"b";
    push.match_indices(KEY).filter_map(|(at, _)| {
        let rest = &push[at + KEY.len()..];
        let tag = &rest[..rest.find('"')?];
        let mut f = tag.splitn(3, '-');
        Some((
            f.next()?.parse().ok()?,
            f.next()?.parse().ok()?,
            f.next()?.parse().ok()?,
        ))
    })
}

/// Starts this bench again with `args`; its stdin and stdout are pipes to us.
fn spawn_self(args: &[&str]) -> (Child, BufReader<ChildStdout>) {
    let exe = std::env::current_exe().expect("this bench's path");
    let mut child = Command::new(exe)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("a child of the bench");
    let out = BufReader::new(child.stdout.take().expect("child stdout"));
    (child, out)
}

fn read_line(out: &mut BufReader<ChildStdout>, what: &str) -> String {
    let mut line = String::new();
    out.read_line(&mut line)
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(!line.is_empty(), "{what}: the child ended");
    line.trim().to_string()
}

/// Waits for this process's stdin to close (the parent is done or gone).
async fn stdin_closed() {
    tokio::task::spawn_blocking(|| {
        let mut sink = Vec::new();
        let _ = std::io::stdin().read_to_end(&mut sink);
    })
    .await
    .expect("stdin");
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .expect("runtime");
    if let Some(i) = args.iter().position(|a| a == "--serve") {
        let endpoint = args.get(i + 1).expect("--serve ENDPOINT").clone();
        rt.block_on(serve(endpoint));
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--clients") {
        let url = args.get(i + 1).expect("--clients URL").clone();
        rt.block_on(clients(url));
        return;
    }
    let secs: f64 = args.iter().find_map(|a| a.parse().ok()).unwrap_or(20.0);
    rt.block_on(run(secs));
}

/// The child: the dashboard alone, connected to the parent's Zenoh peer. Prints its HTTP
/// address on one line, then serves until its stdin closes (the parent is done or gone).
async fn serve(endpoint: String) {
    let session = zenoh::open(peer(&[], &[endpoint]))
        .await
        .expect("dashboard session");
    let settings = Settings {
        site: SITE.into(),
        http: "127.0.0.1:0".parse().expect("addr"),
        limits: Limits {
            staleness_s: 10.0,
            lost_after_s: 1.5,
            site_limit_mps: None,
        },
    };
    let dash = tipoff_dashboard::start(&session, &settings, Vec::new())
        .await
        .expect("dashboard");
    println!("{}", dash.http_addr());
    stdin_closed().await;
    dash.stop().await;
    let _ = session.close().await;
}

/// What one client saw: a latency (ms) per sample it was the first push to carry, the pushes.
#[derive(Default)]
struct Seen {
    latencies_ms: Vec<f64>,
    pushes: u64,
}

/// The clients' child: one client that never reads and [`CLIENTS`] that do, on `url`. Prints
/// `ready` once all are connected, then reads until its stdin closes, then prints one JSON line
/// of what they saw.
async fn clients(url: String) {
    let (stalled, _) = tokio_tungstenite::connect_async(&url)
        .await
        .expect("stalled client");
    let (stop_tx, stop_rx) = tokio::sync::watch::channel(false);
    let mut tasks = Vec::new();
    for _ in 0..CLIENTS {
        let (mut ws, _) = tokio_tungstenite::connect_async(&url)
            .await
            .expect("client");
        let mut stop = stop_rx.clone();
        tasks.push(tokio::spawn(async move {
            let mut seen = Seen::default();
            let mut newest = [None::<u64>; PADS.len()];
            loop {
                let m = tokio::select! {
                    _ = stop.changed() => break,
                    m = ws.next() => m,
                };
                let got_ns = clock_ns();
                let Some(Ok(tokio_tungstenite::tungstenite::Message::Text(t))) = m else {
                    if m.is_none() {
                        break;
                    }
                    continue;
                };
                seen.pushes += 1;
                for (n, i, put_ns) in tags(t.as_str()) {
                    let Some(last) = newest.get_mut(i) else {
                        continue;
                    };
                    if last.is_none_or(|l| n > l) {
                        *last = Some(n);
                        seen.latencies_ms.push((got_ns - put_ns) as f64 * 1e-6);
                    }
                }
            }
            seen
        }));
    }
    println!("ready");
    std::io::stdout().flush().expect("stdout");
    stdin_closed().await;
    let _ = stop_tx.send(true);
    let mut all = Vec::new();
    let mut per_client = Vec::new();
    let mut pushes = 0;
    for t in tasks {
        let s = t.await.expect("client task");
        per_client.push(s.latencies_ms.len());
        pushes += s.pushes;
        all.extend(s.latencies_ms);
    }
    all.sort_by(f64::total_cmp);
    let summary = serde_json::json!({
        "p50_ms": percentile(&all, 0.5),
        "p90_ms": percentile(&all, 0.9),
        "p99_ms": percentile(&all, 0.99),
        "max_ms": all.last().copied().unwrap_or(f64::NAN),
        "deliveries": all.len(),
        "min_seen": per_client.iter().min().copied().unwrap_or(0),
        "pushes": pushes,
        "negative": all.iter().filter(|l| **l < 0.0).count(),
    });
    println!("{summary}");
    drop(stalled);
}

async fn run(secs: f64) {
    let port = free_port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let anemometer = zenoh::open(peer(std::slice::from_ref(&endpoint), &[]))
        .await
        .expect("anemometer session");
    let (mut dash, mut dash_out) = spawn_self(&["--serve", &endpoint]);
    let addr = read_line(&mut dash_out, "the dashboard's address");
    let pid = dash.id();
    let rss_bytes = || status_bytes(pid, "VmRSS");
    tokio::time::sleep(Duration::from_millis(800)).await;
    let rss_idle = rss_bytes();

    let url = format!("ws://{addr}/ws");
    let (mut clients, mut clients_out) = spawn_self(&["--clients", &url]);
    assert_eq!(read_line(&mut clients_out, "the clients' ready"), "ready");

    let pubs: Vec<_> = {
        let mut v = Vec::new();
        for pad in PADS {
            v.push(
                anemometer
                    .declare_publisher(keys::key(SITE, pad, Topic::Wind))
                    .encoding(zenoh::bytes::Encoding::APPLICATION_JSON)
                    .congestion_control(zenoh::qos::CongestionControl::Block)
                    .express(true)
                    .await
                    .expect("publisher"),
            );
        }
        v
    };
    tokio::time::sleep(Duration::from_millis(500)).await;
    let clients_pid = clients.id();
    let cpu0 = (cpu_s(pid), cpu_s(clients_pid), cpu_s(std::process::id()));
    let t0 = tokio::time::Instant::now();
    let stop_at = t0 + Duration::from_secs_f64(secs);
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / RATE_HZ));
    let mut n = 0u64;
    let mut rss_samples = Vec::new();
    while tokio::time::Instant::now() < stop_at {
        tick.tick().await;
        for (i, p) in pubs.iter().enumerate() {
            let mut w = WindSample {
                speed_mps: 3.0 + (n % 7) as f64 * 0.1,
                direction_from_deg: 270.0,
                gust_mps: Some(4.0),
                ..WindSample::default()
            };
            w.source = source_tag(n, i, clock_ns());
            let bytes = Encoding::Json.encode(&w).expect("encode");
            p.put(bytes).await.expect("put");
        }
        n += 1;
        if n.is_multiple_of(10) {
            rss_samples.push(rss_bytes());
        }
    }
    let span_s = t0.elapsed().as_secs_f64();
    let cpu = |now: f64, then: f64| 100.0 * (now - then) / span_s;
    let cpu_dash = cpu(cpu_s(pid), cpu0.0);
    let cpu_clients = cpu(cpu_s(clients_pid), cpu0.1);
    let cpu_pub = cpu(cpu_s(std::process::id()), cpu0.2);
    tokio::time::sleep(Duration::from_millis(500)).await;
    drop(clients.stdin.take());
    let summary: serde_json::Value =
        serde_json::from_str(&read_line(&mut clients_out, "the clients' summary"))
            .expect("the clients' summary is JSON");
    let _ = clients.wait();
    let published = n * PADS.len() as u64;
    let rss_end = rss_bytes();
    let rss_peak = status_bytes(pid, "VmHWM");
    let rss_max = rss_samples.iter().copied().max().unwrap_or(rss_end);
    let rss_mid = rss_samples.get(rss_samples.len() / 2).copied().unwrap_or(0);
    let min_seen = summary["min_seen"].as_u64().unwrap_or(0);
    let ms = |k: &str| summary[k].as_f64().unwrap_or(f64::NAN);
    println!(
        "dashboard load: {CLIENTS} WebSocket clients (+1 that never reads) in a process of their own, {} pads at {RATE_HZ} Hz, {secs} s",
        PADS.len()
    );
    println!(
        "  wind published -> update received (one clock across processes): p50 {:.2} ms, p90 {:.2} ms, p99 {:.2} ms, max {:.2} ms over {} deliveries (goal p99 <= 5 ms)",
        ms("p50_ms"),
        ms("p90_ms"),
        ms("p99_ms"),
        ms("max_ms"),
        summary["deliveries"]
    );
    if summary["negative"].as_u64() != Some(0) {
        println!(
            "  {} latencies were negative: the wall clock was stepped during the run, run again",
            summary["negative"]
        );
    }
    println!(
        "  samples published {published}; each client saw at least {min_seen} of them ({:.1} %), the rest coalesced into a newer push; {} pushes in all",
        100.0 * min_seen as f64 / published as f64,
        summary["pushes"]
    );
    println!(
        "  dashboard RSS (its own process): idle {:.1} MiB, mid-run {:.1} MiB, max sampled {:.1} MiB, peak (VmHWM) {:.1} MiB, end {:.1} MiB (goal <= 30 MiB)",
        mib(rss_idle),
        mib(rss_mid),
        mib(rss_max),
        mib(rss_peak),
        mib(rss_end)
    );
    println!(
        "  CPU while publishing (% of one core): dashboard {cpu_dash:.1} %, clients {cpu_clients:.1} %, publisher {cpu_pub:.1} %; load average {}",
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    drop(dash.stdin.take());
    let _ = dash.wait();
    let _ = anemometer.close().await;
}
