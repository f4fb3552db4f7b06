//! The motor catalog: the bundled thrust curves, user files, and look-up by name.

use std::sync::OnceLock;

use super::{Motor, canonical_manufacturer, manufacturer_matches, normalize_fraction, parse_file};
use crate::{Error, Result};

/// Where thrustcurve.org says a simfile's data came from (`SOURCES.md`, "TC source").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TcSource {
    /// A certification-body measurement (NAR, TRA, CAR).
    Cert,
    /// Manufacturer data.
    Mfr,
    /// User-contributed.
    User,
}

/// Provenance of one bundled file, from `data/motors/SOURCES.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Provenance {
    /// File name in `data/motors/`.
    pub file: &'static str,
    /// Marked public domain by thrustcurve.org ("TC licence" `PD`).
    pub public_domain: bool,
    /// Origin of the data.
    pub tc_source: TcSource,
}

const fn prov(file: &'static str, public_domain: bool, tc_source: TcSource) -> Provenance {
    Provenance {
        file,
        public_domain,
        tc_source,
    }
}

/// Provenance of the bundled files, in the order of `SOURCES.md`'s first table. When several
/// files give the same motor (same manufacturer and designation) the catalog keeps one: a
/// public-domain curve first, then a certification curve, then others; among equals, the one
/// listed first here. Files not listed (a user's) rank after all listed ones.
///
/// `Cesaroni_M1670.eng` and `Estes_A8.rse` have no thrustcurve.org record of their own;
/// `SOURCES.md` notes they hold the same data as the certification files
/// `M1670_..062c.eng` and `A8_..04e3.eng`, so they are marked `Cert` here.
pub const PROVENANCE: &[Provenance] = &[
    prov("12A3_5f4294d20002e900000004e0.eng", false, TcSource::User),
    prov("12A3_5f4294d20002e90000000365.rse", false, TcSource::User),
    prov("A8_5f4294d20002e900000004e3.eng", false, TcSource::Cert),
    prov("A8_5f4294d20002e90000000897.eng", false, TcSource::Cert),
    prov("B6_5f4294d20002e90000000414.eng", false, TcSource::Cert),
    prov("C6_5f4294d20002e900000004e7.eng", false, TcSource::User),
    prov("C6_5f4294d20002e90000000833.eng", true, TcSource::User),
    prov("C6_69eb2379c7d63000021d8c29.eng", false, TcSource::Cert),
    prov("D12_5f4294d20002e900000004ea.eng", false, TcSource::User),
    prov("D12_5f4294d20002e90000000370.rse", false, TcSource::User),
    prov("F52_5f4294d20002e9000000045c.eng", false, TcSource::User),
    prov("F52_5f5e5a6a1e865c0004c95620.eng", true, TcSource::Cert),
    prov("G80_5f4294d20002e900000007dd.eng", false, TcSource::Cert),
    prov("H128_5f4294d20002e9000000000d.eng", true, TcSource::Cert),
    prov("H128_5f4294d20002e90000000397.rse", false, TcSource::User),
    prov("J350_5f4294d20002e900000002a9.eng", false, TcSource::User),
    prov("J350_5f4294d20002e900000002a7.eng", true, TcSource::Cert),
    prov("M1670_5f4294d20002e9000000062c.eng", false, TcSource::Cert),
    prov("M1670_5f4294d20002e90000000615.rse", false, TcSource::Cert),
    prov("G80_5f4294d20002e900000006f0.eng", false, TcSource::Cert),
    prov("B4_5f4294d20002e900000004e5.eng", false, TcSource::User),
    prov("B6_5f4294d20002e9000000036b.rse", false, TcSource::User),
    prov("C11_5f4294d20002e900000004e8.eng", false, TcSource::User),
    prov("E12_5f4294d20002e900000007ad.eng", false, TcSource::Cert),
    prov("F50_5f4294d20002e9000000045b.eng", false, TcSource::User),
    prov("G40_5f4294d20002e90000000463.eng", false, TcSource::User),
    prov("G64_5f4294d20002e9000000081a.eng", false, TcSource::User),
    prov("G80_5f4294d20002e9000000044a.eng", false, TcSource::Cert),
    prov("H242_5f4294d20002e9000000001b.eng", true, TcSource::Cert),
    prov("H669_5f4294d20002e9000000026a.eng", false, TcSource::User),
    prov("H999_5f4294d20002e9000000026b.eng", false, TcSource::User),
    prov("I1299_5f4294d20002e90000000273.eng", false, TcSource::User),
    prov("J570_5f4294d20002e9000000005d.eng", true, TcSource::Cert),
    prov("L540_5f4294d20002e900000000ed.eng", true, TcSource::Cert),
    prov("Cesaroni_M1670.eng", false, TcSource::Cert),
    prov("Estes_A8.rse", false, TcSource::Cert),
];

