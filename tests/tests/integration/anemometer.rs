//! Field anemometers end to end: the real `tipoff anemometer` binary reading a pseudo-terminal
//! (NMEA, Gill), TCP and UDP NMEA, Tempest UDP packets as WeatherFlow documents them and an
//! Ecowitt POST, publishing on the site key `tipoff/<site>/wind`; sentences built by PyPI
//! `pynmea2`; bad input counted and never changing the advice; the unplug test (close the pty,
//! reopen it: stale → NO-GO → fresh → GO). Loopback only, multicast scouting off, every wait
//! bounded.

use std::io::{BufRead, Write};
use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use nix::fcntl::OFlag;
use nix::pty::{PtyMaster, grantpt, posix_openpt, ptsname_r, unlockpt};
use tipoff_msgs::{Encoding, LaunchAdvice, NodeStatus, Topic, WindSample, keys};
use tipoff_node::advisor::STALE_REASON;
use tipoff_node::config::{NodeConfig, ZenohMode, ZenohSettings};
use tipoff_node::daemon;
use tipoff_node::transport::zenoh::{self as zt, NodeOptions, Role};
use tipoff_sensors::nmea::checksum;
use zenoh::Session;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Subscriber;
use zenoh::sample::Sample;

use crate::common::{bounded, python_with, repo, scratch, tipoff_bin};

const SITE: &str = "field";
type Sub = Subscriber<FifoChannelHandler<Sample>>;

/// A pseudo-terminal pair: we hold the master; the slave is what the binary opens by path.
struct Pty {
    master: PtyMaster,
    slave: String,
}

impl Pty {
    fn open() -> Pty {
        let master = posix_openpt(OFlag::O_RDWR | OFlag::O_NOCTTY).expect("posix_openpt");
        grantpt(&master).expect("grantpt");
        unlockpt(&master).expect("unlockpt");
        let slave = ptsname_r(&master).expect("ptsname_r");
        Pty { master, slave }
    }
}

/// `path` → `target`, replacing any old link (a device node that comes back under one name).
fn relink(path: &Path, target: &str) {
    let _ = std::fs::remove_file(path);
    symlink(target, path).expect("symlink");
}

fn nmea(body: &str) -> String {
    format!("${body}*{:02X}\r\n", checksum(body.as_bytes()))
}

fn free_endpoint() -> String {
    zt::resolve_ephemeral_ports(&["tcp/127.0.0.1:0".to_string()])
        .expect("a free port")
        .remove(0)
}

async fn peer(listen: &[String], connect: &[String]) -> Session {
    let s = ZenohSettings {
        mode: Some(ZenohMode::Peer),
        listen: listen.to_vec(),
        connect: connect.to_vec(),
        config_file: None,
        scouting: false,
        ..ZenohSettings::default()
    };
    bounded("a session", zt::open(&s, Role::Client))
        .await
        .expect("session opens")
}

/// The `tipoff anemometer` process.
struct Anemometer {
    child: Child,
    log: PathBuf,
}

impl Anemometer {
    fn spawn(dir: &Path, connect: &str, args: &[&str]) -> Anemometer {
        let log = dir.join("anemometer.log");
        let child = Command::new(tipoff_bin())
            .arg("anemometer")
            .args(args)
            .args(["--site", SITE, "-m", "peer", "-e", connect])
            .env("RUST_LOG", "info,tipoff_node::anemometer=debug")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&log).expect("log file"))
            .spawn()
            .expect("tipoff anemometer starts");
        Anemometer { child, log }
    }

    /// SIGINT, the exit, and the counters it prints: (samples, bad checksums, invalid, ignored).
    fn stop(mut self) -> (u64, u64, u64, u64) {
        let ok = Command::new("kill")
            .arg("-INT")
            .arg(self.child.id().to_string())
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "kill -INT");
        let deadline = Instant::now() + Duration::from_secs(10);
        while self.child.try_wait().expect("try_wait").is_none() {
            assert!(Instant::now() < deadline, "tipoff anemometer did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
        let log = std::fs::read_to_string(&self.log).unwrap_or_default();
        let line = log
            .lines()
            .find(|l| l.starts_with("anemometer ") && l.contains(" samples, "))
            .unwrap_or_else(|| panic!("no closing counts in the log:\n{log}"));
        let n: Vec<u64> = line
            .split(|c: char| !c.is_ascii_digit())
            .filter_map(|t| t.parse().ok())
            .collect();
        let k = n.len();
        assert!(k >= 4, "{line}");
        (n[k - 4], n[k - 3], n[k - 2], n[k - 1])
    }
}

