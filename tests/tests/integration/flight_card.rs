//! Flight cards (issue 15): the `tipoff` binary as a pad node serves two cards in a row (an
//! OpenRocket .ork, zipped as OpenRocket writes it, then our Alpha III TOML), each sent with
//! `tipoff pub rocket`, and publishes advice for each; a card from a source not allowed, a card
//! whose file is not a rocket, a card with a control character in the flyer's name and an
//! oversized payload are refused with a status error naming what is wrong, the advice unchanged.
//! The run's record holds every card, and `tipoff replay` finds no difference and no violation.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

use tipoff_msgs::{Encoding, FlightCard, LaunchAdvice, NodeStatus, Topic, WindSample, keys};
use tipoff_node::record::Record;
use tipoff_node::transport::zenoh::{self as zt, Role};
use zenoh::Session;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Subscriber;
use zenoh::qos::CongestionControl;
use zenoh::sample::Sample;

use crate::common::{bounded, repo, tipoff_bin};

const SITE: &str = "cards";
const PAD: &str = "cpad";
const ALLOWED: &str = "range-safety";

type Sub = Subscriber<FifoChannelHandler<Sample>>;

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("card", name)
}

/// Our hand-written OpenRocket 1.10 design, zipped as OpenRocket saves it (one entry `*.ork`).
fn zipped_ork(dir: &Path) -> PathBuf {
    let xml = std::fs::read(repo().join("config/rockets/tipoff-sport.ork")).expect("sport .ork");
    let path = dir.join("sport.ork");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).expect("create the zip"));
    zip.start_file(
        "rocket.ork",
        zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated),
    )
    .expect("zip entry");
    zip.write_all(&xml).expect("zip data");
    zip.finish().expect("zip finishes");
    path
}

/// `tipoff pub rocket ARGS…` to the node at `endpoint`.
fn pub_rocket(endpoint: &str, args: &[&str]) -> Output {
    Command::new(tipoff_bin())
        .args(["pub", "rocket"])
        .args(args)
        .args(["--site", SITE, "--pad", PAD, "--connect", endpoint])
        .stdin(Stdio::null())
        .output()
        .expect("tipoff pub rocket runs")
}

