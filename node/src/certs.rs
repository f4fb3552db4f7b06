//! The field's certificates: one CA, and per device a certificate whose common name is the
//! device's name (what the Zenoh ACL's `cert_common_names` match, `config/zenoh/field-acl.json5`)
//! and its private key. `tipoff certs` writes them; the tests make theirs with the same calls.
//!
//! Keys are ECDSA P-256 (rcgen's default, through ring: the crypto zenoh's rustls already uses).
//! Every device certificate can serve both ends of a link (extended key usage server and client
//! authentication) and names the `sans` host names and addresses, so the device that listens
//! (the field's router, a node in peer mode) is checked against the address it is reached at.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

use rcgen::{
    BasicConstraints, CertificateParams, DistinguishedName, DnType, ExtendedKeyUsagePurpose, IsCa,
    Issuer, KeyPair, KeyUsagePurpose,
};
use time::{Duration, OffsetDateTime};

use crate::error::{Error, Result};

/// Default lifetime of the CA (days): five years, a club's field network outlives a season.
pub const DEFAULT_CA_DAYS: u32 = 5 * 365 + 1;
/// Default lifetime of a device certificate (days): 397, the longest browsers accept for a
/// server certificate (the dashboard over HTTPS), reissued once a year.
pub const DEFAULT_DEVICE_DAYS: u32 = 397;
/// Host names and addresses a device certificate carries unless told (`--san`).
pub const DEFAULT_SANS: [&str; 2] = ["localhost", "127.0.0.1"];
/// The CA's private key file in the output folder. Whoever has it can make a certificate for
/// any name: keep it off the field network.
pub const CA_KEY_FILE: &str = "ca.key";
/// The CA's certificate file in the output folder (every device needs it).
pub const CA_CERT_FILE: &str = "ca.pem";
/// The longest device or CA name (bytes); X.509 allows 64 for a common name.
pub const MAX_NAME_LEN: usize = 64;
/// Clock skew allowed for: certificates are valid from this long before they are made.
const BACKDATE: Duration = Duration::hours(1);

/// When a certificate is valid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Validity {
    /// First instant it is valid.
    pub not_before: OffsetDateTime,
    /// Last instant it is valid.
    pub not_after: OffsetDateTime,
}

impl Validity {
    /// `days` from an hour ago (the hour for devices whose clocks are a little behind).
    pub fn days_from_now(days: u32) -> Self {
        Self::days_from(OffsetDateTime::now_utc() - BACKDATE, days)
    }

    /// `days` from `start`.
    pub fn days_from(start: OffsetDateTime, days: u32) -> Self {
        Validity {
            not_before: start,
            not_after: start + Duration::days(i64::from(days)),
        }
    }
}

/// Parses `YYYY-MM-DD` as midnight UTC of that day.
pub fn parse_date(s: &str) -> Result<OffsetDateTime> {
    let bad = || Error::Certs(format!("--valid-from must be YYYY-MM-DD, got {s:?}"));
    let parts: Vec<&str> = s.split('-').collect();
    let [y, m, d] = parts.as_slice() else {
        return Err(bad());
    };
    let (y, m, d): (i32, u8, u8) = (
        y.parse().map_err(|_| bad())?,
        m.parse().map_err(|_| bad())?,
        d.parse().map_err(|_| bad())?,
    );
    let month = time::Month::try_from(m).map_err(|_| bad())?;
    let date = time::Date::from_calendar_date(y, month, d).map_err(|_| bad())?;
    Ok(date.midnight().assume_utc())
}

/// Checks a device or CA name: 1 to 64 bytes of letters, digits, `.`, `_` and `-`, not starting
/// with `.` or `-` (it is a file name too), and not `ca` (the CA's own files).
pub fn validate_name(what: &str, name: &str) -> Result<()> {
    let ok_chars = name
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-'));
    if name.is_empty()
        || name.len() > MAX_NAME_LEN
        || !ok_chars
        || name.starts_with(['.', '-'])
        || (what == "device" && name.eq_ignore_ascii_case("ca"))
    {
        return Err(Error::Certs(format!(
            "{what} name must be 1 to {MAX_NAME_LEN} letters, digits, '.', '_' or '-', not \
             starting with '.' or '-'{}, got {:?}",
            if what == "device" {
                " and not \"ca\""
            } else {
                ""
            },
            name
        )));
    }
    Ok(())
}

/// A certificate and its private key, PEM.
#[derive(Clone, Debug)]
pub struct Issued {
    /// The certificate (PEM).
    pub cert_pem: String,
    /// Its private key (PKCS#8 PEM).
    pub key_pem: String,
}

/// A certificate authority: its certificate and the key that signs device certificates.
pub struct Ca {
    issuer: Issuer<'static, KeyPair>,
    cert_pem: String,
    key_pem: String,
    name: String,
}

