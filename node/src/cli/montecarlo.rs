//! `tipoff montecarlo`: the report's Monte Carlo validation (Appendix B, Table 3, Fig. B1):
//! estimates against the 3DOF over random rockets, and the refitted Ka beside Table 2.
//!
//! Settings: defaults (Table 3, 100 runs, seed 1) < `--config FILE` < `--runs`, `--seed`.
//! A progress bar is drawn on stderr when stderr is a terminal. `--plot` draws Figure B1 with
//! the plotting module.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tipoff_estimator::montecarlo::{self as mc, Comparison, MonteCarloConfig, MonteCarloReport};
use tipoff_estimator::rocket::Rocket;

use super::scenario::{load_rocket, print_json};

/// The report's validation rocket (Table 1), the default.
const VALIDATION_ROCKET: &str = include_str!("../../../config/rockets/report-validation.toml");

/// Arguments of `tipoff montecarlo`.
#[derive(Debug, Clone, Args)]
pub struct MontecarloArgs {
    /// Rocket file (TOML); default: the report's validation rocket.
    #[arg(long, value_name = "FILE")]
    rocket: Option<PathBuf>,
    /// Number of runs (default 100, or the config file's).
    #[arg(long, value_name = "N")]
    runs: Option<usize>,
    /// Seed (default 1, or the config file's).
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Monte Carlo settings (TOML; see config/montecarlo.toml).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Run on one thread (the result is identical; for checking and timing).
    #[arg(long)]
    serial: bool,
    /// Print one JSON object (statistics and refitted constants) instead of tables.
    #[arg(long)]
    json: bool,
    /// Include every run's inputs and results in the JSON (`records`).
    #[arg(long)]
    records: bool,
    /// Draw Figure B1 (estimate against 3DOF: Vx at burnout and Ymax) to FILE (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// Runs `tipoff montecarlo`.
pub fn run(args: &MontecarloArgs) -> anyhow::Result<()> {
    let rocket = match &args.rocket {
        Some(path) => load_rocket(path)?,
        None => Rocket::from_toml_str(VALIDATION_ROCKET, "report-validation.toml")?,
    };
    let mut config = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            MonteCarloConfig::from_toml_str(&text, &path.display().to_string())?
        }
        None => MonteCarloConfig::default(),
    };
    if let Some(n) = args.runs {
        config.runs = n;
    }
    if let Some(s) = args.seed {
        config.seed = s;
    }
    config
        .validate()
        .map_err(|e| anyhow::anyhow!(e.to_string().replace("runs must", "--runs must")))?;

    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(config.runs as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} {pos}/{len} runs [{bar:40}] {elapsed_precise} (eta {eta})",
        )
        .expect("the template is valid")
        .progress_chars("=> "),
    );
    let tick = || bar.inc(1);
    let mut report = mc::run(&rocket, &config, !args.serial, Some(&tick))?;
    bar.finish_and_clear();
    if let Some(path) = &args.plot {
        crate::plot::render(&crate::plot::figures::figb1(&report), path)?;
    }
    if !args.records {
        report.records.clear();
    }
    if args.json {
        return print_json(&report);
    }
    print_report(&rocket.name, &config, &report);
    Ok(())
}

fn fmt_k(k: Option<f64>) -> String {
    k.map_or_else(|| "—".to_string(), |k| format!("{k:.3}"))
}