impl Drop for Anemometer {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// The next `n` wind samples on `sub`, within the bound.
async fn samples(sub: &Sub, n: usize) -> Vec<WindSample> {
    bounded("wind samples", async {
        let mut v = Vec::new();
        while v.len() < n {
            let s = sub.recv_async().await.expect("subscriber open");
            v.push(
                zt::decode_valid_sample::<WindSample>(&s, Encoding::Json).expect("a valid sample"),
            );
        }
        v
    })
    .await
}

/// Writes `line` every `period` on a thread until `stop`; gives the pty back at the end.
fn writer(
    mut pty: Pty,
    lines: Vec<String>,
    period: Duration,
    stop: Arc<AtomicBool>,
) -> std::thread::JoinHandle<Pty> {
    std::thread::spawn(move || {
        let mut i = 0;
        while !stop.load(Ordering::Relaxed) {
            let _ = pty.master.write_all(lines[i % lines.len()].as_bytes());
            i += 1;
            std::thread::sleep(period);
        }
        pty
    })
}

fn close_to(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs().max(1.0)
}

/// Sentences built by pynmea2 (PyPI), written to a pty the binary reads, come out on the site
/// key as the wind Python computed from the same fields; status V and a wrong checksum do not.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn nmea_pty_pynmea2_sentences_published_on_site_key() {
    let Some(py) = python_with(
        "nmea_pty_pynmea2_sentences_published_on_site_key",
        &["pynmea2"],
    ) else {
        return;
    };
    let out = Command::new(&py)
        .arg(repo().join("tests/python/nmea_sentences.py"))
        .args(["30", "-5"])
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cases: Vec<serde_json::Value> = out
        .stdout
        .lines()
        .map(|l| serde_json::from_str(&l.expect("utf-8")).expect("json line"))
        .collect();
    let dir = scratch("anemo", "pynmea2");
    let ep = free_endpoint();
    let session = peer(std::slice::from_ref(&ep), &[]).await;
    let sub = session
        .declare_subscriber(keys::site_wind(SITE))
        .await
        .expect("subscriber");
    let pty = Pty::open();
    let link = dir.join("ttyWIND");
    relink(&link, &pty.slave);
    let anem = Anemometer::spawn(
        &dir,
        &ep,
        &[
            "--nmea",
            link.to_str().expect("utf-8 path"),
            "--north-offset-deg",
            "30",
            "--declination-deg",
            "-5",
            "--source",
            "mast",
        ],
    );
    // The binary's open and its Zenoh discovery take a moment: a marker sentence until one
    // arrives, then the cases.
    let mut master = pty.master;
    let marker = nmea("WIMWV,0,R,9.9,M,A");
    bounded("the first sample", async {
        loop {
            master.write_all(marker.as_bytes()).expect("pty write");
            if tokio::time::timeout(Duration::from_millis(300), sub.recv_async())
                .await
                .is_ok()
            {
                break;
            }
        }
    })
    .await;
    tokio::time::sleep(Duration::from_millis(400)).await;
    while sub.try_recv().ok().flatten().is_some() {}
    let mut want = Vec::new();
    for c in &cases {
        master
            .write_all(format!("{}\r\n", c["sentence"].as_str().expect("sentence")).as_bytes())
            .expect("pty write");
        if c["speed_mps"].is_number() {
            want.push(c);
        }
    }
    master.write_all(marker.as_bytes()).expect("pty write");
    let got = samples(&sub, want.len() + 1).await;
    for (g, w) in got.iter().zip(&want) {
        let (speed, from) = (
            w["speed_mps"].as_f64().expect("n"),
            w["from_deg"].as_f64().expect("n"),
        );
        // 1e-9 relative: both sides convert exactly-defined units in f64.
        assert!(
            close_to(g.speed_mps, speed, 1e-9),
            "{} -> {g:?}, want {speed}",
            w["sentence"]
        );
        let d = (g.direction_from_deg - from).rem_euclid(360.0);
        assert!(
            d.min(360.0 - d) < 1e-9,
            "{} -> {g:?}, want from {from}",
            w["sentence"]
        );
        assert_eq!(g.source, "mast");
    }
    assert_eq!(
        got.last().map(|s| s.speed_mps),
        Some(9.9),
        "V and bad checksum were not samples"
    );
    let (n, bad_sum, invalid, _ignored) = anem.stop();
    assert!(n as usize > want.len(), "{n}");
    assert!(bad_sum >= 1 && invalid >= 1, "{bad_sum} {invalid}");
    eprintln!(
        "pynmea2: {} sentences decoded as Python converted them",
        want.len()
    );
    drop(sub);
    bounded("close", session.close()).await.expect("close");
}

