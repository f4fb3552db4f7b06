//! Rocket motors: thrust curves, the RASP `.eng` and RockSim `.rse` parsers, the bundled
//! catalog, and the launcher exit (tip-off) of report eq. (C1).
//!
//! # Conventions
//! - Time `t` is measured from ignition (s); thrust in N; masses in kg; dimensions in m (the
//!   files' mm and g are converted on reading).
//! - **Burn time** is the RASP convention: the time of the last data point. OpenRocket instead
//!   measures burn time between the points where thrust crosses 5 % of peak, and thrustcurve.org
//!   uses its own definition, so their published average thrusts differ from ours.
//! - **Total impulse** is the trapezoidal integral of the points, including the implicit
//!   `(0 s, 0 N)` start point RASP assumes; **average thrust** is total impulse / burn time.
//! - **Propellant** burns in proportion to the impulse delivered:
//!   `m_prop(t) = m_prop·(1 − I(t)/I_tot)`, the assumption RockSim's `auto-calc-mass` and
//!   OpenRocket make.
//! - **Common name** ([`common_name`]): an optional fraction (`1/2`, `1/4`, `1/8`) or total
//!   impulse prefix (dropped), the impulse class letter, and the average-thrust digits; whatever
//!   follows the digits — propellant letters (`T`, `W`, `J`, `NBT`, `C`...), `-delay`,
//!   `-propellant code` — is dropped: `1/2A3T` → `1/2A3`, `G80-SK` → `G80`, `B6-0` → `B6`.

mod catalog;
mod curve;
mod launcher;
mod parse;
pub mod repair;

pub use catalog::{BUNDLED_FILES, Catalog, PROVENANCE, Provenance, TcSource, simfile_id_of};
pub use curve::ThrustCurve;
pub use launcher::LauncherExit;
pub use parse::{ParsedFile, is_motor_file, parse_eng, parse_file, parse_rse, read_file};
pub use repair::Repairs;

use serde::{Deserialize, Serialize};

use crate::error::require_positive;
use crate::{Error, Result};

/// The propellant family, from the manufacturer (RASP files do not carry it).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PropellantKind {
    /// Black powder (Estes and most small single-use motors).
    BlackPowder,
    /// Ammonium-perchlorate composite (AeroTech, Cesaroni).
    Composite,
    /// Not known.
    Unknown,
}

/// A rocket motor: its data and its thrust curve.
///
/// Build one with a parser, [`Motor::constant`], or by hand followed by [`Motor::validate`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Motor {
    /// Designation as in the data file, e.g. `1/2A3T`, `G80-SK`.
    pub designation: String,
    /// Common name, e.g. `1/2A3` (see [`common_name`] for the rule).
    pub common_name: String,
    /// Manufacturer, canonical name when known (`Estes Industries`, `AeroTech`,
    /// `Cesaroni Technology`), else as in the file; `generic` for [`Motor::constant`].
    pub manufacturer: String,
    /// Casing diameter, m.
    pub diameter_m: f64,
    /// Casing length, m.
    pub length_m: f64,
    /// Loaded (lift-off) mass of the motor, kg.
    pub total_mass_kg: f64,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Propellant family.
    pub propellant: PropellantKind,
    /// Available delays as in the file, dash-separated (`2-4`, `0-3-5-7`, `P` = plugged).
    pub delays: String,
    /// The thrust curve.
    pub curve: ThrustCurve,
    /// The data file the motor was read from, or `generic`.
    pub source: String,
    /// Identity and provenance beyond the file header (thrustcurve.org's metadata, where a
    /// folder carries it); empty for a file read alone.
    #[serde(skip_serializing_if = "MotorInfo::is_empty")]
    pub info: MotorInfo,
}

