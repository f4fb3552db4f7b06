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

    /// The CA that `tipoff certs` wrote before: its certificate `cert_pem` and private key
    /// `key_pem`, checked to belong together and to be a CA's, with its lifetime (device
    /// certificates it signs must not outlive it). `what` names the files in errors.
    pub fn load(cert_pem: &str, key_pem: &str, what: &str) -> Result<(Self, Validity)> {
        let key = KeyPair::from_pem(key_pem)
            .map_err(|e| Error::Certs(format!("{what}: the CA key does not parse: {e}")))?;
        let info = CertInfo::from_pem(cert_pem, what)?;
        if !info.is_ca {
            return Err(Error::Certs(format!(
                "{what}: {:?} is not a CA certificate",
                info.common_name
            )));
        }
        if info.public_key_raw.as_slice() != key.public_key_raw() {
            return Err(Error::Certs(format!(
                "{what}: the CA key is not the key of the CA certificate {:?}",
                info.common_name
            )));
        }
        let issuer = Issuer::from_ca_cert_pem(cert_pem, key)
            .map_err(|e| Error::Certs(format!("{what}: reading the CA certificate: {e}")))?;
        let ca = Ca {
            issuer,
            cert_pem: cert_pem.to_string(),
            key_pem: key_pem.to_string(),
            name: info.common_name.clone(),
        };
        Ok((ca, info.validity))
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

/// What a certificate says about itself (read with x509-parser).
#[derive(Clone, Debug)]
pub struct CertInfo {
    /// The subject's common name (a device's name; empty when it has none).
    pub common_name: String,
    /// When it is valid.
    pub validity: Validity,
    /// Whether it is a CA's (basic constraints CA).
    pub is_ca: bool,
    /// Its public key (the subject public key bit string).
    pub public_key_raw: Vec<u8>,
}

impl CertInfo {
    /// The first certificate of the PEM text `pem`; `what` names it in errors.
    pub fn from_pem(pem: &str, what: &str) -> Result<Self> {
        let bad = |e: String| Error::Certs(format!("{what}: not a PEM certificate: {e}"));
        let (_, pem) =
            x509_parser::pem::parse_x509_pem(pem.as_bytes()).map_err(|e| bad(e.to_string()))?;
        let cert = pem.parse_x509().map_err(|e| bad(e.to_string()))?;
        let common_name = cert
            .subject()
            .iter_common_name()
            .next()
            .and_then(|cn| cn.as_str().ok())
            .unwrap_or_default()
            .to_string();
        let is_ca = cert
            .basic_constraints()
            .ok()
            .flatten()
            .is_some_and(|b| b.value.ca);
        Ok(CertInfo {
            common_name,
            validity: Validity {
                not_before: cert.validity().not_before.to_datetime(),
                not_after: cert.validity().not_after.to_datetime(),
            },
            is_ca,
            public_key_raw: cert.public_key().subject_public_key.data.to_vec(),
        })
    }

    /// [`CertInfo::from_pem`] of the file `path`.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_pem(&text, &path.display().to_string())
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
    check_devices(devices)?;
    check_lifetimes(ca_validity, device_validity)?;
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
             signed); to add a device under the existing CA: tipoff certs --out {} --add NAME; \
             to reissue the whole field, choose another --out",
            existing.display(),
            out.display()
        )));
    }
    // A bad --san is refused before anything is written.
    CertificateParams::new(sans.to_vec())
        .map_err(|e| Error::Certs(format!("--san {sans:?}: {e}")))?;
    let ca = Ca::new(ca_name, ca_validity)?;
    write_new(&ca_cert, ca.cert_pem(), 0o644)?;
    write_new(&ca_key, ca.key_pem(), 0o600)?;
    let written = issue_devices(out, &ca, devices, sans, device_validity)?;
    Ok(Written {
        ca_cert,
        ca_key,
        devices: written,
        sans: sans.to_vec(),
        ca_not_after: rfc3339(ca_validity.not_after),
        device_not_after: rfc3339(device_validity.not_after),
    })
}

/// Adds a certificate per device in `out` under the CA already there (`ca.pem`, `ca.key`, as
/// [`write_field`] wrote them): a fifth anemometer without reissuing the field. Refuses a device
/// whose files exist (nothing is overwritten, nothing written then), and device certificates
/// that would outlive the CA.
pub fn add_devices(
    out: &Path,
    devices: &[String],
    sans: &[String],
    device_validity: Validity,
) -> Result<Written> {
    check_devices(devices)?;
    let ca_cert = out.join(CA_CERT_FILE);
    let ca_key = out.join(CA_KEY_FILE);
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| {
            Error::Certs(format!(
                "{}: {e} (--add signs with the CA `tipoff certs --out {}` wrote there)",
                p.display(),
                out.display()
            ))
        })
    };
    let (ca, ca_validity) = Ca::load(
        &read(&ca_cert)?,
        &read(&ca_key)?,
        &format!("{} and {}", ca_cert.display(), ca_key.display()),
    )?;
    check_lifetimes(ca_validity, device_validity)?;
    let existing: Vec<String> = devices
        .iter()
        .flat_map(|d| [out.join(format!("{d}.pem")), out.join(format!("{d}.key"))])
        .filter(|p| p.exists())
        .map(|p| p.display().to_string())
        .collect();
    if !existing.is_empty() {
        return Err(Error::Certs(format!(
            "{} exist{}: not overwritten (nothing written); remove a device's files to reissue it",
            existing.join(", "),
            if existing.len() == 1 { "s" } else { "" }
        )));
    }
    let written = issue_devices(out, &ca, devices, sans, device_validity)?;
    Ok(Written {
        ca_cert,
        ca_key,
        devices: written,
        sans: sans.to_vec(),
        ca_not_after: rfc3339(ca_validity.not_after),
        device_not_after: rfc3339(device_validity.not_after),
    })
}

