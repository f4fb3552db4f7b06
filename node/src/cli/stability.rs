//! `tipoff stability`: Barrowman static stability and α_crit of a rocket with a motor.

use clap::Args;
use serde::Serialize;
use tipoff_estimator::large_angle::LargeAngleModel;
use tipoff_estimator::stability::{Component, stability_at_cg};

use super::scenario::{RocketArgs, print_json};

/// Arguments of `tipoff stability`.
#[derive(Debug, Clone, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    rocket: RocketArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// The `stability --json` object.
#[derive(Debug, Serialize)]
struct StabilityReport {
    rocket: String,
    motor: String,
    cna_per_rad: f64,
    cp_m: f64,
    cg_m: f64,
    static_margin_cal: f64,
    zs_m: f64,
    alpha_crit_deg: f64,
    dmc: f64,
    mass_kg: f64,
    inertia_kg_m2: f64,
    cd0: f64,
    components: Vec<Component>,
}

/// Runs `tipoff stability`.
pub fn run(args: &StabilityArgs) -> anyhow::Result<()> {
    let loaded = args.rocket.load()?;
    let rocket = args.rocket.apply_overrides(&loaded.rocket)?;
    let lo = rocket.liftoff(&loaded.motor)?;
    let st = stability_at_cg(&rocket, lo.cg_m);
    let model = LargeAngleModel::new(&rocket, &st);
    let report = StabilityReport {
        rocket: rocket.name.clone(),
        motor: loaded.motor.designation.clone(),
        cna_per_rad: st.cna_per_rad,
        cp_m: st.cp_m,
        cg_m: st.cg_m,
        static_margin_cal: st.static_margin_cal,
        zs_m: st.zs_m,
        alpha_crit_deg: model.alpha_crit_rad().to_degrees(),
        dmc: st.dmc,
        mass_kg: lo.mass_kg,
        inertia_kg_m2: lo.inertia_kg_m2,
        cd0: rocket.cd0(),
        components: st.components.clone(),
    };
    if args.json {
        return print_json(&report);
    }
    println!("{} with {}", report.rocket, report.motor);
    println!();
    println!(
        "  {:<12} {:>12} {:>10}",
        "component", "CNα (1/rad)", "Cp (mm)"
    );
    for c in &report.components {
        println!(
            "  {:<12} {:>12.3} {:>10.1}",
            c.name,
            c.cna_per_rad,
            c.cp_m * 1e3
        );
    }
    println!(
        "  {:<12} {:>12.3} {:>10.1}",
        "total",
        report.cna_per_rad,
        report.cp_m * 1e3
    );
    println!();
    println!(
        "  CG               {:>8.1} mm   (mass {:.1} g, inertia {:.3e} kg·m²)",
        report.cg_m * 1e3,
        report.mass_kg * 1e3,
        report.inertia_kg_m2
    );
    println!("  Zs = Cg − Cp     {:>8.1} mm", report.zs_m * 1e3);
    let verdict = if report.static_margin_cal > 0.0 {
        "stable"
    } else {
        "UNSTABLE"
    };
    println!(
        "  static margin    {:>8.2} cal  ({verdict})",
        report.static_margin_cal
    );
    println!(
        "  α_crit           {:>8.1} °    (pitching moment stops restoring)",
        report.alpha_crit_deg
    );
    println!("  DMC              {:>8.3e} m⁴", report.dmc);
    println!("  Cd0              {:>8.3}", report.cd0);
    Ok(())
}