impl std::fmt::Debug for Ca {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ca")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

fn rcgen_err(doing: &str) -> impl Fn(rcgen::Error) -> Error + '_ {
    move |e| Error::Certs(format!("{doing}: {e}"))
}

fn dn(common_name: &str) -> DistinguishedName {
    let mut dn = DistinguishedName::new();
    dn.push(DnType::CommonName, common_name);
    dn
}

impl Ca {
    /// A new CA named `name` (its common name), valid for `validity`, that may sign device
    /// certificates only (path length 0).
    pub fn new(name: &str, validity: Validity) -> Result<Self> {
        validate_name("CA", name)?;
        let key = KeyPair::generate().map_err(rcgen_err("making the CA key"))?;
        let mut params = CertificateParams::default();
        params.distinguished_name = dn(name);
        params.is_ca = IsCa::Ca(BasicConstraints::Constrained(0));
        params.key_usages = vec![
            KeyUsagePurpose::KeyCertSign,
            KeyUsagePurpose::CrlSign,
            KeyUsagePurpose::DigitalSignature,
        ];
        params.not_before = validity.not_before;
        params.not_after = validity.not_after;
        let cert = params
            .self_signed(&key)
            .map_err(rcgen_err("signing the CA certificate"))?;
        let key_pem = key.serialize_pem();
        Ok(Ca {
            issuer: Issuer::new(params, key),
            cert_pem: cert.pem(),
            key_pem,
            name: name.into(),
        })
    }

    /// The CA's certificate (PEM): every device's `--tls-ca`.
    pub fn cert_pem(&self) -> &str {
        &self.cert_pem
    }

    /// The CA's private key (PEM).
    pub fn key_pem(&self) -> &str {
        &self.key_pem
    }

    /// The CA's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A certificate for the device `name` (its common name) carrying `sans` (host names, or
    /// IP addresses), valid for `validity`, with a new key.
    pub fn issue(&self, name: &str, sans: &[String], validity: Validity) -> Result<Issued> {
        validate_name("device", name)?;
        let key = KeyPair::generate().map_err(rcgen_err("making a device key"))?;
        let mut params = CertificateParams::new(sans.to_vec())
            .map_err(|e| Error::Certs(format!("--san {sans:?}: {e}")))?;
        params.distinguished_name = dn(name);
        params.is_ca = IsCa::ExplicitNoCa;
        params.key_usages = vec![KeyUsagePurpose::DigitalSignature];
        params.extended_key_usages = vec![
            ExtendedKeyUsagePurpose::ServerAuth,
            ExtendedKeyUsagePurpose::ClientAuth,
        ];
        params.use_authority_key_identifier_extension = true;
        params.not_before = validity.not_before;
        params.not_after = validity.not_after;
        let cert = params
            .signed_by(&key, &self.issuer)
            .map_err(rcgen_err(name))?;
        Ok(Issued {
            cert_pem: cert.pem(),
            key_pem: key.serialize_pem(),
        })
    }
}

/// What [`write_field`] wrote.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Written {
    /// The CA's certificate.
    pub ca_cert: PathBuf,
    /// The CA's private key (mode 0600).
    pub ca_key: PathBuf,
    /// Per device: name, certificate, key (mode 0600).
    pub devices: Vec<WrittenDevice>,
    /// Host names and addresses in every device certificate.
    pub sans: Vec<String>,
    /// Last day of the CA (RFC 3339).
    pub ca_not_after: String,
    /// Last day of the device certificates (RFC 3339).
    pub device_not_after: String,
}

/// One device's files.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WrittenDevice {
    /// Device name (the certificate's common name).
    pub name: String,
    /// `DIR/<name>.pem`.
    pub cert: PathBuf,
    /// `DIR/<name>.key` (mode 0600).
    pub key: PathBuf,
}

/// Writes `contents` to a new file `path` (an existing one is not overwritten), mode `mode` on
/// Unix.
fn write_new(path: &Path, contents: &str, mode: u32) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut opts = OpenOptions::new();
    opts.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.mode(mode);
    }
    #[cfg(not(unix))]
    let _ = mode;
    let mut f = opts.open(path).map_err(io)?;
    f.write_all(contents.as_bytes()).map_err(io)?;
    f.sync_all().map_err(io)
}

fn rfc3339(t: OffsetDateTime) -> String {
    t.format(&time::format_description::well_known::Rfc3339)
        .unwrap_or_else(|_| t.to_string())
}

