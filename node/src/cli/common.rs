//! The zenoh flags every node command takes, as in the zenoh examples' `CommonArgs`: mode,
//! endpoints, a json5 file, and mutual TLS (`--tls-ca`, `--tls-cert`, `--tls-key`).

use std::path::PathBuf;

use clap::Args;

use crate::config::{DEFAULT_PAD, DEFAULT_SITE, ZenohMode, ZenohSettings};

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
