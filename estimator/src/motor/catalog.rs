//! The motor catalog: the bundled thrust curves, user files, and look-up by name.

use std::collections::HashMap;
use std::sync::OnceLock;

use serde::Serialize;

use super::{
    Motor, MotorInfo, canonical_manufacturer, manufacturer_matches, normalize_fraction, parse_file,
};
use crate::{Error, Result};

/// Where thrustcurve.org says a simfile's data came from (`SOURCES.md`, "TC source").
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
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
/// files give the same motor the catalog chooses one by [`Catalog::insert`]'s rule
/// (certification data first, then manufacturer's, then user's, then unknown; public domain
/// first among those; then the first inserted — the bundled files in this order).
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

/// thrustcurve.org's simfile id in a data file's name (`K828_5f4294d20002e9000000042a.eng` →
/// `5f4294d20002e9000000042a`): the 24 hexadecimal digits after the last `_`, before the
/// extension; any directory part is ignored.
pub fn simfile_id_of(file: &str) -> Option<&str> {
    let name = file.rsplit(['/', '\\']).next().unwrap_or(file);
    let stem = name.rsplit_once('.').map_or(name, |(s, _)| s);
    let id = stem.rsplit_once('_')?.1;
    (id.len() == 24 && id.bytes().all(|b| b.is_ascii_hexdigit())).then_some(id)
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

/// Preference of one data file of a motor: lower is preferred. Data source (certification 0,
/// manufacturer 1, user 2, unknown 3), then public domain (0) before not (1), then insertion
/// order.
type Rank = (u8, u8, u64);

fn rank_of(motor: &Motor, seq: u64) -> Rank {
    let source = match motor.info.data_source {
        Some(TcSource::Cert) => 0,
        Some(TcSource::Mfr) => 1,
        Some(TcSource::User) => 2,
        None => 3,
    };
    (source, u8::from(!motor.info.public_domain), seq)
}

/// A name as the indexes hold it: the `12A`/`1/2A` spelling made `1/2A`, lower case, no blanks.
fn name_key(name: &str) -> String {
    normalize_fraction(name)
        .chars()
        .filter(|c| !c.is_whitespace())
        .flat_map(char::to_lowercase)
        .collect()
}

/// Identity of a motor: thrustcurve.org's motor id where known, else the canonical manufacturer
/// and the designation (ignoring case and the `12A`/`1/2A` spelling).
fn identity_key(motor: &Motor) -> String {
    match &motor.info.motor_id {
        Some(id) => format!("id:{id}"),
        None => name_identity_key(motor),
    }
}

/// The identity by manufacturer and designation alone.
fn name_identity_key(motor: &Motor) -> String {
    format!(
        "mfr:{}|{}",
        canonical_manufacturer(&motor.manufacturer).to_ascii_lowercase(),
        name_key(&motor.designation)
    )
}

/// The delay suffix a name may carry after its last `-`: seconds (`-6`, `-10`) or plugged
/// (`-P`); the name without it, if it has one.
fn without_delay(name: &str) -> Option<&str> {
    let (stem, suffix) = name.rsplit_once('-')?;
    let is_delay = suffix.eq_ignore_ascii_case("p")
        || (!suffix.is_empty() && suffix.chars().all(|c| c.is_ascii_digit() || c == '.'));
    (is_delay && !stem.is_empty()).then_some(stem)
}

/// A set of motors: one chosen data file per motor (its identity: thrustcurve.org's motor id, or
/// manufacturer and designation), the other files of the same motor kept and reachable by file
/// name or simfile id ([`Catalog::find_file`]). Names are indexed: a look-up does not scan.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Catalog {
    /// The chosen file of each motor, in order of first insertion.
    motors: Vec<Motor>,
    /// The rank of each chosen file.
    ranks: Vec<Rank>,
    /// The other files of the motors.
    others: Vec<Motor>,
    /// Identity → index in `motors`.
    identities: HashMap<String, usize>,
    /// Designation or alias key → indexes in `motors`.
    designations: HashMap<String, Vec<usize>>,
    /// Common-name key → indexes in `motors`.
    common_names: HashMap<String, Vec<usize>>,
    /// The canonical manufacturers of the motors, each once (a name's manufacturer prefix is
    /// checked against these, not every motor).
    manufacturers: Vec<String>,
    /// Insertion counter (the last key of the rank).
    seq: u64,
}

impl Catalog {
    /// An empty catalog.
    pub fn new() -> Self {
        Self::default()
    }

