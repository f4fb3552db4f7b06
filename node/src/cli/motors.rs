//! `tipoff motors` and `tipoff motor show NAME`: the motor catalog, searched and shown.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use serde::Serialize;
use tipoff_estimator::motor::{Motor, MotorInfo, PropellantKind};
use tipoff_motors::{Filter, motor_class, search};

use super::scenario::{load_catalog, print_json};
use crate::plot::{Color, Figure, Panel, Series, render};

/// Arguments of `tipoff motors`.
#[derive(Debug, Clone, Args)]
pub struct MotorsArgs {
    /// Directory of motor files, read recursively: .eng, .rasp, .rse (repeatable).
    #[arg(long = "motor-dir", value_name = "DIR")]
    motor_dirs: Vec<PathBuf>,
    /// Only motors whose designation, other name or common name holds TEXT (any case: K8).
    #[arg(long, value_name = "TEXT")]
    search: Option<String>,
    /// Only motors of this impulse class (K, 1/2A).
    #[arg(long, value_name = "CLASS")]
    class: Option<String>,
    /// Only motors of this diameter, mm (within 0.5 mm).
    #[arg(long, value_name = "MM")]
    diameter: Option<f64>,
    /// Only motors of this manufacturer (AeroTech, AT, CTI, Loki, ...).
    #[arg(long, value_name = "NAME")]
    manufacturer: Option<String>,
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
        /// Directory of motor files, read recursively: .eng, .rasp, .rse (repeatable).
        #[arg(long = "motor-dir", value_name = "DIR")]
        motor_dirs: Vec<PathBuf>,
        /// Draw the thrust curve to FILE (.svg or .png).
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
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
    /// Impulse class as the motor is named (`K` for a K828).
    class: String,
    source: String,
    /// Identity and provenance (thrustcurve.org's metadata, where the folder has it).
    #[serde(flatten)]
    info: MotorInfo,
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
            class: motor_class(m),
            source: m.source.clone(),
            info: m.info.clone(),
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
    if let Some(d) = args.diameter
        && !(d.is_finite() && d > 0.0)
    {
        anyhow::bail!("--diameter must be a diameter in mm > 0, got {d}");
    }
    let catalog = load_catalog(&args.motor_dirs)?;
    let filter = Filter {
        text: args.search.clone(),
        class: args.class.clone(),
        diameter_mm: args.diameter,
        manufacturer: args.manufacturer.clone(),
    };
    let rows: Vec<MotorRow> = search(&catalog, &filter)
        .into_iter()
        .map(MotorRow::from)
        .collect();
    if rows.is_empty() && filter != Filter::default() {
        eprintln!("no motor of the {} in the catalog matches", catalog.len());
    }
    if args.json {
        return print_json(&rows);
    }
    print_table(&rows);
    Ok(())
}

/// The thrust curve of `motor` as a figure: the points joined, and the average thrust over our
/// burn time dashed.
pub fn curve_figure(motor: &Motor) -> Figure {
    let mut panel = Panel::new(
        format!(
            "{} {} — {:.1} N·s, {:.2} s, {:.1} N average",
            motor.manufacturer,
            motor.designation,
            motor.total_impulse_ns(),
            motor.burn_time_s(),
            motor.average_thrust_n()
        ),
        "time after ignition (s)",
        "thrust (N)",
    );
    let mut points = motor.curve.points().to_vec();
    // The drop to zero after the last point (a curve ending at a thrust).
    if let Some(&(t, f)) = points.last()
        && f > 0.0
    {
        points.push((t, 0.0));
    }
    panel
        .series
        .push(Series::line("thrust curve", points, Color::BLUE));
    panel.series.push(Series::dashed(
        "average thrust",
        vec![
            (0.0, motor.average_thrust_n()),
            (motor.burn_time_s(), motor.average_thrust_n()),
        ],
        Color::ORANGE,
    ));
    panel.zero_line = true;
    let source = motor
        .source
        .rsplit(['/', '\\'])
        .next()
        .unwrap_or(&motor.source);
    Figure::single(format!("Thrust curve ({source})"), panel)
}

/// Runs `tipoff motor show`.
pub fn run_motor(cmd: &MotorCommand) -> anyhow::Result<()> {
    let MotorCommand::Show {
        name,
        manufacturer,
        motor_dirs,
        plot,
        json,
    } = cmd;
    let catalog = load_catalog(motor_dirs)?;
    // A data file by its name or simfile id (the files not chosen for a motor), else a name.
    let motor = match catalog.find_file(name) {
        Some(m) if manufacturer.is_none() => m,
        _ => catalog
            .find(name, manufacturer.as_deref())
            .map_err(|e| anyhow::anyhow!("{e}"))?,
    };
    let other_files: Vec<String> = catalog.others_of(motor).map(|m| m.source.clone()).collect();
    #[derive(Serialize)]
    struct Shown<'a> {
        #[serde(flatten)]
        row: MotorRow,
        /// The motor's other data files (reachable by file name or simfile id).
        other_files: Vec<String>,
        thrust_curve: &'a [(f64, f64)],
    }
    let shown = Shown {
        row: MotorRow::from(motor),
        other_files,
        thrust_curve: motor.curve.points(),
    };
    if let Some(path) = plot {
        render(&curve_figure(motor), path)?;
        eprintln!("thrust curve drawn to {}", path.display());
    }
    if *json {
        return print_json(&shown);
    }
    print_table(std::slice::from_ref(&shown.row));
    println!();
    let info = &shown.row.info;
    let or_unknown = |v: &Option<String>| v.clone().unwrap_or_else(|| "not known".into());
    println!("  class: {}", shown.row.class);
    if !info.aliases.is_empty() {
        println!("  also named: {}", info.aliases.join(", "));
    }
    println!("  type: {}", or_unknown(&info.motor_type));
    println!("  case: {}", or_unknown(&info.case_info));
    println!("  propellant: {}", or_unknown(&info.propellant_info));
    if let Some(sparky) = info.sparky {
        println!("  sparky: {}", if sparky { "yes" } else { "no" });
    }
    println!(
        "  delays: {}",
        if shown.row.delays.is_empty() {
            "none listed".to_string()
        } else {
            shown.row.delays.join("-")
        }
    );
    println!("  source: {}", shown.row.source);
    if let Some(d) = info.data_source {
        println!(
            "  data: {}{}",
            match d {
                tipoff_estimator::motor::TcSource::Cert => "certification",
                tipoff_estimator::motor::TcSource::Mfr => "manufacturer",
                tipoff_estimator::motor::TcSource::User => "user",
            },
            if info.public_domain {
                ", public domain"
            } else {
                ""
            }
        );
    }
    if let (Some(i), Some(t)) = (info.tc_total_impulse_ns, info.tc_burn_time_s) {
        println!("  thrustcurve.org's figures: {i} N·s, burn time {t} s (its definition)");
    }
    for other in &shown.other_files {
        println!("  other file: {other}");
    }
    println!("  thrust curve (t s, F N):");
    for (t, f) in shown.thrust_curve {
        println!("    {t:>7.3} {f:>9.3}");
    }
    Ok(())
}
