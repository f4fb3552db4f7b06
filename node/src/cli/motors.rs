//! `tipoff motors` and `tipoff motor show NAME`: the motor catalog.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use serde::Serialize;
use tipoff_estimator::motor::{Motor, PropellantKind};

use super::scenario::{load_catalog, print_json};

/// Arguments of `tipoff motors`.
#[derive(Debug, Clone, Args)]
pub struct MotorsArgs {
    /// Extra directory of .eng/.rse files (repeatable).
    #[arg(long = "motor-dir", value_name = "DIR")]
    motor_dirs: Vec<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// `tipoff motor ...`.
#[derive(Debug, Clone, Subcommand)]
pub enum MotorCommand {
    /// Show one motor of the catalog, with its thrust curve.
    Show {
        /// Designation or common name (e.g. C6, 1/2A3T, H128W).
        name: String,
        /// Manufacturer, where the name alone is ambiguous.
        #[arg(long)]
        manufacturer: Option<String>,
        /// Extra directory of .eng/.rse files (repeatable).
        #[arg(long = "motor-dir", value_name = "DIR")]
        motor_dirs: Vec<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

/// One catalog row.
#[derive(Debug, Serialize)]
struct MotorRow {
    designation: String,
    common_name: String,
    manufacturer: String,
    diameter_m: f64,
    length_m: f64,
    total_impulse_ns: f64,
    average_thrust_n: f64,
    peak_thrust_n: f64,
    burn_time_s: f64,
    total_mass_kg: f64,
    propellant_mass_kg: f64,
    propellant: PropellantKind,
    /// The delays the data lists (s, or `P` = plugged), as a flyer writes them after the dash.
    delays: Vec<String>,
    source: String,
}

impl From<&Motor> for MotorRow {
    fn from(m: &Motor) -> Self {
        MotorRow {
            designation: m.designation.clone(),
            common_name: m.common_name.clone(),
            manufacturer: m.manufacturer.clone(),
            diameter_m: m.diameter_m,
            length_m: m.length_m,
            total_impulse_ns: m.total_impulse_ns(),
            average_thrust_n: m.average_thrust_n(),
            peak_thrust_n: m.peak_thrust_n(),
            burn_time_s: m.burn_time_s(),
            total_mass_kg: m.total_mass_kg,
            propellant_mass_kg: m.propellant_mass_kg,
            propellant: m.propellant.clone(),
            delays: m.listed_delays().iter().map(ToString::to_string).collect(),
            source: m.source.clone(),
        }
    }
}

fn print_table(rows: &[MotorRow]) {
    println!(
        "{:<10} {:<22} {:>5} {:>9} {:>8} {:>7} {:>8} {:>7} delays (s)",
        "motor", "manufacturer", "mm", "I (N·s)", "Favg (N)", "tb (s)", "mass (g)", "prop (g)"
    );
    for r in rows {
        println!(
            "{:<10} {:<22} {:>5.0} {:>9.2} {:>8.2} {:>7.2} {:>8.1} {:>7.1} {}",
            r.designation,
            r.manufacturer,
            r.diameter_m * 1e3,
            r.total_impulse_ns,
            r.average_thrust_n,
            r.burn_time_s,
            r.total_mass_kg * 1e3,
            r.propellant_mass_kg * 1e3,
            if r.delays.is_empty() {
                "none listed".to_string()
            } else {
                r.delays.join("-")
            }
        );
    }
}

/// Runs `tipoff motors`.
pub fn run_list(args: &MotorsArgs) -> anyhow::Result<()> {
    let catalog = load_catalog(&args.motor_dirs)?;
    let rows: Vec<MotorRow> = catalog.motors().iter().map(MotorRow::from).collect();
    if args.json {
        return print_json(&rows);
    }
    print_table(&rows);
    Ok(())
}

/// Runs `tipoff motor show`.
pub fn run_motor(cmd: &MotorCommand) -> anyhow::Result<()> {
    let MotorCommand::Show {
        name,
        manufacturer,
        motor_dirs,
        json,
    } = cmd;
    let catalog = load_catalog(motor_dirs)?;
    let motor = catalog
        .find(name, manufacturer.as_deref())
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    #[derive(Serialize)]
    struct Shown<'a> {
        #[serde(flatten)]
        row: MotorRow,
        thrust_curve: &'a [(f64, f64)],
    }
    let shown = Shown {
        row: MotorRow::from(motor),
        thrust_curve: motor.curve.points(),
    };
    if *json {
        return print_json(&shown);
    }
    print_table(std::slice::from_ref(&shown.row));
    println!();
    println!("  source: {}", shown.row.source);
    println!("  thrust curve (t s, F N):");
    for (t, f) in shown.thrust_curve {
        println!("    {t:>7.3} {f:>9.3}");
    }
    Ok(())
}
