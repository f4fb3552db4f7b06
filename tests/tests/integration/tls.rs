//! Mutual TLS and access by certificate name (issue 17), over loopback with certificates made
//! here (rcgen, through `tipoff_node::certs`): the field CA's `anemometer-1` moves the advice, its
//! `intruder` cannot; no certificate, another CA's, or an expired one cannot connect; usrpwd
//! with a wrong password is refused. The node loads the shipped `config/zenoh/field-acl.json5`
//! and usrpwd configs. The dashboard serves HTTPS with the same certificates. Multicast scouting
//! off, every wait bounded.

use std::path::{Path, PathBuf};
use std::time::Duration;

use tipoff_msgs::{Encoding, LaunchAdvice, MotorSelection, Topic, WindSample, keys};
use tipoff_node::certs::{Ca, Validity};
use tipoff_node::config::{NodeConfig, ZenohMode, ZenohSettings};
use tipoff_node::daemon;
use tipoff_node::transport::zenoh::{self as zt, NodeHandle, NodeOptions, Role};
use zenoh::Session;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Subscriber;
use zenoh::sample::Sample;

use crate::common::{bounded, bounded_by, repo};

const WAIT: Duration = Duration::from_secs(10);
const SITE: &str = "field";
/// A pad the shipped field ACL names (`node-pad1` may publish its advice).
const PAD: &str = "pad1";

type Sub = Subscriber<FifoChannelHandler<Sample>>;

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("tls", name)
}

fn free(proto: &str) -> String {
    zt::resolve_ephemeral_ports(&[format!("{proto}/127.0.0.1:0")])
        .expect("a free port")
        .remove(0)
}

/// A field: its CA, and the folder the certificates go to.
struct Field {
    dir: PathBuf,
    ca: Ca,
    ca_pem: PathBuf,
}

impl Field {
    fn new(dir: &Path, ca_name: &str) -> Self {
        let ca = Ca::new(ca_name, Validity::days_from_now(30)).expect("a CA");
        let ca_pem = dir.join(format!("{ca_name}.pem"));
        std::fs::write(&ca_pem, ca.cert_pem()).expect("ca.pem");
        Field {
            dir: dir.to_path_buf(),
            ca,
            ca_pem,
        }
    }

    /// `name`'s certificate and key files, valid for `validity`.
    fn device_with(&self, name: &str, validity: Validity) -> (PathBuf, PathBuf) {
        let sans = vec!["localhost".to_string(), "127.0.0.1".to_string()];
        let issued = self.ca.issue(name, &sans, validity).expect("issued");
        let tag = format!("{}-{name}", self.ca.name());
        let (cert, key) = (
            self.dir.join(format!("{tag}.pem")),
            self.dir.join(format!("{tag}.key")),
        );
        std::fs::write(&cert, issued.cert_pem).expect("cert");
        std::fs::write(&key, issued.key_pem).expect("key");
        (cert, key)
    }

    fn device(&self, name: &str) -> (PathBuf, PathBuf) {
        self.device_with(name, Validity::days_from_now(1))
    }

    /// Settings of a session showing `name`'s certificate; `trust` is the CA it checks the
    /// other end against (the field's, for every case here).
    fn settings(
        &self,
        mode: ZenohMode,
        (cert, key): (PathBuf, PathBuf),
        connect: &[String],
        trust: &Path,
    ) -> ZenohSettings {
        ZenohSettings {
            mode: Some(mode),
            connect: connect.to_vec(),
            tls_ca: Some(trust.to_path_buf()),
            tls_cert: Some(cert),
            tls_key: Some(key),
            ..ZenohSettings::default()
        }
    }
}

/// The pad node of `field`, `node-pad1`, with the shipped certificate-name ACL, on mutual TLS.
async fn tls_node(field: &Field) -> NodeHandle {
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = PAD.into();
    c.publish.heartbeat_s = 0.2;
    let (cert, key) = field.device("node-pad1");
    c.zenoh = ZenohSettings {
        listen: vec![free("tls")],
        config_file: Some(repo().join("config/zenoh/field-acl.json5")),
        tls_ca: Some(field.ca_pem.clone()),
        tls_cert: Some(cert),
        tls_key: Some(key),
        ..ZenohSettings::default()
    };
    bounded("the TLS node", daemon::start(&c, NodeOptions::default()))
        .await
        .expect("node starts")
}