/// The node at a pad hears the site's anemometer (a pty): GO in a light breeze, bad input
/// counted and never in the advice; the pty closed (USB unplugged) → "wind data stale" NO-GO;
/// a new pty under the same path → the binary reopens it → fresh wind → GO again.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn nmea_pty_unplugged_stale_no_go_then_reopened_go_bad_input_ignored() {
    let dir = scratch("anemo", "unplug");
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = "upad".into();
    c.zenoh = zt::loopback_peer(&[]);
    c.publish.heartbeat_s = 0.2;
    c.wind.staleness_s = 1.5;
    let node = bounded("the node", daemon::start(&c, NodeOptions::default()))
        .await
        .expect("node starts");
    let ep = node.locators()[0].clone();
    let dash = peer(&[], node.locators()).await;
    let advice: Sub = dash
        .declare_subscriber(keys::key(SITE, "upad", Topic::Advice))
        .await
        .expect("subscriber");

    let link = dir.join("ttyUSB0");
    let pty = Pty::open();
    relink(&link, &pty.slave);
    let anem = Anemometer::spawn(&dir, &ep, &["--nmea", link.to_str().expect("utf-8")]);
    let good = nmea("WIMWV,270.0,R,1.0,M,A");
    // Every bad input below says 60 m/s from 090: if any got through, the advice would show it.
    let mut lines = vec![good.clone()];
    let bad = [
        "$WIMWV,090.0,R,60.0,M,A*00\r\n".to_string(), // wrong checksum
        "$WIMWV,090.0,R,60.0,M,A\r\n".to_string(),    // no checksum
        nmea("WIMWV,090.0,R,60.0,M,V"),               // status V
        nmea("WIMWV,,R,60.0,M,A"),                    // empty angle
        nmea("WIMWV,090.0,R,,M,A"),                   // empty speed
        nmea("WIMWV,090.0,R,60.0,Q,A"),               // unknown unit
        nmea("PLCJE81,090,60"),                       // proprietary
        nmea("WIXDR,C,19.5,C,TEMP"),                  // not wind
        "\x00\u{ff}\x13garbage\x07".to_string(),      // binary noise
        format!("$WIMWV,090.0,R,60.0,M,A{}\r\n", "9".repeat(300)), // over-long line
    ];
    for b in &bad {
        lines.push(b.clone());
        lines.push(good.clone());
    }
    let stop = Arc::new(AtomicBool::new(false));
    let w = writer(
        pty,
        lines.clone(),
        Duration::from_millis(25),
        Arc::clone(&stop),
    );

    let go: LaunchAdvice = next_advice(&advice, Duration::from_secs(10), |a| a.go).await;
    assert!(close_to(go.wind_speed_mps, 1.0, 1e-9), "{go:?}");
    assert!(close_to(go.wind_from_deg, 270.0, 1e-9), "{go:?}");
    // Several seconds of mixed input: every advice keeps the good wind.
    let until = Instant::now() + Duration::from_secs(2);
    while Instant::now() < until {
        let a = next_advice(&advice, Duration::from_secs(2), |_| true).await;
        assert!(
            a.go && a.gust_mps <= 1.0 + 1e-9 && close_to(a.wind_speed_mps, 1.0, 1e-9),
            "{a:?}"
        );
    }

    // Unplug: the writer stops and the master closes; the binary reads EIO.
    stop.store(true, Ordering::Relaxed);
    drop(w.join().expect("writer"));
    let gone = Instant::now();
    let stale = next_advice(&advice, Duration::from_secs(8), |a| {
        !a.go && a.reasons.iter().any(|r| r == STALE_REASON)
    })
    .await;
    eprintln!(
        "unplugged: NO-GO \"{STALE_REASON}\" after {:.2} s ({stale:?})",
        gone.elapsed().as_secs_f64()
    );

    // Plug back in: a new pty under the same name.
    let pty = Pty::open();
    relink(&link, &pty.slave);
    let stop = Arc::new(AtomicBool::new(false));
    let w = writer(
        pty,
        vec![good.clone()],
        Duration::from_millis(25),
        Arc::clone(&stop),
    );
    let back = Instant::now();
    let again = next_advice(&advice, Duration::from_secs(10), |a| a.go).await;
    assert!(again.wind_age_s < c.wind.staleness_s, "{again:?}");
    eprintln!(
        "replugged: GO again after {:.2} s",
        back.elapsed().as_secs_f64()
    );
    stop.store(true, Ordering::Relaxed);
    drop(w.join().expect("writer"));

    let (n, bad_sum, invalid, ignored) = anem.stop();
    eprintln!("counts: {n} samples, {bad_sum} bad checksums, {invalid} invalid, {ignored} ignored");
    assert!(bad_sum >= 2, "wrong and missing checksums: {bad_sum}");
    assert!(
        invalid >= 5,
        "status V, empty fields, unit, noise, long line: {invalid}"
    );
    assert!(ignored >= 2, "proprietary and XDR: {ignored}");
    drop(advice);
    bounded("close", dash.close()).await.expect("close");
    bounded("node stops", node.stop())
        .await
        .expect("clean stop");
}

