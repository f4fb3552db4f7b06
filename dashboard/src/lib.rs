//! # tipoff-dashboard
//!
//! The live dashboard of a site: a read-only Zenoh subscriber to every pad's advice, status,
//! preview and wind, served to browsers (a range view, a page per pad, a JSON API and
//! WebSocket pushes) with every asset embedded in the binary. No physics: it shows what the
//! nodes say, and refuses to show GO when what it holds is old or the node has gone quiet.
//!
//! # Layout
//! - [`state`]: what is known of one pad and what it shows (pure; time is an argument).
//! - [`hub`]: every pad of the site, and the latest-value channels the browsers read.
//! - [`subscriber`]: the Zenoh subscribers that feed the hub (never a publisher).
//! - [`server`]: the axum routes and the one function that serves them.
//! - [`foxglove`]: the same topics over the Foxglove WebSocket protocol (a [`Sink`]).
//! - [`start`]: all of it on a given Zenoh session, until [`DashboardHandle::stop`].
//!
//! # Conventions
//! - SI units with the unit in the name; angles in degrees at this edge, as in the messages.
//!   Wind direction is where the wind blows **from**; the launcher leans toward
//!   `tilt_azimuth_deg`, clockwise from north. Tilt is from vertical.
//! - Names, reasons and sources are text from the network: they are serialized as JSON strings
//!   and written by the pages with `textContent`, never as markup.
//! - **NO DATA** when the advice is older than the node's staleness limit
//!   ([`state::Limits::staleness_s`]) or the node has not been heard from within
//!   [`state::Limits::lost_after_s`]; the pages apply the same rule on their own clock, and
//!   when their connection drops. Also at once when the dashboard's own Zenoh session has no
//!   router or peer left (counted every [`TICK`]): then the tiles and the badge say the
//!   dashboard is cut off, not that the node is silent.

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::{Duration, Instant};

use tokio::net::TcpListener;
use tokio::sync::watch;
use tokio::task::JoinHandle;
use tracing::{info, warn};
use zenoh::Session;

pub mod error;
pub mod foxglove;
pub mod https;
pub mod hub;
pub mod server;
pub mod state;
pub mod subscriber;

pub use error::{Error, Result};
pub use hub::{Event, Hub};
pub use state::{FieldOutline, Limits, PadView};
pub use subscriber::Sink;

/// The default HTTP address: loopback only (serve a field's Wi-Fi with `--http 0.0.0.0:8080`).
pub const DEFAULT_HTTP_ADDR: &str = "127.0.0.1:8080";
/// The node's default staleness limit (s), as `[wind] staleness_s` in `config/node.toml`.
pub const DEFAULT_STALENESS_S: f64 = 10.0;
/// A pad not heard from for this long is shown as NO DATA (s); the node's default heartbeat
/// is 1 s, so a killed node shows NO DATA within 1.5 s plus one push.
pub const DEFAULT_LOST_AFTER_S: f64 = 1.5;
/// How often the views are pushed even when nothing arrives (ages grow, losses show).
pub const TICK: Duration = Duration::from_millis(250);

/// What the dashboard serves and how it judges freshness.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The site whose pads are shown.
    pub site: String,
    /// The HTTP address to bind (port 0: any free port).
    pub http: SocketAddr,
    /// Freshness limits.
    pub limits: Limits,
}

impl Settings {
    /// Checks the site name and the limits.
    pub fn validate(&self) -> Result<()> {
        tipoff_msgs::keys::validate_name("site", &self.site)?;
        let check = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::Setting {
                    field,
                    expected: "finite and > 0 s",
                    value: v.to_string(),
                })
            }
        };
        check("staleness_s", self.limits.staleness_s)?;
        check("lost_after_s", self.limits.lost_after_s)?;
        if let Some(l) = self.limits.site_limit_mps
            && !(l.is_finite() && l > 0.0)
        {
            return Err(Error::Setting {
                field: "site_limit_mps",
                expected: "finite and > 0 m/s",
                value: l.to_string(),
            });
        }
        Ok(())
    }
}