    /// The bundled catalog, parsed once from [`BUNDLED_FILES`], each file's provenance
    /// ([`PROVENANCE`]), simfile id and OpenRocket name in its [`MotorInfo`].
    pub fn bundled() -> Catalog {
        static BUNDLED: OnceLock<Catalog> = OnceLock::new();
        BUNDLED
            .get_or_init(|| {
                let mut catalog = Catalog::new();
                for (name, text) in BUNDLED_FILES {
                    let motors = parse_file(text, name).expect(
                        "every bundled motor file parses (tested in motor::catalog::tests)",
                    );
                    for mut motor in motors {
                        bundled_info(name, &mut motor.info);
                        catalog.insert_valid(motor);
                    }
                }
                catalog
            })
            .clone()
    }

    /// A catalog from `(file name, text)` pairs, the format chosen by the extension (`.eng`,
    /// `.rasp`, `.rse`). The caller reads the files (the estimator does no I/O). Every file is
    /// parsed and all failures are reported together.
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
    /// (identity: thrustcurve.org's motor id, else manufacturer and designation), one file is
    /// chosen by this rule: certification data first, then manufacturer's, then user's, then of
    /// unknown source; among those a public-domain file first; on a tie the one already present.
    /// The other is kept ([`Catalog::find_file`]), and its names find the motor too.
    pub fn insert(&mut self, motor: Motor) -> Result<()> {
        motor.validate()?;
        self.insert_valid(motor);
        Ok(())
    }

    /// [`Catalog::insert`] of a motor the caller has validated (the parsers' motors are).
    pub fn insert_valid(&mut self, motor: Motor) {
        let rank = rank_of(&motor, self.seq);
        self.seq += 1;
        let key = identity_key(&motor);
        // A motor known by its id also answers to its manufacturer and designation, so a file
        // without metadata (a user's copy, RocketPy's Cesaroni_M1670.eng) joins it.
        let by_name = motor
            .info
            .motor_id
            .as_ref()
            .map(|_| name_identity_key(&motor));
        let slot = match self.identities.get(&key) {
            Some(&slot) => slot,
            None => {
                let slot = self.motors.len();
                self.identities.insert(key, slot);
                let maker = canonical_manufacturer(&motor.manufacturer);
                if !self.manufacturers.contains(&maker) {
                    self.manufacturers.push(maker);
                }
                if let Some(k) = by_name {
                    self.identities.entry(k).or_insert(slot);
                }
                self.motors.push(motor.clone());
                self.ranks.push(rank);
                self.index(slot, &motor);
                return;
            }
        };
        if let Some(k) = by_name {
            self.identities.entry(k).or_insert(slot);
        }
        self.index(slot, &motor);
        if rank < self.ranks[slot] {
            self.ranks[slot] = rank;
            let old = std::mem::replace(&mut self.motors[slot], motor);
            self.others.push(old);
        } else {
            self.others.push(motor);
        }
    }

    /// Indexes the names of `motor` (designation, aliases, common names) to `slot`.
    fn index(&mut self, slot: usize, motor: &Motor) {
        let add = |map: &mut HashMap<String, Vec<usize>>, name: &str| {
            let key = name_key(name);
            if key.is_empty() {
                return;
            }
            let slots = map.entry(key).or_default();
            if !slots.contains(&slot) {
                slots.push(slot);
            }
        };
        add(&mut self.designations, &motor.designation);
        add(&mut self.common_names, &motor.common_name);
        for alias in &motor.info.aliases {
            add(&mut self.designations, alias);
        }
    }

    /// Adds every motor of `other` (its chosen files and its others), with the same rule as
    /// [`Catalog::insert`]: e.g. `bundled.merge(user)` adds a user's new motors, while for a
    /// motor both have a bundled certification curve stays.
    pub fn merge(&mut self, other: Catalog) {
        for motor in other.motors.into_iter().chain(other.others) {
            self.insert_valid(motor);
        }
    }

    /// The chosen file of each motor, in order of first insertion.
    pub fn motors(&self) -> &[Motor] {
        &self.motors
    }

    /// The other files of the catalog's motors (not chosen by [`Catalog::insert`]'s rule).
    pub fn others(&self) -> &[Motor] {
        &self.others
    }