async fn next_advice(
    sub: &Sub,
    within: Duration,
    pred: impl Fn(&LaunchAdvice) -> bool,
) -> LaunchAdvice {
    tokio::time::timeout(within, async {
        loop {
            let s = sub.recv_async().await.expect("subscriber open");
            if let Ok(a) = zt::decode_valid_sample::<LaunchAdvice>(&s, Encoding::Json)
                && pred(&a)
            {
                return a;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no matching advice within {within:?}"))
}

/// Starts the binary with `args` and a site-key subscriber; `send` is called until the first
/// sample arrives (discovery), then the next `n` samples are returned with the counters.
async fn through_binary(
    name: &str,
    args: &[&str],
    n: usize,
    send: impl Fn(),
) -> (Vec<WindSample>, (u64, u64, u64, u64)) {
    let dir = scratch("anemo", name);
    let ep = free_endpoint();
    let session = peer(std::slice::from_ref(&ep), &[]).await;
    let sub = session
        .declare_subscriber(keys::site_wind(SITE))
        .await
        .expect("subscriber");
    let anem = Anemometer::spawn(&dir, &ep, args);
    let mut got = Vec::new();
    bounded(name, async {
        while got.len() < n {
            send();
            if let Ok(Ok(s)) =
                tokio::time::timeout(Duration::from_millis(300), sub.recv_async()).await
            {
                got.push(zt::decode_valid_sample::<WindSample>(&s, Encoding::Json).expect("valid"));
            }
        }
    })
    .await;
    let counts = anem.stop();
    drop(sub);
    bounded("close", session.close()).await.expect("close");
    (got, counts)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn nmea_tcp_and_udp_sentences_published() {
    // TCP: a server (a Signal K server, a serial-to-Ethernet adapter) that sends lines.
    let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("listen");
    let addr = listener.local_addr().expect("addr");
    std::thread::spawn(move || {
        for conn in listener.incoming() {
            let Ok(mut c) = conn else { return };
            std::thread::spawn(move || {
                for _ in 0..200 {
                    let line = format!(
                        "{}$IIMWV,338,R,16.36,N,A*29\r\n",
                        nmea("WIMWV,39,R,1.3,M,A")
                    );
                    if c.write_all(line.as_bytes()).is_err() {
                        return;
                    }
                    std::thread::sleep(Duration::from_millis(50));
                }
            });
        }
    });
    let spec = format!("tcp:{addr}");
    let (got, (_, bad, _, _)) = through_binary("tcp", &["--nmea", &spec], 4, || {}).await;
    assert!(
        got.iter()
            .any(|s| close_to(s.speed_mps, 1.3, 1e-12) && s.direction_from_deg == 39.0)
    );
    assert!(
        got.iter()
            .any(|s| close_to(s.speed_mps, 16.36 * 1852.0 / 3600.0, 1e-12))
    );
    assert_eq!(bad, 0);

    // UDP 10110-style datagrams, one of them without its CR/LF, one bad.
    let port = crate::common::free_port(true);
    let spec = format!("udp:127.0.0.1:{port}");
    let tx = std::net::UdpSocket::bind("127.0.0.1:0").expect("udp");
    let to = format!("127.0.0.1:{port}");
    let (got, (_, bad, _, _)) = through_binary("udp", &["--nmea", &spec], 2, || {
        let _ = tx.send_to(b"$WIMWV,041.1,R,01.0,N,A*16", &to);
        let _ = tx.send_to(b"$WIMWV,041.1,R,01.0,N,A*17\r\n", &to);
    })
    .await;
    assert!(got.iter().all(|s| s.direction_from_deg == 41.1), "{got:?}");
    assert!(bad >= 1);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn gill_pty_frames_published_banner_and_errors_counted() {
    let pty = Pty::open();
    let dir = scratch("anemo", "gill-link");
    let link = dir.join("ttyGILL");
    relink(&link, &pty.slave);
    let master = std::sync::Mutex::new(pty.master);
    let mut stream = b"WindSonic V2.35\r\nGill Instruments\r\n".to_vec();
    stream.extend(tipoff_sensors::gill::encode("Q,229,002.74,M,00,"));
    stream.extend(tipoff_sensors::gill::encode("Q,,000.04,M,00,"));
    stream.extend(tipoff_sensors::gill::encode("Q,999,999.99,M,04,"));
    stream.extend(b"\x02Q,229,002.74,M,00,\x0317\r\n");
    let (got, (n, bad, invalid, ignored)) = through_binary(
        "gill",
        &[
            "--gill",
            link.to_str().expect("utf-8"),
            "--north-offset-deg",
            "10",
        ],
        4,
        || {
            let _ = master.lock().expect("pty").write_all(&stream);
        },
    )
    .await;
    assert!(
        got.iter()
            .any(|s| s.speed_mps == 2.74 && s.direction_from_deg == 239.0),
        "{got:?}"
    );
    assert!(
        got.iter().any(|s| s.speed_mps == 0.04),
        "calm frame: {got:?}"
    );
    assert!(got.iter().all(|s| s.speed_mps < 3.0));
    assert!(
        n >= 4 && bad >= 1 && invalid >= 1 && ignored >= 1,
        "{n} {bad} {invalid} {ignored}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn tempest_udp_reference_packets_published_duplicates_dropped() {
    let port = crate::common::free_port(true);
    let spec = format!("udp:127.0.0.1:{port}");
    // A second listener on the same port, as WeeWX would be (SO_REUSEADDR on both).
    let tx = std::net::UdpSocket::bind("127.0.0.1:0").expect("udp");
    let to = format!("127.0.0.1:{port}");
    let epoch = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .expect("clock")
        .as_secs();
    let counter = std::sync::atomic::AtomicU64::new(0);
    let (got, (_, _, _, ignored)) = through_binary(
        "tempest",
        &["--tempest", &spec, "--serial", "ST-00055227"],
        3,
        || {
            let e = epoch + 3 * counter.fetch_add(1, Ordering::Relaxed);
            let rapid = format!(r#"{{"serial_number":"ST-00055227","type":"rapid_wind","hub_sn":"HB-00069665","ob":[{e},0.61,306]}}"#);
            let obs = format!(r#"{{"serial_number":"ST-00055227","type":"obs_st","hub_sn":"HB-00069665","obs":[[{e},0,0.13,0.89,308,3,1012.51,-6.01,81.98,6983,0.08,58,0,0,0,0,2.8,1]],"firmware_revision":171}}"#);
            let other = rapid.replace("ST-00055227", "ST-00000001").replace("0.61", "30.0");
            let hub = r#"{"serial_number":"HB-00069665","type":"hub_status","firmware_revision":"171","uptime":1670133,"rssi":-62,"timestamp":1677182716,"reset_flags":"BOR,PIN,POR","seq":48}"#;
            for d in [rapid.as_str(), rapid.as_str(), obs.as_str(), other.as_str(), hub] {
                let _ = tx.send_to(d.as_bytes(), &to);
            }
        },
    )
    .await;
    assert!(
        got.iter()
            .any(|s| s.speed_mps == 0.61 && s.direction_from_deg == 306.0),
        "{got:?}"
    );
    assert!(
        got.iter().any(|s| s.speed_mps == 0.13
            && s.gust_mps == Some(0.89)
            && s.direction_from_deg == 308.0)
    );
    assert!(
        got.iter().all(|s| s.speed_mps < 1.0),
        "the other station is filtered out"
    );
    assert!(
        ignored >= 3,
        "duplicate, other station, hub_status: {ignored}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn ecowitt_post_published_in_si_station_answered_ok() {
    let port = crate::common::free_port(false);
    let spec = format!("http:127.0.0.1:{port}");
    let body = "PASSKEY=0123456789ABCDEF&stationtype=WH2650A_V1.6.8&dateutc=2021-12-24+11:31:57&tempf=42.8&humidity=82&winddir=261&windspeedmph=8.95&windgustmph=14.76&maxdailygust=21.70&model=WH2650";
    let answers = std::sync::Mutex::new(Vec::new());
    let (got, (_, _, invalid, _)) = through_binary("ecowitt", &["--ecowitt", &spec], 1, || {
        let Ok(mut c) = std::net::TcpStream::connect(("127.0.0.1", port)) else { return };
        let req = format!(
            "POST /data/report/ HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/x-www-form-urlencoded\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        );
        let _ = c.write_all(req.as_bytes());
        let mut answer = String::new();
        let _ = std::io::Read::read_to_string(&mut c, &mut answer);
        answers.lock().expect("answers").push(answer);
        // And a request that is not an upload.
        if let Ok(mut c) = std::net::TcpStream::connect(("127.0.0.1", port)) {
            let _ = c.write_all(b"POST / HTTP/1.1\r\nContent-Length: zz\r\n\r\n");
        }
    })
    .await;
    let s = &got[0];
    assert!(close_to(s.speed_mps, 8.95 * 0.44704, 1e-12), "{s:?}");
    assert!(
        close_to(s.gust_mps.expect("gust"), 14.76 * 0.44704, 1e-12),
        "{s:?}"
    );
    assert_eq!(s.direction_from_deg, 261.0);
    assert!(answers.lock().expect("answers")[0].starts_with("HTTP/1.1 200 OK"));
    assert!(invalid >= 1);
}

/// `[[anemometer]]` in the node's config: `tipoff run` reads the sensor itself (NMEA over UDP
/// here) and publishes on the site's key; its own pad and another pad's node that only hears
/// the network both advise with that wind; bad datagrams are counted by the node's driver and
/// never reach the advice.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn node_reads_its_configured_anemometer_for_every_pad_of_the_site() {
    let port = crate::common::free_port(true);
    let c = config_with_udp_mast("hub", port, 10.0);
    let hub = bounded(
        "the node with the anemometer",
        daemon::start(&c, NodeOptions::default()),
    )
    .await
    .expect("node starts");
    let mut c2 = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config");
    c2.pad = "other".into();
    c2.zenoh = zt::loopback_peer(hub.locators());
    let other = bounded("a second pad", daemon::start(&c2, NodeOptions::default()))
        .await
        .expect("second node starts");
    let dash = peer(&[], hub.locators()).await;
    let sub_hub: Sub = dash
        .declare_subscriber(keys::key(SITE, "hub", Topic::Advice))
        .await
        .expect("subscriber");
    let sub_other: Sub = dash
        .declare_subscriber(keys::key(SITE, "other", Topic::Advice))
        .await
        .expect("subscriber");

    let sensor = UdpSensor::start(
        port,
        vec![
            nmea("WIMWV,260.0,R,1.5,M,A"),
            "$WIMWV,090.0,R,60.0,M,A*00\r\n".into(), // bad checksum
            nmea("WIMWV,090.0,R,60.0,M,V"),          // status V
        ],
        Duration::from_millis(50),
    );
    for sub in [&sub_hub, &sub_other] {
        let a = next_advice(sub, Duration::from_secs(10), |a| {
            a.go && close_to(a.wind_speed_mps, 1.5, 1e-9)
        })
        .await;
        assert!(close_to(a.wind_from_deg, 270.0, 1e-9), "{a:?}");
        assert!(
            a.gust_mps < 1.5 + 1e-9,
            "bad input never in the advice: {a:?}"
        );
    }
    // The advice names the wind it used; the status lists the source with its driver's counts.
    let a = next_advice(&sub_hub, Duration::from_secs(5), |_| true).await;
    assert_eq!(
        (a.wind_source.as_str(), a.wind_origin.as_str()),
        ("mast", "site"),
        "{a:?}"
    );
    let status = next_status(&dash, "hub", |s| {
        s.wind_sources
            .iter()
            .any(|w| w.source == "mast" && w.bad_checksum >= 1 && w.invalid >= 1)
    })
    .await;
    let mast = &status.wind_sources[0];
    assert_eq!(
        (mast.origin.as_str(), status.wind_sources.len()),
        ("site", 1),
        "{status:?}"
    );
    assert!(
        mast.in_use && mast.samples >= 1 && mast.last_sample_age_s < 1.0,
        "{mast:?}"
    );
    sensor.stop();
    let s = hub.anemometers()[0].stats.snapshot();
    assert_eq!(hub.anemometers()[0].source, "mast");
    assert!(
        s.samples >= 1 && s.bad_checksum >= 1 && s.invalid >= 1,
        "{s:?}"
    );
    drop((sub_hub, sub_other));
    bounded("close", dash.close()).await.expect("close");
    bounded("second node stops", other.stop())
        .await
        .expect("clean stop");
    bounded("node stops", hub.stop()).await.expect("clean stop");
}

/// config/node.toml for `pad` on a loopback port of its own (heartbeat 0.2 s), reading an NMEA
/// anemometer "mast" itself on UDP `port` of 127.0.0.1 (`[[anemometer]]`).
fn config_with_udp_mast(pad: &str, port: u16, north_offset_deg: f64) -> NodeConfig {
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = pad.into();
    c.zenoh = zt::loopback_peer(&[]);
    c.publish.heartbeat_s = 0.2;
    c.anemometers.push(
        tipoff_node::config::RawAnemometer {
            nmea: Some(format!("udp:127.0.0.1:{port}")),
            north_offset_deg,
            source: Some("mast".into()),
            ..Default::default()
        }
        .validate(0)
        .expect("valid section"),
    );
    c
}

/// A sensor on UDP: sends each datagram in turn to `port` of 127.0.0.1, then sleeps `period`,
/// until stopped.
struct UdpSensor {
    stop: Arc<AtomicBool>,
    thread: std::thread::JoinHandle<()>,
}

impl UdpSensor {
    fn start(port: u16, datagrams: Vec<String>, period: Duration) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let tx = std::net::UdpSocket::bind("127.0.0.1:0").expect("udp");
        let to = format!("127.0.0.1:{port}");
        let flag = Arc::clone(&stop);
        let thread = std::thread::spawn(move || {
            while !flag.load(Ordering::Relaxed) {
                for d in &datagrams {
                    let _ = tx.send_to(d.as_bytes(), &to);
                }
                std::thread::sleep(period);
            }
        });
        UdpSensor { stop, thread }
    }

    fn stop(self) {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.join().expect("sensor thread");
    }
}

/// The next status of `pad` that satisfies `pred`, within 10 s.
async fn next_status(
    session: &Session,
    pad: &str,
    pred: impl Fn(&NodeStatus) -> bool,
) -> NodeStatus {
    let sub: Sub = session
        .declare_subscriber(keys::key(SITE, pad, Topic::Status))
        .await
        .expect("status subscriber");
    let within = Duration::from_secs(10);
    let mut last = None;
    let found = tokio::time::timeout(within, async {
        loop {
            let s = sub.recv_async().await.expect("subscriber open");
            if let Ok(st) = zt::decode_valid_sample::<NodeStatus>(&s, Encoding::Json) {
                if pred(&st) {
                    return st;
                }
                last = Some(st);
            }
        }
    })
    .await;
    found.unwrap_or_else(|_| panic!("no matching status within {within:?}; last {last:?}"))
}

/// Two sources: a pad wind on the pad's key (10 Hz), then the node's own site anemometer (NMEA
/// over UDP, 10 Hz, with bad checksums among its datagrams). The status lists both with their
/// rates and the bad checksums on the sensor's entry only; the advice names the pad wind while
/// it is fresh, and the site's once the pad's has gone stale.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_sources_listed_with_rates_advice_names_the_pad_then_the_site() {
    let port = crate::common::free_port(true);
    let mut c = config_with_udp_mast("duo", port, 0.0);
    c.wind.staleness_s = 1.5;
    let node = bounded("the node", daemon::start(&c, NodeOptions::default()))
        .await
        .expect("node starts");
    let dash = peer(&[], node.locators()).await;
    let advice: Sub = dash
        .declare_subscriber(keys::key(SITE, "duo", Topic::Advice))
        .await
        .expect("subscriber");

    // The pad's own vane: 3 m/s from 180 at 10 Hz.
    let pad_on = Arc::new(AtomicBool::new(true));
    let vane = {
        let pad_on = Arc::clone(&pad_on);
        let publisher = zt::declare_publisher::<WindSample>(
            &dash,
            keys::key(SITE, "duo", Topic::Wind),
            Encoding::Json,
        )
        .await
        .expect("publisher");
        tokio::spawn(async move {
            let w = WindSample {
                source: "vane".into(),
                ..WindSample::new(3.0, 180.0)
            };
            while pad_on.load(Ordering::Relaxed) {
                zt::put(&publisher, Encoding::Json, &w).await;
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
        })
    };

    let a = next_advice(&advice, Duration::from_secs(10), |a| {
        a.wind_source == "vane"
    })
    .await;
    assert_eq!(a.wind_origin, "pad", "{a:?}");
    // Then the site's sensor (the vane is fresh from now on): 1.5 m/s from 260 at 10 Hz, each good datagram followed by a bad one.
    let sensor = UdpSensor::start(
        port,
        vec![
            nmea("WIMWV,260.0,R,1.5,M,A"),
            "$WIMWV,090.0,R,60.0,M,A*00\r\n".into(),
        ],
        Duration::from_millis(100),
    );
    // Both listed, after a couple of seconds of both: rates near 10 Hz (the senders sleep
    // 100 ms between samples, so a loaded machine only lowers the rate: 10 Hz +10 %/-40 %).
    tokio::time::sleep(Duration::from_secs(2)).await;
    let st = next_status(&dash, "duo", |s| s.wind_sources.len() == 2).await;
    let by = |name: &str| {
        st.wind_sources
            .iter()
            .find(|w| w.source == name)
            .unwrap_or_else(|| panic!("{name} listed: {st:?}"))
            .clone()
    };
    let (mast, vane_st) = (by("mast"), by("vane"));
    assert_eq!(
        (mast.origin.as_str(), vane_st.origin.as_str()),
        ("site", "pad")
    );
    for w in [&mast, &vane_st] {
        assert!((6.0..=11.0).contains(&w.rate_hz), "{w:?}");
        assert!(w.last_sample_age_s < 1.0, "{w:?}");
    }
    assert!(
        mast.bad_checksum >= 5 && vane_st.bad_checksum == 0,
        "{st:?}"
    );
    assert!(vane_st.in_use && !mast.in_use, "{st:?}");
    // While the vane is fresh, the site's samples never enter the advice.
    let a = next_advice(&advice, Duration::from_secs(5), |_| true).await;
    assert!(
        close_to(a.wind_speed_mps, 3.0, 1e-9) && a.wind_source == "vane",
        "{a:?}"
    );

    // The vane stops: past staleness_s the site's wind takes over, and the advice says so.
    pad_on.store(false, Ordering::Relaxed);
    vane.await.expect("vane task");
    let silent = Instant::now();
    let a = next_advice(&advice, Duration::from_secs(10), |a| {
        a.wind_source == "mast" && a.go
    })
    .await;
    assert_eq!(a.wind_origin, "site", "{a:?}");
    assert!(
        silent.elapsed().as_secs_f64() >= c.wind.staleness_s * 0.9,
        "{a:?}"
    );
    let st = next_status(&dash, "duo", |s| {
        s.wind_sources
            .iter()
            .any(|w| w.source == "mast" && w.in_use)
    })
    .await;
    let vane_st = st
        .wind_sources
        .iter()
        .find(|w| w.source == "vane")
        .expect("still listed");
    assert!(
        vane_st.last_sample_age_s >= c.wind.staleness_s,
        "{vane_st:?}"
    );

    sensor.stop();
    drop(advice);
    bounded("close", dash.close()).await.expect("close");
    bounded("node stops", node.stop())
        .await
        .expect("clean stop");
}