/// thrustcurve.org's designation of a bundled file's motor record, for the files whose own header
/// names the motor otherwise and which OpenRocket's example rockets fly: OpenRocket's motor
/// database, and so every .ork, names them by the record (`G80T` for the file headed `G78`).
/// [`Catalog::find`] matches it like the designation. `SOURCES.md` lists the record's designation
/// in its last column (checked by a test).
pub const OPENROCKET_DESIGNATIONS: &[(&str, &str)] = &[
    ("G64_5f4294d20002e9000000081a.eng", "G64W"),
    ("G80_5f4294d20002e9000000044a.eng", "G80T"),
    ("L540_5f4294d20002e900000000ed.eng", "2800CC172L-L540"),
];

/// The [`OPENROCKET_DESIGNATIONS`] name of a motor read from `source`, if any.
fn openrocket_designation(source: &str) -> Option<&'static str> {
    OPENROCKET_DESIGNATIONS
        .iter()
        .find(|(file, _)| *file == source)
        .map(|(_, d)| *d)
}

macro_rules! bundled_files {
    ($($file:literal),* $(,)?) => {
        &[$(($file, include_str!(concat!("../../data/motors/", $file)))),*]
    };
}

/// The bundled motor files `(file name, text)`, compiled in from `data/motors/` (no file I/O at
/// run time).
pub const BUNDLED_FILES: &[(&str, &str)] = bundled_files![
    "12A3_5f4294d20002e900000004e0.eng",
    "12A3_5f4294d20002e90000000365.rse",
    "A8_5f4294d20002e900000004e3.eng",
    "A8_5f4294d20002e90000000897.eng",
    "B6_5f4294d20002e90000000414.eng",
    "C6_5f4294d20002e900000004e7.eng",
    "C6_5f4294d20002e90000000833.eng",
    "C6_69eb2379c7d63000021d8c29.eng",
    "D12_5f4294d20002e900000004ea.eng",
    "D12_5f4294d20002e90000000370.rse",
    "F52_5f4294d20002e9000000045c.eng",
    "F52_5f5e5a6a1e865c0004c95620.eng",
    "G80_5f4294d20002e900000007dd.eng",
    "H128_5f4294d20002e9000000000d.eng",
    "H128_5f4294d20002e90000000397.rse",
    "J350_5f4294d20002e900000002a9.eng",
    "J350_5f4294d20002e900000002a7.eng",
    "M1670_5f4294d20002e9000000062c.eng",
    "M1670_5f4294d20002e90000000615.rse",
    "G80_5f4294d20002e900000006f0.eng",
    "B4_5f4294d20002e900000004e5.eng",
    "B6_5f4294d20002e9000000036b.rse",
    "C11_5f4294d20002e900000004e8.eng",
    "E12_5f4294d20002e900000007ad.eng",
    "F50_5f4294d20002e9000000045b.eng",
    "G40_5f4294d20002e90000000463.eng",
    "G64_5f4294d20002e9000000081a.eng",
    "G80_5f4294d20002e9000000044a.eng",
    "H242_5f4294d20002e9000000001b.eng",
    "H669_5f4294d20002e9000000026a.eng",
    "H999_5f4294d20002e9000000026b.eng",
    "I1299_5f4294d20002e90000000273.eng",
    "J570_5f4294d20002e9000000005d.eng",
    "L540_5f4294d20002e900000000ed.eng",
    "Cesaroni_M1670.eng",
    "Estes_A8.rse",
];

