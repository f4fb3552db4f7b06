//! The dashboard against a real node, in-process peers on loopback (multicast scouting off,
//! ports from the OS): `/api/pads` follows the node's GO → NO-GO, shows the node's tilt and
//! azimuth, goes NO DATA within 2 s of the node stopping; the WebSocket push carries a rocket
//! name that looks like markup as a plain JSON string; the pages carry no data. Every wait is
//! bounded.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use futures_util::StreamExt;
use serde_json::Value;
use tipoff_dashboard::{DashboardHandle, Limits, Settings};
use tipoff_msgs::{Encoding, LaunchAdvice, Topic, WindSample, keys};
use tipoff_node::config::NodeConfig;
use tipoff_node::daemon;
use tipoff_node::transport::zenoh::{self as zt, NodeHandle, Role};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use zenoh::Session;
use zenoh::pubsub::Publisher;

use crate::common::{bounded, repo};

const SITE: &str = "field";
const XSS: &str = "<img src=x onerror=alert(1)>";

/// config/node.toml for `pad` on a loopback port of its own, heartbeat 0.2 s.
fn config(pad: &str) -> NodeConfig {
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = pad.into();
    c.zenoh = zt::loopback_peer(&[]);
    c.publish.heartbeat_s = 0.2;
    c.wind.staleness_s = 30.0;
    c
}

fn limits() -> Limits {
    Limits {
        staleness_s: 30.0,
        lost_after_s: 1.0,
        site_limit_mps: Some(8.94),
    }
}

async fn client(connect: &[String]) -> Session {
    let settings = tipoff_node::config::ZenohSettings {
        mode: Some(tipoff_node::config::ZenohMode::Peer),
        listen: vec![],
        connect: connect.to_vec(),
        ..Default::default()
    };
    bounded("a session", zt::open(&settings, Role::Client))
        .await
        .expect("session opens")
}

struct Rig {
    node: NodeHandle,
    anemometer: Session,
    wind: Publisher<'static>,
    dash_session: Session,
    dash: DashboardHandle,
}

async fn rig(c: &NodeConfig) -> Rig {
    let node = bounded(
        "the node to start",
        daemon::start(c, daemon::default_options(c)),
    )
    .await
    .expect("node starts");
    let anemometer = client(node.locators()).await;
    let wind = zt::declare_publisher::<WindSample>(
        &anemometer,
        keys::key(SITE, &c.pad, Topic::Wind),
        Encoding::Json,
    )
    .await
    .expect("wind publisher");
    assert!(zt::wait_for_subscriber(&wind, Duration::from_secs(10)).await);
    // The dashboard reads on the anemometer's session, as in `run --demo`: peers that listen
    // nowhere reach each other only through a router, and the node does not route.
    let dash_session = anemometer.clone();
    let settings = Settings {
        site: SITE.into(),
        http: "127.0.0.1:0".parse().expect("addr"),
        limits: limits(),
    };
    let dash = bounded(
        "the dashboard to start",
        tipoff_dashboard::start(&dash_session, &settings, Vec::new()),
    )
    .await
    .expect("dashboard starts");
    Rig {
        node,
        anemometer,
        wind,
        dash_session,
        dash,
    }
}

impl Rig {
    async fn send(&self, speed: f64, from: f64, gust: f64) {
        let w = WindSample {
            stamp: zt::now(),
            speed_mps: speed,
            direction_from_deg: from,
            gust_mps: Some(gust),
            source: "test-anemometer".into(),
        };
        self.wind
            .put(Encoding::Json.encode(&w).expect("encodes"))
            .await
            .expect("put");
    }

    async fn close(self) {
        self.dash.stop().await;
        drop(self.wind);
        let _ = self.anemometer.close().await;
        let _ = self.dash_session.close().await;
        let _ = self.node.stop().await;
    }
}

