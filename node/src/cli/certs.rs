//! `tipoff certs`: the field's CA and one certificate per device, for mutual TLS on Zenoh and the
//! certificate-name ACL (`config/zenoh/field-acl.json5`). See README "A field network".

use std::path::PathBuf;

use clap::Args;

use crate::certs::{self, DEFAULT_CA_DAYS, DEFAULT_DEVICE_DAYS, DEFAULT_SANS, Validity};

/// Arguments of `tipoff certs`.
#[derive(Args, Debug)]
pub struct CertsArgs {
    /// Folder to write into (created if missing; existing files are never overwritten).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The CA's name (its certificate's common name), e.g. "myclub-field-ca".
    #[arg(long, value_name = "NAME", required_unless_present = "add")]
    pub ca: Option<String>,
    /// A device (its certificate's common name, the name the ACL knows), e.g. anemometer-1,
    /// range-safety, node-pad1, router, dashboard (repeatable, or several after one flag).
    #[arg(
        long = "device",
        value_name = "NAME",
        num_args = 1..,
        required_unless_present = "add",
        conflicts_with = "add"
    )]
    pub devices: Vec<String>,
    /// Add these devices under the CA already in --out (its ca.pem and ca.key), writing only
    /// their files: a new anemometer without reissuing the field.
    #[arg(
        long = "add",
        value_name = "NAME",
        num_args = 1..,
        conflicts_with_all = ["ca", "ca_days"]
    )]
    pub add: Vec<String>,
    /// Host name or IP address a device is reached at, put in every device certificate
    /// (repeatable) [default: localhost and 127.0.0.1].
    #[arg(long = "san", value_name = "HOST")]
    pub sans: Vec<String>,
    /// Lifetime of the device certificates (days).
    #[arg(long, default_value_t = DEFAULT_DEVICE_DAYS)]
    pub days: u32,
    /// Lifetime of the CA (days).
    #[arg(long = "ca-days", default_value_t = DEFAULT_CA_DAYS)]
    pub ca_days: u32,
    /// First day of validity, YYYY-MM-DD (UTC) [default: an hour ago].
    #[arg(long = "valid-from", value_name = "DATE")]
    pub valid_from: Option<String>,
    /// Print what was written as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tipoff certs`.
pub fn run(a: &CertsArgs) -> anyhow::Result<()> {
    for (flag, d) in [("--days", a.days), ("--ca-days", a.ca_days)] {
        if d == 0 || d > 100 * 365 {
            anyhow::bail!("{flag} must be 1 to 36500 days, got {d}");
        }
    }
    let (ca_validity, device_validity) = match &a.valid_from {
        Some(s) => {
            let start = certs::parse_date(s)?;
            (
                Validity::days_from(start, a.ca_days),
                Validity::days_from(start, a.days),
            )
        }
        None => (
            Validity::days_from_now(a.ca_days),
            Validity::days_from_now(a.days),
        ),
    };
    let sans: Vec<String> = if a.sans.is_empty() {
        DEFAULT_SANS.iter().map(|s| s.to_string()).collect()
    } else {
        a.sans.clone()
    };
    let w = match &a.ca {
        _ if !a.add.is_empty() => certs::add_devices(&a.out, &a.add, &sans, device_validity)?,
        Some(ca) => {
            certs::write_field(&a.out, ca, &a.devices, &sans, ca_validity, device_validity)?
        }
        None => anyhow::bail!("--ca NAME is required (or --add NAME to add a device)"),
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&w)?);
        return Ok(());
    }
    if !a.add.is_empty() {
        println!("under the existing CA (until {}):", w.ca_not_after);
    } else {
        println!(
            "CA {:?} until {}:",
            a.ca.as_deref().unwrap_or(""),
            w.ca_not_after
        );
    }
    println!("  {}  (every device: --tls-ca)", w.ca_cert.display());
    println!(
        "  {}  (0600; signs certificates for any name: keep it OFF the field network)",
        w.ca_key.display()
    );
    println!(
        "devices until {}, host names {}:",
        w.device_not_after,
        w.sans.join(", ")
    );
    for d in &w.devices {
        println!(
            "  {:<16} --tls-cert {}  --tls-key {}  (0600)",
            d.name,
            d.cert.display(),
            d.key.display()
        );
    }
    Ok(())
}