async fn open(s: &ZenohSettings) -> Session {
    bounded("a TLS session", zt::open(s, Role::Client))
        .await
        .expect("session opens")
}

/// Opening a client session with `config` fails (within the bound): the node refused the link.
async fn refused(what: &str, config: zenoh::Config) -> String {
    match bounded(what, zenoh::open(config)).await {
        Ok(s) => {
            let _ = s.close().await;
            panic!("{what}: the session opened, the node should have refused it")
        }
        Err(e) => e.to_string(),
    }
}

async fn put<T: tipoff_msgs::Message>(session: &Session, topic: Topic, msg: &T) {
    session
        .put(
            keys::key(SITE, PAD, topic),
            Encoding::Json.encode(msg).expect("encodes"),
        )
        .encoding(zt::zenoh_encoding::<T>(Encoding::Json))
        .congestion_control(zenoh::qos::CongestionControl::Block)
        .await
        .expect("put");
}

async fn next_advice(sub: &Sub, pred: impl Fn(&LaunchAdvice) -> bool) -> LaunchAdvice {
    tokio::time::timeout(WAIT, async {
        loop {
            let s = sub.recv_async().await.expect("subscriber open");
            if let Ok(m) = zt::decode_valid_sample::<LaunchAdvice>(&s, Encoding::Json)
                && pred(&m)
            {
                return m;
            }
        }
    })
    .await
    .unwrap_or_else(|_| panic!("no matching advice within {WAIT:?}"))
}