fn check_devices(devices: &[String]) -> Result<()> {
    if devices.is_empty() {
        return Err(Error::Certs("give at least one --device NAME".into()));
    }
    for (i, d) in devices.iter().enumerate() {
        validate_name("device", d)?;
        if devices[..i].contains(d) {
            return Err(Error::Certs(format!("device {d:?} given twice")));
        }
    }
    Ok(())
}

fn check_lifetimes(ca_validity: Validity, device_validity: Validity) -> Result<()> {
    if device_validity.not_after > ca_validity.not_after {
        return Err(Error::Certs(format!(
            "device certificates would outlive the CA ({} > {}): shorten --days or lengthen \
             --ca-days",
            rfc3339(device_validity.not_after),
            rfc3339(ca_validity.not_after)
        )));
    }
    Ok(())
}

/// Issues every device's certificate, then writes them all (`<name>.pem`, `<name>.key` 0600).
fn issue_devices(
    out: &Path,
    ca: &Ca,
    devices: &[String],
    sans: &[String],
    validity: Validity,
) -> Result<Vec<WrittenDevice>> {
    let issued = devices
        .iter()
        .map(|d| ca.issue(d, sans, validity))
        .collect::<Result<Vec<_>>>()?;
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
    Ok(written)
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
    fn added_devices_are_signed_by_the_existing_ca_and_nothing_is_overwritten() {
        let dir = std::env::temp_dir().join(format!("tipoff-certs-add-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let sans: Vec<String> = DEFAULT_SANS.iter().map(|s| s.to_string()).collect();
        let first = write_field(
            &dir,
            "myclub-field-ca",
            &["anemometer-1".into()],
            &sans,
            Validity::days_from_now(DEFAULT_CA_DAYS),
            Validity::days_from_now(DEFAULT_DEVICE_DAYS),
        )
        .expect("the field");
        let ca_before = std::fs::read(&first.ca_cert).expect("ca.pem");
        let anem1_before = std::fs::read(&first.devices[0].cert).expect("anemometer-1.pem");
        let added = add_devices(
            &dir,
            &["anemometer-5".into()],
            &sans,
            Validity::days_from_now(DEFAULT_DEVICE_DAYS),
        )
        .expect("added");
        assert_eq!(added.devices.len(), 1);
        // X.509 keeps whole seconds.
        assert_eq!(added.ca_not_after[..19], first.ca_not_after[..19]);
        // The CA and the first device are as they were; the new one is the CA's.
        assert_eq!(std::fs::read(&first.ca_cert).expect("ca.pem"), ca_before);
        assert_eq!(
            std::fs::read(&first.devices[0].cert).expect("pem"),
            anem1_before
        );
        let ca_pem = String::from_utf8(ca_before).expect("utf-8");
        let ca_der = x509_parser::pem::parse_x509_pem(ca_pem.as_bytes())
            .expect("pem")
            .1;
        let ca_cert = ca_der.parse_x509().expect("ca");
        let text = std::fs::read_to_string(&added.devices[0].cert).expect("new pem");
        let new_der = x509_parser::pem::parse_x509_pem(text.as_bytes())
            .expect("pem")
            .1;
        let new_cert = new_der.parse_x509().expect("cert");
        new_cert
            .verify_signature(Some(ca_cert.public_key()))
            .expect("the existing CA signed anemometer-5");
        let info = CertInfo::from_pem(&text, "anemometer-5.pem").expect("info");
        assert_eq!(info.common_name, "anemometer-5");
        assert!(!info.is_ca);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&added.devices[0].key)
                .expect("key")
                .permissions()
                .mode()
                & 0o777;
            assert_eq!(mode, 0o600);
        }
        // Adding an existing name again writes nothing and names the file.
        let e = add_devices(
            &dir,
            &["anemometer-6".into(), "anemometer-1".into()],
            &sans,
            Validity::days_from_now(DEFAULT_DEVICE_DAYS),
        )
        .expect_err("anemometer-1 exists")
        .to_string();
        assert!(
            e.contains("anemometer-1.pem") && e.contains("not overwritten"),
            "{e}"
        );
        assert!(
            !dir.join("anemometer-6.pem").exists(),
            "written before the refusal"
        );
        // Longer than the CA: refused.
        let e = add_devices(
            &dir,
            &["anemometer-7".into()],
            &sans,
            Validity::days_from_now(DEFAULT_CA_DAYS + 10),
        )
        .expect_err("outlives")
        .to_string();
        assert!(e.contains("outlive the CA"), "{e}");
        // A folder without a CA: named.
        let empty = dir.join("empty");
        std::fs::create_dir_all(&empty).expect("dir");
        let e = add_devices(&empty, &["x".into()], &sans, Validity::days_from_now(1))
            .expect_err("no CA")
            .to_string();
        assert!(e.contains("ca.pem"), "{e}");
        // A key that is not the CA's: refused.
        std::fs::copy(&first.ca_cert, empty.join(CA_CERT_FILE)).expect("copy");
        std::fs::copy(&first.devices[0].key, empty.join(CA_KEY_FILE)).expect("copy");
        let e = add_devices(&empty, &["x".into()], &sans, Validity::days_from_now(1))
            .expect_err("a wrong key")
            .to_string();
        assert!(e.contains("not the key of the CA"), "{e}");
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
