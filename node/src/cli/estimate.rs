//! `tipoff estimate`: the report's closed-form estimates and the pad advice.

use clap::Args;
use tipoff_estimator::advice::{Estimate, estimate};

use super::scenario::{ConditionArgs, RocketArgs, flag_names, print_json};

/// Arguments of `tipoff estimate`.
#[derive(Debug, Clone, Args)]
pub struct EstimateArgs {
    #[command(flatten)]
    rocket: RocketArgs,
    #[command(flatten)]
    conditions: ConditionArgs,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    json: bool,
}

/// Runs `tipoff estimate`.
pub fn run(args: &EstimateArgs) -> anyhow::Result<()> {
    let loaded = args.rocket.load()?;
    let cond = args.conditions.conditions(&args.rocket)?;
    let limits = args.conditions.limits()?;
    let e = estimate(&loaded.rocket, &loaded.motor, &cond, &limits)
        .map_err(|e| anyhow::anyhow!(flag_names(&e.to_string())))?;
    if args.json {
        return print_json(&e);
    }
    print_summary(&loaded.rocket.name, &e);
    Ok(())
}

/// A summary a rocketeer reads at a glance.
pub fn print_summary(rocket: &str, e: &Estimate) {
    let verdict = if e.go { "GO" } else { "NO-GO" };
    println!(
        "{rocket} with {} on a {:.2} m launcher",
        e.motor, e.launcher_m
    );
    println!(
        "wind {:.1} m/s from {:.0}° (gust {:.1} m/s)",
        e.wind_speed_mps, e.wind_from_deg, e.gust_mps
    );
    println!();
    println!("  {verdict}");
    for r in &e.reasons {
        println!("    - {r}");
    }
    println!(
        "  tilt the launcher {:.1}° toward {:.0}° (downwind)",
        e.tilt_deg, e.tilt_azimuth_deg
    );
    println!(
        "  critical wind     {:.1} m/s (α_max {:.1}°, α_crit {:.1}°)",
        e.critical_wind_mps, e.alpha_max_used_deg, e.alpha_crit_deg
    );
    println!("  static margin     {:.2} cal", e.static_margin_cal);
    println!();
    println!(
        "  tip-off           {:.1} m/s after {:.2} s",
        e.v_tip_mps, e.t_tip_s
    );
    println!(
        "  burnout           {:.1} m/s at {:.1} m",
        e.v_burnout_mps, e.y_burnout_m
    );
    println!(
        "  apogee (straight) {:.1} m at {:.2} s",
        e.apogee_m, e.time_to_apogee_s
    );
    println!(
        "  Ymax vertical     {:.1} m   tilted {:.1} m   (turn loss {:.1} m)",
        e.ymax_m, e.ymax_tilted_m, e.turn_loss_m
    );
    println!();
    println!(
        "  α peak {:.3} rad  (wind {:.3}, airframe {:.3}, thrust {:.3})",
        e.alpha_peak_rad, e.alpha_wind_rad, e.alpha_airframe_rad, e.alpha_thrust_rad
    );
    println!(
        "  Vx  wind {:+.2}  airframe {:+.2}  thrust {:+.2} m/s;  γ {:+.3} rad (wind {:+.3})",
        e.vx_wind_mps, e.vx_airframe_mps, e.vx_thrust_mps, e.gamma_rad, e.gamma_wind_rad
    );
    println!(
        "  ωn {:.1} rad/s  ξ {:.3}  (Mandell ξ {:.3})",
        e.natural_freq_rad_s, e.damping_ratio, e.damping_ratio_mandell
    );
}