/// Puts `wind` from `session` every 300 ms until an advice with that wind speed arrives.
async fn wind_moves_advice(session: &Session, wind: &WindSample, advice: &Sub) -> LaunchAdvice {
    bounded("advice with the wind", async {
        loop {
            put(session, Topic::Wind, wind).await;
            if let Ok(a) = tokio::time::timeout(
                Duration::from_millis(300),
                next_advice(advice, |a| a.wind_speed_mps == wind.speed_mps),
            )
            .await
            {
                break a;
            }
        }
    })
    .await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn field_ca_anemometer_moves_the_advice_intruder_cannot() {
    let dir = scratch("names");
    let field = Field::new(&dir, "field-ca");
    let node = tls_node(&field).await;
    let ep = node.locators().to_vec();
    assert!(ep[0].starts_with("tls/127.0.0.1:"), "{ep:?}");
    let peer = |name: &str| field.settings(ZenohMode::Peer, field.device(name), &ep, &field.ca_pem);
    let anemometer = open(&peer("anemometer-1")).await;
    let intruder = open(&peer("intruder")).await;
    let station = open(&peer("range-safety")).await;

    // The intruder is authenticated, so it may read: it gets the advice the anemometer moves.
    let advice = intruder
        .declare_subscriber(keys::key(SITE, PAD, Topic::Advice))
        .await
        .expect("subscriber");
    let first = wind_moves_advice(&anemometer, &WindSample::new(2.0, 90.0), &advice).await;
    let moved = wind_moves_advice(&anemometer, &WindSample::new(3.5, 270.0), &advice).await;
    assert_eq!(moved.wind_speed_mps, 3.5, "anemometer-1 moves the advice");
    assert_ne!(moved.tilt_azimuth_deg, first.tilt_azimuth_deg);
    let before = node.advisor().lock().expect("advisor").counters();

    // A valid certificate with the wrong name: its wind and motor never reach the advisor.
    for _ in 0..10 {
        put(&intruder, Topic::Wind, &WindSample::new(9.0, 0.0)).await;
        put(
            &intruder,
            Topic::Motor,
            &MotorSelection::new("A8").from_source("range-safety"),
        )
        .await;
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let after: LaunchAdvice = next_advice(&advice, |_| true).await;
    assert_eq!(after.wind_speed_mps, 3.5, "the intruder's wind got in");
    assert_eq!(after.motor, moved.motor, "the intruder changed the motor");
    let counters = node.advisor().lock().expect("advisor").counters();
    assert_eq!(
        (counters.wind_received, counters.motor_received),
        (before.wind_received, 0),
        "nothing of the intruder's reached the advisor"
    );

    // range-safety may select the motor (so the refusal above is the ACL's, by name).
    let changed = bounded("range-safety's selection", async {
        loop {
            put(
                &station,
                Topic::Motor,
                &MotorSelection::new("A8").from_source("range-safety"),
            )
            .await;
            if let Ok(a) = tokio::time::timeout(
                Duration::from_millis(500),
                next_advice(&advice, |a| a.motor.starts_with("A8")),
            )
            .await
            {
                break a;
            }
        }
    })
    .await;
    assert_ne!(changed.motor, moved.motor);
    drop(advice);
    for s in [anemometer, intruder, station] {
        bounded("close", s.close()).await.expect("close");
    }
    bounded("node stops", node.stop()).await.expect("stop");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The field's router: a router-mode session with the shipped field ACL, showing `router`'s
/// certificate, on a free `tls/` port.
async fn tls_router(field: &Field) -> (Session, String) {
    let ep = free("tls");
    let (cert, key) = field.device("router");
    let router = open(&ZenohSettings {
        mode: Some(ZenohMode::Router),
        listen: vec![ep.clone()],
        config_file: Some(repo().join("config/zenoh/field-acl.json5")),
        tls_ca: Some(field.ca_pem.clone()),
        tls_cert: Some(cert),
        tls_key: Some(key),
        ..ZenohSettings::default()
    })
    .await;
    (router, ep)
}

/// Issue 23 item 1: the README's field — a TLS router with the shipped ACL, a pad node and the
/// anemometer its clients — carries the anemometer's wind on the SITE key
/// (`tipoff/<site>/wind`, where `tipoff anemometer` publishes) to the pad; an intruder's on the
/// same key is dropped.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn site_wind_reaches_a_pad_through_the_field_router() {
    let dir = scratch("site-wind");
    let field = Field::new(&dir, "field-ca");
    let (router, ep) = tls_router(&field).await;
    let connect = vec![ep];
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = PAD.into();
    c.publish.heartbeat_s = 0.2;
    c.zenoh = field.settings(
        ZenohMode::Client,
        field.device("node-pad1"),
        &connect,
        &field.ca_pem,
    );
    let node = bounded("the pad node", daemon::start(&c, NodeOptions::default()))
        .await
        .expect("the pad node starts as the router's client");
    let client = |name: &str| {
        field.settings(
            ZenohMode::Client,
            field.device(name),
            &connect,
            &field.ca_pem,
        )
    };
    let anemometer = open(&client("anemometer-1")).await;
    let intruder = open(&client("intruder")).await;
    let dashboard = open(&client("dashboard")).await;
    let advice = dashboard
        .declare_subscriber(keys::key(SITE, PAD, Topic::Advice))
        .await
        .expect("subscriber");
    let put_site = |session: &Session, wind: WindSample| {
        let session = session.clone();
        async move {
            session
                .put(
                    keys::site_wind(SITE),
                    Encoding::Json.encode(&wind).expect("encodes"),
                )
                .encoding(zt::zenoh_encoding::<WindSample>(Encoding::Json))
                .congestion_control(zenoh::qos::CongestionControl::Block)
                .await
                .expect("put");
        }
    };
    let wind = WindSample {
        source: "anemometer-1".into(),
        ..WindSample::new(3.25, 250.0)
    };
    let moved = bounded("the site wind at the pad, through the router", async {
        loop {
            put_site(&anemometer, wind.clone()).await;
            if let Ok(a) = tokio::time::timeout(
                Duration::from_millis(300),
                next_advice(&advice, |a| a.wind_speed_mps == 3.25),
            )
            .await
            {
                break a;
            }
        }
    })
    .await;
    assert_eq!(moved.wind_source, "anemometer-1", "{moved:?}");
    let before = node.advisor().lock().expect("advisor").counters();
    for _ in 0..10 {
        put_site(&intruder, WindSample::new(9.5, 0.0)).await;
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let after = node.advisor().lock().expect("advisor").counters();
    assert_eq!(
        after.wind_received, before.wind_received,
        "the intruder's site wind reached the advisor"
    );
    drop(advice);
    for s in [anemometer, intruder, dashboard] {
        bounded("close", s.close()).await.expect("close");
    }
    bounded("node stops", node.stop()).await.expect("stop");
    bounded("router closes", router.close())
        .await
        .expect("close");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn no_certificate_another_ca_or_expired_cannot_connect() {
    let dir = scratch("refused");
    let field = Field::new(&dir, "field-ca");
    let other = Field::new(&dir, "other-ca");
    let node = tls_node(&field).await;
    let ep = node.locators().to_vec();
    let client = |s: ZenohSettings| zt::zenoh_config(&s, Role::Client).expect("client config");

    // The same name from another CA (trusting the field CA, so only the client side is wrong).
    let e = refused(
        "another CA's anemometer-1",
        client(other.settings(
            ZenohMode::Client,
            other.device("anemometer-1"),
            &ep,
            &field.ca_pem,
        )),
    )
    .await;
    eprintln!("another CA: {e}");

    // The field CA's anemometer-1, expired in 2020.
    let start = tipoff_node::certs::parse_date("2020-01-01").expect("date");
    let expired = field.device_with("anemometer-1", Validity::days_from(start, 30));
    let e = refused(
        "an expired anemometer-1",
        client(field.settings(ZenohMode::Client, expired, &ep, &field.ca_pem)),
    )
    .await;
    eprintln!("expired: {e}");

    // TLS that trusts the field CA but shows no certificate.
    let mut no_cert = zt::zenoh_config(
        &ZenohSettings {
            mode: Some(ZenohMode::Client),
            connect: ep.clone(),
            ..ZenohSettings::default()
        },
        Role::Client,
    )
    .expect("config");
    let ca = serde_json::to_string(&field.ca_pem.to_string_lossy()).expect("path");
    no_cert
        .insert_json5("transport/link/tls/root_ca_certificate", &ca)
        .expect("ca");
    no_cert
        .insert_json5("transport/link/tls/enable_mtls", "false")
        .expect("mtls off");
    let e = refused("no certificate", no_cert).await;
    eprintln!("no certificate: {e}");

    // Plain TCP to the TLS port.
    let tcp = ep[0].replacen("tls/", "tcp/", 1);
    let plain = zt::zenoh_config(
        &ZenohSettings {
            mode: Some(ZenohMode::Client),
            connect: vec![tcp],
            ..ZenohSettings::default()
        },
        Role::Client,
    )
    .expect("config");
    refused("plain tcp", plain).await;

    // The field CA's valid anemometer-1 does connect, in the same client mode (so each refusal
    // above is its certificate's).
    let ok = open(&field.settings(
        ZenohMode::Client,
        field.device("anemometer-1"),
        &ep,
        &field.ca_pem,
    ))
    .await;
    bounded("close", ok.close()).await.expect("close");
    assert_eq!(
        node.advisor()
            .lock()
            .expect("advisor")
            .counters()
            .wind_received,
        0
    );
    bounded("node stops", node.stop()).await.expect("stop");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn partial_tls_settings_and_tcp_listeners_are_refused() {
    let e = zt::zenoh_config(
        &ZenohSettings {
            tls_ca: Some("ca.pem".into()),
            ..ZenohSettings::default()
        },
        Role::Node,
    )
    .expect_err("only a CA")
    .to_string();
    assert!(e.contains("missing tls_cert, tls_key"), "{e}");
    let dir = scratch("partial");
    let field = Field::new(&dir, "field-ca");
    let (cert, key) = field.device("node-pad1");
    let e = zt::zenoh_config(
        &ZenohSettings {
            listen: vec!["tcp/127.0.0.1:7447".into()],
            tls_ca: Some(field.ca_pem.clone()),
            tls_cert: Some(cert.clone()),
            tls_key: Some(key.clone()),
            ..ZenohSettings::default()
        },
        Role::Node,
    )
    .expect_err("tcp beside TLS")
    .to_string();
    assert!(e.contains("tcp/127.0.0.1:7447 is not tls/"), "{e}");
    let e = zt::zenoh_config(
        &ZenohSettings {
            tls_ca: Some(dir.join("nowhere.pem")),
            tls_cert: Some(cert),
            tls_key: Some(key),
            ..ZenohSettings::default()
        },
        Role::Node,
    )
    .expect_err("a missing CA file")
    .to_string();
    assert!(e.contains("nowhere.pem") && e.contains("--tls-ca"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn usrpwd_wrong_password_refused_right_one_admitted() {
    let dir = scratch("usrpwd");
    let dictionary = dir.join("usrpwd.txt");
    std::fs::write(&dictionary, "anemometer-1:right-horse-battery\n").expect("dictionary");
    let ep = free("tcp");
    let mut listener =
        zenoh::Config::from_file(repo().join("config/zenoh/usrpwd.json5")).expect("usrpwd.json5");
    listener
        .insert_json5(
            "listen/endpoints",
            &serde_json::to_string(&[&ep]).expect("ep"),
        )
        .expect("listen");
    listener
        .insert_json5(
            "transport/auth/usrpwd/dictionary_file",
            &serde_json::to_string(&dictionary.to_string_lossy()).expect("path"),
        )
        .expect("dictionary");
    let node = bounded("the usrpwd listener", zenoh::open(listener))
        .await
        .expect("opens");
    let client = |password: &str| {
        let mut c = zenoh::Config::from_file(repo().join("config/zenoh/usrpwd-client.json5"))
            .expect("usrpwd-client.json5");
        c.insert_json5(
            "connect/endpoints",
            &serde_json::to_string(&[&ep]).expect("ep"),
        )
        .expect("connect");
        c.insert_json5(
            "transport/auth/usrpwd/password",
            &serde_json::to_string(password).expect("pw"),
        )
        .expect("password");
        c
    };
    let e = refused("a wrong password", client("change-me")).await;
    eprintln!("wrong password: {e}");
    let ok = bounded(
        "the right password",
        zenoh::open(client("right-horse-battery")),
    )
    .await
    .expect("the right password is admitted");
    bounded("close", ok.close()).await.expect("close");
    bounded("close", node.close()).await.expect("close");
    let _ = std::fs::remove_dir_all(&dir);
}

/// One HTTP/1.1 GET over `io`, the whole response as text.
async fn get_over<S: tokio::io::AsyncRead + tokio::io::AsyncWrite + Unpin>(
    mut io: S,
    path: &str,
) -> String {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let req = format!("GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    io.write_all(req.as_bytes()).await.expect("request");
    let mut out = Vec::new();
    let _ = io.read_to_end(&mut out).await;
    String::from_utf8_lossy(&out).into_owned()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dashboard_over_https_with_the_field_certificates() {
    use tokio_rustls::rustls::pki_types::pem::PemObject;
    use tokio_rustls::rustls::pki_types::{CertificateDer, ServerName};
    use tokio_rustls::rustls::{ClientConfig, RootCertStore};

    let dir = scratch("https");
    let field = Field::new(&dir, "field-ca");
    let (cert, key) = field.device("dashboard");
    let session = open(&ZenohSettings {
        mode: Some(ZenohMode::Peer),
        listen: vec![free("tls")],
        tls_ca: Some(field.ca_pem.clone()),
        tls_cert: Some(cert.clone()),
        tls_key: Some(key.clone()),
        ..ZenohSettings::default()
    })
    .await;
    let settings = tipoff_dashboard::Settings {
        site: SITE.into(),
        http: "127.0.0.1:0".parse().expect("addr"),
        limits: tipoff_dashboard::Limits {
            staleness_s: 10.0,
            lost_after_s: 1.5,
            site_limit_mps: None,
        },
    };
    let https = tipoff_dashboard::https::server_config(&cert, &key).expect("server config");
    let dash = bounded(
        "the dashboard",
        tipoff_dashboard::start_with(&session, &settings, Vec::new(), Some(https)),
    )
    .await
    .expect("dashboard starts");
    assert!(
        dash.url().starts_with("https://127.0.0.1:"),
        "{}",
        dash.url()
    );
    let addr = dash.http_addr();

    // A client that trusts only the field CA gets the pads as JSON.
    let mut roots = RootCertStore::empty();
    for c in CertificateDer::pem_file_iter(&field.ca_pem).expect("ca.pem") {
        roots.add(c.expect("a certificate")).expect("a root");
    }
    // ring, as the dashboard and zenoh (deprecated only for its lack of post-quantum exchange).
    #[allow(deprecated)]
    let provider = std::sync::Arc::new(tokio_rustls::rustls::crypto::ring::default_provider());
    let client_config = |roots: RootCertStore| {
        std::sync::Arc::new(
            ClientConfig::builder_with_provider(provider.clone())
                .with_safe_default_protocol_versions()
                .expect("versions")
                .with_root_certificates(roots)
                .with_no_client_auth(),
        )
    };
    let connector = tokio_rustls::TlsConnector::from(client_config(roots));
    let tcp = bounded("tcp", tokio::net::TcpStream::connect(addr))
        .await
        .expect("connects");
    let name = ServerName::try_from("127.0.0.1").expect("name");
    let tls = bounded("the TLS handshake", connector.connect(name.clone(), tcp))
        .await
        .expect("the dashboard's certificate is the field CA's, for 127.0.0.1");
    let response = bounded("GET /api/pads", get_over(tls, "/api/pads")).await;
    assert!(response.starts_with("HTTP/1.1 200"), "{response}");
    assert!(response.contains("application/json"), "{response}");

    // A client that trusts another CA refuses the dashboard's certificate.
    let other = Field::new(&dir, "other-ca");
    let mut other_roots = RootCertStore::empty();
    for c in CertificateDer::pem_file_iter(&other.ca_pem).expect("other ca") {
        other_roots.add(c.expect("a certificate")).expect("a root");
    }
    let tcp = bounded("tcp", tokio::net::TcpStream::connect(addr))
        .await
        .expect("connects");
    let refused = bounded(
        "the refused handshake",
        tokio_rustls::TlsConnector::from(client_config(other_roots)).connect(name, tcp),
    )
    .await;
    assert!(
        refused.is_err(),
        "another CA's client accepted the dashboard"
    );

    // Plain HTTP gets no page.
    let tcp = bounded("tcp", tokio::net::TcpStream::connect(addr))
        .await
        .expect("connects");
    let plain = bounded("plain HTTP", get_over(tcp, "/api/pads")).await;
    assert!(!plain.contains("200 OK"), "{plain}");

    bounded("dashboard stops", dash.stop()).await;
    bounded("close", session.close()).await.expect("close");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A `tipoff` process, its stderr in a file; killed when dropped.
struct Proc {
    child: std::process::Child,
    log: PathBuf,
}

impl Proc {
    fn spawn(dir: &Path, name: &str, cwd: &Path, args: &[&str]) -> Proc {
        let log = dir.join(format!("{name}.log"));
        let child = std::process::Command::new(crate::common::tipoff_bin())
            .args(args)
            .current_dir(cwd)
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .stderr(std::fs::File::create(&log).expect("log file"))
            .spawn()
            .unwrap_or_else(|e| panic!("tipoff {args:?}: {e}"));
        Proc { child, log }
    }

    fn log(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }

    /// Still running (else a panic with its log).
    fn running(&mut self, what: &str) {
        if let Some(status) = self.child.try_wait().expect("try_wait") {
            panic!("{what} exited ({status}):\n{}", self.log());
        }
    }

    /// Waits (bounded) until its log holds `text`.
    async fn logged(&mut self, what: &str, text: &str) -> String {
        bounded(what, async {
            loop {
                let log = self.log();
                if log.contains(text) {
                    return log;
                }
                self.running(what);
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
        })
        .await
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The key of every sample on `sub` within `span`.
async fn heard(sub: &Sub, span: Duration) -> Vec<String> {
    let mut out = Vec::new();
    let _ = tokio::time::timeout(span, async {
        while let Ok(s) = sub.recv_async().await {
            out.push(s.key_expr().as_str().to_string());
        }
    })
    .await;
    out
}

/// Issue 23 item 2: `tipoff router`, and `tipoff run --mode router` without `--pad`/`--pads`
/// run from a folder with no config/node.toml, are routers only: a client subscribed to
/// everything hears nothing from them (a pad advisor's heartbeat would come every second),
/// while a pad node's advice passes through them.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_router_is_only_a_router() {
    let dir = scratch("router-only");
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).expect("dir");
    for (name, args) in [
        ("tipoff router", vec!["router"]),
        ("tipoff run --mode router", vec!["run", "--mode", "router"]),
    ] {
        let ep = free("tcp");
        let mut args: Vec<&str> = args;
        args.extend(["--listen", &ep]);
        let mut router = Proc::spawn(&dir, &name.replace(' ', "-"), &elsewhere, &args);
        let log = router.logged(name, "serving no pad").await;
        assert!(
            !log.contains("advisor loaded"),
            "{name} loaded an advisor:\n{log}"
        );
        let client = ZenohSettings {
            mode: Some(ZenohMode::Client),
            connect: vec![ep.clone()],
            ..ZenohSettings::default()
        };
        let reader = open(&client).await;
        let everything = reader
            .declare_subscriber("tipoff/**")
            .await
            .expect("subscriber");
        let got = heard(&everything, Duration::from_secs(3)).await;
        assert!(got.is_empty(), "{name} published {got:?}");
        // It routes: a pad node, its client, reaches the reader through it.
        let mut c =
            NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
        c.pad = "rpad".into();
        c.publish.heartbeat_s = 0.2;
        c.zenoh = client.clone();
        let node = bounded("the pad node", daemon::start(&c, NodeOptions::default()))
            .await
            .expect("node starts");
        let got = heard(&everything, Duration::from_secs(2)).await;
        assert!(
            got.iter().any(|k| k == "tipoff/field/rpad/status"),
            "{name}: the pad node's status did not pass: {got:?}"
        );
        assert!(
            got.iter().all(|k| k.starts_with("tipoff/field/rpad/")),
            "{name}: {got:?}"
        );
        router.running(name);
        drop(everything);
        bounded("node stops", node.stop()).await.expect("stop");
        bounded("close", reader.close()).await.expect("close");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 23 item 11: a client-mode pad node and `tipoff anemometer` started before the router
/// neither exit nor print raw zenoh errors: they log "router … not reachable yet, retrying" and,
/// the router up 2 s later, the anemometer's wind reaches the pad's advice.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clients_started_before_the_router_wait_for_it() {
    let dir = scratch("boot-order");
    let ep = free("tcp");
    let udp = crate::common::free_port(true);
    let nmea_in = format!("udp:127.0.0.1:{udp}");
    let mut anemometer = Proc::spawn(
        &dir,
        "anemometer",
        &repo(),
        &[
            "anemometer",
            "--nmea",
            &nmea_in,
            "--site",
            SITE,
            "--source",
            "mast",
            "--mode",
            "client",
            "--connect",
            &ep,
        ],
    );
    let client = ZenohSettings {
        mode: Some(ZenohMode::Client),
        connect: vec![ep.clone()],
        ..ZenohSettings::default()
    };
    let mut c = NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    c.pad = "bpad".into();
    c.publish.heartbeat_s = 0.2;
    c.zenoh = client.clone();
    let node = tokio::spawn(async move { daemon::start(&c, NodeOptions::default()).await });
    let log = anemometer
        .logged("the anemometer's retry line", "not reachable yet, retrying")
        .await;
    let ours = log
        .lines()
        .find(|l| l.contains("not reachable yet"))
        .expect("the retry line");
    assert!(
        ours.contains(&format!("router {ep} not reachable yet")),
        "{ours}"
    );
    assert!(
        !ours.contains(".rs:"),
        "a source path in the retry line: {ours}"
    );
    tokio::time::sleep(Duration::from_secs(2)).await;
    anemometer.running("the anemometer, 2 s without a router");
    assert!(
        !node.is_finished(),
        "the node gave up before the router was up"
    );
    let router = open(&ZenohSettings {
        mode: Some(ZenohMode::Router),
        listen: vec![ep.clone()],
        ..ZenohSettings::default()
    })
    .await;
    let node = bounded_by(
        Duration::from_secs(20),
        "the node, once the router is up (its retry waits up to 5 s)",
        node,
    )
    .await
    .expect("the start task")
    .expect("node starts");
    anemometer
        .logged("the anemometer reaching the router", "router reached")
        .await;
    let reader = open(&client).await;
    let advice = reader
        .declare_subscriber(keys::key(SITE, "bpad", Topic::Advice))
        .await
        .expect("subscriber");
    let sock = std::net::UdpSocket::bind("127.0.0.1:0").expect("udp");
    let line = {
        let body = "WIMWV,123.0,T,2.7,M,A";
        let sum = body.bytes().fold(0u8, |a, b| a ^ b);
        format!("${body}*{sum:02X}\r\n")
    };
    let got = bounded("the anemometer's wind in the advice", async {
        loop {
            sock.send_to(line.as_bytes(), ("127.0.0.1", udp))
                .expect("send");
            if let Ok(a) = tokio::time::timeout(
                Duration::from_millis(250),
                next_advice(&advice, |a| a.wind_source == "mast"),
            )
            .await
            {
                break a;
            }
        }
    })
    .await;
    assert!((got.wind_speed_mps - 2.7).abs() < 1e-9, "{got:?}");
    drop(advice);
    bounded("close", reader.close()).await.expect("close");
    bounded("node stops", node.stop()).await.expect("stop");
    drop(anemometer);
    bounded("router closes", router.close())
        .await
        .expect("close");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 23 item 7: the README's pad node command over TLS on the shipped config/node.toml (whose
/// `listen` is tcp/) is accepted in client mode; a node serving `--pads pad1,pad2` through the
/// field router with `node-pad1`'s certificate loses pad2's status and advice to the ACL and
/// says so in its log; with the `node-range` certificate the shipped ACL names, both pads pass.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_multi_pad_node_needs_a_name_allowed_every_pad() {
    let dir = scratch("multi-pad");
    let field = Field::new(&dir, "field-ca");
    let shipped =
        NodeConfig::from_file(&repo().join("config/node.toml")).expect("config/node.toml");
    let (cert, key) = field.device("node-pad1");
    let mut readme = shipped.zenoh.clone();
    readme.apply(&field.settings(
        ZenohMode::Client,
        (cert, key),
        &["tls/127.0.0.1:7447".to_string()],
        &field.ca_pem,
    ));
    assert!(
        readme.listen.iter().any(|l| l.starts_with("tcp/")),
        "the shipped config no longer listens on tcp/: {:?}",
        readme.listen
    );
    zt::zenoh_config(&readme, Role::Node).expect("a TLS client beside the config's tcp/ listen");

    let (router, ep) = tls_router(&field).await;
    let reader = open(&field.settings(
        ZenohMode::Client,
        field.device("dashboard"),
        std::slice::from_ref(&ep),
        &field.ca_pem,
    ))
    .await;
    let status = reader
        .declare_subscriber(format!("tipoff/{SITE}/*/status"))
        .await
        .expect("subscriber");
    for (name, pad2_passes) in [("node-pad1", false), ("node-range", true)] {
        let (cert, key) = field.device(name);
        let (cert, key) = (cert.display().to_string(), key.display().to_string());
        let mut node = Proc::spawn(
            &dir,
            name,
            &repo(),
            &[
                "run",
                "--pads",
                "pad1,pad2",
                "--mode",
                "client",
                "--connect",
                &ep,
                "--tls-ca",
                &field.ca_pem.display().to_string(),
                "--tls-cert",
                &cert,
                "--tls-key",
                &key,
            ],
        );
        node.logged(name, "node running").await;
        while status.try_recv().ok().flatten().is_some() {}
        let mut got = bounded("pad1's status through the router", async {
            loop {
                let s = status.recv_async().await.expect("subscriber open");
                let k = s.key_expr().as_str().to_string();
                if k.ends_with("/pad1/status") {
                    break vec![k];
                }
            }
        })
        .await;
        // Three heartbeats more: pad2's status (the same ACL rule as its advice), if passed.
        got.extend(heard(&status, Duration::from_secs(3)).await);
        assert_eq!(
            got.iter().any(|k| k.ends_with("/pad2/status")),
            pad2_passes,
            "{name}: pad2's status {got:?}"
        );
        let log = if pad2_passes {
            node.logged(name, "status comes back through the router")
                .await
        } else {
            node.logged(
                name,
                "pad2: its status did not come back through the router",
            )
            .await
        };
        let line = log
            .lines()
            .find(|l| l.contains("status comes back") || l.contains("did not come back"))
            .expect("the check's line");
        if pad2_passes {
            assert!(line.contains("pad1") && line.contains("pad2"), "{line}");
            assert!(!log.contains("did not come back"), "{name}:\n{log}");
        } else {
            assert!(
                line.contains("\"node-pad1\""),
                "the certificate unnamed: {line}"
            );
            assert!(
                !log.contains("pad1: its status did not come back"),
                "{name}:\n{log}"
            );
        }
        node.running(name);
    }
    drop(status);
    bounded("close", reader.close()).await.expect("close");
    bounded("router closes", router.close())
        .await
        .expect("close");
    let _ = std::fs::remove_dir_all(&dir);
}