/// What is known of a motor beyond its data file's header: thrustcurve.org's record of it (from
/// a folder's `motors_metadata.json` and `simfile_to_motor.json`) and the file's provenance.
/// Every field is optional; [`Catalog`] ranks a motor's files by `data_source` and
/// `public_domain`, and matches `aliases` like the designation.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MotorInfo {
    /// Other designations the motor goes by (thrustcurve.org's, e.g. `7579M1520-P` for a file
    /// headed `M1520-BS`; OpenRocket's), matched like the designation.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub aliases: Vec<String>,
    /// thrustcurve.org's simfile id of the data file (also in its name: `K828_<id>.eng`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simfile_id: Option<String>,
    /// thrustcurve.org's motor id (several files may give one motor).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor_id: Option<String>,
    /// Where the data came from: certification, manufacturer, user.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub data_source: Option<TcSource>,
    /// Marked public domain by thrustcurve.org.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub public_domain: bool,
    /// Motor type: `SU` (single use), `reload`, `hybrid`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor_type: Option<String>,
    /// The case (`RMS-54/2560`, `Pro98-3G`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub case_info: Option<String>,
    /// The propellant by name (`Blue Streak`, `Black Max`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub propellant_info: Option<String>,
    /// A sparky (titanium sponge) propellant.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sparky: Option<bool>,
    /// thrustcurve.org's own total impulse of the motor, N·s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tc_total_impulse_ns: Option<f64>,
    /// thrustcurve.org's own burn time of the motor, s (its definition, not ours).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tc_burn_time_s: Option<f64>,
}

impl MotorInfo {
    /// Whether nothing is known beyond the header.
    pub fn is_empty(&self) -> bool {
        *self == MotorInfo::default()
    }
}

/// The impulse class of a total impulse (NAR/TRA): `1/8A` up to 0.3125 N·s, `1/4A`, `1/2A` up
/// to 1.25, `A` up to 2.5 N·s, and each later letter doubling (`B` 5, `C` 10, ... `O` 81 920);
/// `?` beyond `Z` or for a non-positive impulse.
pub fn impulse_class(total_impulse_ns: f64) -> String {
    if total_impulse_ns.is_nan() || total_impulse_ns <= 0.0 {
        return "?".into();
    }
    for (limit, name) in [(0.3125, "1/8A"), (0.625, "1/4A"), (1.25, "1/2A")] {
        if total_impulse_ns <= limit {
            return name.into();
        }
    }
    let mut limit = 2.5;
    for letter in 'A'..='Z' {
        if total_impulse_ns <= limit * (1.0 + 1e-9) {
            return letter.to_string();
        }
        limit *= 2.0;
    }
    "?".into()
}

/// Manufacturers the catalog knows by several spellings: canonical name, then lower-case
/// aliases (RASP abbreviations and common short names).
const MANUFACTURER_ALIASES: &[(&str, &[&str])] = &[
    (
        "Estes Industries",
        &[
            "estes industries",
            "estes",
            "e",
            "es",
            "estes industries, inc.",
            "estes industries inc",
        ],
    ),
    (
        "AeroTech",
        &[
            "aerotech",
            "aero tech",
            "at",
            "aerotech consumer aerospace",
            "rcs",
            "aerotech/rcs",
            "rcs/aerotech",
            "at/rcs",
            "at-rms",
            "aero",
        ],
    ),
    (
        "Cesaroni Technology",
        &[
            "cesaroni technology",
            "cesaroni technology inc.",
            "cesaroni technology inc",
            "cesaroni",
            "cti",
            "csr",
            "ces",
        ],
    ),
    ("Quest Aerospace", &["quest aerospace", "quest", "q", "qu"]),
    ("Apogee Components", &["apogee components", "apogee", "a"]),
    ("Loki Research", &["loki research", "loki", "lr"]),
    ("Hypertek", &["hypertek", "ht"]),
    ("Alpha Hybrids", &["alpha hybrids", "alpha", "ahr"]),
    (
        "Animal Motor Works",
        &[
            "animal motor works",
            "amw",
            "amw-prox",
            "amw/prox",
            "amwprox",
            "animal",
            "aw",
        ],
    ),
    ("Contrail Rockets", &["contrail rockets", "contrail"]),
    ("Ellis Mountain", &["ellis mountain", "ellis", "em"]),
    (
        "Gorilla Rocket Motors",
        &["gorilla rocket motors", "gorilla motors", "gorilla"],
    ),
    ("Kosdon TRM", &["kosdon trm", "kosdon"]),
    (
        "Kosdon by AeroTech",
        &["kosdon by aerotech", "kosdon-by-aerotech", "kba", "kos"],
    ),
    (
        "Piotr Tendera Rocket Motors",
        &["piotr tendera rocket motors", "tendera", "tsp"],
    ),
    (
        "Propulsion Polymers",
        &["propulsion polymers", "propulsion-polymers", "pp"],
    ),
    (
        "Public Missiles Ltd",
        &[
            "public missiles ltd",
            "public missiles, ltd.",
            "public missiles",
            "pml",
        ],
    ),
    (
        "RATT Works",
        &["ratt works", "r.a.t.t. works", "ratt", "rtw"],
    ),
    (
        "Raketenmodellbau Klima",
        &["raketenmodellbau klima", "klima"],
    ),
    (
        "Roadrunner Rocketry",
        &["roadrunner rocketry", "roadrunner", "rr"],
    ),
    (
        "Rocketvision Flight-Star",
        &["rocketvision flight-star", "rocketvision", "rv"],
    ),
    (
        "Sky Ripper Systems",
        &["sky ripper systems", "sky ripper", "skyr", "srs"],
    ),
    (
        "Southern Cross Rocketry",
        &["southern cross rocketry", "scr"],
    ),
    ("West Coast Hybrids", &["west coast hybrids", "wch"]),
];