/// Preference of a motor's source file: lower is preferred. `(class, index)` with class 0 for
/// public domain, 1 for certification data, 2 for the rest, and the index in [`PROVENANCE`]
/// (files not listed come last).
fn rank(source: &str) -> (u8, usize) {
    PROVENANCE
        .iter()
        .position(|p| p.file == source)
        .map_or((2, usize::MAX), |i| {
            let p = &PROVENANCE[i];
            let class = if p.public_domain {
                0
            } else if p.tc_source == TcSource::Cert {
                1
            } else {
                2
            };
            (class, i)
        })
}

/// Identity of a motor for de-duplication: manufacturer and designation, ignoring case and the
/// `12A`/`1/2A` spelling.
fn same_motor(a: &Motor, b: &Motor) -> bool {
    canonical_manufacturer(&a.manufacturer)
        .eq_ignore_ascii_case(&canonical_manufacturer(&b.manufacturer))
        && normalize_fraction(&a.designation)
            .eq_ignore_ascii_case(&normalize_fraction(&b.designation))
}

/// A set of motors, one entry per manufacturer and designation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Catalog {
    motors: Vec<Motor>,
}

impl Catalog {
    /// An empty catalog.
    pub fn new() -> Self {
        Self::default()
    }

    /// The bundled catalog, parsed once from [`BUNDLED_FILES`].
    pub fn bundled() -> Catalog {
        static BUNDLED: OnceLock<Catalog> = OnceLock::new();
        BUNDLED
            .get_or_init(|| {
                Catalog::from_sources(BUNDLED_FILES.iter().copied())
                    .expect("every bundled motor file parses (tested in motor::catalog::tests)")
            })
            .clone()
    }

    /// A catalog from `(file name, text)` pairs, the format chosen by the extension (`.eng`,
    /// `.rse`). The caller reads the files (the estimator does no I/O). Every file is parsed and
    /// all failures are reported together.
    pub fn from_sources<I, N, T>(sources: I) -> Result<Catalog>
    where
        I: IntoIterator<Item = (N, T)>,
        N: AsRef<str>,
        T: AsRef<str>,
    {
        let mut catalog = Catalog::new();
        let mut errors = Vec::new();
        for (name, text) in sources {
            match parse_file(text.as_ref(), name.as_ref()) {
                Ok(motors) => motors.into_iter().for_each(|m| catalog.insert_valid(m)),
                Err(e) => errors.push(e),
            }
        }
        match errors.len() {
            0 => Ok(catalog),
            1 => Err(errors.remove(0)),
            _ => Err(Error::Many(errors)),
        }
    }

    /// Adds a motor after [`Motor::validate`]. If the catalog already has the same motor
    /// (manufacturer and designation), the preferred source is kept (see [`PROVENANCE`]); on a
    /// tie the one already present stays.
    pub fn insert(&mut self, motor: Motor) -> Result<()> {
        motor.validate()?;
        self.insert_valid(motor);
        Ok(())
    }

    fn insert_valid(&mut self, motor: Motor) {
        match self.motors.iter_mut().find(|m| same_motor(m, &motor)) {
            Some(existing) => {
                if rank(&motor.source) < rank(&existing.source) {
                    *existing = motor;
                }
            }
            None => self.motors.push(motor),
        }
    }

    /// Adds every motor of `other`, with the same preference as [`Catalog::insert`]: e.g.
    /// `bundled.merge(user)` adds a user's new motors, while for a motor both have a bundled
    /// public-domain or certification curve stays.
    pub fn merge(&mut self, other: Catalog) {
        for motor in other.motors {
            self.insert_valid(motor);
        }
    }

