//! thrustcurve.org's metadata of a motor folder: `motors_metadata.json` (one record per motor)
//! and `simfile_to_motor.json` (each data file's simfile id → its motor, source and licence), as
//! OpenRocket's mirror of thrustcurve.org carries them. See `../shared/motors/SOURCES.md`.

use std::collections::HashMap;

use serde::Deserialize;
use tipoff_estimator::motor::{Motor, TcSource};

/// thrustcurve.org's record of one motor (the fields tipoff uses).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct MotorRecord {
    /// Manufacturer, full name (`Cesaroni Technology`).
    pub manufacturer: String,
    /// Designation (`7579M1520-P`).
    pub designation: String,
    /// Common name (`M1520`).
    #[serde(default)]
    pub common_name: Option<String>,
    /// Impulse class letter.
    #[serde(default)]
    pub impulse_class: Option<String>,
    /// `SU`, `reload` or `hybrid`.
    #[serde(default, rename = "type")]
    pub motor_type: Option<String>,
    /// Total impulse, N·s.
    #[serde(default)]
    pub tot_impulse_ns: Option<f64>,
    /// Burn time, s (thrustcurve.org's definition).
    #[serde(default)]
    pub burn_time_s: Option<f64>,
    /// Delays, comma-separated (`5,7,10`; `P` plugged; empty unknown).
    #[serde(default)]
    pub delays: Option<String>,
    /// The case.
    #[serde(default)]
    pub case_info: Option<String>,
    /// The propellant.
    #[serde(default)]
    pub prop_info: Option<String>,
    /// Sparky propellant.
    #[serde(default)]
    pub sparky: Option<bool>,
    /// Number of data files thrustcurve.org holds for the motor.
    #[serde(default)]
    pub data_files: Option<u32>,
}

/// One data file's entry of `simfile_to_motor.json`.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SimfileRecord {
    /// The motor it gives.
    pub motor_id: String,
    /// `cert`, `mfr` or `user`.
    #[serde(default)]
    pub source: Option<String>,
    /// `PD` when public domain, else null or another licence.
    #[serde(default)]
    pub license: Option<String>,
}

#[derive(Deserialize)]
struct MotorsFile {
    motors: HashMap<String, MotorRecord>,
}

/// The metadata of a folder (or several, merged).
#[derive(Debug, Clone, Default)]
pub struct Metadata {
    /// Motor id → record.
    pub motors: HashMap<String, MotorRecord>,
    /// Simfile id → entry.
    pub simfiles: HashMap<String, SimfileRecord>,
}

impl Metadata {
    /// Reads `motors_metadata.json`'s text into `self`; an error names what serde_json found.
    pub fn add_motors(&mut self, text: &str) -> Result<usize, String> {
        let file: MotorsFile = serde_json::from_str(text).map_err(|e| e.to_string())?;
        let n = file.motors.len();
        self.motors.extend(file.motors);
        Ok(n)
    }

    /// Reads `simfile_to_motor.json`'s text into `self`.
    pub fn add_simfiles(&mut self, text: &str) -> Result<usize, String> {
        let file: HashMap<String, SimfileRecord> =
            serde_json::from_str(text).map_err(|e| e.to_string())?;
        let n = file.len();
        self.simfiles.extend(file);
        Ok(n)
    }

    /// Whether any metadata was read.
    pub fn is_empty(&self) -> bool {
        self.motors.is_empty() && self.simfiles.is_empty()
    }

    /// The record of the motor a simfile gives, if both are known.
    pub fn record_of_simfile(&self, simfile_id: &str) -> Option<(&str, &MotorRecord)> {
        let sim = self.simfiles.get(simfile_id)?;
        self.motors
            .get(&sim.motor_id)
            .map(|r| (sim.motor_id.as_str(), r))
    }

    /// Fills `motor`'s identity from the metadata of its simfile id (already in
    /// `motor.info.simfile_id`): motor id, data source and licence, and from the motor's record
    /// the manufacturer, thrustcurve.org's designation (an alias when the header's differs),
    /// type, case, propellant, sparky, its impulse and burn time, and the delays when the
    /// header lists none. A motor whose simfile the metadata does not know is left as it is.
    pub fn enrich(&self, motor: &mut Motor) {
        let Some(id) = motor.info.simfile_id.clone() else {
            return;
        };
        let Some(sim) = self.simfiles.get(&id) else {
            return;
        };
        motor.info.motor_id = Some(sim.motor_id.clone());
        motor.info.data_source = match sim.source.as_deref() {
            Some("cert") => Some(TcSource::Cert),
            Some("mfr") => Some(TcSource::Mfr),
            Some("user") => Some(TcSource::User),
            _ => None,
        };
        motor.info.public_domain = sim.license.as_deref() == Some("PD");
        let Some(record) = self.motors.get(&sim.motor_id) else {
            return;
        };
        motor.manufacturer = record.manufacturer.clone();
        if !record.designation.eq_ignore_ascii_case(&motor.designation)
            && !motor.info.aliases.contains(&record.designation)
        {
            motor.info.aliases.push(record.designation.clone());
        }
        motor.info.motor_type = record.motor_type.clone();
        motor.info.case_info = record.case_info.clone().filter(|s| !s.is_empty());
        motor.info.propellant_info = record.prop_info.clone().filter(|s| !s.is_empty());
        motor.info.sparky = record.sparky;
        motor.info.tc_total_impulse_ns = record.tot_impulse_ns;
        motor.info.tc_burn_time_s = record.burn_time_s;
        if motor.delays.trim().is_empty()
            && let Some(d) = record.delays.as_deref().filter(|d| !d.is_empty())
        {
            motor.delays = d.replace(',', "-").replace(' ', "");
        }
    }
}
