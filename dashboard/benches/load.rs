//! Load on the dashboard (a bench, not a timed test): 50 WebSocket clients of the range view,
//! 3 pads with wind at 10 Hz each, published from a Zenoh peer of its own over loopback TCP.
//! Prints the latency from `put` of a wind sample to its arrival in each client's push (p50,
//! p99, max), the pushes coalesced away (latest-value channel), and the dashboard's RSS; one more
//! client completes the WebSocket handshake and then never reads, to show it delays no one and
//! grows no memory.
//!
//! The dashboard runs in a child process of its own (this bench re-run with `--serve`), so its
//! RSS is read from `/proc/<child>/status` alone, without the publisher's and the 51 clients'.
//!
//! `cargo bench -p tipoff-dashboard --bench load [-- SECONDS]` (default 20 s).

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use futures_util::StreamExt;
use tipoff_dashboard::{Limits, Settings};
use tipoff_msgs::{Encoding, Topic, WindSample, keys};

const SITE: &str = "bench";
const PADS: [&str; 3] = ["pad1", "pad2", "pad3"];
const CLIENTS: usize = 50;
const RATE_HZ: f64 = 10.0;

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
        field: None,
    };
    let dash = tipoff_dashboard::start(&session, &settings, Vec::new())
        .await
        .expect("dashboard");
    println!("{}", dash.http_addr());
    tokio::task::spawn_blocking(|| {
        let mut sink = Vec::new();
        let _ = std::io::stdin().read_to_end(&mut sink);
    })
    .await
    .expect("stdin");
    dash.stop().await;
    let _ = session.close().await;
}

/// Starts the dashboard child and reads the HTTP address it prints.
fn spawn_dashboard(endpoint: &str) -> (Child, String) {
    let exe = std::env::current_exe().expect("this bench's path");
    let mut child = Command::new(exe)
        .args(["--serve", endpoint])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the dashboard child");
    let mut line = String::new();
    BufReader::new(child.stdout.take().expect("child stdout"))
        .read_line(&mut line)
        .expect("the child's address");
    (child, line.trim().to_string())
}

async fn run(secs: f64) {
    let port = free_port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let anemometer = zenoh::open(peer(std::slice::from_ref(&endpoint), &[]))
        .await
        .expect("anemometer session");
    let (mut child, addr) = spawn_dashboard(&endpoint);
    let pid = child.id();
    let rss_bytes = || status_bytes(pid, "VmRSS");
    let url = format!("ws://{addr}/ws");
    tokio::time::sleep(Duration::from_millis(800)).await;
    let rss_idle = rss_bytes();

    // When each sample was put, by its source tag.
    let sent: Arc<Mutex<HashMap<String, Instant>>> = Arc::new(Mutex::new(HashMap::new()));
    let start = Instant::now();
    let stop_at = start + Duration::from_secs_f64(secs);

    // The stalled client: handshake, then never read.
    let (stalled, _) = tokio_tungstenite::connect_async(&url)
        .await
        .expect("stalled client");

    let mut clients = Vec::new();
    for _ in 0..CLIENTS {
        let (mut ws, _) = tokio_tungstenite::connect_async(&url)
            .await
            .expect("client");
        let sent = Arc::clone(&sent);
        clients.push(tokio::spawn(async move {
            let mut latencies = Vec::new();
            let mut seen: HashMap<&'static str, String> = HashMap::new();
            let mut pushes = 0u64;
            while Instant::now() < stop_at + Duration::from_millis(500) {
                let Ok(Some(Ok(m))) =
                    tokio::time::timeout(Duration::from_millis(500), ws.next()).await
                else {
                    continue;
                };
                let got = Instant::now();
                let tokio_tungstenite::tungstenite::Message::Text(t) = m else {
                    continue;
                };
                pushes += 1;
                let v: serde_json::Value = serde_json::from_str(t.as_str()).expect("json");
                for p in v["pads"].as_array().into_iter().flatten() {
                    let Some(src) = p["wind"]["source"].as_str() else {
                        continue;
                    };
                    let Some(pad) = PADS.iter().find(|n| p["pad"] == **n) else {
                        continue;
                    };
                    if seen.get(pad).map(String::as_str) != Some(src) {
                        seen.insert(pad, src.to_string());
                        if let Some(t0) = sent.lock().expect("lock").get(src) {
                            latencies.push(got.duration_since(*t0).as_secs_f64() * 1e3);
                        }
                    }
                }
            }
            (latencies, pushes)
        }));
    }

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
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / RATE_HZ));
    let mut n = 0u64;
    let mut rss_samples = Vec::new();
    while Instant::now() < stop_at {
        tick.tick().await;
        for (i, p) in pubs.iter().enumerate() {
            let src = format!("b{n}-{i}");
            let w = WindSample {
                speed_mps: 3.0 + (n % 7) as f64 * 0.1,
                direction_from_deg: 270.0,
                gust_mps: Some(4.0),
                source: src.clone(),
                ..WindSample::default()
            };
            let bytes = Encoding::Json.encode(&w).expect("encode");
            sent.lock().expect("lock").insert(src, Instant::now());
            p.put(bytes).await.expect("put");
        }
        n += 1;
        if n.is_multiple_of(10) {
            rss_samples.push(rss_bytes());
        }
    }
    let published = n * PADS.len() as u64;
    let mut all = Vec::new();
    let mut pushes = 0;
    let mut per_client_received = Vec::new();
    for c in clients {
        let (l, p) = c.await.expect("client task");
        per_client_received.push(l.len());
        all.extend(l);
        pushes += p;
    }
    all.sort_by(f64::total_cmp);
    let rss_end = rss_bytes();
    let rss_peak = status_bytes(pid, "VmHWM");
    let rss_max = rss_samples.iter().copied().max().unwrap_or(rss_end);
    let rss_mid = rss_samples.get(rss_samples.len() / 2).copied().unwrap_or(0);
    let min_recv = per_client_received.iter().min().copied().unwrap_or(0);
    println!(
        "dashboard load: {CLIENTS} WebSocket clients (+1 that never reads), {} pads at {RATE_HZ} Hz, {secs} s",
        PADS.len()
    );
    println!(
        "  wind published -> update received: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms over {} deliveries (goal p99 <= 5 ms)",
        percentile(&all, 0.5),
        percentile(&all, 0.99),
        all.last().copied().unwrap_or(f64::NAN),
        all.len()
    );
    println!(
        "  samples published {published}; each client saw at least {min_recv} of them ({:.1} %), the rest coalesced into a newer push; {pushes} pushes in all",
        100.0 * min_recv as f64 / published as f64
    );
    println!(
        "  dashboard RSS (its own process): idle {:.1} MiB, mid-run {:.1} MiB, max sampled {:.1} MiB, peak (VmHWM) {:.1} MiB, end {:.1} MiB (goal <= 30 MiB)",
        mib(rss_idle),
        mib(rss_mid),
        mib(rss_max),
        mib(rss_peak),
        mib(rss_end)
    );
    drop(stalled);
    drop(child.stdin.take());
    let _ = child.wait();
    let _ = anemometer.close().await;
}