    /// All motors, in insertion order.
    pub fn motors(&self) -> &[Motor] {
        &self.motors
    }

    /// Number of motors.
    pub fn len(&self) -> usize {
        self.motors.len()
    }

    /// Whether the catalog is empty.
    pub fn is_empty(&self) -> bool {
        self.motors.is_empty()
    }

    /// Finds a motor by name, optionally restricted to a manufacturer.
    ///
    /// Matching, case-insensitive, with `12A3` read as `1/2A3`:
    /// 1. the designation (`1/2A3T`, `H128W`, `G80-SK`), or the name OpenRocket gives the file
    ///    ([`OPENROCKET_DESIGNATIONS`]: `G80T`, `2800CC172L-L540`);
    /// 2. else the common name (`1/2A3`, `G80`); where one manufacturer has several motors of
    ///    that common name, the preferred source wins (public domain, then certification);
    /// 3. else 1 and 2 again with the name cut at its first `-` (a delay suffix: `C6-5` → `C6`).
    ///
    /// The manufacturer is matched tolerantly (`Estes` = `Estes Industries` = `E`, `AT` =
    /// `AeroTech`, `CTI` = `Cesaroni Technology`).
    ///
    /// # Errors
    /// `Error::Invalid { field: "motor", .. }` when the name is unknown (listing the known
    /// designations), made by another manufacturer than the one given, or made by several
    /// manufacturers and none was given (listing the candidates).
    pub fn find(&self, name: &str, manufacturer: Option<&str>) -> Result<&Motor> {
        let query = normalize_fraction(name);
        if query.is_empty() {
            return Err(Error::invalid("motor", "the motor name is empty"));
        }
        let mut queries = vec![query.clone()];
        if let Some(i) = query.find('-').filter(|&i| i > 0) {
            queries.push(query[..i].to_string());
        }
        let wanted =
            |m: &Motor| manufacturer.is_none_or(|q| manufacturer_matches(q, &m.manufacturer));
        let mut any_maker: Vec<&Motor> = Vec::new();
        for q in &queries {
            let by_designation = |m: &&Motor| {
                normalize_fraction(&m.designation).eq_ignore_ascii_case(q)
                    || openrocket_designation(&m.source).is_some_and(|d| d.eq_ignore_ascii_case(q))
            };
            let by_common = |m: &&Motor| m.common_name.eq_ignore_ascii_case(q);
            for matches in [&by_designation as &dyn Fn(&&Motor) -> bool, &by_common] {
                let all: Vec<&Motor> = self.motors.iter().filter(|m| matches(m)).collect();
                let found: Vec<&Motor> = all.iter().copied().filter(|m| wanted(m)).collect();
                if !found.is_empty() {
                    return Self::resolve(name, found);
                }
                if any_maker.is_empty() {
                    any_maker = all;
                }
            }
        }
        if let (Some(maker), false) = (manufacturer, any_maker.is_empty()) {
            return Err(Error::invalid(
                "motor",
                format!(
                    "no motor '{name}' from manufacturer '{maker}'; '{name}' is made by: {}",
                    Self::describe(&any_maker)
                ),
            ));
        }
        let mut known: Vec<&str> = self.motors.iter().map(|m| m.designation.as_str()).collect();
        known.sort_unstable();
        known.dedup();
        Err(Error::invalid(
            "motor",
            format!("unknown motor '{name}'; known: {}", known.join(", ")),
        ))
    }

