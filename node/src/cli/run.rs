//! `tipoff run`: the pad node, until SIGINT or SIGTERM; `--demo` adds a synthetic anemometer.
//! `tipoff router` (and `run --mode router` without `--pad`/`--pads`): the field's router only,
//! serving no pad.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use tipoff_msgs::{LaunchAdvice, Topic, WindSample, keys};

use super::common::{ZenohArgs, limits_for, shutdown_signal};
use crate::config::{NodeConfig, ZenohMode, ZenohSettings};
use crate::daemon;
use crate::demo::{SyntheticAnemometer, table_header, table_row};
use crate::transport::zenoh::{self as zt, Role};

/// Where `run` looks for its config unless told.
pub const DEFAULT_CONFIG_PATH: &str = "config/node.toml";
/// Period of the demo anemometer (s).
pub const DEMO_WIND_PERIOD_S: f64 = 0.5;

/// Arguments of `tipoff run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Node config file (TOML); every key is documented in config/node.toml
    /// [default: config/node.toml].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Also run a synthetic gusty anemometer over Zenoh in this process, and print the advice
    /// live as a table.
    #[arg(long)]
    pub demo: bool,
    /// Where `--demo` serves the dashboard (a free port if this one is taken).
    #[arg(long, value_name = "ADDR:PORT", default_value = tipoff_dashboard::DEFAULT_HTTP_ADDR)]
    pub dashboard_http: std::net::SocketAddr,
    /// Serve several pads from this one node, comma-separated (`--pads pad01,pad02,pad03`):
    /// each with its own keys, advisor, flight card and record, all on one Zenoh session;
    /// overrides the config's `pad`/`pads` (Zenoh only).
    #[arg(
        long,
        value_name = "PAD,...",
        value_delimiter = ',',
        conflicts_with = "pad"
    )]
    pub pads: Vec<String>,
    /// Stop after this many seconds (default: run until SIGINT or SIGTERM).
    #[arg(long, value_name = "SECONDS")]
    pub duration_s: Option<f64>,
    /// Record every input and output to one MCAP file per run in this folder (overrides
    /// `[record] dir`); `tipoff replay FILE` re-runs the advisor over it.
    #[arg(long, value_name = "DIR")]
    pub record_dir: Option<PathBuf>,
    /// A folder of motor files (.eng, .rasp, .rse), read recursively at start, beside the
    /// config's `[motors] dirs` (repeatable).
    #[arg(long = "motor-dir", value_name = "DIR")]
    pub motor_dirs: Vec<PathBuf>,
    /// Keep the accepted flight card in this folder (`card-<pad>.json`) and read it back at
    /// start, so a restarted node advises for the day's card (overrides `[flight_card]
    /// state_dir`).
    #[arg(long, value_name = "DIR")]
    pub state_dir: Option<PathBuf>,
    /// Zenoh flags.
    #[command(flatten)]
    pub zenoh: ZenohArgs,
    /// ROS 2 arguments, as `ros2 launch` passes them: `--ros-args -r __ns:=/pad2
    /// -r __node:=tipoff_pad2 -r /tipoff/pad1/wind:=/pad1/wind` (last on the command line).
    #[arg(long = "ros-args", num_args = 0.., allow_hyphen_values = true, value_name = "ARGS")]
    pub ros_args: Option<Vec<String>>,
}