/// The canonical spelling of a manufacturer (`E`, `Estes` → `Estes Industries`; `AT`,
/// `Aerotech` → `AeroTech`; `CTI`, `Cesaroni` → `Cesaroni Technology`; `AMW`, `Loki`, `KBA`,
/// ... for the 27 manufacturers of thrustcurve.org's files, as their headers write them, `_`
/// read as a blank); unknown names come back trimmed.
pub fn canonical_manufacturer(name: &str) -> String {
    let lower = name
        .replace('_', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_ascii_lowercase();
    MANUFACTURER_ALIASES
        .iter()
        .find(|(_, aliases)| aliases.contains(&lower.as_str()))
        .map_or_else(
            || name.trim().to_string(),
            |(canonical, _)| (*canonical).to_string(),
        )
}

/// Whether a manufacturer given by a user matches a motor's manufacturer: same canonical name,
/// or one a prefix of the other ignoring case (`Estes` matches `Estes Industries`).
pub fn manufacturer_matches(query: &str, manufacturer: &str) -> bool {
    let q = canonical_manufacturer(query).to_ascii_lowercase();
    let m = canonical_manufacturer(manufacturer).to_ascii_lowercase();
    !q.is_empty() && (q == m || m.starts_with(&q) || q.starts_with(&m))
}

/// Propellant family from the manufacturer: Estes → black powder; AeroTech, Cesaroni →
/// composite; others unknown.
pub fn propellant_of_manufacturer(manufacturer: &str) -> PropellantKind {
    match canonical_manufacturer(manufacturer).as_str() {
        "Estes Industries" => PropellantKind::BlackPowder,
        "AeroTech" | "Cesaroni Technology" => PropellantKind::Composite,
        _ => PropellantKind::Unknown,
    }
}

/// Rewrites the file-name spelling of fractional classes (`12A3`, `14A`, `18A`) as `1/2A3`,
/// `1/4A`, `1/8A`. A total-impulse prefix of 12, 14 or 18 N·s is impossible for an A motor
/// (≤ 2.5 N·s), so the rewrite is unambiguous.
pub fn normalize_fraction(name: &str) -> String {
    let t = name.trim();
    for (file, frac) in [("12A", "1/2A"), ("14A", "1/4A"), ("18A", "1/8A")] {
        if t.len() >= 3 && t[..3].eq_ignore_ascii_case(file) {
            return format!("{frac}{}", &t[3..]);
        }
    }
    t.to_string()
}

/// The common name of a designation (see the module docs for the rule): `1/2A3T` → `1/2A3`,
/// `G80NBT` → `G80`, `M1670-BS` → `M1670`, `93G80-14A` → `G80`, `12A3` → `1/2A3`. A designation
/// that does not fit the pattern is its own common name.
pub fn common_name(designation: &str) -> String {
    let d = normalize_fraction(designation);
    let (prefix, rest) = match ["1/2", "1/4", "1/8"].iter().find(|f| d.starts_with(**f)) {
        Some(f) => (*f, &d[f.len()..]),
        None => ("", d.trim_start_matches(|c: char| c.is_ascii_digit())),
    };
    let mut chars = rest.chars();
    let Some(letter) = chars.next().filter(|c| c.is_ascii_alphabetic()) else {
        return d;
    };
    let letter = letter.to_ascii_uppercase();
    if !('A'..='O').contains(&letter) {
        return d;
    }
    let digits: String = chars.take_while(char::is_ascii_digit).collect();
    if digits.is_empty() {
        return d;
    }
    format!("{prefix}{letter}{digits}")
}

impl Motor {
    /// A generic constant-thrust motor: thrust rises at ignition to `thrust_n`, holds, and drops
    /// to 0 at `burn_time_s`, so the total impulse is `thrust_n · burn_time_s` exactly and
    /// [`Motor::burn_time_s`] is `burn_time_s`. Manufacturer and source are `generic`,
    /// propellant unknown, no delays.
    pub fn constant(
        designation: &str,
        thrust_n: f64,
        burn_time_s: f64,
        total_mass_kg: f64,
        propellant_mass_kg: f64,
        diameter_m: f64,
        length_m: f64,
    ) -> Result<Motor> {
        require_positive("thrust_n", "N", thrust_n)?;
        require_positive("burn_time_s", "s", burn_time_s)?;
        let curve = ThrustCurve::new(vec![(0.0, thrust_n), (burn_time_s, thrust_n)])?;
        let motor = Motor {
            designation: designation.trim().to_string(),
            common_name: common_name(designation),
            manufacturer: "generic".to_string(),
            diameter_m,
            length_m,
            total_mass_kg,
            propellant_mass_kg,
            propellant: PropellantKind::Unknown,
            delays: String::new(),
            curve,
            source: "generic".to_string(),
            info: MotorInfo::default(),
        };
        motor.validate()?;
        Ok(motor)
    }

    /// Checks a motor built by hand: non-empty designation, positive dimensions and masses,
    /// propellant lighter than the loaded motor. All problems are reported at once.
    pub fn validate(&self) -> Result<()> {
        let mut errors = Vec::new();
        if self.designation.trim().is_empty() {
            errors.push(Error::invalid("motor.designation", "must not be empty"));
        }
        let checks = [
            ("motor.diameter_m", "m", self.diameter_m),
            ("motor.length_m", "m", self.length_m),
            ("motor.total_mass_kg", "kg", self.total_mass_kg),
            ("motor.propellant_mass_kg", "kg", self.propellant_mass_kg),
        ];
        for (field, unit, value) in checks {
            if let Err(e) = require_positive(field, unit, value) {
                errors.push(e);
            }
        }
        if self.propellant_mass_kg.is_finite()
            && self.total_mass_kg.is_finite()
            && self.propellant_mass_kg >= self.total_mass_kg
        {
            errors.push(Error::out_of_range(
                "motor.propellant_mass_kg",
                format!("must be < motor.total_mass_kg ({} kg)", self.total_mass_kg),
                self.propellant_mass_kg,
            ));
        }
        match errors.len() {
            0 => Ok(()),
            1 => Err(errors.remove(0)),
            _ => Err(Error::Many(errors)),
        }
    }

    /// Total impulse, N·s (trapezoid rule over the curve).
    pub fn total_impulse_ns(&self) -> f64 {
        self.curve.total_impulse_ns()
    }

    /// Burn time, s: the RASP convention, time of the last data point (OpenRocket uses the
    /// span above 5 % of peak thrust instead).
    pub fn burn_time_s(&self) -> f64 {
        self.curve.last_time_s()
    }

    /// Average thrust over the burn time, N: `I_tot / t_b`. This is the report's `Fb`.
    pub fn average_thrust_n(&self) -> f64 {
        self.total_impulse_ns() / self.burn_time_s()
    }

    /// Peak thrust, N.
    pub fn peak_thrust_n(&self) -> f64 {
        self.curve.peak_thrust_n()
    }

    /// Thrust at `t_s` after ignition, N (linear interpolation, 0 outside the burn).
    pub fn thrust_at(&self, t_s: f64) -> f64 {
        self.curve.thrust_at(t_s)
    }

    /// Impulse delivered from ignition to `t_s`, N·s.
    pub fn impulse_at(&self, t_s: f64) -> f64 {
        self.curve.impulse_at(t_s)
    }

    /// Mass of the empty casing (loaded mass minus propellant), kg.
    pub fn casing_mass_kg(&self) -> f64 {
        self.total_mass_kg - self.propellant_mass_kg
    }

    /// Propellant left at `t_s`, kg: `m_prop·(1 − I(t)/I_tot)` (burned in proportion to the
    /// impulse delivered).
    pub fn propellant_mass_at(&self, t_s: f64) -> f64 {
        self.propellant_mass_kg * (1.0 - self.impulse_at(t_s) / self.total_impulse_ns())
    }

    /// Motor mass at `t_s`, kg: casing plus remaining propellant.
    pub fn mass_at(&self, t_s: f64) -> f64 {
        self.casing_mass_kg() + self.propellant_mass_at(t_s)
    }

    /// Propellant mass flow at `t_s`, kg/s (positive): `m_prop·F(t)/I_tot`.
    pub fn mass_flow_at(&self, t_s: f64) -> f64 {
        self.propellant_mass_kg * self.thrust_at(t_s) / self.total_impulse_ns()
    }
}

/// One delay a motor's data lists (its `delays`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum ListedDelay {
    /// The charge fires this many seconds after burnout (0: a booster's, at burnout).
    Seconds(f64),
    /// Plugged (`P`): no ejection charge.
    Plugged,
}

