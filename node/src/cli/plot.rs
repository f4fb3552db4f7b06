//! `tipoff plot fig1|fig3|fig4|fig5|fig6|fig7|figb1 --rocket FILE --out FILE.{svg,png}`: the
//! report's figures for a rocket.
//!
//! Each figure's disturbance defaults to the report's example for it (Figure 3: 5 m/s of wind;
//! Figure 4: ψ = 0.08 rad; Figure 5 and 6: β = −0.011 rad; Figure 7: all three, each alone and
//! combined) on a 0.914 m launcher; `--wind`, `--airframe-error`, `--thrust-misalignment` and
//! `--launcher` replace them. These are not the pad flags of `estimate` (whose unset errors
//! mean the procedure's defaults), hence their own struct.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::design::{DEFAULT_ALPHA_MAX_DEG, Problem, Variable, linspace, sweep};
use tipoff_estimator::estimates::{Constants, Scenario};
use tipoff_estimator::montecarlo::{self as mc, MonteCarloConfig};
use tipoff_estimator::sim::SimConfig;

use super::design::LateBar;
use super::scenario::RocketArgs;
use crate::plot::figures::{self, Curve, Disturbance};
use crate::plot::{self, Color, Figure};

/// The report's example wind (m/s), Figure 3.
pub const REPORT_WIND_MPS: f64 = 5.0;
/// The report's example airframe error (rad), Figure 4.
pub const REPORT_AIRFRAME_ERROR_RAD: f64 = 0.08;
/// The report's example thrust misalignment (rad), Figures 5 and 6.
pub const REPORT_THRUST_MISALIGNMENT_RAD: f64 = -0.011;
/// The report's launcher (m).
pub const REPORT_LAUNCHER_M: f64 = 0.914;

/// Which figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FigureName {
    /// Pitching moment against angle of attack, α_crit marked.
    Fig1,
    /// Wind: α, θ, γ and Vx against time (3DOF), the estimate at the peaks.
    Fig3,
    /// Airframe error: the same.
    Fig4,
    /// Thrust misalignment: the same.
    Fig5,
    /// Altitude against fin span, estimate and 3DOF.
    Fig6,
    /// Altitude against launcher length, each disturbance and combined.
    Fig7,
    /// Monte Carlo: estimate against 3DOF.
    Figb1,
}

/// Arguments of `tipoff plot`.
#[derive(Debug, Clone, Args)]
pub struct PlotArgs {
    /// The figure.
    #[arg(value_enum)]
    figure: FigureName,
    #[command(flatten)]
    rocket: RocketArgs,
    /// Output file, .svg or .png.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Launcher length (m).
    #[arg(long = "launcher", value_name = "M", default_value_t = REPORT_LAUNCHER_M)]
    launcher_m: f64,
    /// Wind along the launch plane (m/s); default: the figure's example.
    #[arg(long = "wind", value_name = "MPS", allow_hyphen_values = true)]
    wind_mps: Option<f64>,
    /// Airframe error ψ (rad); default: the figure's example.
    #[arg(
        long = "airframe-error",
        value_name = "RAD",
        allow_hyphen_values = true
    )]
    airframe_error_rad: Option<f64>,
    /// Thrust misalignment β (rad); default: the figure's example.
    #[arg(
        long = "thrust-misalignment",
        value_name = "RAD",
        allow_hyphen_values = true
    )]
    thrust_misalignment_rad: Option<f64>,
    /// First swept value of fig6 (m span) or fig7 (m launcher).
    #[arg(long, value_name = "X")]
    from: Option<f64>,
    /// Last swept value of fig6 or fig7.
    #[arg(long, value_name = "Y")]
    to: Option<f64>,
    /// Points of the fig6 or fig7 sweep.
    #[arg(long, value_name = "N", default_value_t = 29)]
    steps: usize,
    /// Monte Carlo runs of figb1.
    #[arg(long, value_name = "N", default_value_t = mc::DEFAULT_RUNS)]
    runs: usize,
    /// Monte Carlo seed of figb1.
    #[arg(long, value_name = "S", default_value_t = mc::DEFAULT_SEED)]
    seed: u64,
}

