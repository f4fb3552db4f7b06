//! What several commands share: the zenoh flags every node command takes, as in the zenoh
//! examples' `CommonArgs` (mode, endpoints, a json5 file, and mutual TLS: `--tls-ca`,
//! `--tls-cert`, `--tls-key`); the shutdown signal of every long-running command; and the
//! dashboard's view of a node config (`run --demo` and `dashboard` both serve it).

use std::path::PathBuf;
use std::time::Duration;

use clap::Args;
use tipoff_dashboard::{DEFAULT_LOST_AFTER_S, Limits};
use tipoff_msgs::Encoding;
use tracing::info;

use crate::config::{DEFAULT_PAD, DEFAULT_SITE, NodeConfig, ZenohMode, ZenohSettings};

/// Zenoh connection flags, and the site and pad that name the keys.
#[derive(Args, Debug, Clone, Default)]
pub struct ZenohArgs {
    /// Zenoh session mode.
    #[arg(short = 'm', long, value_enum)]
    pub mode: Option<ZenohMode>,
    /// Endpoint to listen on, e.g. tcp/127.0.0.1:7447 (repeatable).
    #[arg(short = 'l', long = "listen", value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// Endpoint to connect to, e.g. tcp/127.0.0.1:7447 (repeatable).
    #[arg(short = 'e', long = "connect", value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// A zenoh json5 config file; the flags above override it.
    #[arg(long = "zenoh-config", value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// Turn multicast scouting on (off by default).
    #[arg(long)]
    pub scout: bool,
    /// Mutual TLS: the field CA's certificate (PEM); with --tls-cert and --tls-key the default
    /// endpoints become tls/127.0.0.1:7447 and every peer must show a certificate it signed.
    #[arg(long = "tls-ca", value_name = "FILE")]
    pub tls_ca: Option<PathBuf>,
    /// Mutual TLS: this device's certificate (PEM), its common name the name the ACL knows.
    #[arg(long = "tls-cert", value_name = "FILE")]
    pub tls_cert: Option<PathBuf>,
    /// Mutual TLS: this device's private key (PEM).
    #[arg(long = "tls-key", value_name = "FILE")]
    pub tls_key: Option<PathBuf>,
    /// Site name (key chunk) [default: the config's, else "field"].
    #[arg(long)]
    pub site: Option<String>,
    /// Pad name (key chunk) [default: the config's, else "pad1"].
    #[arg(long)]
    pub pad: Option<String>,
}

impl ZenohArgs {
    /// The flags as zenoh settings (what was not given stays unset).
    pub fn settings(&self) -> ZenohSettings {
        ZenohSettings {
            mode: self.mode,
            listen: self.listen.clone(),
            connect: self.connect.clone(),
            config_file: self.zenoh_config.clone(),
            scouting: self.scout,
            tls_ca: self.tls_ca.clone(),
            tls_cert: self.tls_cert.clone(),
            tls_key: self.tls_key.clone(),
        }
    }

    /// The site, validated.
    pub fn site(&self) -> anyhow::Result<String> {
        let s = self.site.clone().unwrap_or_else(|| DEFAULT_SITE.into());
        tipoff_msgs::keys::validate_name("site", &s)?;
        Ok(s)
    }

    /// The pad, validated.
    pub fn pad(&self) -> anyhow::Result<String> {
        let p = self.pad.clone().unwrap_or_else(|| DEFAULT_PAD.into());
        tipoff_msgs::keys::validate_name("pad", &p)?;
        Ok(p)
    }
}

/// Resolves on SIGINT, SIGTERM, or after `duration`.
pub async fn shutdown_signal(duration: Option<Duration>) {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    let timer = async {
        match duration {
            Some(d) => tokio::time::sleep(d).await,
            None => std::future::pending::<()>().await,
        }
    };
    tokio::select! {
        _ = ctrl_c => info!("SIGINT received"),
        _ = term => info!("SIGTERM received"),
        _ = timer => info!("duration elapsed"),
    }
}

/// The dashboard's limits for nodes run with `config`.
pub fn limits_for(config: &NodeConfig) -> Limits {
    Limits {
        staleness_s: config.wind.staleness_s,
        lost_after_s: (1.5 * config.publish.heartbeat_s).max(DEFAULT_LOST_AFTER_S),
        site_limit_mps: Some(config.limits.site_wind_limit_mps),
    }
}

/// `--encoding json|cdr`, the payload encoding of the commands that publish or read.
pub fn parse_encoding(s: &str) -> Result<Encoding, String> {
    match s {
        "json" => Ok(Encoding::Json),
        "cdr" => Ok(Encoding::Cdr),
        _ => Err(format!("encoding must be json or cdr, got {s:?}")),
    }
}