impl std::fmt::Display for ListedDelay {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ListedDelay::Seconds(s) => write!(f, "{s}"),
            ListedDelay::Plugged => f.write_str("P"),
        }
    }
}

impl Motor {
    /// The delays the motor's data lists (`delays`, dash-separated as read: `0-3-5-7`, `P`,
    /// `6-10-14`), in order; a token that is neither a number of seconds nor `P` (some files
    /// write `S-M-L`) is left out. Empty when the data lists none.
    pub fn listed_delays(&self) -> Vec<ListedDelay> {
        self.delays
            .split(['-', ',', ' '])
            .map(str::trim)
            .filter_map(|t| {
                if t.eq_ignore_ascii_case("p") {
                    Some(ListedDelay::Plugged)
                } else {
                    t.parse::<f64>()
                        .ok()
                        .filter(|s| s.is_finite() && *s >= 0.0)
                        .map(ListedDelay::Seconds)
                }
            })
            .collect()
    }
}

/// The ejection delay (s) a motor name carries after its last `-`: `C6-5` → 5, `A3-4T` → 4,
/// `C6-0` → 0 (a booster: the charge fires at burnout). None when the name has no delay
/// (`C6`), is plugged (`-P`) or the suffix is not a number.
pub fn ejection_delay_from_name(name: &str) -> Option<f64> {
    let (_, suffix) = name.trim().rsplit_once('-')?;
    let digits: String = suffix
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let d: f64 = digits.parse().ok()?;
    (d.is_finite() && (0.0..=60.0).contains(&d)).then_some(d)
}