/// Runs `tipoff plot`.
pub fn run(args: &PlotArgs) -> anyhow::Result<()> {
    let fig = build(args)?;
    plot::render(&fig, &args.out)?;
    println!("{}", args.out.display());
    Ok(())
}

fn base_scenario(args: &PlotArgs) -> anyhow::Result<Scenario> {
    if !(args.launcher_m.is_finite() && args.launcher_m > 0.0) {
        anyhow::bail!("--launcher must be > 0 m, got {}", args.launcher_m);
    }
    Ok(Scenario {
        launcher_m: args.launcher_m,
        wind_mps: 0.0,
        airframe_error_rad: 0.0,
        thrust_misalignment_rad: 0.0,
        site: Site::default(),
        constants: Constants::default(),
    })
}

fn grid(args: &PlotArgs, default: (f64, f64)) -> anyhow::Result<Vec<f64>> {
    let (from, to) = (args.from.unwrap_or(default.0), args.to.unwrap_or(default.1));
    if !(from.is_finite() && to.is_finite() && to > from && from > 0.0) {
        anyhow::bail!("--from and --to must satisfy 0 < from < to, got {from} and {to}");
    }
    if args.steps < 3 {
        anyhow::bail!("--steps must be at least 3, got {}", args.steps);
    }
    Ok(linspace(from, to, args.steps))
}