/// Makes a CA named `ca_name` and a certificate per device in `out` (created if missing):
/// `ca.pem`, `ca.key` (0600), and `<device>.pem`, `<device>.key` (0600). Refuses to overwrite
/// any file: a new CA would orphan every certificate the old one signed.
pub fn write_field(
    out: &Path,
    ca_name: &str,
    devices: &[String],
    sans: &[String],
    ca_validity: Validity,
    device_validity: Validity,
) -> Result<Written> {
    if devices.is_empty() {
        return Err(Error::Certs("give at least one --device NAME".into()));
    }
    for (i, d) in devices.iter().enumerate() {
        validate_name("device", d)?;
        if devices[..i].contains(d) {
            return Err(Error::Certs(format!("device {d:?} given twice")));
        }
    }
    if device_validity.not_after > ca_validity.not_after {
        return Err(Error::Certs(format!(
            "device certificates would outlive the CA ({} > {}): shorten --days or lengthen \
             --ca-days",
            rfc3339(device_validity.not_after),
            rfc3339(ca_validity.not_after)
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::Io {
        path: out.to_path_buf(),
        message: e.to_string(),
    })?;
    let ca_cert = out.join(CA_CERT_FILE);
    let ca_key = out.join(CA_KEY_FILE);
    let mut targets = vec![ca_cert.clone(), ca_key.clone()];
    for d in devices {
        targets.push(out.join(format!("{d}.pem")));
        targets.push(out.join(format!("{d}.key")));
    }
    if let Some(existing) = targets.iter().find(|p| p.exists()) {
        return Err(Error::Certs(format!(
            "{} exists: not overwritten (a new CA orphans every certificate the old one \
             signed); choose another --out, or remove the folder to reissue the whole field",
            existing.display()
        )));
    }
    let ca = Ca::new(ca_name, ca_validity)?;
    let issued = devices
        .iter()
        .map(|d| ca.issue(d, sans, device_validity))
        .collect::<Result<Vec<_>>>()?;
    write_new(&ca_cert, ca.cert_pem(), 0o644)?;
    write_new(&ca_key, ca.key_pem(), 0o600)?;
    let mut written = Vec::new();
    for (d, i) in devices.iter().zip(issued) {
        let cert = out.join(format!("{d}.pem"));
        let key = out.join(format!("{d}.key"));
        write_new(&cert, &i.cert_pem, 0o644)?;
        write_new(&key, &i.key_pem, 0o600)?;
        written.push(WrittenDevice {
            name: d.clone(),
            cert,
            key,
        });
    }
    Ok(Written {
        ca_cert,
        ca_key,
        devices: written,
        sans: sans.to_vec(),
        ca_not_after: rfc3339(ca_validity.not_after),
        device_not_after: rfc3339(device_validity.not_after),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_checked() {
        for good in ["anemometer-1", "node-pad1", "range-safety", "a.b_c"] {
            validate_name("device", good).expect(good);
        }
        for bad in [
            "",
            "ca",
            "CA",
            "../x",
            "a/b",
            "-x",
            ".x",
            "with space",
            &"x".repeat(65),
        ] {
            let e = validate_name("device", bad).expect_err(bad).to_string();
            assert!(e.contains("device name"), "{e}");
        }
    }

    #[test]
    fn dates_parse_or_are_named() {
        let t = parse_date("2020-02-29").expect("a leap day");
        assert_eq!((t.year(), t.month() as u8, t.day()), (2020, 2, 29));
        for bad in ["2021-02-29", "2020-13-01", "20200101", "x-y-z"] {
            let e = parse_date(bad).expect_err(bad).to_string();
            assert!(e.contains(bad), "{e}");
        }
    }

    #[test]
    fn field_written_with_private_keys_0600_and_never_overwritten() {
        let dir = std::env::temp_dir().join(format!("tipoff-certs-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let sans: Vec<String> = DEFAULT_SANS.iter().map(|s| s.to_string()).collect();
        let w = write_field(
            &dir,
            "field-ca",
            &["anemometer-1".into(), "node-pad1".into()],
            &sans,
            Validity::days_from_now(DEFAULT_CA_DAYS),
            Validity::days_from_now(DEFAULT_DEVICE_DAYS),
        )
        .expect("written");
        assert_eq!(w.devices.len(), 2);
        for p in [&w.ca_cert, &w.devices[0].cert] {
            let text = std::fs::read_to_string(p).expect("cert");
            assert!(text.starts_with("-----BEGIN CERTIFICATE-----"), "{text}");
        }
        #[cfg(unix)]
        for p in [&w.ca_key, &w.devices[0].key, &w.devices[1].key] {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(p).expect("key").permissions().mode() & 0o777;
            assert_eq!(mode, 0o600, "{}", p.display());
        }
        let again = write_field(
            &dir,
            "field-ca",
            &["anemometer-2".into()],
            &sans,
            Validity::days_from_now(DEFAULT_CA_DAYS),
            Validity::days_from_now(DEFAULT_DEVICE_DAYS),
        )
        .expect_err("ca.pem exists")
        .to_string();
        assert!(again.contains("ca.pem exists"), "{again}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn devices_may_not_outlive_the_ca() {
        let e = write_field(
            &std::env::temp_dir().join("tipoff-certs-never-written"),
            "field-ca",
            &["x".into()],
            &[],
            Validity::days_from_now(10),
            Validity::days_from_now(20),
        )
        .expect_err("outlives")
        .to_string();
        assert!(e.contains("outlive the CA"), "{e}");
    }
}
