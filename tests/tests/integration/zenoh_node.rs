//! The node over real Zenoh, in-process peers on loopback (multicast scouting off, ports picked
//! from the OS): wind → advice, motor change, bad inputs, staleness, late joiners, previews, CDR,
//! and three pads behind one router. Every wait is bounded.

use std::sync::Arc;
use std::time::Duration;

use tipoff_estimator::advice::estimate;
use tipoff_estimator::conditions::Conditions;
use tipoff_estimator::motor::Catalog;
use tipoff_estimator::rocket::Rocket;
use tipoff_msgs::{
    Encoding, LaunchAdvice, Message, MotorSelection, NodeState, NodeStatus, Topic,
    TrajectoryPreview, TrajectorySample, TrajectorySummary, WindSample, keys,
};
use tipoff_node::config::{NodeConfig, ZenohMode, ZenohSettings};
use tipoff_node::daemon;
use tipoff_node::preview::{FnPreviewer, PreviewRequest};
use tipoff_node::record::{Entry, Record, replay};
use tipoff_node::transport::zenoh::{self as zt, NodeHandle, NodeOptions, Role};
use zenoh::Session;
use zenoh::bytes::Encoding as ZEncoding;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::sample::Sample;

use crate::common::{bounded, repo};

/// Longest any single wait may take.
const WAIT: Duration = Duration::from_secs(10);
const SITE: &str = "field";

/// config/node.toml for `pad`, on a loopback port of its own, with a fast heartbeat.
fn config(pad: &str) -> NodeConfig {
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = pad.into();
    c.zenoh = zt::loopback_peer(&[]);
    c.publish.heartbeat_s = 0.2;
    c.wind.staleness_s = 30.0;
    c
}

async fn start(c: &NodeConfig, options: NodeOptions) -> NodeHandle {
    bounded("the node to start", daemon::start(c, options))
        .await
        .expect("node starts")
}

async fn stop(node: NodeHandle) {
    bounded("the node to stop", node.stop())
        .await
        .expect("clean shutdown");
}

fn client_settings(mode: ZenohMode, connect: &[String]) -> ZenohSettings {
    ZenohSettings {
        mode: Some(mode),
        listen: vec![],
        connect: connect.to_vec(),
        ..ZenohSettings::default()
    }
}

async fn session(mode: ZenohMode, connect: &[String]) -> Session {
    bounded(
        "a session",
        zt::open(&client_settings(mode, connect), Role::Client),
    )
    .await
    .expect("session opens")
}

type Sub = Subscriber<FifoChannelHandler<Sample>>;

/// What an anemometer and a dashboard of one pad do.
struct PadClient {
    session: Session,
    site: String,
    pad: String,
    wind: Publisher<'static>,
    motor: Publisher<'static>,
    advice: Sub,
    status: Sub,
    encoding: Encoding,
}

impl PadClient {
    async fn new(mode: ZenohMode, connect: &[String], pad: &str, encoding: Encoding) -> Self {
        let session = session(mode, connect).await;
        let key = |t| keys::key(SITE, pad, t);
        let wind = zt::declare_publisher::<WindSample>(&session, key(Topic::Wind), encoding)
            .await
            .expect("wind pub");
        let motor = zt::declare_publisher::<MotorSelection>(&session, key(Topic::Motor), encoding)
            .await
            .expect("motor pub");
        let advice = session
            .declare_subscriber(key(Topic::Advice))
            .await
            .expect("advice sub");
        let status = session
            .declare_subscriber(key(Topic::Status))
            .await
            .expect("status sub");
        assert!(
            zt::wait_for_subscriber(&wind, WAIT).await,
            "the node subscribes to wind"
        );
        assert!(
            zt::wait_for_subscriber(&motor, WAIT).await,
            "the node subscribes to motor"
        );
        let c = PadClient {
            session,
            site: SITE.into(),
            pad: pad.into(),
            wind,
            motor,
            advice,
            status,
            encoding,
        };
        // A heartbeat status proves the node's publishers see our subscribers.
        c.next_status(|_| true).await;
        c
    }