/// Builds the figure asked for.
pub fn build(args: &PlotArgs) -> anyhow::Result<Figure> {
    let loaded = args.rocket.load()?;
    let rocket = args.rocket.apply_overrides(&loaded.rocket)?;
    let motor = loaded.motor;
    let base = base_scenario(args)?;
    let alpha_max_rad = DEFAULT_ALPHA_MAX_DEG.to_radians();
    let sim = SimConfig::default();
    Ok(match args.figure {
        FigureName::Fig1 => figures::fig1(&rocket, &motor)?,
        FigureName::Fig3 => figures::time_history(
            &rocket,
            &motor,
            &base,
            Disturbance::Wind(args.wind_mps.unwrap_or(REPORT_WIND_MPS)),
        )?,
        FigureName::Fig4 => figures::time_history(
            &rocket,
            &motor,
            &base,
            Disturbance::Airframe(args.airframe_error_rad.unwrap_or(REPORT_AIRFRAME_ERROR_RAD)),
        )?,
        FigureName::Fig5 => figures::time_history(
            &rocket,
            &motor,
            &base,
            Disturbance::Thrust(
                args.thrust_misalignment_rad
                    .unwrap_or(REPORT_THRUST_MISALIGNMENT_RAD),
            ),
        )?,
        FigureName::Fig6 => {
            let scenario = Scenario {
                wind_mps: args.wind_mps.unwrap_or(0.0),
                airframe_error_rad: args.airframe_error_rad.unwrap_or(0.0),
                thrust_misalignment_rad: args
                    .thrust_misalignment_rad
                    .unwrap_or(REPORT_THRUST_MISALIGNMENT_RAD),
                ..base
            };
            let span = rocket.fins.span_m;
            let values = grid(args, (0.6 * span, 2.0 * span))?;
            let problem = Problem {
                rocket: rocket.clone(),
                motor: motor.clone(),
                scenario,
                variable: Variable::FinSpan,
                alpha_max_rad,
            };
            let mut bar = LateBar::new(values.len(), "fin spans");
            let s = sweep(&problem, &values, Some(&sim), &mut |d, _| bar.update(d));
            bar.finish();
            let s = s?;
            figures::sweep_figure(
                format!(
                    "Figure 6: altitude against fin span, β = {:.4} rad, {:.3} m launcher",
                    scenario.thrust_misalignment_rad, scenario.launcher_m
                ),
                &[Curve {
                    label: "Ymax".into(),
                    sweep: &s,
                    color: Color::BLUE,
                    sim_color: Color::ORANGE,
                    mark_optimum: true,
                }],
            )
        }
        FigureName::Fig7 => {
            let w = args.wind_mps.unwrap_or(REPORT_WIND_MPS);
            let psi = args.airframe_error_rad.unwrap_or(REPORT_AIRFRAME_ERROR_RAD);
            let beta = args
                .thrust_misalignment_rad
                .unwrap_or(REPORT_THRUST_MISALIGNMENT_RAD);
            let values = grid(args, (0.2, 3.0))?;
            let cases = [
                (
                    format!("wind {w:.1} m/s"),
                    Disturbance::Wind(w).scenario(&base),
                    Color::ORANGE,
                    false,
                ),
                (
                    format!("ψ {psi:.3} rad"),
                    Disturbance::Airframe(psi).scenario(&base),
                    Color::GREEN,
                    false,
                ),
                (
                    format!("β {beta:.4} rad"),
                    Disturbance::Thrust(beta).scenario(&base),
                    Color::PURPLE,
                    false,
                ),
                (
                    "combined".to_string(),
                    Scenario {
                        wind_mps: w,
                        airframe_error_rad: psi,
                        thrust_misalignment_rad: beta,
                        ..base
                    },
                    Color::BLUE,
                    true,
                ),
            ];
            let mut bar = LateBar::new(values.len() * cases.len(), "launchers");
            let mut sweeps = Vec::new();
            for (k, (_, scenario, _, with_sim)) in cases.iter().enumerate() {
                let problem = Problem {
                    rocket: rocket.clone(),
                    motor: motor.clone(),
                    scenario: *scenario,
                    variable: Variable::Launcher,
                    alpha_max_rad,
                };
                let n = values.len();
                let s = sweep(&problem, &values, with_sim.then_some(&sim), &mut |d, _| {
                    bar.update(k * n + d)
                })?;
                sweeps.push(s);
            }
            bar.finish();
            let curves: Vec<Curve<'_>> = cases
                .iter()
                .zip(&sweeps)
                .map(|((label, _, color, mark), s)| Curve {
                    label: label.clone(),
                    sweep: s,
                    color: *color,
                    sim_color: *color,
                    mark_optimum: *mark,
                })
                .collect();
            figures::sweep_figure(
                format!(
                    "Figure 7: altitude against launcher length, {:.1} mm fins",
                    rocket.fins.span_m * 1e3
                ),
                &curves,
            )
        }
        FigureName::Figb1 => {
            let config = MonteCarloConfig {
                runs: args.runs,
                seed: args.seed,
                ..MonteCarloConfig::default()
            };
            config.validate()?;
            let bar = if std::io::stderr().is_terminal() {
                indicatif::ProgressBar::with_draw_target(
                    Some(config.runs as u64),
                    indicatif::ProgressDrawTarget::stderr(),
                )
            } else {
                indicatif::ProgressBar::hidden()
            };
            let tick = || bar.inc(1);
            let report = mc::run(&rocket, &config, true, Some(&tick))?;
            bar.finish_and_clear();
            figures::figb1(&report)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: PlotArgs,
    }

    #[test]
    fn figure_names_parse_and_bad_extension_fails() {
        let rocket = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../config/rockets/report-validation.toml"
        );
        let args = Cli::try_parse_from(["plot", "fig1", "--rocket", rocket, "--out", "x.gif"])
            .expect("parse")
            .args;
        assert_eq!(args.figure, FigureName::Fig1);
        let err = run(&args).expect_err("gif");
        assert!(format!("{err:#}").contains(".svg or .png"), "{err:#}");
        let args = Cli::try_parse_from(["plot", "figb1", "--rocket", rocket, "--out", "x.svg"])
            .expect("parse")
            .args;
        assert_eq!(args.figure, FigureName::Figb1);
    }
}