/// A GET over plain HTTP/1.1: (status, headers, body).
async fn get(addr: SocketAddr, path: &str) -> (u16, String, String) {
    bounded("an HTTP GET", async {
        let mut s = tokio::net::TcpStream::connect(addr).await.expect("connect");
        let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
        s.write_all(req.as_bytes()).await.expect("write");
        let mut buf = Vec::new();
        s.read_to_end(&mut buf).await.expect("read");
        let text = String::from_utf8(buf).expect("utf-8 response");
        let (head, body) = text.split_once("\r\n\r\n").expect("head and body");
        let status = head
            .split(' ')
            .nth(1)
            .and_then(|c| c.parse().ok())
            .expect("status code");
        (status, head.to_ascii_lowercase(), body.to_string())
    })
    .await
}

async fn pads(addr: SocketAddr) -> Vec<Value> {
    let (status, head, body) = get(addr, "/api/pads").await;
    assert_eq!(status, 200, "{head}");
    assert!(head.contains("content-type: application/json"), "{head}");
    serde_json::from_str(&body).expect("a JSON list")
}

/// Polls `/api/pads` until `pad` satisfies `pred`; returns it and when it did.
async fn until(addr: SocketAddr, pad: &str, what: &str, pred: impl Fn(&Value) -> bool) -> Value {
    bounded(what, async {
        loop {
            if let Some(p) = pads(addr).await.into_iter().find(|p| p["pad"] == pad)
                && pred(&p)
            {
                return p;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    })
    .await
}

fn latest_advice(node: &NodeHandle) -> LaunchAdvice {
    node.advisor()
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .advice(zt::now())
        .expect("the node has advice")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_api_go_then_nogo_then_no_data_within_2s() {
    let c = config("pad1");
    let rig = rig(&c).await;
    let addr = rig.dash.http_addr();
    // Wind every 250 ms until GO (GO needs 3 samples over 3 s in the node's window).
    let p = bounded("GO on the dashboard", async {
        loop {
            rig.send(2.0, 270.0, 2.5).await;
            if let Some(p) = pads(addr).await.into_iter().find(|p| p["pad"] == "pad1")
                && p["state"] == "go"
            {
                return p;
            }
            tokio::time::sleep(Duration::from_millis(250)).await;
        }
    })
    .await;
    assert_eq!(p["go"], true);
    assert_eq!(p["stale"], false);
    for key in [
        "pad",
        "go",
        "stale",
        "tilt_deg",
        "tilt_azimuth_deg",
        "critical_wind_mps",
        "wind_speed_mps",
        "wind_from_deg",
        "gust_mps",
        "rocket",
        "motor",
        "age_s",
        "reasons",
    ] {
        assert!(p.get(key).is_some(), "/api/pads lacks {key}: {p}");
    }
    // The tilt and azimuth shown are the node's advice of the same seq (exactly: JSON floats
    // round-trip).
    let a = latest_advice(&rig.node);
    let p = until(addr, "pad1", "the node's latest seq", |p| p["seq"] == a.seq).await;
    assert_eq!(p["tilt_deg"].as_f64(), Some(a.tilt_deg));
    assert_eq!(p["tilt_azimuth_deg"].as_f64(), Some(a.tilt_azimuth_deg));
    assert_eq!(p["critical_wind_mps"].as_f64(), Some(a.critical_wind_mps));
    assert!(
        (a.tilt_azimuth_deg - 90.0).abs() < 1e-6,
        "wind from 270 → lean toward 90"
    );
    assert_eq!(p["rocket"], a.rocket.as_str());
    let critical = a.critical_wind_mps;

    // A gust above the critical wind: NO-GO with the node's reason.
    rig.send(2.0, 270.0, critical + 1.0).await;
    let p = until(addr, "pad1", "NO-GO after the gust", |p| {
        p["state"] == "no-go"
    })
    .await;
    assert_eq!(p["go"], false);
    let reasons = p["reasons"].as_array().expect("reasons");
    assert!(
        reasons
            .iter()
            .any(|r| r.as_str().is_some_and(|r| r.contains("critical"))),
        "{reasons:?}"
    );

    // The node stops: NO DATA within 2 s.
    let Rig {
        node,
        anemometer,
        wind,
        dash_session,
        dash,
    } = rig;
    drop(wind);
    let _ = anemometer.close().await;
    bounded("the node to stop", node.stop())
        .await
        .expect("clean stop");
    let stopped = Instant::now();
    let p = until(addr, "pad1", "NO DATA after the node stops", |p| {
        p["state"] == "no-data"
    })
    .await;
    let took = stopped.elapsed();
    assert!(took < Duration::from_secs(2), "NO DATA after {took:?}");
    // The node was the dashboard's only peer here (no router): its session has none left, and
    // the tile says so rather than guess which side went away.
    assert_eq!(
        (p["go"].clone(), p["zenoh_link_up"].clone()),
        (false.into(), false.into())
    );
    let reasons = p["reasons"].to_string();
    assert!(reasons.contains("no Zenoh peer left"), "{reasons}");
    dash.stop().await;
    let _ = dash_session.close().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_push_carries_markup_names_as_text_and_pages_carry_no_data() {
    let dir = std::env::temp_dir().join(format!("tipoff-dash-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut c = config("xss");
    let text = std::fs::read_to_string(&c.rocket).expect("rocket file");
    let name_line = text
        .lines()
        .find(|l| l.starts_with("name = "))
        .expect("a name line");
    let rocket = dir.join("xss.toml");
    std::fs::write(&rocket, text.replace(name_line, &format!("name = {XSS:?}"))).expect("write");
    c.rocket = rocket;
    let rig = rig(&c).await;
    let addr = rig.dash.http_addr();

    let (mut ws, _) = bounded(
        "the WebSocket",
        tokio_tungstenite::connect_async(format!("ws://{addr}/ws")),
    )
    .await
    .expect("WebSocket connects");
    rig.send(2.0, 90.0, 2.5).await;
    let msg = bounded("a push naming the rocket", async {
        loop {
            let m = ws.next().await.expect("open").expect("a message");
            if let tokio_tungstenite::tungstenite::Message::Text(t) = m {
                let v: Value = serde_json::from_str(t.as_str()).expect("JSON push");
                if v["pads"]
                    .as_array()
                    .is_some_and(|ps| ps.iter().any(|p| p["rocket"] != ""))
                {
                    return v;
                }
            }
        }
    })
    .await;
    assert_eq!(msg["type"], "pads");
    assert_eq!(
        msg["pads"][0]["rocket"], XSS,
        "the name, unchanged, as a string"
    );
    assert_eq!(msg["pads"][0]["pad"], "xss");

    // The pages are static: no data in them, scripts only from the server, no inline script.
    for path in ["/", "/pad/xss"] {
        let (status, head, body) = get(addr, path).await;
        assert_eq!(status, 200, "{path}");
        assert!(head.contains("content-security-policy: default-src 'none'; script-src 'self'"));
        assert!(
            !body.contains("onerror") && !body.contains("<script>"),
            "{body}"
        );
    }
    for path in ["/pad/%3Cimg%20src=x%3E", "/api/pads/%3Cb%3E", "/nope"] {
        let (status, _, body) = get(addr, path).await;
        assert_eq!(status, 404, "{path}");
        assert!(!body.contains('<'), "the path is not echoed: {body}");
    }
    // The pad page's data: the wind history.
    let d = bounded("wind in the pad's history", async {
        loop {
            rig.send(2.0, 90.0, 2.5).await;
            let (status, _, body) = get(addr, "/api/pads/xss").await;
            assert_eq!(status, 200);
            let d: Value = serde_json::from_str(&body).expect("JSON");
            if d["history"].as_array().is_some_and(|h| !h.is_empty()) {
                return d;
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    })
    .await;
    assert_eq!(d["rocket"], XSS);
    assert_eq!(d["wind"]["source"], "test-anemometer");
    rig.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}

/// `/api/pads/<pad>` until `pred` holds, calling `poke` before each look (a put that keeps the
/// wind coming); returns the pad's page data.
async fn detail_until<F: std::future::Future<Output = ()>>(
    addr: SocketAddr,
    pad: &str,
    what: &str,
    poke: impl Fn() -> F,
    pred: impl Fn(&Value) -> bool,
) -> Value {
    bounded(what, async {
        loop {
            poke().await;
            let (status, _, body) = get(addr, &format!("/api/pads/{pad}")).await;
            if status == 200 {
                let d: Value = serde_json::from_str(&body).expect("JSON");
                if pred(&d) {
                    return d;
                }
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    })
    .await
}

/// The README's field (issue 23, item 6): one anemometer on the site key `tipoff/<site>/wind`
/// for every pad. Each pad's page shows that wind (sample and chart) because the node's advice
/// used it (`wind_origin` "site"); a pad whose own wind the node takes shows its own, the other
/// pad still the site's.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_shows_the_site_wind_the_node_used_on_every_pad() {
    let mut c = config("pad1");
    c.pads = vec!["pad1".into(), "pad2".into()];
    let rig = rig(&c).await;
    let addr = rig.dash.http_addr();
    let site =
        zt::declare_publisher::<WindSample>(&rig.anemometer, keys::site_wind(SITE), Encoding::Json)
            .await
            .expect("site wind publisher");
    assert!(zt::wait_for_subscriber(&site, Duration::from_secs(10)).await);
    let put_site = || async {
        let w = WindSample {
            stamp: zt::now(),
            speed_mps: 3.0,
            direction_from_deg: 200.0,
            gust_mps: Some(3.5),
            source: "field-anemometer".into(),
        };
        site.put(Encoding::Json.encode(&w).expect("encodes"))
            .await
            .expect("put site wind");
    };
    for pad in ["pad1", "pad2"] {
        let d = detail_until(
            addr,
            pad,
            "the site's wind on the pad's page",
            put_site,
            |d| d["wind_origin"] == "site" && d["wind"]["key"] == "site",
        )
        .await;
        assert_eq!(d["wind"]["source"], "field-anemometer", "{pad}: {d}");
        assert_eq!(d["wind"]["from_deg"].as_f64(), Some(200.0), "{pad}");
        assert_eq!(d["wind_source"], "field-anemometer", "{pad}");
        let history = d["history"].as_array().expect("history");
        assert!(!history.is_empty(), "{pad}: the chart has the site's wind");
        assert!(
            history.iter().all(|b| b["speed_mps"].as_f64() == Some(3.0)),
            "{pad}: {history:?}"
        );
    }
    // pad1's own anemometer: the node takes it for pad1 (fresh own wind wins), so pad1's page
    // shows it; pad2 keeps the site's.
    let d = detail_until(
        addr,
        "pad1",
        "pad1's own wind on its page",
        || rig.send(2.0, 90.0, 2.5),
        |d| d["wind_origin"] == "pad" && d["wind"]["key"] == "pad",
    )
    .await;
    assert_eq!(d["wind"]["source"], "test-anemometer");
    assert_eq!(d["wind"]["from_deg"].as_f64(), Some(90.0));
    let d = detail_until(addr, "pad2", "pad2 still on the site's", put_site, |d| {
        d["wind"]["key"] == "site"
    })
    .await;
    assert_eq!(d["wind_origin"], "site");
    assert_eq!(d["wind"]["source"], "field-anemometer");
    drop(site);
    rig.close().await;
}

/// Each pad's field is its own node's (issue 23, item 6): a dashboard given no config draws
/// the 800 m circle of the node that has one (from its status) with that node's
/// inside/outside verdict, and for the pad whose node has no field draws none and gives no
/// verdict (it said "OUTSIDE the field" when it drew its own config's field on every pad).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_draws_each_pads_own_field_and_no_verdict_without_one() {
    let mut with_field = config("fieldpad");
    with_field.field = Some(tipoff_estimator::field::Field::circle(800.0));
    let open = config("open");
    let start = |c: NodeConfig| async move {
        bounded(
            "a node to start",
            daemon::start(&c, daemon::default_options(&c)),
        )
        .await
        .expect("node starts")
    };
    let (a, b) = (start(with_field).await, start(open).await);
    let locators: Vec<String> = a.locators().iter().chain(b.locators()).cloned().collect();
    let session = client(&locators).await;
    let mut winds = Vec::new();
    for pad in ["fieldpad", "open"] {
        let p = zt::declare_publisher::<WindSample>(
            &session,
            keys::key(SITE, pad, Topic::Wind),
            Encoding::Json,
        )
        .await
        .expect("wind publisher");
        assert!(zt::wait_for_subscriber(&p, Duration::from_secs(10)).await);
        winds.push(p);
    }
    let settings = Settings {
        site: SITE.into(),
        http: "127.0.0.1:0".parse().expect("addr"),
        limits: limits(),
    };
    let dash = bounded(
        "the dashboard to start",
        tipoff_dashboard::start(&session, &settings, Vec::new()),
    )
    .await
    .expect("dashboard starts");
    let addr = dash.http_addr();
    let put = |i: usize| {
        let w = WindSample {
            stamp: zt::now(),
            speed_mps: 2.0,
            direction_from_deg: 270.0,
            gust_mps: Some(2.5),
            source: "test-anemometer".into(),
        };
        let bytes = Encoding::Json.encode(&w).expect("encodes");
        let p = &winds[i];
        async move { p.put(bytes).await.expect("put") }
    };
    let d = detail_until(
        addr,
        "fieldpad",
        "fieldpad's field and its verdict",
        || put(0),
        |d| d["landing"]["inside_field"].is_boolean() && d["status"].is_object(),
    )
    .await;
    assert_eq!(
        d["field"]["radius_m"].as_f64(),
        Some(800.0),
        "{}",
        d["field"]
    );
    let a_now = latest_advice(&a);
    assert!(
        a_now.landing_distance_m > 0.0,
        "the node predicted a landing"
    );
    let d = detail_until(
        addr,
        "open",
        "open's landing with its status",
        || put(1),
        |d| d["landing"].is_object() && d["status"].is_object(),
    )
    .await;
    assert!(
        d["field"].is_null(),
        "no field on a pad without one: {}",
        d["field"]
    );
    assert!(
        d["landing"]["inside_field"].is_null(),
        "no verdict without a field: {}",
        d["landing"]
    );
    dash.stop().await;
    drop(winds);
    let _ = session.close().await;
    let _ = a.stop().await;
    let _ = b.stop().await;
}

/// Outages told apart (issue 23, item 11), the README's field: a router, two pad nodes and the
/// dashboard its clients. pad1's node stopped while the router is up: pad1's tile blames its
/// node, pad2 stays GO, the link is up. The router stopped: within 2 s every tile is NO DATA
/// naming the dashboard's lost router, none blames its node, `/api/link` says down.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_tells_its_lost_router_from_a_silent_node() {
    use tipoff_node::config::{ZenohMode, ZenohSettings};
    let ep = zt::resolve_ephemeral_ports(&["tcp/127.0.0.1:0".into()]).expect("a port");
    let via_router = |mode| ZenohSettings {
        mode: Some(mode),
        listen: if mode == ZenohMode::Router {
            ep.clone()
        } else {
            vec![]
        },
        connect: if mode == ZenohMode::Router {
            vec![]
        } else {
            ep.clone()
        },
        ..ZenohSettings::default()
    };
    let router = bounded(
        "the router",
        zt::open(&via_router(ZenohMode::Router), Role::Node),
    )
    .await
    .expect("router opens");
    let mut nodes = Vec::new();
    for pad in ["pad1", "pad2"] {
        let mut c = config(pad);
        c.zenoh = via_router(ZenohMode::Client);
        nodes.push(
            bounded(
                "a node to start",
                daemon::start(&c, daemon::default_options(&c)),
            )
            .await
            .expect("node starts"),
        );
    }
    let session = bounded("the dashboard's session", async {
        zt::open(&via_router(ZenohMode::Client), Role::Client).await
    })
    .await
    .expect("client opens");
    let site = zt::declare_publisher::<WindSample>(&session, keys::site_wind(SITE), Encoding::Json)
        .await
        .expect("site wind publisher");
    assert!(zt::wait_for_subscriber(&site, Duration::from_secs(10)).await);
    let settings = Settings {
        site: SITE.into(),
        http: "127.0.0.1:0".parse().expect("addr"),
        limits: limits(),
    };
    let dash = bounded(
        "the dashboard to start",
        tipoff_dashboard::start(&session, &settings, Vec::new()),
    )
    .await
    .expect("dashboard starts");
    let addr = dash.http_addr();
    let put = || async {
        let w = WindSample {
            stamp: zt::now(),
            speed_mps: 2.0,
            direction_from_deg: 270.0,
            gust_mps: Some(2.5),
            source: "field-anemometer".into(),
        };
        site.put(Encoding::Json.encode(&w).expect("encodes"))
            .await
            .expect("put");
    };
    for pad in ["pad1", "pad2"] {
        detail_until(addr, pad, "GO on the site's wind", put, |d| {
            d["state"] == "go"
        })
        .await;
    }
    let link = |addr| async move {
        let (status, _, body) = get(addr, "/api/link").await;
        assert_eq!(status, 200);
        serde_json::from_str::<Value>(&body).expect("JSON")
    };
    let l = link(addr).await;
    assert_eq!(
        (l["up"].clone(), l["routers"].clone()),
        (true.into(), 1.into()),
        "{l}"
    );

    // pad1's node stops; the router is up: pad1 blames its node.
    let pad1 = nodes.remove(0);
    bounded("pad1's node to stop", pad1.stop())
        .await
        .expect("clean stop");
    let p = detail_until(addr, "pad1", "pad1 NO DATA", put, |d| {
        d["state"] == "no-data"
    })
    .await;
    assert_eq!(p["zenoh_link_up"], true);
    let reasons = p["reasons"].to_string();
    assert!(reasons.contains("node not heard from"), "{reasons}");
    assert!(!reasons.contains("router"), "{reasons}");
    let p = detail_until(addr, "pad2", "pad2 still GO", put, |d| d["state"] == "go").await;
    assert_eq!(p["zenoh_link_up"], true);

    // The router stops: every tile NO DATA within 2 s, naming the dashboard's link.
    bounded("the router to close", router.close())
        .await
        .expect("router closes");
    let stopped = Instant::now();
    for pad in ["pad1", "pad2"] {
        let p = until(addr, pad, "NO DATA naming the router", |p| {
            p["state"] == "no-data" && p["zenoh_link_up"] == false
        })
        .await;
        let reasons = p["reasons"].to_string();
        assert!(reasons.contains("lost its router"), "{pad}: {reasons}");
        assert!(!reasons.contains("node not heard from"), "{pad}: {reasons}");
    }
    let took = stopped.elapsed();
    assert!(
        took < Duration::from_secs(2),
        "the router's loss shown after {took:?}"
    );
    let l = link(addr).await;
    assert_eq!(
        (l["up"].clone(), l["routers"].clone()),
        (false.into(), 0.into()),
        "{l}"
    );
    dash.stop().await;
    drop(site);
    let _ = session.close().await;
    for n in nodes {
        let _ = n.stop().await;
    }
}

/// A refused flight card is shown where people look (issue 23, item 4's tile): the pad's tile
/// carries the node's card_error (as text) with card_verdict "refused", and a later accepted
/// card clears it.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_tile_shows_a_refused_card_until_one_is_accepted() {
    use tipoff_msgs::FlightCard;
    let c = config("pad1");
    let text = std::fs::read(&c.rocket).expect("rocket file");
    let rig = rig(&c).await;
    let addr = rig.dash.http_addr();
    let cards = zt::declare_publisher::<FlightCard>(
        &rig.anemometer,
        keys::key(SITE, "pad1", Topic::Rocket),
        Encoding::Json,
    )
    .await
    .expect("card publisher");
    assert!(zt::wait_for_subscriber(&cards, Duration::from_secs(10)).await);
    let put = |card: FlightCard| {
        let bytes = Encoding::Json.encode(&card).expect("encodes");
        let p = &cards;
        async move { p.put(bytes).await.expect("put card") }
    };
    rig.send(2.0, 270.0, 2.5).await;
    until(addr, "pad1", "an advice", |p| p["seq"].is_u64()).await;
    put(FlightCard::new("A. Flyer", "r.toml", text.clone()).with_motor("Z9-99")).await;
    let p = until(addr, "pad1", "the refusal on the tile", |p| {
        p["card_verdict"] == "refused"
    })
    .await;
    let error = p["card_error"].as_str().expect("a string");
    assert!(
        error.contains("Z9-99"),
        "the refusal names the motor: {error}"
    );
    put(FlightCard::new("A. Flyer", "r.toml", text)).await;
    let p = until(addr, "pad1", "the accepted card", |p| {
        p["card_verdict"] == "accepted"
    })
    .await;
    assert_eq!(p["card_error"], "", "cleared by the accepted card: {p}");
    drop(cards);
    rig.close().await;
}
