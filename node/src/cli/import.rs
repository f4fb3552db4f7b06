//! `tipoff import FILE.ork`: an OpenRocket design as tipoff sees it, and everything the import
//! approximated or ignored, by component name; `--out` writes it as our TOML.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use serde::Serialize;
use tipoff_estimator::Catalog;
use tipoff_estimator::atmosphere::standard_atmosphere;
use tipoff_estimator::drag::DragBreakdown;
use tipoff_estimator::rocket::Rocket;
use tipoff_estimator::stability::stability_at_cg;
use tipoff_ork::{Import, MotorChoice, RecoveryDevice, Warning};

use super::scenario::print_json;
use crate::rocket_file;

/// Arguments of `tipoff import`.
#[derive(Debug, Clone, Args)]
pub struct ImportArgs {
    /// The OpenRocket file (.ork: zip, gzip or plain XML).
    pub file: PathBuf,
    /// Write the rocket as tipoff's TOML to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Drag at one Mach number in the standard sea-level atmosphere.
#[derive(Debug, Serialize)]
struct DragRow {
    mach: f64,
    reynolds: f64,
    #[serde(flatten)]
    cd: DragBreakdown,
}

/// The `import --json` object.
#[derive(Debug, Serialize)]
struct ImportReport<'a> {
    file: String,
    format_version: &'a str,
    rocket: &'a Rocket,
    airframe_mass_kg: f64,
    airframe_cg_m: f64,
    airframe_inertia_kg_m2: f64,
    motor: Option<&'a MotorChoice>,
    loaded_cg_m: Option<f64>,
    cp_m: f64,
    static_margin_cal: Option<f64>,
    reference_area_m2: f64,
    openrocket_reference_area_m2: f64,
    drag: Vec<DragRow>,
    recovery: &'a [RecoveryDevice],
    warnings: &'a [Warning],
}