/// A running dashboard.
#[derive(Debug)]
pub struct DashboardHandle {
    http: SocketAddr,
    https: bool,
    hub: Arc<Hub>,
    stop: watch::Sender<bool>,
    tasks: Vec<JoinHandle<()>>,
}

impl DashboardHandle {
    /// The address the HTTP server is bound to.
    pub fn http_addr(&self) -> SocketAddr {
        self.http
    }

    /// The URL of the range view.
    pub fn url(&self) -> String {
        let scheme = if self.https { "https" } else { "http" };
        format!("{scheme}://{}/", self.http)
    }

    /// The hub (for tests and other sinks).
    pub fn hub(&self) -> &Arc<Hub> {
        &self.hub
    }

    /// Stops serving and subscribing; every task is awaited.
    pub async fn stop(self) {
        let _ = self.stop.send(true);
        for t in self.tasks {
            if let Err(e) = t.await {
                warn!(error = %e, "a dashboard task failed");
            }
        }
        info!("dashboard stopped");
    }
}

/// Starts the dashboard on `session` (which it only reads from): subscribers, the periodic
/// push, and the HTTP server. `sinks` get every accepted message too (Foxglove).
pub async fn start(
    session: &Session,
    settings: &Settings,
    sinks: Vec<Arc<dyn Sink>>,
) -> Result<DashboardHandle> {
    start_with(session, settings, sinks, None).await
}

/// [`start`], over HTTPS when `https` is given (see [`https::server_config`]).
pub async fn start_with(
    session: &Session,
    settings: &Settings,
    sinks: Vec<Arc<dyn Sink>>,
    https: Option<Arc<tokio_rustls::rustls::ServerConfig>>,
) -> Result<DashboardHandle> {
    settings.validate()?;
    let is_https = https.is_some();
    let scheme = if is_https { "https" } else { "http" };
    let hub = Hub::new(&settings.site, settings.limits)?;
    let listener = TcpListener::bind(settings.http)
        .await
        .map_err(|source| Error::Io {
            what: format!("binding the dashboard's HTTP address {}", settings.http),
            source,
        })?;
    let http = listener.local_addr().map_err(|source| Error::Io {
        what: "reading the bound HTTP address".into(),
        source,
    })?;
    let (routers, peers) = subscriber::link_counts(session).await;
    hub.set_link(routers, peers, Instant::now());
    let (stop_tx, stop_rx) = watch::channel(false);
    let mut tasks = Vec::new();
    tasks.push(subscriber::spawn(session, Arc::clone(&hub), sinks, stop_rx.clone()).await?);
    {
        let hub = Arc::clone(&hub);
        let mut stop = stop_rx.clone();
        let session = session.clone();
        tasks.push(tokio::spawn(async move {
            let mut tick = tokio::time::interval(TICK);
            tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
            loop {
                tokio::select! {
                    _ = stop.changed() => break,
                    _ = tick.tick() => {
                        let (routers, peers) = subscriber::link_counts(&session).await;
                        hub.set_link(routers, peers, Instant::now());
                        hub.publish(Instant::now());
                    }
                }
            }
        }));
    }
    {
        let app = server::router(Arc::clone(&hub), stop_rx.clone());
        let mut stop = stop_rx.clone();
        let shutdown = async move {
            let _ = stop.changed().await;
        };
        tasks.push(tokio::spawn(async move {
            if let Err(e) = server::serve(listener, app, https, shutdown).await {
                warn!(error = %e, "the dashboard's HTTP server failed");
            }
        }));
    }
    info!(url = %format!("{scheme}://{http}/"), site = %settings.site, "dashboard serving");
    Ok(DashboardHandle {
        http,
        https: is_https,
        hub,
        stop: stop_tx,
        tasks,
    })
}
