//! Measures the importer, Barrowman and the drag buildup against the results OpenRocket stores
//! in its own example files, and prints the table of `docs/validation.md`.
//!
//! OpenRocket's examples may not be committed here: point this at a local copy of
//! `core/src/main/resources/datafiles/examples` of the OpenRocket repository.
//!
//! ```text
//! cargo run -p tipoff-ork --example openrocket_examples -- DIR
//! TIPOFF_ORK_EXAMPLES=DIR cargo run -p tipoff-ork --example openrocket_examples
//! ```

mod common;

use roxmltree::{Document, Node, ParsingOptions};
use tipoff_estimator::Catalog;
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::sim::{Launch, SimConfig, simulate};
use tipoff_estimator::stability::stability_at_cg;

fn attr(n: Node, a: &str) -> f64 {
    n.attribute(a)
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN)
}

fn child_num(n: Node, tag: &str) -> f64 {
    n.children()
        .find(|c| c.has_tag_name(tag))
        .and_then(|c| c.text())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(f64::NAN)
}

fn pct(ours: f64, theirs: f64) -> String {
    if ours.is_finite() && theirs.is_finite() && theirs != 0.0 {
        format!("{:+.1} %", common::pct(ours, theirs))
    } else {
        "–".into()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files = common::ork_files()?;
    println!(
        "| Example (simulation, motor) | CG mm OR / ours | CP mm OR / ours (α) | CD OR / ours at M, Re | CD max diff ascent | rod exit m/s OR stored / ours; OR at the rod's end | apogee m OR / ours |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut refused = Vec::new();
    for path in files {
        let bytes = std::fs::read(&path)?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = tipoff_ork::container::xml_text(&bytes)?;
        let doc = Document::parse_with_options(
            &text,
            ParsingOptions {
                allow_dtd: false,
                nodes_limit: u32::MAX,
            },
        )?;
        let sims: Vec<Node> = doc
            .descendants()
            .filter(|n| n.has_tag_name("simulation"))
            .collect();
        let mut done = false;
        for sim in sims {
            let Some(cond) = sim.children().find(|c| c.has_tag_name("conditions")) else {
                continue;
            };
            let config = cond
                .children()
                .find(|c| c.has_tag_name("configid"))
                .and_then(|c| c.text())
                .map(str::to_string);
            if sim.descendants().any(|n| n.has_tag_name("extension")) {
                continue;
            }
            let imp = match tipoff_ork::import_config(&bytes, &name, config.as_deref()) {
                Ok(i) => i,
                Err(e) => {
                    refused.push(format!("{name}: {e}"));
                    done = true;
                    break;
                }
            };
            let motor = imp.rocket.reference_motor(&Catalog::bundled())?;
            let sim_name = sim
                .children()
                .find(|c| c.has_tag_name("name"))
                .and_then(|c| c.text())
                .unwrap_or("");
            let Some(fd) = sim.children().find(|c| c.has_tag_name("flightdata")) else {
                continue;
            };
            let Some(branch) = fd.children().find(|c| c.has_tag_name("databranch")) else {
                continue;
            };
            let types: Vec<&str> = branch.attribute("types").unwrap_or("").split(',').collect();
            let col = |t: &str| types.iter().position(|c| *c == t);
            let rows: Vec<Vec<f64>> = branch
                .children()
                .filter(|c| c.has_tag_name("datapoint"))
                .map(|c| {
                    c.text()
                        .unwrap_or("")
                        .split(',')
                        .map(|v| v.parse().unwrap_or(f64::NAN))
                        .collect()
                })
                .collect();
            let apogee_t = branch
                .children()
                .find(|e| e.has_tag_name("event") && e.attribute("type") == Some("apogee"))
                .map_or(f64::INFINITY, |e| attr(e, "time"));
            let deploy_t = branch
                .children()
                .filter(|e| {
                    e.has_tag_name("event")
                        && e.attribute("type") == Some("recoverydevicedeployment")
                })
                .map(|e| attr(e, "time"))
                .fold(f64::INFINITY, f64::min);
            let (Some(ct), Some(ccg), Some(ccp), Some(ca), Some(ccd), Some(cm), Some(cre), _caref) = (
                col("Time"),
                col("CG location"),
                col("CP location"),
                col("Angle of attack"),
                col("Drag coefficient"),
                col("Mach number"),
                col("Reynolds number"),
                col("Reference area"),
            ) else {
                continue;
            };
            let lo = match &motor {
                Some(m) => Some(imp.rocket.liftoff(m)?),
                None => None,
            };
            let lo_cg = lo.map_or(f64::NAN, |l| l.cg_m);
            let st = stability_at_cg(&imp.rocket, imp.rocket.airframe()?.1);
            let cg_or = rows.first().map_or(f64::NAN, |r| r[ccg]);
            let end_t = apogee_t.min(deploy_t);
            let ascent: Vec<&Vec<f64>> = rows
                .iter()
                .filter(|r| r[ct] < end_t && r[cm] > 0.02 && r[ccp].is_finite())
                .collect();
            let small = ascent
                .iter()
                .min_by(|a, b| a[ca].abs().total_cmp(&b[ca].abs()));
            let b = imp.rocket.aero.drag.buildup.as_ref().ok_or("no buildup")?;
            let sref = imp.rocket.reference_area_m2();
            let or_sref = imp.openrocket_reference_area_m2;
            let ours_cd = |r: &Vec<f64>| b.coefficients(r[cm], r[cre], sref).total * sref / or_sref;
            let fastest = ascent.iter().max_by(|a, b| a[cm].total_cmp(&b[cm]));
            if let (Some(r), Some(cf), Some(cp), Some(cb)) = (
                fastest,
                col("Friction drag coefficient"),
                col("Pressure drag coefficient"),
                col("Base drag coefficient"),
            ) {
                let c = b.coefficients(r[cm], r[cre], sref);
                let k = sref / or_sref;
                eprintln!(
                    "  {name}: breakdown OR/ours friction {:.3}/{:.3} pressure {:.3}/{:.3} base {:.3}/{:.3} override {:.3}",
                    r[cf],
                    c.friction * k,
                    r[cp],
                    c.pressure * k,
                    r[cb],
                    c.base * k,
                    c.overrides * k
                );
            }
            let max_diff = ascent
                .iter()
                .map(|r| (ours_cd(r) / r[ccd] - 1.0).abs())
                .fold(0.0, f64::max);
            let launch = Launch {
                launcher_m: child_num(cond, "launchrodlength"),
                tilt_rad: child_num(cond, "launchrodangle").to_radians(),
                wind_mps: child_num(cond, "windaverage"),
                airframe_error_rad: 0.0,
                thrust_misalignment_rad: 0.0,
                site: Site {
                    elevation_m: child_num(cond, "launchaltitude").max(0.0),
                    ..Site::default()
                },
                wind_cross_mps: 0.0,
                // OpenRocket's average wind is the same at every height.
                wind_profile: tipoff_estimator::sim::WindProfile::Uniform,
                tilt_azimuth_deg: 0.0,
                ejection_delay_s: imp.rocket.reference_delay_s(),
            };
            let run = motor
                .as_ref()
                .map(|m| simulate(&imp.rocket, m, &launch, &SimConfig::default()));
            let (rod, apo) = match &run {
                Some(Ok(r)) => (r.summary.v_tip_mps, r.summary.apogee_m),
                _ => (f64::NAN, f64::NAN),
            };
            let motor_name = match (&motor, &imp.motor) {
                (Some(m), Some(c)) if c.designation != m.designation => {
                    format!("{} (our {})", c.designation, m.designation)
                }
                (Some(m), _) => m.designation.clone(),
                (None, Some(c)) => {
                    format!("{} {}: not in our catalog", c.manufacturer, c.designation)
                }
                (None, None) => "no motor".into(),
            };
            let (rod_or, apo_or) = (attr(fd, "launchrodvelocity"), attr(fd, "maxaltitude"));
            // OpenRocket stores the speed of its first time step past the rod's end; its rows
            // interpolated to the rod's end (the height the rod's length reaches at its angle)
            // give the speed there, as ours is.
            let rod_or_at_end = match (col("Altitude"), col("Total velocity")) {
                (Some(calt), Some(cv)) => {
                    let top = launch.launcher_m * launch.tilt_rad.cos();
                    rows.windows(2)
                        .find(|w| w[0][calt] < top && w[1][calt] >= top)
                        .map_or(f64::NAN, |w| {
                            let f = (top - w[0][calt]) / (w[1][calt] - w[0][calt]);
                            w[0][cv] + f * (w[1][cv] - w[0][cv])
                        })
                }
                _ => f64::NAN,
            };
            println!(
                "| {name} ({sim_name}, {}) | {:.1} / {:.1} ({:+.1}) | {} | {} | {:.1} % | {:.2} / {:.2} ({}); at the rod's end {:.2} ({}) | {:.1} / {:.1} ({}) |",
                motor_name,
                cg_or * 1e3,
                lo_cg * 1e3,
                (lo_cg - cg_or) * 1e3,
                small.map_or("–".into(), |r| format!(
                    "{:.1} / {:.1} ({:+.1}, α {:.3})",
                    r[ccp] * 1e3,
                    st.cp_m * 1e3,
                    (st.cp_m - r[ccp]) * 1e3,
                    r[ca]
                )),
                fastest.map_or("–".into(), |r| format!(
                    "{:.3} / {:.3} ({}) at M {:.3}, Re {:.2e}",
                    r[ccd],
                    ours_cd(r),
                    pct(ours_cd(r), r[ccd]),
                    r[cm],
                    r[cre]
                )),
                100.0 * max_diff,
                rod_or,
                rod,
                pct(rod, rod_or),
                rod_or_at_end,
                pct(rod, rod_or_at_end),
                apo_or,
                apo,
                if deploy_t < apogee_t - 0.1 {
                    format!(
                        "chute at {deploy_t:.2} s, {:.2} s before apogee",
                        apogee_t - deploy_t
                    )
                } else {
                    pct(apo, apo_or)
                },
            );
            if let Some(Err(e)) = run {
                println!("|  ↳ 3DOF: {e} | | | | | | |");
            }
            for w in &imp.warnings {
                eprintln!("  {name}: {w}");
            }
            done = true;
        }
        if !done {
            refused.push(format!("{name}: no simulation with a motor of our catalog"));
        }
    }
    println!();
    for r in refused {
        println!("- {r}");
    }
    Ok(())
}
