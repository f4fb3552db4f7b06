//! Flies every single-stage simulation OpenRocket stores in its example files to the ground with
//! our 3DOF and prints ours against OpenRocket's stored results: flight time, descent rate and
//! ground-hit velocity, landing distance (the table of `docs/validation.md`, issue 16).
//!
//! Each simulation is flown with the file's motor configuration (its motor and ejection delay),
//! the file's recovery devices and deploy events, its launch rod (length, angle, direction or
//! into the wind), site altitude and mean wind (speed and direction, uniform with height as
//! OpenRocket's "Average" model), no airframe or thrust errors. OpenRocket adds random
//! turbulence (its stored intensity `I`, the wind speed's standard deviation over its mean) with
//! an unsaved seed, which no deterministic flight reproduces: the tolerances below honour it.
//!
//! ```text
//! cargo run -p tipoff-ork --example openrocket_landings -- DIR
//! ```
//!
//! Tolerances (printed per row, a difference beyond one is marked `✗`):
//! - descent rate 3 % (the issue's goal; the turbulence's horizontal gusts change the vertical
//!   drag only to second order);
//! - flight time 5 % (the goal);
//! - ground-hit velocity 3 % + 2·I·(W/V)²: OpenRocket's is the ground-frame speed, whose
//!   horizontal part is the wind W of that instant, a 2σ gust moves V by 2·I·W²/V;
//! - landing distance √(10 %² + (2I)²): the drift is the wind integrated over the descent, and a
//!   2σ turbulence fully correlated over it (the worst case; pink noise keeps long correlations)
//!   moves it by 2I.

mod common;

use tipoff_estimator::Catalog;
use tipoff_estimator::sim::{End, SimConfig, east_north_m, simulate};
use tipoff_ork::stored::simulations;