    /// One motor per manufacturer (the best-ranked); an error if several manufacturers remain.
    fn resolve<'a>(name: &str, found: Vec<&'a Motor>) -> Result<&'a Motor> {
        let mut best: Vec<&'a Motor> = Vec::new();
        for m in found {
            match best.iter_mut().find(|b| {
                canonical_manufacturer(&b.manufacturer) == canonical_manufacturer(&m.manufacturer)
            }) {
                Some(b) => {
                    if rank(&m.source) < rank(&b.source) {
                        *b = m;
                    }
                }
                None => best.push(m),
            }
        }
        match best.as_slice() {
            [one] => Ok(one),
            _ => Err(Error::invalid(
                "motor",
                format!(
                    "'{name}' is ambiguous, made by several manufacturers: {}; give the manufacturer",
                    Self::describe(&best)
                ),
            )),
        }
    }

    fn describe(motors: &[&Motor]) -> String {
        motors
            .iter()
            .map(|m| format!("{} ({})", m.designation, m.manufacturer))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motor::PropellantKind;

    #[test]
    fn bundled_files_cover_the_data_directory_and_provenance() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/motors");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .expect("data/motors exists")
            .map(|e| {
                e.expect("dir entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .filter(|n| n != "SOURCES.md")
            .collect();
        on_disk.sort();
        let mut bundled: Vec<String> = BUNDLED_FILES
            .iter()
            .map(|(n, _)| (*n).to_string())
            .collect();
        bundled.sort();
        assert_eq!(
            on_disk, bundled,
            "BUNDLED_FILES must list every file of data/motors"
        );
        let mut listed: Vec<String> = PROVENANCE.iter().map(|p| p.file.to_string()).collect();
        listed.sort();
        assert_eq!(
            listed, bundled,
            "PROVENANCE must describe every bundled file"
        );
        // The provenance table agrees with SOURCES.md's first table.
        let sources = include_str!("../../data/motors/SOURCES.md");
        for p in PROVENANCE {
            let row = sources
                .lines()
                .find(|l| l.starts_with(&format!("| `{}`", p.file)))
                .unwrap_or_else(|| panic!("{} not in SOURCES.md", p.file));
            let cols: Vec<&str> = row.split('|').map(str::trim).collect();
            assert_eq!(
                cols[6] == "PD",
                p.public_domain,
                "{}: licence column {:?}",
                p.file,
                cols[6]
            );
            let source = match cols[5] {
                "cert" => Some(TcSource::Cert),
                "user" => Some(TcSource::User),
                "mfr" => Some(TcSource::Mfr),
                _ => None,
            };
            if let Some(source) = source {
                assert_eq!(source, p.tc_source, "{}", p.file);
            }
        }
    }

    #[test]
    fn every_bundled_file_parses() {
        for (name, text) in BUNDLED_FILES {
            let motors = parse_file(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(motors.len(), 1, "{name}");
            assert_eq!(motors[0].source, *name);
        }
        let catalog = Catalog::bundled();
        assert!(!catalog.is_empty());
    }

    /// Parses a number of the SOURCES.md table and the absolute rounding of its printed form.
    fn printed(text: &str) -> (f64, f64) {
        let value: f64 = text.parse().unwrap_or_else(|_| panic!("number {text:?}"));
        let decimals = text.split('.').nth(1).map_or(0, str::len);
        (value, 0.5 * 10f64.powi(-(decimals as i32)))
    }

    #[test]
    fn bundled_motors_match_sources_table() {
        // Every row of SOURCES.md's "Motor data" table, computed there with the same RASP
        // conventions: within 0.5 %, or within the rounding of the printed figure when that is
        // coarser (e.g. 1.09 N·s printed to 2 decimals).
        let sources = include_str!("../../data/motors/SOURCES.md");
        let table = sources
            .split("## Motor data")
            .nth(1)
            .expect("motor data table");
        let mut rows = 0;
        for row in table.lines().filter(|l| l.starts_with("| `")) {
            let cols: Vec<&str> = row.split('|').map(str::trim).collect();
            let file = cols[1].trim_matches('`');
            let text = BUNDLED_FILES
                .iter()
                .find(|(n, _)| *n == file)
                .map(|(_, t)| *t)
                .expect("bundled");
            let motor = &parse_file(text, file).expect("parses")[0];
            assert_eq!(motor.designation, cols[2], "{file}");
            assert!(
                manufacturer_matches(cols[3], &motor.manufacturer),
                "{file}: {} vs {}",
                cols[3],
                motor.manufacturer
            );
            assert_eq!(motor.delays, cols[6].replace(',', "-"), "{file}");
            let kind = match cols[7] {
                "black powder" => PropellantKind::BlackPowder,
                "hybrid" => PropellantKind::Unknown,
                _ => PropellantKind::Composite,
            };
            assert_eq!(motor.propellant, kind, "{file}");
            let checks = [
                ("diameter mm", motor.diameter_m * 1e3, cols[4]),
                ("length mm", motor.length_m * 1e3, cols[5]),
                ("propellant g", motor.propellant_mass_kg * 1e3, cols[8]),
                ("total mass g", motor.total_mass_kg * 1e3, cols[9]),
                ("Itot N·s", motor.total_impulse_ns(), cols[10]),
                ("Favg N", motor.average_thrust_n(), cols[11]),
                ("burn s", motor.burn_time_s(), cols[12]),
                ("Fmax N", motor.peak_thrust_n(), cols[13]),
            ];
            for (what, ours, theirs) in checks {
                let (value, rounding) = printed(theirs);
                let tolerance = (5e-3 * value).max(rounding * 1.0001);
                assert!(
                    (ours - value).abs() <= tolerance,
                    "{file} {what}: ours {ours} vs table {value}"
                );
            }
            rows += 1;
        }
        assert_eq!(rows, BUNDLED_FILES.len(), "one table row per bundled file");
    }

    #[test]
    fn chosen_curves_of_known_motors() {
        let c = Catalog::bundled();
        // Explicit figures (SOURCES.md) for the motors the report and the lead use most.
        let cases = [
            (
                "1/2A3T",
                "12A3_5f4294d20002e900000004e0.eng",
                1.0913,
                0.360,
                3.031,
            ),
            ("C6", "C6_69eb2379c7d63000021d8c29.eng", 8.82, 1.860, 4.74),
            (
                "C6-0",
                "C6_5f4294d20002e90000000833.eng",
                10.02,
                2.024,
                4.95,
            ),
            (
                "H128W",
                "H128_5f4294d20002e9000000000d.eng",
                177.77,
                1.293,
                137.49,
            ),
            (
                "D12",
                "D12_5f4294d20002e900000004ea.eng",
                16.84,
                1.650,
                10.21,
            ),
            (
                "M1670",
                "M1670_5f4294d20002e9000000062c.eng",
                6026.35,
                3.900,
                1545.22,
            ),
        ];
        for (name, file, impulse, burn, average) in cases {
            let m = c.find(name, None).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(m.source, file, "{name}");
            assert!(
                (m.total_impulse_ns() - impulse).abs() / impulse < 5e-3,
                "{name}: I {}",
                m.total_impulse_ns()
            );
            assert!(
                (m.burn_time_s() - burn).abs() < 1e-12,
                "{name}: tb {}",
                m.burn_time_s()
            );
            assert!(
                (m.average_thrust_n() - average).abs() / average < 5e-3,
                "{name}: F {}",
                m.average_thrust_n()
            );
        }
    }

    #[test]
    fn duplicates_are_resolved_by_preference() {
        let c = Catalog::bundled();
        let count = |designation: &str| {
            c.motors()
                .iter()
                .filter(|m| m.designation == designation)
                .count()
        };
        for d in ["1/2A3T", "A8", "C6", "D12", "H128W", "M1670-BS"] {
            assert_eq!(count(d), 1, "{d} kept once");
        }
        let source = |name: &str| c.find(name, None).expect("known").source.clone();
        assert_eq!(
            source("H128W"),
            "H128_5f4294d20002e9000000000d.eng",
            "PD beats user .rse"
        );
        assert_eq!(
            source("A8"),
            "A8_5f4294d20002e900000004e3.eng",
            "cert tie: first listed"
        );
        assert_eq!(
            source("1/2A3T"),
            "12A3_5f4294d20002e900000004e0.eng",
            "user tie: first listed"
        );
        assert_eq!(
            source("C6"),
            "C6_69eb2379c7d63000021d8c29.eng",
            "cert beats user"
        );
        assert_eq!(
            source("J350"),
            "J350_5f4294d20002e900000002a7.eng",
            "common name: PD J350W beats J350W-L"
        );
        assert_eq!(
            source("J350W-L"),
            "J350_5f4294d20002e900000002a9.eng",
            "designation still reachable"
        );
        assert_eq!(c.len(), 28);
    }

    #[test]
    fn openrocket_example_motors_are_found_by_their_ork_names() {
        // (manufacturer, designation) as OpenRocket's example .ork files name them, and the file
        // whose OpenRocket digest equals the one the .ork stores (SOURCES.md).
        let c = Catalog::bundled();
        let cases = [
            ("Estes", "B4", "B4_5f4294d20002e900000004e5.eng"),
            ("Estes", "B6", "B6_5f4294d20002e9000000036b.rse"),
            ("Estes", "B6-0", "B6_5f4294d20002e90000000414.eng"),
            ("Estes", "C11", "C11_5f4294d20002e900000004e8.eng"),
            ("Estes", "E12", "E12_5f4294d20002e900000007ad.eng"),
            ("AeroTech", "F50T", "F50_5f4294d20002e9000000045b.eng"),
            ("AeroTech", "G40W", "G40_5f4294d20002e90000000463.eng"),
            ("AeroTech", "G64W", "G64_5f4294d20002e9000000081a.eng"),
            ("AeroTech", "G80T", "G80_5f4294d20002e9000000044a.eng"),
            ("AeroTech", "H242T", "H242_5f4294d20002e9000000001b.eng"),
            ("AeroTech", "H669N", "H669_5f4294d20002e9000000026a.eng"),
            ("AeroTech", "H999N", "H999_5f4294d20002e9000000026b.eng"),
            ("AeroTech", "I1299N", "I1299_5f4294d20002e90000000273.eng"),
            ("AeroTech", "J570W", "J570_5f4294d20002e9000000005d.eng"),
            (
                "HyperTEK",
                "2800CC172L-L540",
                "L540_5f4294d20002e900000000ed.eng",
            ),
        ];
        for (maker, name, file) in cases {
            let m = c
                .find(name, Some(maker))
                .unwrap_or_else(|e| panic!("{maker} {name}: {e}"));
            assert_eq!(m.source, file, "{maker} {name}");
        }
        // The second name is thrustcurve.org's designation of the file's motor record, as
        // SOURCES.md's last column gives it ("<manufacturer> <designation>; ...").
        let sources = include_str!("../../data/motors/SOURCES.md");
        let table = sources.split("## Motor data").nth(1).expect("table");
        for (file, name) in OPENROCKET_DESIGNATIONS {
            let row = table
                .lines()
                .find(|l| l.starts_with(&format!("| `{file}`")))
                .unwrap_or_else(|| panic!("{file} not in SOURCES.md"));
            let record = row
                .split('|')
                .map(str::trim)
                .nth(14)
                .expect("record column");
            let designation = record
                .split(';')
                .next()
                .and_then(|r| r.split_whitespace().last())
                .expect("designation");
            assert_eq!(designation, *name, "{file}");
        }
        // The header's own designation is still found, and the AeroTech G80 by common name is
        // still the G80NBT.
        assert_eq!(c.find("G78", None).expect("header").source, cases[8].2);
        assert_eq!(
            c.find("G80", Some("AeroTech")).expect("G80").designation,
            "G80NBT"
        );
    }

    #[test]
    fn lookup_cases() {
        let c = Catalog::bundled();
        let find = |name: &str, mfr: Option<&str>| c.find(name, mfr).map(|m| m.designation.clone());
        assert_eq!(find("1/2A3T", None).expect("designation"), "1/2A3T");
        assert_eq!(
            find("1/2a3", None).expect("common name, any case"),
            "1/2A3T"
        );
        assert_eq!(find("12A3", None).expect("file-name spelling"), "1/2A3T");
        assert_eq!(
            find("12a3t", None).expect("file-name spelling of designation"),
            "1/2A3T"
        );
        assert_eq!(find("C6", None).expect("C6"), "C6");
        assert_eq!(find("c6-5", None).expect("delay suffix"), "C6");
        assert_eq!(find("H128W", None).expect("H128W"), "H128W");
        assert_eq!(find("h128", Some("AT")).expect("H128 by AeroTech"), "H128W");
        assert_eq!(find("G80", Some("Cesaroni")).expect("CTI G80"), "G80-SK");
        assert_eq!(find("G80", Some("CTI")).expect("CTI G80"), "G80-SK");
        assert_eq!(find("G80", Some("AeroTech")).expect("AT G80"), "G80NBT");
        assert_eq!(find("C6", Some("Estes")).expect("Estes C6"), "C6");
        assert_eq!(find("M1670-BS", None).expect("M1670"), "M1670-BS");

        let err = c.find("G80", None).expect_err("ambiguous");
        let Error::Invalid { field, message } = &err else {
            panic!("{err:?}")
        };
        assert_eq!(field, "motor");
        for needle in [
            "ambiguous",
            "G80NBT (AeroTech)",
            "G80-SK (Cesaroni Technology)",
            "give the manufacturer",
        ] {
            assert!(message.contains(needle), "{message}");
        }

        let err = c.find("Z99", None).expect_err("unknown");
        let Error::Invalid { field, message } = &err else {
            panic!("{err:?}")
        };
        assert_eq!(field, "motor");
        assert!(
            message.starts_with("unknown motor 'Z99'; known: "),
            "{message}"
        );
        assert!(
            message.contains("1/2A3T") && message.contains("M1670-BS"),
            "{message}"
        );

        let err = c.find("G80", Some("Klima")).expect_err("wrong maker");
        assert!(
            err.to_string()
                .contains("no motor 'G80' from manufacturer 'Klima'"),
            "{err}"
        );
        assert!(err.to_string().contains("AeroTech"), "{err}");
        assert!(c.find("  ", None).is_err());
    }

    #[test]
    fn user_sources_merge_with_bundled() {
        let user = [
            (
                "K550.eng",
                "K550W 54 410 P 0.7 1.4 AT\n0.1 600\n1.5 500\n1.9 0\n",
            ),
            // A user copy of the H128W must not displace the PD curve.
            (
                "my_h128.eng",
                "H128W 29 194 14 0.09 0.2 AeroTech\n0.1 100\n1.0 100\n1.1 0\n",
            ),
        ];
        let mut c = Catalog::bundled();
        let before = c.len();
        c.merge(Catalog::from_sources(user).expect("user files parse"));
        assert_eq!(c.len(), before + 1);
        assert_eq!(c.find("K550", None).expect("new").source, "K550.eng");
        assert_eq!(
            c.find("H128W", None).expect("kept").source,
            "H128_5f4294d20002e9000000000d.eng"
        );

        let bad = [
            ("a.eng", "A 1 1 1 0.5 1 E\n0.1 x\n"),
            ("b.rse", "<engine code='B'/>"),
            ("c.txt", ""),
        ];
        let err = Catalog::from_sources(bad).expect_err("three bad files");
        let Error::Many(list) = &err else {
            panic!("{err:?}")
        };
        assert_eq!(list.len(), 3);
        let text = err.to_string();
        assert!(
            text.contains("a.eng:2:") && text.contains("b.rse:1:") && text.contains("c.txt:0:"),
            "{text}"
        );
    }

    #[test]
    fn insert_validates_hand_built_motors() {
        let mut c = Catalog::new();
        let mut m = crate::motor::report_validation_motor();
        c.insert(m.clone()).expect("valid");
        assert_eq!(
            c.find("1/2A3", None).expect("found").designation,
            "1/2A3-const"
        );
        m.designation = "other".into();
        m.diameter_m = 0.0;
        assert!(c.insert(m).is_err());
        assert_eq!(c.len(), 1);
    }
}