/// Arguments of `tipoff router`.
#[derive(Args, Debug)]
pub struct RouterArgs {
    /// Stop after this many seconds (default: run until SIGINT or SIGTERM).
    #[arg(long, value_name = "SECONDS")]
    pub duration_s: Option<f64>,
    /// Zenoh flags (`--mode` may only be router; `--site` and `--pad` are not used).
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// Runs `tipoff router`: a Zenoh router (with the `--zenoh-config` file's access control, the
/// TLS flags' certificates) and nothing else — no advisor, no pad — until SIGINT or SIGTERM.
pub fn router(args: RouterArgs) -> anyhow::Result<ExitCode> {
    if let Some(m) = args.zenoh.mode
        && m != ZenohMode::Router
    {
        anyhow::bail!("tipoff router: --mode must be router, got {}", m.as_str());
    }
    if args.zenoh.pad.is_some() {
        anyhow::bail!("tipoff router serves no pad: run `tipoff run --pad NAME` for a pad node");
    }
    let mut settings = args.zenoh.settings();
    settings.mode = Some(ZenohMode::Router);
    serve_router(settings, duration(args.duration_s)?)
}

fn duration(d: Option<f64>) -> anyhow::Result<Option<Duration>> {
    match d {
        Some(d) if d.is_finite() && d > 0.0 => Ok(Some(Duration::from_secs_f64(d))),
        Some(d) => anyhow::bail!("--duration-s must be > 0 s, got {d}"),
        None => Ok(None),
    }
}

/// The router of `settings` until the shutdown signal.
fn serve_router(
    mut settings: ZenohSettings,
    duration: Option<Duration>,
) -> anyhow::Result<ExitCode> {
    if settings.listen.is_empty() && settings.config_file.is_none() {
        settings.listen = vec![zt::default_endpoint(&settings).to_string()];
    }
    settings.listen = zt::resolve_ephemeral_ports(&settings.listen)?;
    super::runtime()?.block_on(async move {
        let session = zt::open(&settings, Role::Node).await?;
        let listen = match settings.listen.as_slice() {
            [] => "the --zenoh-config file's endpoints".to_string(),
            l => l.join(", "),
        };
        tracing::info!(
            zid = %session.zid(),
            tls = settings.tls_on(),
            "router listening on {listen}, serving no pad"
        );
        shutdown_signal(duration).await;
        session
            .close()
            .await
            .map_err(|e| anyhow::anyhow!("closing the router session: {e}"))
    })?;
    Ok(ExitCode::SUCCESS)
}

/// Runs `tipoff run`.
pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let router_only = args.zenoh.mode == Some(ZenohMode::Router)
        && args.zenoh.pad.is_none()
        && args.pads.is_empty()
        && !args.demo;
    let config_path = args
        .config
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_CONFIG_PATH));
    if router_only {
        // A router that is only a router (issue 23): no advisor, no pad, no tile. The config
        // is read for its [zenoh] only, and only when given or present.
        let mut settings = if args.config.is_some() || config_path.exists() {
            NodeConfig::from_file(&config_path)
                .with_context(|| format!("reading the node config {}", config_path.display()))?
                .zenoh
        } else {
            ZenohSettings::default()
        };
        settings.apply(&args.zenoh.settings());
        tracing::info!(
            "--mode router without --pad or --pads: a router only, serving no pad \
             (`tipoff router` is the same; give --pad NAME to serve a pad as well)"
        );
        return serve_router(settings, duration(args.duration_s)?);
    }
    let mut config = NodeConfig::from_file(&config_path).with_context(|| {
        format!(
            "reading the node config {}{}",
            config_path.display(),
            if args.config.is_none() {
                " (the default: run from the repo's folder, or give --config FILE)"
            } else {
                ""
            }
        )
    })?;
    if args.zenoh.site.is_some() {
        config.site = args.zenoh.site()?;
    }
    if args.zenoh.pad.is_some() {
        config.pad = args.zenoh.pad()?;
        config.pads.clear();
    }
    if let Some(first) = args.pads.first() {
        config.pad = first.clone();
        config.pads = args.pads.clone();
    }
    config.zenoh.apply(&args.zenoh.settings());
    if let Some(dir) = &args.record_dir {
        config.record.dir = Some(dir.clone());
    }
    config.motor_dirs.extend(args.motor_dirs.iter().cloned());
    if let Some(dir) = &args.state_dir {
        config.flight_card.state_dir = Some(dir.clone());
    }
    if let Some(ros_args) = &args.ros_args {
        config.ros2.apply_ros_args(ros_args, &config.pad)?;
    }
    config
        .check_pads()
        .map_err(|e| anyhow::anyhow!("{}: {e}", config_path.display()))?;
    if args.demo && args.zenoh.listen.is_empty() && config.zenoh.config_file.is_none() {
        // The demo must not collide with a node already on the default port.
        let proto = if config.zenoh.tls_on() { "tls" } else { "tcp" };
        config.zenoh.listen = vec![format!("{proto}/127.0.0.1:0")];
    }
    let duration = duration(args.duration_s)?;
    super::runtime()?.block_on(async move {
        if args.demo {
            demo(config, args.dashboard_http, shutdown_signal(duration)).await
        } else {
            Ok(daemon::run(config, shutdown_signal(duration)).await?)
        }
    })?;
    Ok(ExitCode::SUCCESS)
}

