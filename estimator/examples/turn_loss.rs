//! The turn loss of the report's cases: the 3DOF's `Ya·cos γ − Ymax` against (C9)–(C11) as
//! printed and with the induced drag only (docs/validation.md, "Turn loss").
//!
//! `cargo run -p tipoff-estimator --example turn_loss`

use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::estimates::{
    Scenario, TABLE_2, TurnLoss, estimate_flight, turn_loss_altitude, turn_loss_energy_as,
};
use tipoff_estimator::motor::Catalog;
use tipoff_estimator::rocket::Rocket;
use tipoff_estimator::sim::{Launch, SimConfig, measure_turn_loss};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rocket = Rocket::from_toml_str(
        include_str!("../../config/rockets/report-validation.toml"),
        "report-validation.toml",
    )?;
    let motor = rocket
        .reference_motor(&Catalog::new())?
        .ok_or("the validation rocket pins its motor")?;
    let cases: [(&str, f64, f64, f64); 5] = [
        ("wind 5 m/s", 5.0, 0.0, 0.0),
        ("ψ 0.08 rad", 0.0, 0.08, 0.0),
        ("β −0.011 rad", 0.0, 0.0, -0.011),
        ("combined", 5.0, 0.08, -0.011),
        ("step 2: 10 m/s, 0.018, −0.018", 10.0, 0.018, -0.018),
    ];
    println!(
        "| case | launcher (m) | α_peak 3DOF (rad) | γ 3DOF (rad) | 3DOF Y_L (m) | printed (m) | induced (m) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for (name, w, psi, beta) in cases {
        for launcher_m in [0.914, 1.83] {
            let s = Scenario {
                launcher_m,
                wind_mps: w,
                airframe_error_rad: psi,
                thrust_misalignment_rad: beta,
                site: Site::default(),
                constants: TABLE_2,
            };
            let e = estimate_flight(&rocket, &motor, &s)?;
            let m = measure_turn_loss(
                &rocket,
                &motor,
                &Launch::from_scenario(&s, 0.0),
                &SimConfig::default(),
            )?
            .ok_or("the flight reaches apogee")?;
            let yl = |r: TurnLoss| {
                turn_loss_altitude(
                    turn_loss_energy_as(
                        r,
                        e.liftoff_mass_kg,
                        e.v_tip_mps,
                        e.alpha_peak_rad,
                        e.stability.cna_per_rad,
                        e.cd0,
                    ),
                    e.coast_mass_kg,
                )
            };
            println!(
                "| {name} | {launcher_m:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} |",
                m.alpha_peak_rad,
                m.gamma_burnout_rad,
                m.turn_loss_m,
                yl(TurnLoss::Printed),
                yl(TurnLoss::Induced)
            );
        }
    }
    figure_7(&rocket, &motor)?;
    Ok(())
}

/// Figure 7: Ymax against launcher length for the combined case under each reading, with the
/// burn-time correction of (B16), (B20) held at its 0.914 m value, and the 3DOF.
fn figure_7(
    rocket: &Rocket,
    motor: &tipoff_estimator::motor::Motor,
) -> Result<(), Box<dyn std::error::Error>> {
    use tipoff_estimator::estimates::{burn_time_correction, max_altitude, resonant_frequency_hz};
    let corr = |e: &tipoff_estimator::estimates::FlightEstimate, v: f64| {
        let q = 0.5 * e.density_pad_kg_m3 * v * v;
        burn_time_correction(
            e.burn_time_s,
            resonant_frequency_hz(q, e.stability.cmc_m3(), e.inertia_kg_m2),
        )
    };
    let scen = |l: f64, c| Scenario {
        launcher_m: l,
        wind_mps: 5.0,
        airframe_error_rad: 0.08,
        thrust_misalignment_rad: -0.011,
        site: Site::default(),
        constants: c,
    };
    let e0 = estimate_flight(rocket, motor, &scen(0.914, TABLE_2))?;
    let (ca0, ct0) = (
        corr(&e0, e0.v_eff_airframe_mps),
        corr(&e0, e0.v_eff_thrust_mps),
    );
    println!();
    println!(
        "| launcher (m) | printed (m) | induced (m) | induced, corr frozen (m) | corr_a | corr_t | 3DOF (m) | 3DOF straight (m) | 3DOF Y_L (m) |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for i in 0..=27 {
        let l = 0.3 + 0.1 * f64::from(i);
        let p = estimate_flight(
            rocket,
            motor,
            &scen(l, tipoff_estimator::estimates::REPORT_AS_PRINTED),
        )?;
        let e = estimate_flight(rocket, motor, &scen(l, TABLE_2))?;
        let (ca, ct) = (corr(&e, e.v_eff_airframe_mps), corr(&e, e.v_eff_thrust_mps));
        let ga = if ca > 0.0 {
            e.gamma_airframe_rad * ca0 / ca
        } else {
            0.0
        };
        let gt = if ct > 0.0 {
            e.gamma_thrust_rad * ct0 / ct
        } else {
            0.0
        };
        let frozen = max_altitude(e.apogee_m, e.gamma_wind_rad + ga + gt, e.turn_loss_m);
        let m = measure_turn_loss(
            rocket,
            motor,
            &Launch::from_scenario(&scen(l, TABLE_2), 0.0),
            &SimConfig::default(),
        )?
        .ok_or("apogee")?;
        println!(
            "| {l:.1} | {:.2} | {:.2} | {:.2} | {ca:.3} | {ct:.3} | {:.2} | {:.2} | {:.2} |",
            p.ymax_m, e.ymax_m, frozen, m.apogee_m, m.straight_apogee_m, m.turn_loss_m
        );
    }
    Ok(())
}