/// `ours / theirs (±x.x %)`, with `✗` past `tol_pct`.
fn cell(ours: Option<f64>, theirs: Option<f64>, tol_pct: f64, digits: usize) -> (String, bool) {
    match (ours, theirs) {
        (Some(o), Some(t)) if t != 0.0 => {
            let d = common::pct(o, t);
            let miss = d.abs() > tol_pct;
            (
                format!(
                    "{o:.digits$} / {t:.digits$} ({d:+.1} %{})",
                    if miss { " ✗" } else { "" }
                ),
                miss,
            )
        }
        (o, t) => (
            format!(
                "{} / {}",
                o.map_or("–".into(), |v| format!("{v:.digits$}")),
                t.map_or("–".into(), |v| format!("{v:.digits$}"))
            ),
            false,
        ),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files = common::ork_files()?;
    println!(
        "| Example (simulation, motor) | recovery | flight time s ours / OR | descent rate m/s ours / OR | ground-hit m/s ours / OR (tol) | landing distance m ours / OR (tol) | landing east, north m ours / OR | apogee east m ours / OR | drift apogee → ground m ours / OR |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let (mut rows, mut misses) = (0, 0);
    let mut skipped = Vec::new();
    for path in files {
        let bytes = std::fs::read(&path)?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        for s in simulations(&bytes)? {
            let label = format!("{name} ({})", s.name);
            if s.uses_extensions {
                skipped.push(format!("{label}: simulation extensions"));
                continue;
            }
            let Some(flight) = &s.flight else {
                skipped.push(format!("{label}: no stored results"));
                continue;
            };
            let imp = match tipoff_ork::import_config(&bytes, &name, s.config_id.as_deref()) {
                Ok(i) => i,
                Err(e) => {
                    skipped.push(format!("{label}: {e}"));
                    break;
                }
            };
            let Some(motor) = imp.rocket.reference_motor(&Catalog::bundled())? else {
                skipped.push(format!("{label}: motor not in our catalog"));
                continue;
            };
            let launch = s.conditions.launch(imp.rocket.reference_delay_s());
            let config = SimConfig {
                end: End::Ground,
                ..SimConfig::default()
            };
            let run = match simulate(&imp.rocket, &motor, &launch, &config) {
                Ok(r) => r.summary,
                Err(e) => {
                    skipped.push(format!("{label}: 3DOF: {e}"));
                    continue;
                }
            };
            let turbulence = s.conditions.wind_turbulence;
            let wind = s.conditions.wind_mean_mps;
            let landing = flight.landing;
            let hit_or = flight.ground_hit_velocity_mps;
            let hit_tol =
                3.0 + 100.0 * 2.0 * turbulence * hit_or.map_or(0.0, |v| (wind / v).powi(2));
            let dist_tol = 100.0 * (0.1f64.powi(2) + (2.0 * turbulence).powi(2)).sqrt();
            let (time, m1) = cell(run.landing_time_s, flight.flight_time_s, 5.0, 2);
            let (rate, m2) = cell(
                run.descent_rate_mps,
                landing.map(|l| -l.vertical_velocity_mps),
                3.0,
                2,
            );
            let (hit, m3) = cell(run.landing_speed_mps, hit_or, hit_tol, 2);
            let (dist, m4) = cell(
                run.landing_distance_m,
                landing.map(|l| l.distance_m),
                dist_tol,
                1,
            );
            misses += [m1, m2, m3, m4].iter().filter(|m| **m).count();
            rows += 1;
            let devices: Vec<String> = imp
                .rocket
                .recovery
                .iter()
                .map(|d| {
                    let event = match d.deploy {
                        tipoff_estimator::rocket::DeployEvent::Ejection => {
                            match imp.rocket.reference_delay_s() {
                                Some(delay) => format!("ejection +{delay:.0} s"),
                                None => "ejection (no delay: apogee)".into(),
                            }
                        }
                        tipoff_estimator::rocket::DeployEvent::Apogee => "apogee".into(),
                        tipoff_estimator::rocket::DeployEvent::Altitude => {
                            format!("{:.0} m", d.deploy_altitude_m.unwrap_or(0.0))
                        }
                    };
                    format!("{:?} Cd·A {:.4} m², {event}", d.kind, d.cd * d.area())
                })
                .collect();
            // Where each is at apogee, and the drift from there to the ground: the ascent's share
            // and the descent's.
            let (apo_e, apo_n) = east_north_m(run.downrange_m, 0.0, launch.tilt_azimuth_deg);
            let or_apo = flight.apogee_east_north_m;
            let drift = |land: Option<(f64, f64)>, apo: Option<(f64, f64)>| {
                let ((le, ln), (ae, an)) = land.zip(apo)?;
                Some((le - ae).hypot(ln - an))
            };
            let ours_land = run.landing_east_m.zip(run.landing_north_m);
            let or_land = landing.map(|l| (l.east_m, l.north_m));
            // For information (no tolerance of its own): the descent's share of the distance.
            let (drifts, _) = cell(
                drift(ours_land, Some((apo_e, apo_n))),
                drift(or_land, or_apo),
                f64::INFINITY,
                1,
            );
            let motor_name = match &imp.motor {
                Some(c) if c.designation != motor.designation => {
                    format!("{} (our {})", c.designation, motor.designation)
                }
                _ => motor.designation.clone(),
            };
            println!(
                "| {label}, {motor_name} | {} | {time} | {rate} | {hit} (±{hit_tol:.1} %) | {dist} (±{dist_tol:.1} %) | {:.1}, {:.1} / {:.1}, {:.1} | {apo_e:.1} / {} | {drifts} |",
                if devices.is_empty() {
                    "none".into()
                } else {
                    devices.join("; ")
                },
                run.landing_east_m.unwrap_or(f64::NAN),
                run.landing_north_m.unwrap_or(f64::NAN),
                landing.map_or(f64::NAN, |l| l.east_m),
                landing.map_or(f64::NAN, |l| l.north_m),
                or_apo.map_or("–".into(), |(e, _)| format!("{e:.1}")),
            );
            eprintln!(
                "  {label}: apogee ours {:.1} m / OR {:.1} m; deploy ours {:.2} s at {:.1} m/s / OR {:.2} s at {:.1} m/s; wind {wind:.2} m/s from {:.0}°, I {turbulence}; notes {:?}",
                run.apogee_m,
                flight.max_altitude_m.unwrap_or(f64::NAN),
                run.deploy_time_s.unwrap_or(f64::NAN),
                run.deploy_speed_mps.unwrap_or(f64::NAN),
                flight
                    .event_time_s("recoverydevicedeployment")
                    .unwrap_or(f64::NAN),
                flight.deployment_velocity_mps.unwrap_or(f64::NAN),
                s.conditions.wind_from_deg,
                run.notes,
            );
        }
    }
    println!();
    println!("{rows} simulations flown, {misses} figures beyond their tolerance (✗).");
    for s in skipped {
        println!("- {s}");
    }
    Ok(())
}