/// The node plus, in the same process, a synthetic anemometer on its own Zenoh session that
/// publishes wind to the node over loopback and prints the advice it receives.
async fn demo(
    config: NodeConfig,
    dashboard_http: std::net::SocketAddr,
    shutdown: impl std::future::Future<Output = ()>,
) -> anyhow::Result<()> {
    let node = daemon::start(&config, daemon::default_options(&config)).await?;
    let client_settings = ZenohSettings {
        mode: Some(ZenohMode::Peer),
        listen: vec![],
        connect: node
            .locators()
            .iter()
            .filter(|l| l.starts_with("tcp/") || l.starts_with("tls/"))
            .cloned()
            .collect(),
        // The demo's anemometer shows the node's own certificate.
        tls_ca: config.zenoh.tls_ca.clone(),
        tls_cert: config.zenoh.tls_cert.clone(),
        tls_key: config.zenoh.tls_key.clone(),
        ..ZenohSettings::default()
    };
    let client = zt::open(&client_settings, Role::Client).await?;
    let wind_key = keys::key(&config.site, &config.pad, Topic::Wind);
    let wind_pub =
        zt::declare_publisher::<WindSample>(&client, wind_key.clone(), config.encoding.wind)
            .await?;
    let advice_sub = client
        .declare_subscriber(keys::key(&config.site, &config.pad, Topic::Advice))
        .await
        .map_err(|e| anyhow::anyhow!("declaring the demo's advice subscriber: {e}"))?;
    if !zt::wait_for_subscriber(&wind_pub, Duration::from_secs(5)).await {
        anyhow::bail!("the demo anemometer found no subscriber on {wind_key} within 5 s");
    }
    let dashboard = start_dashboard(&client, &config, dashboard_http).await?;
    println!("tipoff demo: dashboard at {}", dashboard.url());
    println!(
        "tipoff demo: pad {}/{}, synthetic gusty wind every {DEMO_WIND_PERIOD_S} s (Ctrl-C to stop)",
        config.site, config.pad
    );
    println!("{}", table_header());
    let mut anemometer = SyntheticAnemometer::new(3.5, 270.0);
    let started = tokio::time::Instant::now();
    let mut tick = tokio::time::interval(Duration::from_secs_f64(DEMO_WIND_PERIOD_S));
    let mut last_seq = 0;
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            _ = tick.tick() => {
                let sample = anemometer.sample(started.elapsed().as_secs_f64(), zt::now());
                zt::put(&wind_pub, config.encoding.wind, &sample).await;
            }
            s = advice_sub.recv_async() => {
                let Ok(s) = s else { break };
                match zt::decode_valid_sample::<LaunchAdvice>(&s, config.encoding.advice) {
                    Ok(a) if a.seq != last_seq => {
                        last_seq = a.seq;
                        println!("{}", table_row(&a));
                    }
                    Ok(_) => {}
                    Err(e) => eprintln!("undecodable advice: {e}"),
                }
            }
        }
    }
    drop((wind_pub, advice_sub));
    dashboard.stop().await;
    client
        .close()
        .await
        .map_err(|e| anyhow::anyhow!("closing the demo session: {e}"))?;
    node.stop().await?;
    Ok(())
}

/// The demo's dashboard on the demo client's session, at `http` or, when that is taken, on a
/// free port of the same address.
async fn start_dashboard(
    session: &zenoh::Session,
    config: &NodeConfig,
    http: std::net::SocketAddr,
) -> anyhow::Result<tipoff_dashboard::DashboardHandle> {
    let mut settings = tipoff_dashboard::Settings {
        site: config.site.clone(),
        http,
        limits: limits_for(config),
    };
    match tipoff_dashboard::start(session, &settings, Vec::new()).await {
        Ok(d) => Ok(d),
        Err(tipoff_dashboard::Error::Io { .. }) if http.port() != 0 => {
            settings.http.set_port(0);
            Ok(tipoff_dashboard::start(session, &settings, Vec::new()).await?)
        }
        Err(e) => Err(e.into()),
    }
}
