//! `tipoff dashboard`: the live dashboard of a site (crate `tipoff-dashboard`), on a Zenoh
//! session of its own that only subscribes, until SIGINT or SIGTERM.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use std::sync::Arc;

use anyhow::Context;
use clap::Args;
use tipoff_dashboard::Sink;
use tipoff_dashboard::foxglove::FoxgloveServer;
use tipoff_dashboard::{
    DEFAULT_HTTP_ADDR, DEFAULT_LOST_AFTER_S, DEFAULT_STALENESS_S, Limits, Settings,
};

use super::common::{ZenohArgs, limits_for, shutdown_signal};
use crate::config::{DEFAULT_SITE, NodeConfig};
use crate::transport::zenoh::{self as zt, Role};

/// Arguments of `tipoff dashboard`.
#[derive(Args, Debug)]
pub struct DashboardArgs {
    /// Address of the web dashboard. Loopback by default; `0.0.0.0:8080` serves every network
    /// of the machine (a field's Wi-Fi).
    #[arg(long, value_name = "ADDR:PORT", default_value = DEFAULT_HTTP_ADDR)]
    pub http: SocketAddr,
    /// Also serve the same topics over the Foxglove WebSocket protocol here, e.g.
    /// 127.0.0.1:8765 (off unless given).
    #[arg(long, value_name = "ADDR:PORT")]
    pub foxglove: Option<SocketAddr>,
    /// The nodes' config (TOML): the site, the staleness limit, the heartbeat and the site wind
    /// limit are read from it (its zenoh section is the node's, not used here).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Advice older than this is NO DATA (s) [default: the config's `wind.staleness_s`, else 10].
    #[arg(long, value_name = "SECONDS")]
    pub staleness_s: Option<f64>,
    /// A pad not heard from for this long is NO DATA (s) [default: 1.5 × the config's heartbeat,
    /// at least 1.5].
    #[arg(long, value_name = "SECONDS")]
    pub lost_after_s: Option<f64>,
    /// The dashboard's own site wind limit (m/s) [default: the config's
    /// `limits.site_wind_limit_mps`, else none]: a GO past it is shown NO-GO. The gauges draw
    /// the limit each node says it applies (its status), this one only for a node that does not.
    #[arg(long, value_name = "MPS")]
    pub site_limit_mps: Option<f64>,
    /// Serve HTTPS, with the certificate and key of --tls-cert and --tls-key (the dashboard's
    /// from `tipoff certs`, its --san the address phones browse to; they must trust the field's
    /// ca.pem).
    #[arg(long)]
    pub https: bool,
    /// Stop after this many seconds (default: until SIGINT or SIGTERM).
    #[arg(long, value_name = "SECONDS")]
    pub duration_s: Option<f64>,
    /// Zenoh flags (`--pad` is refused: the dashboard shows every pad of the site).
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// The settings the flags and the config say.
pub fn settings(args: &DashboardArgs) -> anyhow::Result<Settings> {
    if args.zenoh.pad.is_some() {
        anyhow::bail!("--pad: the dashboard shows every pad of the site; give --site only");
    }
    let config = match &args.config {
        Some(path) => Some(
            NodeConfig::from_file(path)
                .with_context(|| format!("reading the node config {}", path.display()))?,
        ),
        None => None,
    };
    let mut limits = match &config {
        Some(c) => limits_for(c),
        None => Limits {
            staleness_s: DEFAULT_STALENESS_S,
            lost_after_s: DEFAULT_LOST_AFTER_S,
            site_limit_mps: None,
        },
    };
    if let Some(s) = args.staleness_s {
        limits.staleness_s = s;
    }
    if let Some(l) = args.lost_after_s {
        limits.lost_after_s = l;
    }
    if let Some(m) = args.site_limit_mps {
        limits.site_limit_mps = Some(m);
    }
    let site = match (&args.zenoh.site, &config) {
        (Some(_), _) => args.zenoh.site()?,
        (None, Some(c)) => c.site.clone(),
        (None, None) => DEFAULT_SITE.to_string(),
    };
    let settings = Settings {
        site,
        http: args.http,
        limits,
    };
    settings.validate()?;
    Ok(settings)
}

/// Runs `tipoff dashboard`.
pub fn run(args: DashboardArgs) -> anyhow::Result<ExitCode> {
    let settings = settings(&args)?;
    if let Some(d) = args.duration_s
        && !(d.is_finite() && d > 0.0)
    {
        anyhow::bail!("--duration-s must be > 0 s, got {d}");
    }
    let duration = args.duration_s.map(Duration::from_secs_f64);
    let https = if args.https {
        let (Some(cert), Some(key)) = (&args.zenoh.tls_cert, &args.zenoh.tls_key) else {
            anyhow::bail!("--https needs --tls-cert and --tls-key (the dashboard's certificate)");
        };
        Some(tipoff_dashboard::https::server_config(cert, key)?)
    } else {
        None
    };
    super::runtime()?.block_on(async move {
        let session = zt::open_retrying(&args.zenoh.settings(), Role::Client).await?;
        let foxglove = match args.foxglove {
            Some(addr) => Some(FoxgloveServer::start(addr).await?),
            None => None,
        };
        let sinks: Vec<Arc<dyn Sink>> = foxglove
            .iter()
            .map(|f| Arc::clone(f) as Arc<dyn Sink>)
            .collect();
        let dash = tipoff_dashboard::start_with(&session, &settings, sinks, https).await?;
        println!(
            "tipoff dashboard: site {}, {} (Ctrl-C to stop)",
            settings.site,
            dash.url()
        );
        if let (Some(f), Some(addr)) = (&foxglove, args.foxglove) {
            println!(
                "tipoff dashboard: Foxglove WebSocket at ws://{}:{}",
                addr.ip(),
                f.port()
            );
        }
        shutdown_signal(duration).await;
        dash.stop().await;
        if let Some(f) = foxglove {
            f.stop().await;
        }
        session
            .close()
            .await
            .map_err(|e| anyhow::anyhow!("closing the dashboard's session: {e}"))?;
        anyhow::Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}
