//! Flags shared by every command that evaluates one rocket in one set of pad conditions
//! (`stability`, `estimate`, `simulate`, `design`, `plot`), and the loading of rocket files and
//! motor catalogs. Raw flags become validated estimator inputs here, in one step.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use tipoff_estimator::advice::Limits;
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::conditions::Conditions;
use tipoff_estimator::estimates::{Constants, TurnLoss};
use tipoff_estimator::motor::{Catalog, Motor};
use tipoff_estimator::rocket::Rocket;

/// The rocket file, the motor and the motor catalog.
#[derive(Debug, Clone, Args)]
pub struct RocketArgs {
    /// Rocket file (TOML), e.g. config/rockets/report-validation.toml.
    #[arg(long, value_name = "FILE")]
    pub rocket: PathBuf,
    /// Motor by catalog name (designation or common name, e.g. C6, 1/2A3T, H128W); default: the
    /// rocket file's reference motor.
    #[arg(long, value_name = "NAME")]
    pub motor: Option<String>,
    /// Manufacturer, where the motor name alone is ambiguous (e.g. G80).
    #[arg(long, value_name = "NAME")]
    pub manufacturer: Option<String>,
    /// Extra directory of .eng/.rse files to add to the bundled catalog (repeatable).
    #[arg(long = "motor-dir", value_name = "DIR")]
    pub motor_dirs: Vec<PathBuf>,
    /// Fin span override (m).
    #[arg(long = "fin-span", value_name = "M", allow_hyphen_values = true)]
    pub fin_span_m: Option<f64>,
    /// Loaded CG override (m from the nose tip).
    #[arg(long = "cg", value_name = "M", allow_hyphen_values = true)]
    pub cg_m: Option<f64>,
}

/// Pad conditions: launcher, wind, error specifications, site.
#[derive(Debug, Clone, Args)]
pub struct ConditionArgs {
    /// Launcher length (m).
    #[arg(long = "launcher", value_name = "M", allow_hyphen_values = true, default_value_t = tipoff_estimator::conditions::DEFAULT_LAUNCHER_M)]
    pub launcher_m: f64,
    /// Mean wind speed (m/s).
    #[arg(
        long = "wind",
        value_name = "MPS",
        allow_hyphen_values = true,
        default_value_t = 0.0
    )]
    pub wind_mps: f64,
    /// Direction the wind blows from (deg clockwise from north).
    #[arg(
        long = "wind-from",
        value_name = "DEG",
        allow_hyphen_values = true,
        default_value_t = 0.0
    )]
    pub wind_from_deg: f64,
    /// Gust speed (m/s); default: the mean wind.
    #[arg(long = "gust", value_name = "MPS", allow_hyphen_values = true)]
    pub gust_mps: Option<f64>,
    /// Airframe error ψ (rad); default 0.018 (design procedure step 2).
    #[arg(
        long = "airframe-error",
        value_name = "RAD",
        allow_hyphen_values = true
    )]
    pub airframe_error_rad: Option<f64>,
    /// Thrust misalignment β (rad); default by propellant (−0.018 black powder, −0.006 composite).
    #[arg(
        long = "thrust-misalignment",
        value_name = "RAD",
        allow_hyphen_values = true
    )]
    pub thrust_misalignment_rad: Option<f64>,
    /// Site elevation above sea level (m); default 0 (a wind profile's heights above the site
    /// need it given, or the file's own).
    #[arg(long = "site-elevation", value_name = "M", allow_hyphen_values = true)]
    pub site_elevation_m: Option<f64>,
    /// Measured ground temperature at the site (K); default: the standard atmosphere's.
    #[arg(long = "site-temperature", value_name = "K")]
    pub site_temperature_k: Option<f64>,
    /// Largest angle of attack to allow (deg).
    #[arg(long = "alpha-max", value_name = "DEG", default_value_t = tipoff_estimator::advice::DEFAULT_ALPHA_MAX_DEG)]
    pub alpha_max_deg: f64,
    /// Reading of the turn loss (C9)–(C11): `induced` (the turn's induced drag, what the 3DOF
    /// supports) or `printed` (the report's form, to reproduce its figures).
    #[arg(long = "turn-loss", value_name = "READING", default_value = "induced", value_parser = ["induced", "printed"])]
    pub turn_loss: String,
}