/// The report's validation motor: a ½A3 taken as constant thrust, 3.8 N for 0.325 s
/// (1.235 N·s), with the masses and size of the Estes ½A3T data file (6.6 g loaded, 2.0 g
/// propellant, 13 × 45 mm). See the reading notes, "Inputs the report leaves unstated".
pub fn report_validation_motor() -> Motor {
    Motor::constant("1/2A3-const", 3.8, 0.325, 0.0066, 0.0020, 0.013, 0.045)
        .expect("the validation motor's constants are positive and consistent")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listed_delays_parsed_from_the_data() {
        let with = |d: &str| Motor {
            delays: d.into(),
            ..report_validation_motor()
        };
        use ListedDelay::{Plugged, Seconds};
        assert_eq!(
            with("0-3-5-7").listed_delays(),
            [Seconds(0.0), Seconds(3.0), Seconds(5.0), Seconds(7.0)]
        );
        assert_eq!(with("P").listed_delays(), [Plugged]);
        assert_eq!(with("6-10-14-P").listed_delays().len(), 4);
        assert_eq!(with("S-M-L").listed_delays(), []);
        assert_eq!(with("").listed_delays(), []);
        assert_eq!(Seconds(4.5).to_string(), "4.5");
    }

    #[test]
    fn impulse_classes() {
        for (i, class) in [
            (0.3, "1/8A"),
            (1.09, "1/2A"),
            (2.5, "A"),
            (2.51, "B"),
            (8.82, "C"),
            (2120.0, "K"),
            (7579.0, "M"),
            (0.0, "?"),
            (f64::NAN, "?"),
        ] {
            assert_eq!(impulse_class(i), class, "{i}");
        }
    }

    #[test]
    fn delays_from_names() {
        for (name, d) in [
            ("C6-5", Some(5.0)),
            ("A3-4T", Some(4.0)),
            ("C6-0", Some(0.0)),
            ("C6", None),
            ("C6-P", None),
            ("1/2A3-const", None),
            ("H128W-14A", Some(14.0)),
        ] {
            assert_eq!(ejection_delay_from_name(name), d, "{name}");
        }
    }

    #[test]
    fn common_name_rule_cases() {
        let cases = [
            ("1/2A3T", "1/2A3"),
            ("1/2A3-const", "1/2A3"),
            ("12A3", "1/2A3"),
            ("A8", "A8"),
            ("B6-0", "B6"),
            ("C6-0", "C6"),
            ("F52C", "F52"),
            ("G80-SK", "G80"),
            ("G80NBT", "G80"),
            ("H128W", "H128"),
            ("J350W-L", "J350"),
            ("M1670-BS", "M1670"),
            ("93G80-14A", "G80"),
            ("h128w", "H128"),
            ("Mystery", "Mystery"),
            ("Z9", "Z9"),
        ];
        for (designation, expected) in cases {
            assert_eq!(common_name(designation), expected, "{designation}");
        }
    }

    #[test]
    fn manufacturer_aliases() {
        assert_eq!(canonical_manufacturer("E"), "Estes Industries");
        assert_eq!(canonical_manufacturer(" estes "), "Estes Industries");
        assert_eq!(canonical_manufacturer("AT"), "AeroTech");
        assert_eq!(canonical_manufacturer("Aerotech"), "AeroTech");
        assert_eq!(canonical_manufacturer("CTI"), "Cesaroni Technology");
        assert_eq!(canonical_manufacturer("Acme Rocketry"), "Acme Rocketry");
        assert_eq!(
            canonical_manufacturer("Animal_Motor_Works"),
            "Animal Motor Works"
        );
        assert_eq!(canonical_manufacturer("KBA"), "Kosdon by AeroTech");
        assert!(manufacturer_matches("Estes", "Estes Industries"));
        assert!(manufacturer_matches("estes ind", "Estes Industries"));
        assert!(manufacturer_matches("AT", "AeroTech"));
        assert!(manufacturer_matches("Cesaroni", "Cesaroni Technology"));
        assert!(!manufacturer_matches("AeroTech", "Cesaroni Technology"));
        assert!(!manufacturer_matches("", "AeroTech"));
        // The RASP headers of OpenRocket's example motors (G80T, G64W, I1299N, L540).
        for header in ["RCS/Aerotech", "AERO", "AT-RMS"] {
            assert_eq!(canonical_manufacturer(header), "AeroTech", "{header}");
        }
        assert!(manufacturer_matches("HyperTEK", "HT"));
        assert_eq!(propellant_of_manufacturer("E"), PropellantKind::BlackPowder);
        assert_eq!(propellant_of_manufacturer("CTI"), PropellantKind::Composite);
        assert_eq!(propellant_of_manufacturer("Acme"), PropellantKind::Unknown);
    }

    #[test]
    fn propellant_kind_serializes_snake_case() {
        let json = serde_json::to_string(&PropellantKind::BlackPowder).expect("serialize");
        assert_eq!(json, "\"black_powder\"");
        let back: PropellantKind = serde_json::from_str("\"composite\"").expect("deserialize");
        assert_eq!(back, PropellantKind::Composite);
    }

    #[test]
    fn validation_motor_is_exactly_constant() {
        let m = report_validation_motor();
        assert_eq!(m.designation, "1/2A3-const");
        assert_eq!(m.common_name, "1/2A3");
        assert_eq!(m.source, "generic");
        assert!((m.total_impulse_ns() - 3.8 * 0.325).abs() < 1e-15);
        assert_eq!(m.burn_time_s(), 0.325);
        assert!((m.average_thrust_n() - 3.8).abs() < 1e-14);
        assert_eq!(m.peak_thrust_n(), 3.8);
        assert_eq!(m.thrust_at(0.0), 3.8);
        assert_eq!(m.thrust_at(0.1), 3.8);
        assert_eq!(m.thrust_at(0.33), 0.0);
        assert!((m.casing_mass_kg() - 0.0046).abs() < 1e-15);
        // Half the impulse delivered → half the propellant left.
        assert!((m.propellant_mass_at(0.1625) - 0.0010).abs() < 1e-15);
        assert!((m.mass_at(0.0) - 0.0066).abs() < 1e-15);
        assert!((m.mass_at(1.0) - 0.0046).abs() < 1e-15);
        assert!((m.mass_flow_at(0.2) - 0.0020 / 0.325).abs() < 1e-12);
        assert_eq!(m.mass_flow_at(0.4), 0.0);
    }

    #[test]
    fn constant_rejects_bad_inputs_naming_the_field() {
        let cases = [
            (
                Motor::constant("X", 0.0, 1.0, 0.01, 0.005, 0.018, 0.07),
                "thrust_n",
            ),
            (
                Motor::constant("X", 1.0, -1.0, 0.01, 0.005, 0.018, 0.07),
                "burn_time_s",
            ),
            (
                Motor::constant("X", 1.0, 1.0, 0.01, 0.02, 0.018, 0.07),
                "motor.propellant_mass_kg",
            ),
            (
                Motor::constant("X", 1.0, 1.0, 0.01, 0.005, 0.0, 0.07),
                "motor.diameter_m",
            ),
            (
                Motor::constant(" ", 1.0, 1.0, 0.01, 0.005, 0.018, 0.07),
                "motor.designation",
            ),
        ];
        for (result, field) in cases {
            let err = result.expect_err("invalid");
            assert!(err.to_string().starts_with(field), "{field}: {err}");
        }
    }

    #[test]
    fn validate_reports_every_bad_field() {
        let mut m = report_validation_motor();
        m.length_m = -1.0;
        m.total_mass_kg = f64::NAN;
        let err = m.validate().expect_err("two bad fields");
        let text = err.to_string();
        assert!(matches!(err, Error::Many(ref v) if v.len() == 2), "{text}");
        assert!(
            text.contains("motor.length_m") && text.contains("motor.total_mass_kg"),
            "{text}"
        );
    }

    #[test]
    fn mass_flow_integrates_to_propellant_mass() {
        let catalog = Catalog::bundled();
        for motor in catalog.motors() {
            let n = 20_000;
            let tb = motor.burn_time_s();
            let dt = tb / n as f64;
            let integral: f64 = (0..n)
                .map(|k| {
                    let (a, b) = (dt * k as f64, dt * (k + 1) as f64);
                    // Stay just inside the burn at the ends so a step at ignition or burnout counts.
                    let (a, b) = (a.max(1e-12), b.min(tb));
                    0.5 * (b - a) * (motor.mass_flow_at(a) + motor.mass_flow_at(b))
                })
                .sum();
            let rel = (integral - motor.propellant_mass_kg).abs() / motor.propellant_mass_kg;
            assert!(
                rel < 1e-3,
                "{}: ∫ṁ = {integral} vs {}",
                motor.designation,
                motor.propellant_mass_kg
            );
            // And the mass bookkeeping is consistent at burnout.
            assert!((motor.mass_at(tb) - motor.casing_mass_kg()).abs() < 1e-12);
        }
    }
}