fn assert_ok(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

async fn next<T: tipoff_msgs::Message>(sub: &Sub, what: &str, pred: impl Fn(&T) -> bool) -> T {
    bounded(what, async {
        loop {
            let s = sub.recv_async().await.expect("subscriber open");
            let msg: T = zt::decode_valid_sample(&s, Encoding::Json).expect("a valid message");
            if pred(&msg) {
                return msg;
            }
        }
    })
    .await
}

/// The next advice after a status whose last error contains `needle` (the refusal), and that
/// status. The advice is read after the status, so it is what the node holds after the refusal.
async fn refused(advice: &Sub, status: &Sub, needle: &str) -> (NodeStatus, LaunchAdvice) {
    let s = next::<NodeStatus>(status, needle, |s| s.last_error.contains(needle)).await;
    // Drain what was queued before, then take a fresh one.
    while advice.try_recv().ok().flatten().is_some() {}
    let a = next::<LaunchAdvice>(advice, "advice after a refused card", |_| true).await;
    (s, a)
}

/// The same rocket, motor and figures (the wind is steady; `seq` moves with the window's count).
fn assert_unchanged(after: &LaunchAdvice, before: &LaunchAdvice) {
    assert_eq!(
        (
            after.rocket.as_str(),
            after.motor.as_str(),
            after.apogee_m,
            after.tilt_deg,
            after.critical_wind_mps
        ),
        (
            before.rocket.as_str(),
            before.motor.as_str(),
            before.apogee_m,
            before.tilt_deg,
            before.critical_wind_mps
        ),
        "advice unchanged"
    );
}

struct RunningNode {
    child: Child,
    endpoint: String,
    records: PathBuf,
}

fn start_node(dir: &Path) -> RunningNode {
    start_node_keeping(dir, None)
}

/// A node as [`start_node`], keeping its card in `state_dir` when given (`--state-dir`).
fn start_node_keeping(dir: &Path, state_dir: Option<&Path>) -> RunningNode {
    let port = crate::common::free_port(false);
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let records = dir.join("records");
    let cfg = dir.join("node.toml");
    std::fs::write(
        &cfg,
        format!(
            "site = {SITE:?}\npad = {PAD:?}\nrocket = {:?}\n[publish]\nheartbeat_s = 0.2\n\
             [wind]\nstaleness_s = 30.0\n[zenoh]\nmode = \"peer\"\nlisten = [{endpoint:?}]\n\
             scouting = false\n[flight_card]\nallowed_sources = [{ALLOWED:?}]\n",
            repo()
                .join("config/rockets/report-validation.toml")
                .display()
                .to_string()
        ),
    )
    .expect("write config");
    let mut cmd = Command::new(tipoff_bin());
    cmd.arg("run")
        .arg("--config")
        .arg(&cfg)
        .arg("--record-dir")
        .arg(&records);
    if let Some(d) = state_dir {
        cmd.arg("--state-dir").arg(d);
    }
    let child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("tipoff run starts");
    RunningNode {
        child,
        endpoint,
        records,
    }
}

impl RunningNode {
    /// SIGKILL: no chance to finish anything (a power cut, a crash).
    fn kill(mut self) -> String {
        self.child.kill().expect("kill -9 the node");
        let out = self.child.wait_with_output().expect("the node is reaped");
        String::from_utf8_lossy(&out.stderr).into_owned()
    }

    /// SIGTERM (the node finishes its record), then its exit status and stderr.
    fn stop(self) -> (std::process::ExitStatus, String) {
        let pid = self.child.id().to_string();
        let killed = Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .expect("kill runs");
        assert!(killed.success(), "kill -TERM {pid}");
        let out = self.child.wait_with_output().expect("the node exits");
        (
            out.status,
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
}

async fn client(endpoint: &str) -> Session {
    bounded(
        "a client session",
        zt::open(&zt::loopback_peer(&[endpoint.to_string()]), Role::Client),
    )
    .await
    .expect("session opens")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn flight_cards_two_in_a_row_each_advised_bad_and_foreign_cards_refused() {
    let dir = scratch("two");
    let ork = zipped_ork(&dir);
    let alpha = repo().join("config/rockets/estes-alpha-iii.toml");
    let node = start_node(&dir);
    let session = client(&node.endpoint).await;
    let key = |t| keys::key(SITE, PAD, t);
    let advice: Sub = session
        .declare_subscriber(key(Topic::Advice))
        .await
        .expect("advice sub");
    let status: Sub = session
        .declare_subscriber(key(Topic::Status))
        .await
        .expect("status sub");
    let wind = zt::declare_publisher::<WindSample>(&session, key(Topic::Wind), Encoding::Json)
        .await
        .expect("wind pub");
    assert!(
        zt::wait_for_subscriber(&wind, Duration::from_secs(30)).await,
        "the node subscribes to wind"
    );
    // A steady 3 m/s from the west every 0.25 s, for the whole test.
    let wind_task = tokio::spawn(async move {
        loop {
            let w = WindSample {
                stamp: zt::now(),
                gust_mps: Some(4.0),
                ..WindSample::new(3.0, 270.0)
            };
            let _ = wind.put(Encoding::Json.encode(&w).expect("encodes")).await;
            tokio::time::sleep(Duration::from_millis(250)).await;
        }
    });
    let first = next::<LaunchAdvice>(&advice, "the configured rocket's advice", |_| true).await;
    assert_eq!(
        first.rocket, "Report validation rocket (Table 1)",
        "{first:?}"
    );

    // Card 1: the zipped .ork, its own motor (the file's default configuration, C6) and delay.
    let out = pub_rocket(
        &node.endpoint,
        &[
            ork.to_str().expect("utf-8 path"),
            "--flyer",
            "Ada <b>Lovelace</b>",
            "--source",
            ALLOWED,
        ],
    );
    assert_ok(&out, "pub rocket sport.ork");
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains(&format!(
            "accepted by {SITE}/{PAD}: rocket \"Tipoff Sport\""
        )),
        "the sender hears the node accept its card: {said}"
    );
    let sport = next::<LaunchAdvice>(&advice, "the .ork card's advice", |a| {
        a.rocket == "Tipoff Sport"
    })
    .await;
    assert!(sport.motor.starts_with("C6"), "{sport:?}");
    assert!(sport.seq > first.seq);

    // Card 2: our Alpha III TOML on a C6-5.
    let out = pub_rocket(
        &node.endpoint,
        &[
            alpha.to_str().expect("utf-8 path"),
            "--motor",
            "C6-5",
            "--flyer",
            "Grace Hopper",
            "--source",
            ALLOWED,
        ],
    );
    assert_ok(&out, "pub rocket estes-alpha-iii.toml");
    let alpha_advice = next::<LaunchAdvice>(&advice, "the TOML card's advice", |a| {
        a.rocket == "Estes Alpha III"
    })
    .await;
    assert!(alpha_advice.motor.starts_with("C6"), "{alpha_advice:?}");
    assert!(alpha_advice.seq > sport.seq);
    // Two different rockets on the same motor and wind: different figures.
    assert!(
        (alpha_advice.apogee_m - sport.apogee_m).abs() > 1e-3 * sport.apogee_m,
        "{} vs {}",
        alpha_advice.apogee_m,
        sport.apogee_m
    );

    // A card from a source the node does not allow: refused, the advice unchanged.
    let out = pub_rocket(
        &node.endpoint,
        &[
            ork.to_str().expect("utf-8 path"),
            "--flyer",
            "Mallory",
            "--source",
            "intruder",
        ],
    );
    // The sender hears the node's verdict: a refusal exits non-zero with the node's error.
    assert!(
        !out.status.success(),
        "pub rocket of a refused card must fail: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("refused card")
            && err.contains("source \"intruder\" may not send a flight card"),
        "{err}"
    );
    let (s, after) = refused(
        &advice,
        &status,
        "rocket: source \"intruder\" may not send a flight card (allowed: range-safety)",
    )
    .await;
    assert!(s.bad_inputs >= 1, "{s:?}");
    assert_unchanged(&after, &alpha_advice);

    // Hostile cards straight on the wire, from the allowed source.
    let put = |card: FlightCard| {
        let session = session.clone();
        async move {
            session
                .put(
                    key(Topic::Rocket),
                    Encoding::Json.encode(&card).expect("encodes"),
                )
                .encoding(zt::zenoh_encoding::<FlightCard>(Encoding::Json))
                .congestion_control(CongestionControl::Block)
                .await
                .expect("put card");
        }
    };
    put(FlightCard::new(
        "Eve",
        "evil.toml",
        b"name = \"<script>x</script>\"\n".to_vec(),
    )
    .with_motor("C6-5")
    .from_source(ALLOWED))
    .await;
    let (_, after) = refused(&advice, &status, "rocket: rocket_file \"evil.toml\": ").await;
    assert_unchanged(&after, &alpha_advice);
    let text = std::fs::read(&alpha).expect("alpha");
    put(FlightCard::new("Eve\u{1b}[2J", "a.toml", text.clone()).from_source(ALLOWED)).await;
    let (_, after) = refused(
        &advice,
        &status,
        "rocket: flyer must not hold control characters, got \"Eve\\u{1b}[2J\"",
    )
    .await;
    assert_unchanged(&after, &alpha_advice);
    let huge = vec![b'#'; tipoff_msgs::flight_card::MAX_PAYLOAD_BYTES + 1];
    // Blocking, not the default drop: 8 MB goes out in some 130 fragments, and under a loaded
    // machine a full transmit queue dropped the whole message (seen once in CI).
    session
        .put(key(Topic::Rocket), huge)
        .congestion_control(CongestionControl::Block)
        .await
        .expect("put a huge payload");
    let (_, after) = refused(&advice, &status, "larger than the 8454144-byte limit").await;
    assert_unchanged(&after, &alpha_advice);

    wind_task.abort();
    drop((advice, status));
    bounded("close", session.close()).await.expect("close");
    let records = node.records.clone();
    let (exit, stderr) = node.stop();
    assert!(exit.success(), "the node exits cleanly: {stderr}");
    assert!(
        stderr.contains("flight card accepted") && stderr.contains("flyer=\"Grace Hopper\""),
        "accepted cards are logged, names quoted: {stderr}"
    );

    // The record holds every card; a replay agrees with every advice and finds no violation.
    let files: Vec<PathBuf> = std::fs::read_dir(&records)
        .expect("record dir")
        .map(|e| e.expect("entry").path())
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let record = Record::read(&files[0]).expect("the record reads");
    let cards = record.counts.get(&format!("/tipoff/{PAD}/rocket")).copied();
    assert_eq!(cards, Some(5), "{:?}", record.counts);
    let raw = record
        .counts
        .get(&format!("/tipoff/{PAD}/rocket/undecodable"))
        .copied();
    assert_eq!(raw, Some(1), "{:?}", record.counts);
    let out = Command::new(tipoff_bin())
        .arg("replay")
        .arg(&files[0])
        .arg("--json")
        .output()
        .expect("tipoff replay runs");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "replay JSON ({e}): {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    assert_eq!(out.status.code(), Some(0), "{report:#}");
    assert_eq!(report["differences"], serde_json::json!([]), "{report:#}");
    assert_eq!(report["violations"], serde_json::json!([]), "{report:#}");
}

/// Issue 23 item 12: `tipoff motors` lists the delays a card may name (the data's, `P` =
/// plugged), and `tipoff --help` says `pub` sends flight cards too.
#[test]
fn motors_list_their_delays_and_pub_help_names_the_flight_card() {
    let out = crate::common::tipoff_ok(&["motors", "--json"]);
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).expect("motors JSON");
    let delays = |designation: &str| -> Vec<String> {
        list.as_array()
            .expect("array")
            .iter()
            .find(|m| m["designation"] == designation)
            .unwrap_or_else(|| panic!("{designation} in the catalog: {list}"))["delays"]
            .as_array()
            .unwrap_or_else(|| panic!("{designation}: delays is a list"))
            .iter()
            .map(|d| d.as_str().expect("a delay is a string").to_string())
            .collect()
    };
    // As the bundled files' headers list them: Estes C6 `0-3-5-7`, AeroTech H669N `0`,
    // the J350W-L `P`.
    assert_eq!(delays("C6"), ["0", "3", "5", "7"]);
    assert_eq!(delays("H669N"), ["0"]);
    assert_eq!(delays("J350W-L"), ["P"]);
    let table = String::from_utf8(crate::common::tipoff_ok(&["motors"]).stdout).expect("utf-8");
    let header = table.lines().next().expect("a header");
    assert!(header.contains("delays"), "{header}");
    let g80 = table
        .lines()
        .find(|l| l.starts_with("G80-SK "))
        .unwrap_or_else(|| panic!("G80-SK row: {table}"));
    assert!(g80.ends_with(" 14-11-9-7-5"), "{g80}");

    let help = String::from_utf8(crate::common::tipoff_ok(&["--help"]).stdout).expect("utf-8");
    let line = help
        .lines()
        .find(|l| l.trim_start().starts_with("pub "))
        .unwrap_or_else(|| panic!("a pub line: {help}"));
    assert!(line.contains("flight card"), "{line}");
    let help =
        String::from_utf8(crate::common::tipoff_ok(&["pub", "--help"]).stdout).expect("utf-8");
    assert!(
        help.contains("rocket") && help.contains("flight card"),
        "{help}"
    );
}

/// A client of `node` with its advice and status subscribers, and a steady 3 m/s west wind
/// every 0.25 s until the returned task is aborted.
async fn attach(node: &RunningNode) -> (Session, Sub, Sub, tokio::task::JoinHandle<()>) {
    let session = client(&node.endpoint).await;
    let key = |t| keys::key(SITE, PAD, t);
    let advice: Sub = session
        .declare_subscriber(key(Topic::Advice))
        .await
        .expect("advice sub");
    let status: Sub = session
        .declare_subscriber(key(Topic::Status))
        .await
        .expect("status sub");
    let wind = zt::declare_publisher::<WindSample>(&session, key(Topic::Wind), Encoding::Json)
        .await
        .expect("wind pub");
    assert!(
        zt::wait_for_subscriber(&wind, Duration::from_secs(30)).await,
        "the node subscribes to wind"
    );
    let wind_task = tokio::spawn(async move {
        loop {
            let w = WindSample {
                stamp: zt::now(),
                gust_mps: Some(4.0),
                ..WindSample::new(3.0, 270.0)
            };
            let _ = wind.put(Encoding::Json.encode(&w).expect("encodes")).await;
            tokio::time::sleep(Duration::from_millis(250)).await;
        }
    });
    (session, advice, status, wind_task)
}

fn stderr_of(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Issue 23 item 4: the card's fate where people look. `tipoff pub rocket` waits for the node's
/// verdict and exits non-zero with the node's error on a refusal; the status names the card
/// (`card_id`) and keeps the refusal until a card is accepted; a delay past what a motor can
/// have is refused naming the motor, one the data does not list is accepted with a warning
/// naming the listed ones; the advice carries the delay.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn flight_card_verdict_reaches_the_sender_and_stays_on_the_status() {
    let dir = scratch("verdict");
    let alpha = repo().join("config/rockets/estes-alpha-iii.toml");
    let alpha = alpha.to_str().expect("utf-8 path");
    let node = start_node(&dir);
    let (session, advice, status, wind_task) = attach(&node).await;
    next::<LaunchAdvice>(&advice, "the configured rocket's advice", |_| true).await;
    let send = |motor: &str, id: &str| {
        pub_rocket(
            &node.endpoint,
            &[
                alpha,
                "--motor",
                motor,
                "--source",
                ALLOWED,
                "--card-id",
                id,
                "--verdict-timeout-s",
                "10",
            ],
        )
    };

    // Accepted, on a delay the C6's data lists: the advice shows C6 with its delay 5.
    let out = send("C6-5", "card-1");
    assert_ok(&out, "C6-5 accepted");
    assert!(
        stderr_of(&out).contains("card card-1 accepted"),
        "{}",
        stderr_of(&out)
    );
    let a = next::<LaunchAdvice>(&advice, "the Alpha III on a C6-5", |a| {
        a.rocket == "Estes Alpha III"
    })
    .await;
    assert_eq!(
        (a.motor.as_str(), a.motor_delay.as_str()),
        ("C6", "5"),
        "{a:?}"
    );

    // A motor not in the catalog: refused, the node's error printed, non-zero exit.
    let out = send("Z99-5", "card-2");
    assert!(!out.status.success(), "{}", stderr_of(&out));
    let err = stderr_of(&out);
    assert!(
        err.contains(&format!(
            "the node {SITE}/{PAD} refused card card-2: motor: "
        )),
        "{err}"
    );
    // A delay no motor has: refused naming the motor as sent and the delay.
    let out = send("C6-99", "card-3");
    assert!(!out.status.success(), "{}", stderr_of(&out));
    let err = stderr_of(&out);
    assert!(
        err.contains(
            "refused card card-3: motor: motor \"C6-99\": a delay of 99 s is not one a motor has"
        ) && err.contains("C6 lists 0-3-5-7"),
        "{err}"
    );
    // The refusal stays on the status, heartbeat after heartbeat (0.2 s), naming the card.
    let first =
        next::<NodeStatus>(&status, "the refusal of card-3", |s| s.card_id == "card-3").await;
    tokio::time::sleep(Duration::from_millis(1000)).await;
    while status.try_recv().ok().flatten().is_some() {}
    let later = next::<NodeStatus>(&status, "a later status", |s| s.stamp > first.stamp).await;
    assert_eq!(
        (later.card_id.as_str(), later.card_verdict.as_str()),
        ("card-3", "refused"),
        "{later:?}"
    );
    assert!(later.card_error.contains("a delay of 99 s"), "{later:?}");
    assert_eq!(
        later.rocket, "Estes Alpha III",
        "the card in force stays: {later:?}"
    );

    // A delay the data does not list (C6: 0-3-5-7): accepted with a warning naming them.
    let out = send("C6-4", "card-4");
    assert_ok(&out, "C6-4 accepted with a warning");
    let said = stderr_of(&out);
    assert!(
        said.contains(
            "warning: motor C6: a delay of 4 s is not among the delays its data lists (0-3-5-7)"
        ),
        "{said}"
    );
    let s = next::<NodeStatus>(&status, "card-4's verdict", |s| s.card_id == "card-4").await;
    assert_eq!(s.card_verdict, "accepted", "{s:?}");
    assert_eq!(
        s.card_error, "",
        "an accepted card clears the refusal: {s:?}"
    );
    assert!(!s.last_error.starts_with("rocket:"), "{s:?}");
    assert!(s.card_warning.contains("a delay of 4 s"), "{s:?}");
    let a = next::<LaunchAdvice>(&advice, "the C6-4's advice", |a| a.motor_delay == "4").await;
    assert_eq!(a.motor, "C6");
    // Plugged: P, which the C6's data does not list either.
    let out = send("C6-P", "card-5");
    assert_ok(&out, "C6-P accepted with a warning");
    assert!(
        stderr_of(&out).contains("plugged (P) is not among"),
        "{}",
        stderr_of(&out)
    );
    next::<LaunchAdvice>(&advice, "the C6-P's advice", |a| a.motor_delay == "P").await;

    wind_task.abort();
    drop((advice, status));
    bounded("close", session.close()).await.expect("close");
    let (exit, stderr) = node.stop();
    assert!(exit.success(), "the node exits cleanly: {stderr}");
}

/// Issue 23 item 5: the accepted card is kept across a restart (`--state-dir`): a node killed
/// with SIGKILL and started again advises for the card's rocket, not the config's; a kept file
/// that is not a card is named and ignored.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn flight_card_kept_across_a_restart_and_a_bad_state_file_ignored() {
    let dir = scratch("restart");
    let state = dir.join("state");
    let alpha = repo().join("config/rockets/estes-alpha-iii.toml");
    let node = start_node_keeping(&dir, Some(&state));
    let (session, advice, _status, wind_task) = attach(&node).await;
    let first = next::<LaunchAdvice>(&advice, "the configured rocket's advice", |_| true).await;
    assert_eq!(first.rocket, "Report validation rocket (Table 1)");
    let out = pub_rocket(
        &node.endpoint,
        &[
            alpha.to_str().expect("utf-8 path"),
            "--motor",
            "C6-5",
            "--flyer",
            "Grace Hopper",
            "--source",
            ALLOWED,
        ],
    );
    assert_ok(&out, "the card accepted");
    next::<LaunchAdvice>(&advice, "the card's advice", |a| {
        a.rocket == "Estes Alpha III"
    })
    .await;
    wind_task.abort();
    drop(advice);
    bounded("close", session.close()).await.expect("close");
    let stderr = node.kill();
    assert!(
        state.join(format!("card-{PAD}.json")).is_file(),
        "the card is kept: {stderr}"
    );

    // Restarted: the day's card, before any new card.
    let node = start_node_keeping(&dir, Some(&state));
    let (session, advice, status, wind_task) = attach(&node).await;
    let a = next::<LaunchAdvice>(&advice, "the restarted node's advice", |_| true).await;
    assert_eq!(
        (a.rocket.as_str(), a.motor.as_str(), a.motor_delay.as_str()),
        ("Estes Alpha III", "C6", "5"),
        "{a:?}"
    );
    let s = next::<NodeStatus>(&status, "the restarted node's status", |_| true).await;
    assert_eq!(
        (s.rocket.as_str(), s.card_verdict.as_str()),
        ("Estes Alpha III", "accepted")
    );
    wind_task.abort();
    drop((advice, status));
    bounded("close", session.close()).await.expect("close");
    let stderr = node.kill();
    assert!(stderr.contains("kept flight card restored"), "{stderr}");

    // A kept file that is not a card: named in a warning, ignored; the config's rocket flies.
    let kept = state.join(format!("card-{PAD}.json"));
    std::fs::write(&kept, b"{\"flyer\": \"Eve\", \"rocket\": \"not bytes\"}").expect("spoil it");
    let node = start_node_keeping(&dir, Some(&state));
    let (session, advice, _status, wind_task) = attach(&node).await;
    let a = next::<LaunchAdvice>(&advice, "the advice after a bad state file", |_| true).await;
    assert_eq!(a.rocket, "Report validation rocket (Table 1)", "{a:?}");
    wind_task.abort();
    drop(advice);
    bounded("close", session.close()).await.expect("close");
    let (exit, stderr) = node.stop();
    assert!(exit.success(), "{stderr}");
    assert!(
        stderr.contains("the kept flight card is ignored")
            && stderr.contains(&kept.display().to_string()),
        "the bad file is named: {stderr}"
    );
}

/// Issue 23 item 4: a card's motor must fit the rocket's motor mount (`[motor_mount]` in our
/// TOML, the mount tube of an .ork): a D12 (24 mm) in the 18 mm Alpha III, an M1670 (75 mm) in
/// the 18 mm mount of the sport .ork and in a 54 mm airframe, an H669N (152 mm long) in a
/// 70 mm tube are refused naming the motor, its size and the mount's; a narrower motor is
/// accepted with the adapter it needs as a warning.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn flight_card_motor_must_fit_the_mount() {
    let dir = scratch("mount");
    let ork = zipped_ork(&dir);
    let alpha_text =
        std::fs::read_to_string(repo().join("config/rockets/estes-alpha-iii.toml")).expect("alpha");
    assert!(
        alpha_text.contains("[motor_mount]\ndiameter_m = 0.018\n"),
        "the kit's mount"
    );
    let write = |name: &str, diameter: &str| {
        let p = dir.join(name);
        let text = alpha_text.replace(
            "[motor_mount]\ndiameter_m = 0.018\n",
            &format!("[motor_mount]\ndiameter_m = {diameter}\n"),
        );
        std::fs::write(&p, text).expect("write the rocket");
        p.to_str().expect("utf-8").to_string()
    };
    let alpha = write("alpha.toml", "0.018");
    let alpha54 = write("alpha54.toml", "0.054");
    let alpha38 = write("alpha38.toml", "0.038");
    let node = start_node(&dir);
    let (session, advice, _status, wind_task) = attach(&node).await;
    next::<LaunchAdvice>(&advice, "the configured rocket's advice", |_| true).await;
    let send = |file: &str, motor: &str| {
        pub_rocket(
            &node.endpoint,
            &[
                file,
                "--motor",
                motor,
                "--source",
                ALLOWED,
                "--verdict-timeout-s",
                "10",
            ],
        )
    };
    for (file, motor, part) in [
        (
            alpha.as_str(),
            "D12-5",
            "motor: D12 is 24 mm across and does not fit the 18 mm motor mount of rocket \"Estes Alpha III\"",
        ),
        (
            ork.to_str().expect("utf-8"),
            "M1670",
            "is 75 mm across and does not fit the 18 mm motor mount of rocket \"Tipoff Sport\"",
        ),
        (
            alpha54.as_str(),
            "M1670",
            "is 75 mm across and does not fit the 54 mm motor mount",
        ),
        (
            alpha38.as_str(),
            "H669N-P",
            "motor: H669N is 152 mm long and does not fit the motor mount, which takes 70 mm",
        ),
    ] {
        let out = send(file, motor);
        let err = stderr_of(&out);
        assert!(
            !out.status.success(),
            "{motor} in {file} must be refused: {err}"
        );
        assert!(
            err.contains(part),
            "{motor} in {file}: {part:?} missing in {err}"
        );
    }
    while advice.try_recv().ok().flatten().is_some() {}
    let a = next::<LaunchAdvice>(&advice, "the advice after the refusals", |_| true).await;
    assert_eq!(
        a.rocket, "Report validation rocket (Table 1)",
        "nothing changed: {a:?}"
    );
    // 13 mm in the 18 mm mount: it flies, in an adapter.
    let out = send(&alpha, "1/2A3T");
    assert_ok(&out, "a 1/2A3 in the Alpha III");
    assert!(
        stderr_of(&out)
            .contains("is 13 mm across in a 18 mm motor mount: it flies only in an adapter"),
        "{}",
        stderr_of(&out)
    );
    wind_task.abort();
    drop(advice);
    bounded("close", session.close()).await.expect("close");
    let (exit, stderr) = node.stop();
    assert!(exit.success(), "{stderr}");
}