/// Tables: the comparisons (Fig. B1) and the constants beside Table 2.
pub fn print_report(rocket: &str, config: &MonteCarloConfig, r: &MonteCarloReport) {
    println!(
        "Monte Carlo of the estimates against the 3DOF: {} runs, seed {}, {}, {:.3} m launcher",
        r.runs, r.seed, rocket, config.launcher_m
    );
    println!(
        "  3DOF: {} to apogee, {} tumbled, {} failed; {} compared ({} with a static margin below {} cal left out)",
        r.nominal, r.tumbles, r.failures, r.compared, r.low_margin, r.min_static_margin_cal
    );
    if let Some(f) = &r.first_failure {
        println!("  first failure: {f}");
    }
    println!();
    println!(
        "  {:<22} {:>5} {:>10} {:>10} {:>7} {:>7} {:>10} {:>10}",
        "3DOF vs estimate", "n", "est mean", "3DOF mean", "slope", "r²", "err mean", "err std"
    );
    let row = |name: &str, c: &Comparison| {
        println!(
            "  {:<22} {:>5} {:>10.3} {:>10.3} {:>7.3} {:>7.3} {:>10.3} {:>10.3}",
            name, c.n, c.est_mean, c.sim_mean, c.slope, c.r2, c.error_mean, c.error_std
        );
    };
    row("Vx at burnout (m/s)", &r.vx);
    row("γ at burnout (rad)", &r.gamma);
    row("α peak (rad)", &r.alpha_peak);
    row("Ymax (m)", &r.ymax);
    row("turn loss, printed (m)", &r.turn_loss_printed);
    row("turn loss, induced (m)", &r.turn_loss_induced);
    row("Ymax, printed loss (m)", &r.ymax_printed);
    row("Ymax, induced loss (m)", &r.ymax_induced);
    if let Some(c) = &r.vx_refit {
        row("Vx, joint refit Ka", c);
    }
    row("Vx, every margin", &r.vx_all_margins);
    println!();
    println!(
        "  {:<10} {:>8} {:>12} {:>13} {:>11}",
        "constant", "Table 2", "joint refit", "single refit", "used here"
    );
    let (j, s) = (r.refit_joint, r.refit_single);
    for (name, t2, jk, sk, used) in [
        (
            "Ka_w",
            r.table_2.ka_w,
            j.and_then(|f| f.ka_w),
            s.and_then(|f| f.ka_w),
            r.constants.ka_w,
        ),
        (
            "Ka_a",
            r.table_2.ka_a,
            j.and_then(|f| f.ka_a),
            s.and_then(|f| f.ka_a),
            r.constants.ka_a,
        ),
        (
            "Ka_t",
            r.table_2.ka_t,
            j.and_then(|f| f.ka_t),
            s.and_then(|f| f.ka_t),
            r.constants.ka_t,
        ),
    ] {
        println!(
            "  {name:<10} {t2:>8.3} {:>12} {:>13} {used:>11.3}",
            fmt_k(jk),
            fmt_k(sk)
        );
    }
    println!(
        "  {:<10} {:>8} {:>12} {:>13}",
        "resid. std",
        "",
        j.map_or("—".into(), |f| format!("{:.2} m/s", f.residual_std_mps)),
        s.map_or("—".into(), |f| format!("{:.2} m/s", f.residual_std_mps))
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: MontecarloArgs,
    }

    #[test]
    fn flags_override_the_config_file() {
        let config = concat!(env!("CARGO_MANIFEST_DIR"), "/../config/montecarlo.toml");
        let args = Cli::try_parse_from([
            "montecarlo",
            "--config",
            config,
            "--runs",
            "4",
            "--seed",
            "9",
            "--json",
        ])
        .expect("flags parse")
        .args;
        assert_eq!((args.runs, args.seed), (Some(4), Some(9)));
        run(&args).expect("montecarlo");
        let args = Cli::try_parse_from(["montecarlo", "--runs", "0"])
            .expect("flags parse")
            .args;
        let err = run(&args).expect_err("zero runs");
        assert!(format!("{err:#}").contains("--runs must be ≥ 1"), "{err:#}");
    }

    #[test]
    fn the_default_rocket_is_the_validation_rocket() {
        let r =
            Rocket::from_toml_str(VALIDATION_ROCKET, "v.toml").expect("bundled validation rocket");
        assert_eq!(r.fins.span_m, 0.020);
    }
}