    async fn send_wind(&self, w: &WindSample) {
        self.wind
            .put(self.encoding.encode(w).expect("encodes"))
            .await
            .expect("put wind");
    }

    async fn send_raw(&self, topic: Topic, bytes: Vec<u8>, encoding: ZEncoding) {
        let key = keys::key(&self.site, &self.pad, topic);
        self.session
            .put(key, bytes)
            .encoding(encoding)
            .congestion_control(zenoh::qos::CongestionControl::Block)
            .await
            .expect("put raw");
    }

    async fn send_motor(&self, m: &MotorSelection) {
        self.motor
            .put(self.encoding.encode(m).expect("encodes"))
            .await
            .expect("put motor");
    }

    async fn next<T: Message>(
        sub: &Sub,
        what: &str,
        fallback: Encoding,
        pred: impl Fn(&T) -> bool,
    ) -> T {
        bounded(what, async {
            loop {
                let s = sub.recv_async().await.expect("subscriber open");
                let msg: T = zt::decode_valid_sample(&s, fallback).expect("a valid message");
                if pred(&msg) {
                    return msg;
                }
            }
        })
        .await
    }

    async fn next_advice(&self, pred: impl Fn(&LaunchAdvice) -> bool) -> LaunchAdvice {
        Self::next(&self.advice, "advice", self.encoding, pred).await
    }

    async fn next_status(&self, pred: impl Fn(&NodeStatus) -> bool) -> NodeStatus {
        Self::next(&self.status, "status", self.encoding, pred).await
    }

    async fn close(self) {
        drop((self.wind, self.motor, self.advice, self.status));
        bounded("close", self.session.close()).await.expect("close");
    }
}