/// Runs `tipoff import`.
pub fn run(args: &ImportArgs) -> anyhow::Result<()> {
    let bytes = rocket_file::read_bounded(&args.file)?;
    let name = args.file.display().to_string();
    let import: Import =
        tipoff_ork::import(&bytes, &name).with_context(|| format!("cannot import {name}"))?;
    let r = &import.rocket;
    let (m, cg, inertia) = r.airframe()?;
    let motor = r.reference_motor(&Catalog::bundled())?;
    let loaded_cg = match &motor {
        Some(mo) => Some(r.liftoff(mo)?.cg_m),
        None => None,
    };
    let st = stability_at_cg(r, loaded_cg.unwrap_or(cg));
    let sref = r.reference_area_m2();
    let air = standard_atmosphere(0.0);
    let nu = tipoff_estimator::drag::kinematic_viscosity_m2_s(air.temperature_k, air.density_kg_m3);
    let drag: Vec<DragRow> = match &r.aero.drag.buildup {
        None => Vec::new(),
        Some(b) => [0.1, 0.2, 0.3, 0.5, 0.8]
            .into_iter()
            .map(|mach| {
                let re = mach * air.speed_of_sound_mps * b.length_m / nu;
                DragRow {
                    mach,
                    reynolds: re,
                    cd: b.coefficients(mach, re, sref),
                }
            })
            .collect(),
    };
    if let Some(out) = &args.out {
        let text = format!(
            "# Imported by `tipoff import` from {}; approximations are listed by the command.\n{}",
            args.file
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            rocket_file::to_toml(r)
        );
        std::fs::write(out, text).with_context(|| format!("cannot write {}", out.display()))?;
    }
    let report = ImportReport {
        file: name.clone(),
        format_version: &import.format_version,
        rocket: r,
        airframe_mass_kg: m,
        airframe_cg_m: cg,
        airframe_inertia_kg_m2: inertia,
        motor: import.motor.as_ref(),
        loaded_cg_m: loaded_cg,
        cp_m: st.cp_m,
        static_margin_cal: loaded_cg.map(|_| st.static_margin_cal),
        reference_area_m2: sref,
        openrocket_reference_area_m2: import.openrocket_reference_area_m2,
        drag,
        recovery: &import.recovery,
        warnings: &import.warnings,
    };
    if args.json {
        return print_json(&report);
    }
    println!(
        "{} ({}, OpenRocket format {})",
        r.name, name, import.format_version
    );
    println!(
        "  nose        {:?} L {:.1} mm, d {:.1} mm",
        r.nose.shape,
        r.nose.length_m * 1e3,
        r.nose.diameter_m * 1e3
    );
    println!("  body        L {:.1} mm", r.body.length_m * 1e3);
    if let Some(t) = &r.transition {
        println!(
            "  transition  at {:.1} mm, L {:.1} mm, d {:.1} -> {:.1} mm",
            t.position_m * 1e3,
            t.length_m * 1e3,
            t.fore_diameter_m.unwrap_or(r.body.diameter_m) * 1e3,
            t.aft_diameter_m * 1e3
        );
    }
    for (label, f) in
        std::iter::once(("fins", &r.fins)).chain(r.extra_fins.iter().map(|f| ("fins+", f)))
    {
        println!(
            "  {label:<11} {} x root {:.1} tip {:.1} span {:.1} sweep {:.1} mm at {:.1} mm",
            f.count,
            f.root_chord_m * 1e3,
            f.tip_chord_m * 1e3,
            f.span_m * 1e3,
            f.sweep_offset_m() * 1e3,
            f.position_m * 1e3
        );
    }
    println!(
        "  airframe    {:.1} g, CG {:.1} mm, I {:.3e} kg·m² (no motor)",
        m * 1e3,
        cg * 1e3,
        inertia
    );
    match (&import.motor, loaded_cg) {
        (Some(mc), Some(lcg)) => println!(
            "  motor       {} {} delay {} -> CG {:.1} mm, CP {:.1} mm, margin {:.2} cal",
            mc.manufacturer,
            mc.designation,
            mc.delay_s
                .map_or("plugged".to_string(), |d| format!("{d} s")),
            lcg * 1e3,
            st.cp_m * 1e3,
            st.static_margin_cal
        ),
        (Some(mc), None) => println!(
            "  motor       {} {} (not in the catalog); CP {:.1} mm",
            mc.manufacturer,
            mc.designation,
            st.cp_m * 1e3
        ),
        (None, _) => println!("  motor       none; CP {:.1} mm", st.cp_m * 1e3),
    }
    if let Some(file) = import.motor.as_ref().and_then(|mc| {
        mc.catalog_file.as_deref().map(|f| {
            (
                f,
                if mc.digest_matched {
                    "the file's own curve, by its OpenRocket digest"
                } else {
                    "by name"
                },
            )
        })
    }) {
        println!("              thrust curve {} ({})", file.0, file.1);
    }
    println!("  drag (sea level, Sref {:.2} cm²):", sref * 1e4);
    println!("      Mach        Re      CD   friction  pressure    base  override");
    for d in &report.drag {
        println!(
            "    {:>6.2} {:>9.3e} {:>7.4} {:>10.4} {:>9.4} {:>7.4} {:>9.4}",
            d.mach, d.reynolds, d.cd.total, d.cd.friction, d.cd.pressure, d.cd.base, d.cd.overrides
        );
    }
    for rd in &import.recovery {
        println!(
            "  recovery    {} '{}': Cd {:.2} on {:.4} m², {:?} (+{} s)",
            rd.kind, rd.name, rd.cd, rd.area_m2, rd.deploy_event, rd.deploy_delay_s
        );
    }
    if import.warnings.is_empty() {
        println!("  nothing approximated or ignored");
    } else {
        println!("  approximated or ignored:");
        for w in &import.warnings {
            println!("    - {w}");
        }
    }
    if let Some(out) = &args.out {
        println!("wrote {}", out.display());
    }
    Ok(())
}