impl ConditionArgs {
    /// The estimator's conditions (validated by the estimator itself, which names the field;
    /// flags are named here where they differ from the field).
    pub fn conditions(&self, rocket: &RocketArgs) -> anyhow::Result<Conditions> {
        let c = Conditions {
            launcher_m: self.launcher_m,
            wind_speed_mps: self.wind_mps,
            wind_from_deg: self.wind_from_deg,
            gust_mps: self.gust_mps.unwrap_or(self.wind_mps),
            airframe_error_rad: self.airframe_error_rad,
            thrust_misalignment_rad: self.thrust_misalignment_rad,
            site: Site {
                elevation_m: self.site_elevation_m.unwrap_or(0.0),
                temperature_k: self.site_temperature_k,
                pressure_pa: None,
            },
            fin_span_m: rocket.fin_span_m,
            cg_m: rocket.cg_m,
            constants: Constants {
                turn_loss: TurnLoss::from_name("--turn-loss", &self.turn_loss)?,
                ..Constants::default()
            },
        };
        c.validate()
            .map_err(|e| anyhow::anyhow!(flag_names(&e.to_string())))?;
        Ok(c)
    }

    /// The design limits with `--alpha-max`.
    pub fn limits(&self) -> anyhow::Result<Limits> {
        let l = Limits {
            alpha_max_deg: self.alpha_max_deg,
            ..Limits::default()
        };
        l.validate()
            .map_err(|e| anyhow::anyhow!(flag_names(&e.to_string())))?;
        Ok(l)
    }
}

/// Rewrites estimator field names in a message to the CLI flags a user typed.
pub fn flag_names(message: &str) -> String {
    const MAP: &[(&str, &str)] = &[
        ("launcher_m", "--launcher"),
        ("wind_speed_mps", "--wind"),
        ("wind_from_deg", "--wind-from"),
        ("gust_mps", "--gust"),
        ("airframe_error_rad", "--airframe-error"),
        ("thrust_misalignment_rad", "--thrust-misalignment"),
        ("fin_span_m", "--fin-span"),
        ("cg_m", "--cg"),
        ("limits.alpha_max_deg", "--alpha-max"),
        ("site.elevation_m", "--site-elevation"),
        ("site.temperature_k", "--site-temperature"),
    ];
    let mut out = message.to_string();
    for (field, flag) in MAP {
        if out.starts_with(field) {
            out = format!("{flag}{}", &out[field.len()..]);
            break;
        }
    }
    out
}

/// Reads and validates a rocket file.
pub fn load_rocket(path: &Path) -> anyhow::Result<Rocket> {
    let loaded = crate::rocket_file::load(path)
        .with_context(|| format!("cannot load rocket file {}", path.display()))?;
    Ok(loaded.rocket)
}

/// The bundled catalog plus every motor file under `dirs` (`tipoff_motors::load`): each file
/// skipped is one warning on stderr (file, line, why), then one summary line when folders were
/// given. Only a folder that cannot be read at all fails.
pub fn load_catalog(dirs: &[PathBuf]) -> anyhow::Result<Catalog> {
    let loaded = tipoff_motors::load(dirs)?;
    if !dirs.is_empty() {
        for skipped in &loaded.report.skipped {
            eprintln!("warning: motor file skipped: {skipped}");
        }
        eprintln!("motors: {}", loaded.report.summary());
    }
    Ok(loaded.catalog)
}

/// Loaded rocket, motor and catalog of one command.
#[derive(Debug)]
pub struct Loaded {
    /// The rocket as in its file (overrides are applied by the estimator from the conditions).
    pub rocket: Rocket,
    /// The motor chosen.
    pub motor: Motor,
    /// The catalog (bundled + user directories).
    pub catalog: Catalog,
}

impl RocketArgs {
    /// Loads the rocket, the catalog and the motor (`--motor`, else the file's reference motor).
    pub fn load(&self) -> anyhow::Result<Loaded> {
        let rocket = load_rocket(&self.rocket)?;
        let catalog = load_catalog(&self.motor_dirs)?;
        let motor = match &self.motor {
            Some(name) => catalog
                .find(name, self.manufacturer.as_deref())
                .map_err(|e| anyhow::anyhow!("--motor: {e}"))?
                .clone(),
            None => rocket.reference_motor(&catalog)?.ok_or_else(|| {
                anyhow::anyhow!(
                    "{} names no reference motor: give --motor NAME",
                    self.rocket.display()
                )
            })?,
        };
        Ok(Loaded {
            rocket,
            motor,
            catalog,
        })
    }

    /// The rocket with `--fin-span` and `--cg` applied.
    pub fn apply_overrides(&self, rocket: &Rocket) -> anyhow::Result<Rocket> {
        let mut r = match self.fin_span_m {
            Some(s) => rocket.with_fin_span(s).map_err(|e| {
                anyhow::anyhow!(flag_names(&e.to_string()).replace("fin span", "--fin-span"))
            })?,
            None => rocket.clone(),
        };
        if let Some(cg) = self.cg_m {
            r = r
                .with_cg(cg)
                .map_err(|e| anyhow::anyhow!(e.to_string().replace("cg must", "--cg must")))?;
        }
        Ok(r)
    }
}

/// Prints `value` as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> anyhow::Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}