/// `get` on `key` until some reply arrives (a new session needs a moment for routes); returns
/// the replies, `Ok` payloads decoded and error payloads as text.
async fn get_all<T: Message>(session: &Session, key: &str, want: usize) -> Vec<Result<T, String>> {
    bounded("get replies", async {
        loop {
            let replies = session
                .get(key)
                .timeout(Duration::from_secs(2))
                .await
                .expect("get");
            let mut out = Vec::new();
            while let Ok(reply) = replies.recv_async().await {
                out.push(match reply.result() {
                    Ok(s) => {
                        Ok(zt::decode_valid_sample::<T>(s, Encoding::Json).expect("valid reply"))
                    }
                    Err(e) => Err(String::from_utf8_lossy(&e.payload().to_bytes()).into_owned()),
                });
            }
            if out.len() >= want {
                return out;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    })
    .await
}

/// The advice the estimator gives for one wind sample with config/node.toml's rocket and motor.
fn expected(
    c: &NodeConfig,
    speed: f64,
    from: f64,
    gust: f64,
) -> tipoff_estimator::advice::Estimate {
    let text = std::fs::read_to_string(&c.rocket).expect("rocket file");
    let rocket = Rocket::from_toml_str(&text, "rocket").expect("rocket");
    let motor = rocket
        .reference_motor(&Catalog::bundled())
        .expect("motor")
        .expect("pinned motor");
    let cond = Conditions {
        launcher_m: c.launch.launcher_m,
        wind_speed_mps: speed,
        wind_from_deg: from,
        gust_mps: gust,
        site: c.atmosphere,
        ..Conditions::default()
    };
    estimate(&rocket, &motor, &cond, &c.limits).expect("estimate")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn wind_sample_advice_tilted_toward_wind_heading() {
    let mut c = config("pad1");
    c.wind.span_s = 0.05; // each sample alone in the window
    let node = start(&c, NodeOptions::default()).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    for (speed, from) in [(3.0, 300.0), (5.0, 45.0), (1.5, 180.0)] {
        tokio::time::sleep(Duration::from_millis(100)).await;
        pad.send_wind(&WindSample {
            gust_mps: Some(speed + 1.0),
            ..WindSample::new(speed, from)
        })
        .await;
        let a = pad.next_advice(|a| a.wind_speed_mps == speed).await;
        assert_eq!(a.wind_samples, 1);
        let e = expected(&c, a.wind_speed_mps, a.wind_from_deg, a.gust_mps);
        assert!(
            (a.tilt_deg - e.tilt_deg).abs() < 1e-9,
            "tilt {} vs {}",
            a.tilt_deg,
            e.tilt_deg
        );
        assert!(a.tilt_deg > 0.0);
        assert!((a.gamma_wind_rad - e.gamma_wind_rad).abs() < 1e-12);
        assert!((a.critical_wind_mps - e.critical_wind_mps).abs() < 1e-9);
        assert_eq!((a.site.as_str(), a.pad.as_str()), (SITE, "pad1"));
        assert!((a.wind_from_deg - from).abs() < 1e-9, "{}", a.wind_from_deg);
        assert!(
            (a.tilt_azimuth_deg - (from + 180.0) % 360.0).abs() < 1e-9,
            "{}",
            a.tilt_azimuth_deg
        );
    }
    pad.close().await;
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn motor_change_recomputes_advice() {
    let c = config("pad1");
    let node = start(&c, NodeOptions::default()).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    pad.send_wind(&WindSample::new(2.0, 90.0)).await;
    let first = pad.next_advice(|_| true).await;
    pad.send_motor(&MotorSelection::new("A8")).await;
    let second = pad.next_advice(|a| a.seq > first.seq).await;
    assert!(second.motor.starts_with("A8"), "{}", second.motor);
    assert_ne!(second.motor, first.motor);
    assert_ne!(second.v_tip_mps, first.v_tip_mps);
    assert!(second.motor_age_s >= 0.0 && first.motor_age_s == -1.0);
    let s = pad.next_status(|s| s.motor_received == 1).await;
    assert!(s.motor.starts_with("A8"));
    pad.close().await;
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_inputs_status_error_advice_unchanged() {
    let c = config("pad1");
    let node = start(&c, NodeOptions::default()).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    pad.send_wind(&WindSample::new(2.0, 90.0)).await;
    let good = pad.next_advice(|_| true).await;
    let nan_cdr = Encoding::Cdr
        .encode(&WindSample::new(f64::NAN, 90.0))
        .expect("cdr");
    let json = ZEncoding::APPLICATION_JSON;
    let cases: Vec<(Topic, Vec<u8>, ZEncoding, &str)> = vec![
        (
            Topic::Wind,
            br#"{"speed_mps": NaN, "direction_from_deg": 0}"#.to_vec(),
            json.clone(),
            "wind: cannot decode tipoff_msgs/msg/WindSample from application/json",
        ),
        (
            Topic::Wind,
            nan_cdr,
            ZEncoding::APPLICATION_CDR,
            "wind: speed_mps must be finite and >= 0, got NaN",
        ),
        (
            Topic::Wind,
            br#"{"speed_mps": 3, "direction_from_deg": 400}"#.to_vec(),
            json.clone(),
            "wind: direction_from_deg must be <= 360 deg, got 400",
        ),
        (
            Topic::Wind,
            br#"{"speed_mps": 99, "direction_from_deg": 40}"#.to_vec(),
            json.clone(),
            "wind: speed_mps must be <= 75 m/s, got 99",
        ),
        (
            Topic::Wind,
            vec![0xde, 0xad],
            ZEncoding::APPLICATION_CDR,
            "wind: cannot decode tipoff_msgs/msg/WindSample from application/cdr",
        ),
        (
            Topic::Wind,
            b"3,90".to_vec(),
            ZEncoding::TEXT_CSV,
            "wind: encoding \"text/csv\" is not supported",
        ),
        (
            Topic::Motor,
            br#"{"motor": "Z999"}"#.to_vec(),
            json.clone(),
            "motor: ",
        ),
        (
            Topic::Motor,
            br#"{"motr": "C6"}"#.to_vec(),
            json.clone(),
            "motor: cannot decode tipoff_msgs/msg/MotorSelection",
        ),
        (
            Topic::Motor,
            br#"{"motor": "A8", "count": 2}"#.to_vec(),
            json,
            "motor: count must be 1",
        ),
    ];
    for (i, (topic, bytes, enc, expect)) in cases.into_iter().enumerate() {
        pad.send_raw(topic, bytes, enc).await;
        let s = pad.next_status(|s| s.bad_inputs == i as u64 + 1).await;
        assert_eq!(s.state, NodeState::Error, "case {i}");
        assert!(
            s.last_error.starts_with(expect),
            "case {i}: {:?} does not start with {expect:?}",
            s.last_error
        );
        let kept =
            get_all::<LaunchAdvice>(&pad.session, &keys::key(SITE, "pad1", Topic::Advice), 1).await;
        let kept = kept[0].clone().expect("advice kept");
        assert_eq!(kept.seq, good.seq, "case {i}: advice unchanged");
        assert_eq!(
            (kept.wind_speed_mps, kept.tilt_deg, &kept.motor),
            (good.wind_speed_mps, good.tilt_deg, &good.motor)
        );
    }
    // the unknown motor names itself
    pad.send_motor(&MotorSelection::new("Z999")).await;
    let s = pad.next_status(|s| s.bad_inputs == 10).await;
    assert!(s.last_error.contains("Z999"), "{}", s.last_error);
    // a good sample clears the error state
    pad.send_wind(&WindSample::new(2.5, 90.0)).await;
    pad.next_advice(|a| a.seq > good.seq).await;
    let s = pad.next_status(|s| s.state == NodeState::Ok).await;
    assert_eq!(s.bad_inputs, 10);
    pad.close().await;
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn stale_wind_turns_advice_no_go() {
    let mut c = config("pad1");
    c.wind.staleness_s = 0.6;
    let node = start(&c, NodeOptions::default()).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    pad.send_wind(&WindSample::new(2.0, 90.0)).await;
    let fresh = pad.next_advice(|_| true).await;
    assert!(!fresh.reasons.iter().any(|r| r == "wind data stale"));
    let stale = pad.next_advice(|a| a.seq > fresh.seq).await;
    assert!(!stale.go);
    assert!(
        stale.reasons.iter().any(|r| r == "wind data stale"),
        "{:?}",
        stale.reasons
    );
    assert!(stale.wind_age_s > 0.6, "{}", stale.wind_age_s);
    let s = pad.next_status(|s| s.state == NodeState::Stale).await;
    assert!(s.wind_age_s > 0.6);
    pad.close().await;
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn late_joiner_gets_last_advice_by_get_and_within_a_heartbeat() {
    let c = config("pad1");
    let node = start(&c, NodeOptions::default()).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    pad.send_wind(&WindSample::new(3.0, 200.0)).await;
    let last = pad.next_advice(|_| true).await;
    pad.close().await;

    let late = session(ZenohMode::Peer, node.locators()).await;
    let key = keys::key(SITE, "pad1", Topic::Advice);
    let got = get_all::<LaunchAdvice>(&late, &key, 1).await;
    let got = got[0].clone().expect("advice");
    assert_eq!((got.seq, got.tilt_deg), (last.seq, last.tilt_deg));
    assert!(got.age_s >= 0.0);
    let sub = late.declare_subscriber(key).await.expect("sub");
    let t0 = tokio::time::Instant::now();
    let s = bounded("a heartbeat", sub.recv_async())
        .await
        .expect("sample");
    let a: LaunchAdvice = zt::decode_valid_sample(&s, Encoding::Json).expect("advice");
    assert_eq!(a.seq, last.seq);
    assert!(
        t0.elapsed() < Duration::from_secs_f64(c.publish.heartbeat_s + 0.5),
        "{:?}",
        t0.elapsed()
    );
    drop(sub);
    late.close().await.expect("close");
    stop(node).await;
}

fn fake_3dof(req: &PreviewRequest) -> Result<(TrajectorySummary, Vec<TrajectorySample>), String> {
    let e = &req.estimate;
    let summary = TrajectorySummary {
        apogee_m: e.ymax_tilted_m,
        time_to_apogee_s: e.time_to_apogee_s,
        v_tip_mps: e.v_tip_mps,
        alpha_peak_rad: e.alpha_peak_rad,
        outcome: "apogee".into(),
        ..TrajectorySummary::default()
    };
    let samples = (0..5)
        .map(|i| TrajectorySample {
            t_s: f64::from(i) * 0.1,
            y_m: f64::from(i),
            ..TrajectorySample::default()
        })
        .collect();
    Ok((summary, samples))
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn preview_published_and_query_answered() {
    let mut c = config("pad1");
    c.preview.max_rate_hz = 20.0;
    let options = NodeOptions {
        previewer: Some(Arc::new(FnPreviewer(fake_3dof))),
    };
    let node = start(&c, options).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    let key = keys::key(SITE, "pad1", Topic::Preview);
    let previews = pad
        .session
        .declare_subscriber(key.clone())
        .await
        .expect("preview sub");
    pad.send_wind(&WindSample::new(3.0, 0.0)).await;
    let a = pad.next_advice(|_| true).await;
    let p: TrajectoryPreview = PadClient::next(
        &previews,
        "preview",
        Encoding::Json,
        |p: &TrajectoryPreview| p.advice_seq == a.seq,
    )
    .await;
    assert_eq!(
        (p.tilt_deg, p.tilt_azimuth_deg),
        (a.tilt_deg, a.tilt_azimuth_deg)
    );
    assert_eq!(p.summary.apogee_m, a.ymax_tilted_m);
    assert_eq!(p.samples.len(), 5);
    let got = get_all::<TrajectoryPreview>(&pad.session, &key, 1).await;
    assert_eq!(got[0].clone().expect("preview").advice_seq, a.seq);
    let s = pad.next_status(|s| s.preview_published >= 1).await;
    assert!(s.preview_published >= 1);
    drop(previews);
    pad.close().await;
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn preview_query_without_3dof_answered_with_error() {
    let c = config("pad1");
    let node = start(&c, NodeOptions::default()).await;
    let s = session(ZenohMode::Peer, node.locators()).await;
    let got = get_all::<TrajectoryPreview>(&s, &keys::key(SITE, "pad1", Topic::Preview), 1).await;
    let err = got[0].clone().expect_err("no 3DOF");
    assert!(err.contains("preview not available"), "{err}");
    let got = get_all::<LaunchAdvice>(&s, &keys::key(SITE, "pad1", Topic::Advice), 1).await;
    assert!(
        got[0]
            .clone()
            .expect_err("no wind yet")
            .contains("no advice yet")
    );
    s.close().await.expect("close");
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cdr_topics_end_to_end() {
    let mut c = config("pad1");
    c.encoding.wind = Encoding::Cdr;
    c.encoding.motor = Encoding::Cdr;
    c.encoding.advice = Encoding::Cdr;
    c.encoding.status = Encoding::Cdr;
    let node = start(&c, NodeOptions::default()).await;
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Cdr).await;
    pad.send_wind(&WindSample {
        gust_mps: Some(4.0),
        ..WindSample::new(3.0, 120.0)
    })
    .await;
    let s = bounded("cdr advice", pad.advice.recv_async())
        .await
        .expect("sample");
    let enc = s.encoding().to_string();
    assert_eq!(enc, "application/cdr;tipoff_msgs/msg/LaunchAdvice");
    let bytes = s.payload().to_bytes();
    assert_eq!(bytes[..4], [0x00, 0x01, 0x00, 0x00], "CDR_LE encapsulation");
    let a: LaunchAdvice = Encoding::Cdr.decode_valid(&bytes).expect("decodes");
    assert!((a.tilt_azimuth_deg - 300.0).abs() < 1e-9);
    // a JSON sample is still understood: its encoding field says so
    pad.send_raw(
        Topic::Wind,
        br#"{"speed_mps": 1, "direction_from_deg": 120}"#.to_vec(),
        ZEncoding::APPLICATION_JSON,
    )
    .await;
    let b = pad.next_advice(|b| b.seq > a.seq).await;
    assert_eq!(b.wind_samples, 2);
    pad.close().await;
    stop(node).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn three_pads_behind_one_router_dashboard_sees_all() {
    let router_listen = zt::resolve_ephemeral_ports(&["tcp/127.0.0.1:0".into()]).expect("port");
    let router = bounded(
        "router",
        zt::open(
            &ZenohSettings {
                mode: Some(ZenohMode::Router),
                listen: router_listen.clone(),
                connect: vec![],
                ..ZenohSettings::default()
            },
            Role::Node,
        ),
    )
    .await
    .expect("router opens");
    let pads = [("pad1", 0.0), ("pad2", 90.0), ("pad3", 225.0)];
    let mut nodes = Vec::new();
    for (pad, _) in pads {
        let mut c = config(pad);
        c.zenoh = client_settings(ZenohMode::Client, &router_listen);
        nodes.push(start(&c, NodeOptions::default()).await);
    }
    let dashboard = session(ZenohMode::Client, &router_listen).await;
    let all = dashboard
        .declare_subscriber(keys::all_pads(SITE, Topic::Advice))
        .await
        .expect("dashboard sub");
    let mut clients = Vec::new();
    for (pad, from) in pads {
        let p = PadClient::new(ZenohMode::Client, &router_listen, pad, Encoding::Json).await;
        p.send_wind(&WindSample::new(3.0, from)).await;
        clients.push(p);
    }
    let mut seen = std::collections::BTreeMap::new();
    bounded("advice of all three pads", async {
        while seen.len() < 3 {
            let s = all.recv_async().await.expect("sample");
            let a: LaunchAdvice = zt::decode_valid_sample(&s, Encoding::Json).expect("advice");
            let (site, pad, topic) = keys::parse_key(s.key_expr().as_str()).expect("a tipoff key");
            assert_eq!(
                (site, pad, topic),
                (SITE, a.pad.as_str(), Topic::Advice),
                "each node keeps to its keys"
            );
            seen.insert(a.pad.clone(), a);
        }
    })
    .await;
    for (pad, from) in pads {
        let a = &seen[pad];
        assert!(
            (a.wind_from_deg - from).abs() < 1e-9,
            "{pad} sees its own wind only: {}",
            a.wind_from_deg
        );
        assert!(
            (a.tilt_azimuth_deg - (from + 180.0) % 360.0).abs() < 1e-9,
            "{pad}: {}",
            a.tilt_azimuth_deg
        );
    }
    let got = get_all::<LaunchAdvice>(&dashboard, &keys::all_pads(SITE, Topic::Advice), 3).await;
    let mut got_pads: Vec<String> = got.into_iter().map(|r| r.expect("advice").pad).collect();
    got_pads.sort();
    assert_eq!(got_pads, ["pad1", "pad2", "pad3"]);
    for c in clients {
        c.close().await;
    }
    drop(all);
    dashboard.close().await.expect("close");
    for n in nodes {
        stop(n).await;
    }
    router.close().await.expect("router close");
}

/// One node serving three pads (`pads`, issue 13's range on one machine): a site wind sample
/// reaches every pad; a pad's own wind wins for that pad alone; a motor selection on one pad
/// changes that pad's advice only; each pad publishes on its own keys.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn one_node_serves_three_pads_each_on_its_own_keys() {
    let pads = ["pad1", "pad2", "pad3"];
    let mut c = config("pad1");
    c.pads = pads.iter().map(|p| p.to_string()).collect();
    c.wind.span_s = 0.05; // each sample alone in the window
    let records = crate::common::scratch("zenoh", "pads").join("records");
    c.record.dir = Some(records.clone());
    let node = start(&c, NodeOptions::default()).await;
    assert_eq!(node.pads(), pads);
    assert_eq!(node.record_paths().len(), 3, "one record per pad");
    for p in pads {
        let a = node.advisor_of(p).expect("an advisor per pad");
        assert_eq!(a.lock().expect("advisor").settings().pad, p);
    }
    assert!(node.advisor_of("pad4").is_none());
    let mut clients = Vec::new();
    for p in pads {
        clients.push(PadClient::new(ZenohMode::Peer, node.locators(), p, Encoding::Json).await);
    }
    let site = session(ZenohMode::Peer, node.locators()).await;
    let site_wind =
        zt::declare_publisher::<WindSample>(&site, keys::site_wind(SITE), Encoding::Json)
            .await
            .expect("site wind pub");
    assert!(zt::wait_for_subscriber(&site_wind, WAIT).await);
    let put_site = |from: f64| {
        let w = WindSample::new(3.0, from);
        let bytes = Encoding::Json.encode(&w).expect("encodes");
        let p = &site_wind;
        async move { p.put(bytes).await.expect("put site wind") }
    };

    // Site wind: every pad advises on it.
    put_site(200.0).await;
    for (p, client) in pads.iter().zip(&clients) {
        let a = client
            .next_advice(|a| (a.wind_from_deg - 200.0).abs() < 1e-9)
            .await;
        assert_eq!(a.pad, *p);
        assert_eq!(a.wind_origin, "site", "{p}");
        let s = client.next_status(|_| true).await;
        assert_eq!(s.pad, *p, "each pad's status on its own key");
    }

    // pad2's own wind wins for pad2; pad1 and pad3 keep taking the site's (each sample alone
    // in the window: 100 ms apart).
    tokio::time::sleep(Duration::from_millis(100)).await;
    clients[1].send_wind(&WindSample::new(4.0, 90.0)).await;
    let a2 = clients[1]
        .next_advice(|a| (a.wind_from_deg - 90.0).abs() < 1e-9)
        .await;
    assert_eq!(a2.wind_origin, "pad");
    tokio::time::sleep(Duration::from_millis(100)).await;
    put_site(210.0).await;
    for i in [0, 2] {
        let a = clients[i]
            .next_advice(|a| (a.wind_from_deg - 210.0).abs() < 1e-9)
            .await;
        assert_eq!(a.wind_origin, "site", "{}", pads[i]);
    }
    // The same site sample reached pad2 and was set aside: no recompute, its advice unchanged.
    tokio::time::sleep(Duration::from_millis(200)).await;
    let a2_now = node
        .advisor_of("pad2")
        .expect("pad2")
        .lock()
        .expect("advisor")
        .advice(zt::now())
        .expect("pad2 has advice");
    assert!(
        a2_now.seq == a2.seq && (a2_now.wind_from_deg - 90.0).abs() < 1e-9,
        "pad2's own fresh wind still wins: {a2_now:?}"
    );

    // A motor selection on pad3 changes pad3's advice only.
    let before = clients[0].next_advice(|_| true).await;
    clients[2].send_motor(&MotorSelection::new("A8")).await;
    let a3 = clients[2].next_advice(|a| a.motor.starts_with("A8")).await;
    assert_eq!(a3.pad, "pad3");
    assert_ne!(a3.motor, before.motor);
    for p in ["pad1", "pad2"] {
        let a = node
            .advisor_of(p)
            .expect("served")
            .lock()
            .expect("advisor")
            .advice(zt::now())
            .expect("advice");
        assert_eq!(a.motor, before.motor, "{p}'s motor is its own");
    }

    drop(site_wind);
    site.close().await.expect("close");
    for client in clients {
        client.close().await;
    }
    stop(node).await;

    // Each pad's record holds its own inputs, the site's wind on the site's channel, and
    // replays without a difference or a violation.
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(&records)
        .expect("record dir")
        .map(|e| e.expect("entry").path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 3, "{files:?}");
    for (p, file) in pads.iter().zip(&files) {
        let name = file.file_name().and_then(|n| n.to_str()).expect("a name");
        assert!(name.contains(&format!("-{p}-")), "{name} is {p}'s record");
        let record = Record::read(file).expect("the record reads");
        let site_n = record.counts.get("/tipoff/wind").copied().unwrap_or(0);
        let own_n = record
            .counts
            .get(&format!("/tipoff/{p}/wind"))
            .copied()
            .unwrap_or(0);
        let motor_n = record
            .counts
            .get(&format!("/tipoff/{p}/motor"))
            .copied()
            .unwrap_or(0);
        let (want_site, want_own, want_motor) = match *p {
            "pad2" => (1, 1, 0), // the site's 200 deg, then its own wind wins
            "pad3" => (2, 0, 1),
            _ => (2, 0, 0),
        };
        assert_eq!(
            (site_n, own_n, motor_n),
            (want_site, want_own, want_motor),
            "{p}: {:?}",
            record.counts
        );
        assert_eq!(
            record
                .events
                .iter()
                .filter(|e| matches!(e.entry, Entry::SiteWind(_)))
                .count() as u64,
            site_n
        );
        let advisor = record.advisor().expect("an advisor from the record");
        let report = replay(&record, advisor);
        assert!(report.advice_compared > 0, "{p}");
        assert!(report.violations.is_empty(), "{p}: {:?}", report.violations);
        assert!(
            report.differences.is_empty(),
            "{p}: {:?}",
            report.differences
        );
    }
}

/// A node given the whole thrustcurve.org folder (issue 24), read once at start: a selection of
/// a motor only the folder has, by the name a flyer uses, is advised; a flight card naming a
/// motor the folder does not have either is a status error naming the motor and the closest
/// names, and the advice is unchanged.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_card_naming_a_motor_not_in_the_folder_names_the_closest() {
    let mut c = config("pad1");
    c.motor_dirs = vec![repo().join("../shared/motors/thrustcurve.org")];
    // The debug build reads the 2 981 files in some 6 s on a busy machine.
    let node = crate::common::bounded_by(
        Duration::from_secs(120),
        "the node to read the folder and start",
        daemon::start(&c, NodeOptions::default()),
    )
    .await
    .expect("node starts");
    let pad = PadClient::new(ZenohMode::Peer, node.locators(), "pad1", Encoding::Json).await;
    pad.send_wind(&WindSample::new(2.0, 90.0)).await;
    // The Estes 1/4A3T is in the folder only (the bundled 13 mm motor is the 1/2A3T).
    pad.send_motor(&MotorSelection::new("Estes 1/4A3-3T")).await;
    let good = pad.next_advice(|a| a.motor.contains("1/4A3")).await;
    let rocket =
        std::fs::read(repo().join("config/rockets/report-validation.toml")).expect("rocket");
    let card = tipoff_msgs::FlightCard::new("Ada", "report-validation.toml", rocket)
        .with_motor("K829FJ-6");
    pad.send_raw(
        Topic::Rocket,
        Encoding::Json.encode(&card).expect("encodes"),
        ZEncoding::APPLICATION_JSON,
    )
    .await;
    let s = pad.next_status(|s| s.last_error.contains("K829FJ")).await;
    assert_eq!(s.state, NodeState::Error, "{s:?}");
    assert!(
        s.last_error.contains("closest: K828FJ (AeroTech"),
        "{}",
        s.last_error
    );
    let kept =
        get_all::<LaunchAdvice>(&pad.session, &keys::key(SITE, "pad1", Topic::Advice), 1).await;
    let kept = kept[0].clone().expect("advice kept");
    assert_eq!(
        (kept.motor.as_str(), kept.rocket.as_str(), kept.apogee_m),
        (good.motor.as_str(), good.rocket.as_str(), good.apogee_m),
        "advice unchanged"
    );
    pad.close().await;
    stop(node).await;
}