    /// The other files of the motor `motor` was chosen for (same identity).
    pub fn others_of<'a>(&'a self, motor: &'a Motor) -> impl Iterator<Item = &'a Motor> + 'a {
        let slot = self.identities.get(&identity_key(motor)).copied();
        self.others.iter().filter(move |m| {
            slot.is_some() && self.identities.get(&identity_key(m)).copied() == slot
        })
    }

    /// Number of motors (one per identity).
    pub fn len(&self) -> usize {
        self.motors.len()
    }

    /// Whether the catalog is empty.
    pub fn is_empty(&self) -> bool {
        self.motors.is_empty()
    }

    /// A motor by one of its data files, chosen or not: the file name (with or without its
    /// directory, as the motor's `source` ends) or thrustcurve.org's simfile id.
    pub fn find_file(&self, file_or_id: &str) -> Option<&Motor> {
        let q = file_or_id.trim();
        if q.is_empty() {
            return None;
        }
        self.motors.iter().chain(&self.others).find(|m| {
            m.info.simfile_id.as_deref() == Some(q)
                || m.source == q
                || m.source
                    .rsplit(['/', '\\'])
                    .next()
                    .is_some_and(|name| name == q)
        })
    }

    /// Finds a motor by name, optionally restricted to a manufacturer.
    ///
    /// Matching, case-insensitive, with `12A3` read as `1/2A3`:
    /// 1. the designation (`1/2A3T`, `H128W`, `G80-SK`), or another the motor goes by
    ///    ([`MotorInfo::aliases`]: thrustcurve.org's `7579M1520-P`, OpenRocket's `G80T`);
    /// 2. else the common name (`1/2A3`, `G80`); where one manufacturer has several motors of
    ///    that common name, the preferred source wins (certification data, then public domain);
    /// 3. else 1 and 2 again without a delay suffix (`K828FJ-6` → `K828FJ`, `C6-P` → `C6`), then
    ///    with the name cut at its first `-` (`C6-5` → `C6`);
    /// 4. else, with no manufacturer given, a name of several words is read as a manufacturer
    ///    and a motor: `AeroTech K828FJ-6`, `CTI 7579M1520-P`, `Loki G66-LR`.
    ///
    /// The manufacturer is matched tolerantly (`Estes` = `Estes Industries` = `E`, `AT` =
    /// `AeroTech`, `CTI` = `Cesaroni Technology`).
    ///
    /// # Errors
    /// `Error::Invalid { field: "motor", .. }` when the name is unknown (naming the closest
    /// names), made by another manufacturer than the one given, or made by several
    /// manufacturers and none was given (listing the candidates and what tells them apart).
    pub fn find(&self, name: &str, manufacturer: Option<&str>) -> Result<&Motor> {
        let query = normalize_fraction(name);
        if query.is_empty() {
            return Err(Error::invalid("motor", "the motor name is empty"));
        }
        let mut queries = vec![query.clone()];
        if let Some(stem) = without_delay(&query) {
            queries.push(stem.to_string());
        }
        if let Some(i) = query.find('-').filter(|&i| i > 0) {
            queries.push(query[..i].to_string());
        }
        queries.dedup();
        let wanted =
            |m: &Motor| manufacturer.is_none_or(|q| manufacturer_matches(q, &m.manufacturer));
        let mut any_maker: Vec<&Motor> = Vec::new();
        for q in &queries {
            let key = name_key(q);
            for map in [&self.designations, &self.common_names] {
                let all: Vec<&Motor> = map
                    .get(&key)
                    .map(|slots| slots.iter().map(|&i| &self.motors[i]).collect())
                    .unwrap_or_default();
                let found: Vec<&Motor> = all.iter().copied().filter(|m| wanted(m)).collect();
                if !found.is_empty() {
                    return self.resolve(name, found);
                }
                if any_maker.is_empty() {
                    any_maker = all;
                }
            }
        }
        if manufacturer.is_none()
            && let Some((maker, motor)) = query.trim().rsplit_once(char::is_whitespace)
            && !maker.trim().is_empty()
            && self
                .manufacturers
                .iter()
                .any(|m| manufacturer_matches(maker.trim(), m))
        {
            return self.find(motor, Some(maker.trim()));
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
        let closest = self.closest(without_delay(&query).unwrap_or(&query), 5);
        Err(Error::invalid(
            "motor",
            format!(
                "unknown motor '{name}'{}; closest: {} (of {} motors)",
                manufacturer.map_or(String::new(), |m| format!(" from '{m}'")),
                Self::describe(&closest),
                self.motors.len()
            ),
        ))
    }

    /// The `n` motors whose designation, alias or common name is closest to `name` (edit
    /// distance on the lower-case names, the shortest first among equals).
    pub fn closest(&self, name: &str, n: usize) -> Vec<&Motor> {
        let key = name_key(name);
        let mut scored: Vec<(usize, usize, usize)> = Vec::new();
        for map in [&self.designations, &self.common_names] {
            for (k, slots) in map {
                let d = strsim::damerau_levenshtein(&key, k);
                for &slot in slots {
                    scored.push((d, k.len(), slot));
                }
            }
        }
        scored.sort_unstable();
        let mut out: Vec<&Motor> = Vec::new();
        let mut seen = Vec::new();
        for (_, _, slot) in scored {
            if !seen.contains(&slot) {
                seen.push(slot);
                out.push(&self.motors[slot]);
                if out.len() == n {
                    break;
                }
            }
        }
        out
    }

    /// One motor per manufacturer (the best-ranked); an error if several manufacturers remain.
    fn resolve<'a>(&self, name: &str, found: Vec<&'a Motor>) -> Result<&'a Motor> {
        let rank = |m: &Motor| {
            self.identities
                .get(&identity_key(m))
                .map_or((u8::MAX, u8::MAX, u64::MAX), |&slot| self.ranks[slot])
        };
        let mut best: Vec<&'a Motor> = Vec::new();
        for m in found {
            match best.iter_mut().find(|b| {
                canonical_manufacturer(&b.manufacturer) == canonical_manufacturer(&m.manufacturer)
            }) {
                Some(b) => {
                    if rank(m) < rank(b) {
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

    /// `designation (manufacturer; diameter, impulse, file)` of each motor: what tells motors
    /// of one name apart.
    fn describe(motors: &[&Motor]) -> String {
        motors
            .iter()
            .map(|m| {
                format!(
                    "{} ({}; {:.0} mm, {:.0} N·s, {})",
                    m.designation,
                    m.manufacturer,
                    m.diameter_m * 1e3,
                    m.total_impulse_ns(),
                    m.source.rsplit(['/', '\\']).next().unwrap_or(&m.source)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The provenance of a bundled file in its motor's [`MotorInfo`]: [`PROVENANCE`]'s source and
/// licence, the simfile id of its name, and [`OPENROCKET_DESIGNATIONS`]' name as an alias.
fn bundled_info(file: &str, info: &mut MotorInfo) {
    if let Some(p) = PROVENANCE.iter().find(|p| p.file == file) {
        info.data_source = Some(p.tc_source);
        info.public_domain = p.public_domain;
    }
    info.simfile_id = simfile_id_of(file).map(str::to_string);
    if let Some(alias) = openrocket_designation(file) {
        info.aliases.push(alias.to_string());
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
            "G80NBT (AeroTech; 29 mm, 136 N·s, G80_5f4294d20002e900000007dd.eng)",
            "G80-SK (Cesaroni Technology; 29 mm, 94 N·s",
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
            message.starts_with("unknown motor 'Z99'; closest: "),
            "{message}"
        );
        assert!(message.ends_with("(of 28 motors)"), "{message}");
        // The closest names by edit distance: a C6 misspelt finds the C6 first.
        let err = c
            .find("C7", Some("Estes"))
            .expect_err("unknown")
            .to_string();
        assert!(
            err.contains("closest: C6 (Estes Industries; 18 mm"),
            "{err}"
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
    fn names_with_a_maker_a_delay_or_a_file() {
        let c = Catalog::bundled();
        let find = |name: &str| c.find(name, None).map(|m| m.source.clone());
        assert_eq!(
            find("AeroTech H128W-14").expect("maker and delay"),
            "H128_5f4294d20002e9000000000d.eng"
        );
        assert_eq!(
            find("CTI G80-SK-7").expect("maker, designation with a dash, delay"),
            "G80_5f4294d20002e900000006f0.eng"
        );
        assert_eq!(
            find("Estes C6-P").expect("plugged"),
            "C6_69eb2379c7d63000021d8c29.eng"
        );
        // A maker that made no such motor.
        let err = c.find("Estes H128W", None).expect_err("not Estes");
        assert!(
            err.to_string()
                .contains("no motor 'H128W' from manufacturer 'Estes'"),
            "{err}"
        );
        // The files not chosen are reachable by file name or simfile id.
        let other = c
            .find_file("H128_5f4294d20002e90000000397.rse")
            .expect("the user .rse");
        assert_eq!(other.designation, "H128W");
        assert_eq!(
            c.find_file("5f4294d20002e90000000397")
                .expect("by id")
                .source,
            other.source
        );
        let chosen = c.find("H128W", None).expect("chosen");
        assert_eq!(c.others_of(chosen).count(), 1);
        assert!(c.find_file("nothing.eng").is_none());
        assert_eq!(
            simfile_id_of("dir/K828_5f4294d20002e9000000042a.rasp"),
            Some("5f4294d20002e9000000042a")
        );
        assert_eq!(simfile_id_of("Cesaroni_M1670.eng"), None);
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
