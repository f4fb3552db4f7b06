//! `tipoff design`: the report's design procedure at home.
//!
//! - `design fins|launcher|mass`: sweep fin span, launcher length or lift-off mass (ballast at
//!   `--ballast-at`) under the estimate's flags; each point the estimator's Ymax, α_peak and
//!   margin (and the 3DOF apogee with `--with-3dof`); the optimum located by Brent's method
//!   inside the grid's bracket, not the best grid point. Values are SI: m for spans and
//!   launchers, kg for masses.
//! - `design report`: steps 1–5 for a rocket and a specification (`config/design/*.toml`),
//!   written as a self-contained HTML page (plots inline) or Markdown with SVGs beside it.
//!
//! A progress bar is drawn on stderr when stderr is a terminal and a sweep runs over a second.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::{Value, json};
use tipoff_estimator::conditions::prepare;
use tipoff_estimator::design::{
    DecidedBy, DesignOutcome, DesignSpec, OptimumKind, Problem, Sweep, Variable, design_procedure,
    linspace, margin_at_cg, sweep,
};
use tipoff_estimator::estimates::TurnLoss;
use tipoff_estimator::sim::SimConfig;

use super::scenario::{ConditionArgs, RocketArgs, flag_names, print_json};
use crate::plot::figures::{self, Curve};
use crate::plot::{self, Color, Figure};

/// Default number of points of a sweep.
pub const DEFAULT_STEPS: usize = 31;
/// Default launcher range of `design launcher` (m).
pub const DEFAULT_LAUNCHER_RANGE_M: (f64, f64) = (0.2, 3.0);
/// Default fin-span range of `design fins`, as multiples of the rocket's span.
pub const DEFAULT_SPAN_FACTORS: (f64, f64) = (0.5, 2.0);
/// Default largest lift-off mass of `design mass`, as a multiple of the rocket's.
pub const DEFAULT_MASS_FACTOR: f64 = 3.0;

/// `tipoff design` commands.
#[derive(Debug, Clone, Subcommand)]
pub enum DesignCommand {
    /// Sweep the fin span (m): Ymax, α_peak and margin per span, the optimum (Figure 6).
    Fins(SweepArgs),
    /// Sweep the launcher length (m): the optimum and the α limit of step 5 (Figure 7).
    Launcher(SweepArgs),
    /// Sweep the lift-off mass (kg) by ballast at --ballast-at (the report: keep it forward).
    Mass(MassArgs),
    /// Run the procedure's five steps and write a report with the plots.
    Report(ReportArgs),
}

/// Flags of a sweep.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    rocket: RocketArgs,
    #[command(flatten)]
    conditions: ConditionArgs,
    /// First value (m, or kg for mass); default: half the span, 0.2 m, the lift-off mass.
    #[arg(long, value_name = "X")]
    from: Option<f64>,
    /// Last value; default: twice the span, 3 m, three times the lift-off mass.
    #[arg(long, value_name = "Y")]
    to: Option<f64>,
    /// Number of values, evenly spaced.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_STEPS)]
    steps: usize,
    /// Also fly every point in the 3DOF (vertical launcher) and locate its optimum.
    #[arg(long = "with-3dof")]
    with_3dof: bool,
    /// Write the altitude plot to FILE (.svg or .png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Flags of `design mass`.
#[derive(Debug, Clone, Args)]
pub struct MassArgs {
    #[command(flatten)]
    sweep: SweepArgs,
    /// Station of the ballast (m from the nose tip); default: the nose shoulder, the most
    /// forward spot in the body tube.
    #[arg(long = "ballast-at", value_name = "M")]
    ballast_at_m: Option<f64>,
}

/// Report format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    /// One self-contained HTML page, plots inline.
    Html,
    /// Markdown, with the plots as SVG files beside it.
    Md,
}

/// Flags of `design report`.
#[derive(Debug, Clone, Args)]
pub struct ReportArgs {
    #[command(flatten)]
    rocket: RocketArgs,
    /// Design specification (TOML; see config/design/report-validation.toml).
    #[arg(long, value_name = "FILE")]
    spec: PathBuf,
    /// Directory to write the report into (created).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Report format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Html)]
    format: ReportFormat,
    /// Reading of the turn loss (C9)–(C11), overriding the spec's `constants.turn_loss`:
    /// `induced` (default) or `printed` (the report's form).
    #[arg(long = "turn-loss", value_name = "READING", value_parser = ["induced", "printed"])]
    turn_loss: Option<String>,
    /// Also print the outcome as one JSON object on stdout (the report is still written).
    #[arg(long)]
    json: bool,
}

/// Runs a `tipoff design` command.
pub fn run(cmd: &DesignCommand) -> anyhow::Result<()> {
    match cmd {
        DesignCommand::Fins(a) => run_sweep(a, Variable::FinSpan),
        DesignCommand::Launcher(a) => run_sweep(a, Variable::Launcher),
        DesignCommand::Mass(a) => {
            let loaded = a.sweep.rocket.load()?;
            let at = a.ballast_at_m.unwrap_or(loaded.rocket.nose.length_m);
            run_sweep(&a.sweep, Variable::LiftoffMass { ballast_at_m: at })
        }
        DesignCommand::Report(a) => run_report(a),
    }
}

/// A progress bar that appears on a terminal only once the work has taken a second.
#[derive(Debug)]
pub struct LateBar {
    bar: ProgressBar,
    start: Instant,
    tty: bool,
    shown: bool,
}

impl LateBar {
    /// A hidden bar for `total` steps.
    pub fn new(total: usize, what: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{{spinner}} {what} {{pos}}/{{len}} [{{bar:40}}] {{elapsed_precise}} (eta {{eta}})"
            ))
            .expect("the template is valid")
            .progress_chars("=> "),
        );
        LateBar {
            bar,
            start: Instant::now(),
            tty: std::io::stderr().is_terminal(),
            shown: false,
        }
    }

    /// Records `done` steps, drawing the bar from the first second on.
    pub fn update(&mut self, done: usize) {
        if self.tty && !self.shown && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(done as u64);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

fn run_sweep(args: &SweepArgs, variable: Variable) -> anyhow::Result<()> {
    let loaded = args.rocket.load()?;
    let cond = args.conditions.conditions(&args.rocket)?;
    let limits = args.conditions.limits()?;
    let (rocket, scenario) = prepare(&loaded.rocket, &loaded.motor, &cond)
        .map_err(|e| anyhow::anyhow!(flag_names(&e.to_string())))?;
    let problem = Problem {
        rocket,
        motor: loaded.motor,
        scenario,
        variable,
        alpha_max_rad: limits.alpha_max_deg.to_radians(),
    };
    let base = problem.base_value()?;
    let (from, to) = match variable {
        Variable::FinSpan => (
            args.from.unwrap_or(base * DEFAULT_SPAN_FACTORS.0),
            args.to.unwrap_or(base * DEFAULT_SPAN_FACTORS.1),
        ),
        Variable::Launcher => (
            args.from.unwrap_or(DEFAULT_LAUNCHER_RANGE_M.0),
            args.to.unwrap_or(DEFAULT_LAUNCHER_RANGE_M.1),
        ),
        Variable::LiftoffMass { .. } => (
            args.from.unwrap_or(base),
            args.to.unwrap_or(base * DEFAULT_MASS_FACTOR),
        ),
    };
    check_grid(from, to, args.steps)?;
    let grid = linspace(from, to, args.steps);
    let sim = args.with_3dof.then(SimConfig::default);
    let mut bar = LateBar::new(grid.len(), variable.label());
    let result = sweep(&problem, &grid, sim.as_ref(), &mut |done, _| {
        bar.update(done)
    });
    bar.finish();
    let result = result.map_err(|e| anyhow::anyhow!(flag_names(&e.to_string())))?;
    if let Some(path) = &args.plot {
        let fig = figures::sweep_figure(
            format!(
                "{}: altitude against {}",
                problem.rocket.name,
                variable.label()
            ),
            &[Curve {
                label: scenario_label(&problem),
                sweep: &result,
                color: Color::BLUE,
                sim_color: Color::ORANGE,
                mark_optimum: true,
            }],
        );
        plot::render(&fig, path)?;
    }
    if args.json {
        return print_json(&sweep_json(&problem, &result));
    }
    print_sweep(&problem, &result);
    Ok(())
}

fn check_grid(from: f64, to: f64, steps: usize) -> anyhow::Result<()> {
    if !(from.is_finite() && to.is_finite() && to > from) {
        anyhow::bail!("--to ({to}) must exceed --from ({from})");
    }
    if steps < 3 {
        anyhow::bail!("--steps must be at least 3, got {steps}");
    }
    Ok(())
}

fn scenario_label(p: &Problem) -> String {
    let s = &p.scenario;
    let mut parts = Vec::new();
    if s.wind_mps != 0.0 {
        parts.push(format!("wind {:.1} m/s", s.wind_mps));
    }
    if s.airframe_error_rad != 0.0 {
        parts.push(format!("ψ {:.3} rad", s.airframe_error_rad));
    }
    if s.thrust_misalignment_rad != 0.0 {
        parts.push(format!("β {:.4} rad", s.thrust_misalignment_rad));
    }
    if parts.is_empty() {
        parts.push("no disturbance".into());
    }
    if !matches!(p.variable, Variable::Launcher) {
        parts.push(format!("{:.2} m launcher", s.launcher_m));
    }
    parts.join(", ")
}

/// The JSON of a sweep: `points` (each with the swept value under its own key and `value`),
/// `optimum` and, with the 3DOF, `optimum_3dof`.
pub fn sweep_json(problem: &Problem, sweep: &Sweep) -> Value {
    let key = problem.variable.key();
    let points: Vec<Value> = sweep
        .points
        .iter()
        .map(|pt| {
            let mut v = serde_json::to_value(pt).unwrap_or(Value::Null);
            if let Value::Object(map) = &mut v {
                map.insert(key.to_string(), json!(pt.value));
            }
            v
        })
        .collect();
    let optimum = |o: &Option<tipoff_estimator::design::Optimum>| match o {
        Some(o) => {
            let mut v = serde_json::to_value(o).unwrap_or(Value::Null);
            if let Value::Object(map) = &mut v {
                map.insert(key.to_string(), json!(o.value));
            }
            v
        }
        None => Value::Null,
    };
    let s = &problem.scenario;
    let mut out = json!({
        "rocket": problem.rocket.name,
        "motor": problem.motor.designation,
        "variable": key,
        "unit": problem.variable.unit(),
        "scenario": {
            "launcher_m": s.launcher_m,
            "wind_mps": s.wind_mps,
            "airframe_error_rad": s.airframe_error_rad,
            "thrust_misalignment_rad": s.thrust_misalignment_rad,
        },
        "alpha_max_deg": (problem.alpha_max_rad.to_degrees() * 1e9).round() / 1e9,
        "points": points,
        "optimum": optimum(&sweep.optimum),
    });
    if let Variable::LiftoffMass { ballast_at_m } = problem.variable {
        out["ballast_at_m"] = json!(ballast_at_m);
    }
    if sweep.optimum_3dof.is_some() {
        out["optimum_3dof"] = optimum(&sweep.optimum_3dof);
    }
    out
}

/// Display scale and unit of a variable's values in tables.
fn shown(variable: &Variable) -> (f64, &'static str) {
    match variable {
        Variable::FinSpan => (1e3, "mm"),
        Variable::Launcher => (1.0, "m"),
        Variable::LiftoffMass { .. } => (1e3, "g"),
    }
}

fn kind_words(kind: OptimumKind) -> &'static str {
    match kind {
        OptimumKind::Interior => "interior maximum",
        OptimumKind::Constraint => "on the feasible edge (stability or α limit)",
        OptimumKind::RangeEnd => "at the end of the range: widen --from/--to",
    }
}

fn print_sweep(problem: &Problem, sweep: &Sweep) {
    let (scale, unit) = shown(&problem.variable);
    println!(
        "{} with {}: {} sweep ({})",
        problem.rocket.name,
        problem.motor.designation,
        problem.variable.label(),
        scenario_label(problem)
    );
    let with_3dof = sweep.points.iter().any(|p| p.apogee_3dof_m.is_some());
    let name = format!("{} ({unit})", problem.variable.label());
    print!(
        "  {name:>22} {:>9} {:>9} {:>9} {:>8}",
        "Ymax (m)", "α_pk (°)", "lim (°)", "SM (cal)"
    );
    if with_3dof {
        print!(" {:>10}", "3DOF (m)");
    }
    println!();
    for pt in &sweep.points {
        print!(
            "  {:>22.3} {:>9.1} {:>9.1} {:>9.1} {:>8.2}",
            pt.value * scale,
            pt.ymax_m,
            pt.alpha_peak_rad.to_degrees(),
            pt.alpha_limit_rad.to_degrees(),
            pt.static_margin_cal
        );
        if with_3dof {
            match (&pt.outcome_3dof, pt.apogee_3dof_m) {
                (Some(o), Some(a)) if o == "apogee" => print!(" {a:>10.1}"),
                (Some(o), _) => print!(" {o:>10}"),
                _ => print!(" {:>10}", "—"),
            }
        }
        println!("{}", if pt.feasible { "" } else { "  ✗" });
    }
    println!("  ✗: unstable or α_peak over the limit");
    match &sweep.optimum {
        Some(o) => println!(
            "  optimum (estimate): {:.3} {unit}, Ymax {:.1} m, {}",
            o.value * scale,
            o.ymax_m,
            kind_words(o.kind)
        ),
        None => println!("  no feasible point in the range"),
    }
    if let Some(o) = &sweep.optimum_3dof {
        println!(
            "  optimum (3DOF):     {:.3} {unit}, apogee {:.1} m, {}",
            o.value * scale,
            o.ymax_m,
            kind_words(o.kind)
        );
    }
}

// ---------------------------------------------------------------------------------------------
// design report

/// The report's figures: (file stem, caption, figure). The sweeps carry the 3DOF apogees when
/// the spec's `confirm.with_3dof` flew them.
fn report_figures(
    outcome: &DesignOutcome,
    rocket: &tipoff_estimator::rocket::Rocket,
    motor: &tipoff_estimator::motor::Motor,
) -> anyhow::Result<Vec<(String, String, Figure)>> {
    let (fin_sweep, launcher_sweep) = (&outcome.fin_sweep, &outcome.launcher_sweep);
    let mut figs = Vec::new();
    let mut fin_fig = figures::sweep_figure(
        format!(
            "Step 4: altitude against fin span ({:.2} m launcher)",
            outcome.launcher_m
        ),
        &[Curve {
            label: "specification".into(),
            sweep: fin_sweep,
            color: Color::BLUE,
            sim_color: Color::ORANGE,
            mark_optimum: true,
        }],
    );
    let worst: Vec<(f64, f64)> = fin_sweep
        .points
        .iter()
        .filter_map(|pt| {
            rocket
                .with_fin_span(pt.value)
                .ok()
                .map(|r| (pt.value, margin_at_cg(&r, outcome.worst_case_cg_m)))
        })
        .collect();
    fin_fig.panels.push(figures::margin_panel(
        fin_sweep,
        Some(&worst),
        Some(outcome.required_margin_cal),
    ));
    fin_fig.cols = 2;
    fin_fig.size = (1600, 700);
    for p in &mut fin_fig.panels {
        p.vlines.push(plot::VLine {
            x: outcome.fin_span_m * 1e3,
            label: format!("chosen {:.1} mm", outcome.fin_span_m * 1e3),
            color: Color::RED,
        });
    }
    figs.push((
        "fin-span".to_string(),
        "Step 4: Ymax against fin span (Figure 6) and the static margin at the nominal and worst-case CG.".to_string(),
        fin_fig,
    ));
    let mut launcher_fig = figures::sweep_figure(
        format!(
            "Step 5: altitude against launcher length ({:.1} mm fins)",
            outcome.fin_span_m * 1e3
        ),
        &[Curve {
            label: "specification".into(),
            sweep: launcher_sweep,
            color: Color::BLUE,
            sim_color: Color::ORANGE,
            mark_optimum: true,
        }],
    );
    if let Some(p) = launcher_fig.panels.first_mut() {
        p.vlines.push(plot::VLine {
            x: outcome.launcher_m,
            label: format!("chosen {:.2} m", outcome.launcher_m),
            color: Color::RED,
        });
    }
    figs.push((
        "launcher".to_string(),
        "Step 5: Ymax against launcher length (Figure 7), the estimate and the 3DOF; dashed where α_peak exceeds the limit."
            .to_string(),
        launcher_fig,
    ));
    let chosen = rocket.with_fin_span(outcome.fin_span_m)?;
    figs.push((
        "pitching-moment".to_string(),
        "Figure 1 for the chosen fins: the pitching moment and α_crit, where it turns positive."
            .to_string(),
        figures::fig1(&chosen, motor)?,
    ));
    Ok(figs)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn summary_rows(o: &DesignOutcome) -> Vec<(&'static str, String)> {
    vec![
        ("fin span", format!("{:.2} mm", o.fin_span_m * 1e3)),
        ("launcher length", format!("{:.2} m", o.launcher_m)),
        (
            "estimated Ymax (vertical launcher)",
            format!("{:.1} m", o.ymax_m),
        ),
        (
            "peak angle of attack",
            format!(
                "{:.3} rad ({:.1}°), limit {:.1}°",
                o.alpha_peak_rad,
                o.alpha_peak_rad.to_degrees(),
                o.alpha_limit_rad.to_degrees()
            ),
        ),
        (
            "static margin, nominal CG",
            format!("{:.2} cal", o.static_margin_cal),
        ),
        (
            "static margin, worst-case CG",
            format!(
                "{:.2} cal at {:.1} mm (required {:.2} cal)",
                o.static_margin_worst_cal,
                o.worst_case_cg_m * 1e3,
                o.required_margin_cal
            ),
        ),
        ("Mach at burnout", format!("{:.2}", o.mach_burnout)),
        (
            "shortest launcher within the α limit",
            o.smallest_launcher_m
                .map_or("—".to_string(), |l| format!("{l:.2} m")),
        ),
        (
            "turn loss (C9)–(C11)",
            match o.turn_loss {
                TurnLoss::Induced => "induced drag only, Mt·Vtip²·α²".to_string(),
                TurnLoss::Printed => "as printed, Mt·Vtip²·(Cdo + CNα·α²)/CNα".to_string(),
            },
        ),
        (
            "fin span decided by",
            match (&o.fin_choice, o.min_span_for_margin_m) {
                (_, Some(s)) if (s - o.fin_span_m).abs() < 1e-9 => {
                    "the static margin at the worst-case CG (step 4's check)".to_string()
                }
                (Some(j), _) => decided_words(j.decided_by).to_string(),
                (None, _) => "—".to_string(),
            },
        ),
        (
            "launcher decided by",
            o.launcher_choice.as_ref().map_or("—".to_string(), |j| {
                format!(
                    "{}{}",
                    decided_words(j.decided_by),
                    if j.rises_to_range_end {
                        " (longer is better up to the longest you would use)"
                    } else {
                        ""
                    }
                )
            }),
        ),
        (
            "meets the specification",
            if o.meets_spec { "yes" } else { "NO" }.to_string(),
        ),
    ]
}

fn decided_words(d: DecidedBy) -> &'static str {
    match d {
        DecidedBy::Estimate => "the estimate, confirmed by the 3DOF",
        DecidedBy::Flight => "the 3DOF, where the estimate disagrees",
    }
}

/// One row per swept value: the estimate and the 3DOF side by side.
fn sweep_rows(sweep: &Sweep, chosen: f64) -> (Vec<String>, Vec<Vec<String>>) {
    let (scale, unit) = shown(&sweep.variable);
    let head = vec![
        format!("{} ({unit})", sweep.variable.label()),
        "estimate Ymax (m)".to_string(),
        "3DOF apogee (m)".to_string(),
        "3DOF − estimate (m)".to_string(),
        "α_peak (°)".to_string(),
        "limit (°)".to_string(),
        "margin (cal)".to_string(),
        "feasible".to_string(),
    ];
    // The grid point nearest the choice is marked.
    let nearest = sweep
        .points
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1.value - chosen)
                .abs()
                .total_cmp(&(b.1.value - chosen).abs())
        })
        .map(|(i, _)| i);
    let rows = sweep
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            // The estimate means nothing where the margin is not positive (no restoring moment:
            // docs/physics.md, "Rotation axis") or where it has diverged below the ground (the
            // thrust term's 1/|Zs| as the margin nears 0: "−513.2 m" at 0.00 cal): "—".
            let estimate = (p.static_margin_cal > 0.0 && p.ymax_m.is_finite() && p.ymax_m > 0.0)
                .then_some(p.ymax_m);
            let sim = match (&p.outcome_3dof, p.apogee_3dof_m, estimate) {
                (Some(o), Some(a), Some(y)) if o == "apogee" => {
                    (format!("{a:.1}"), format!("{:+.1}", a - y))
                }
                (Some(o), Some(a), None) if o == "apogee" => (format!("{a:.1}"), "—".to_string()),
                (Some(o), _, _) => (o.clone(), "—".to_string()),
                _ => ("—".to_string(), "—".to_string()),
            };
            vec![
                format!(
                    "{:.3}{}",
                    p.value * scale,
                    if Some(i) == nearest { " ◀" } else { "" }
                ),
                estimate.map_or("—".to_string(), |y| format!("{y:.1}")),
                sim.0,
                sim.1,
                format!("{:.1}", p.alpha_peak_rad.to_degrees()),
                format!("{:.1}", p.alpha_limit_rad.to_degrees()),
                format!("{:.2}", p.static_margin_cal),
                if p.feasible { "yes" } else { "no" }.to_string(),
            ]
        })
        .collect();
    (head, rows)
}

/// One sweep table of the report: its heading, columns and rows.
struct SweepTable {
    head: &'static str,
    cols: Vec<String>,
    rows: Vec<Vec<String>>,
}

/// The report's two sweep tables (steps 4 and 5), the grid point nearest the choice marked:
/// one list for every format of the report.
fn sweep_tables(o: &DesignOutcome) -> [SweepTable; 2] {
    [
        (
            "Step 4: each fin span, the estimate and the 3DOF",
            &o.fin_sweep,
            o.fin_span_m,
        ),
        (
            "Step 5: each launcher length, the estimate and the 3DOF",
            &o.launcher_sweep,
            o.launcher_m,
        ),
    ]
    .map(|(head, sweep, chosen)| {
        let (cols, rows) = sweep_rows(sweep, chosen);
        SweepTable { head, cols, rows }
    })
}

fn spec_rows(spec: &DesignSpec) -> Vec<(&'static str, String)> {
    let e = &spec.errors;
    vec![
        ("wind", format!("{:.1} m/s", e.wind_mps)),
        (
            "airframe error ψ",
            format!("{:.4} rad", e.airframe_error_rad),
        ),
        (
            "thrust misalignment β",
            format!("{:.4} rad", e.thrust_misalignment_rad),
        ),
        (
            "α limit",
            format!("{:.1}° (or α_crit)", spec.limits.alpha_max_deg),
        ),
        (
            "least margin at the worst-case CG",
            format!("{:.2} cal", spec.limits.min_static_margin_cal),
        ),
        (
            "fin spans tried",
            format!(
                "{:.1}–{:.1} mm ({} steps)",
                spec.fins.from_m * 1e3,
                spec.fins.to_m * 1e3,
                spec.fins.steps
            ),
        ),
        (
            "launchers tried",
            format!(
                "{:.2}–{:.2} m ({} steps), starting at {:.3} m",
                spec.launcher.from_m,
                spec.launcher.to_m,
                spec.launcher.steps,
                spec.launcher.length_m
            ),
        ),
    ]
}

/// Writes the report into `dir`; returns the path of the main file.
pub fn write_report(
    dir: &Path,
    format: ReportFormat,
    title: &str,
    spec: &DesignSpec,
    outcome: &DesignOutcome,
    figs: &[(String, String, Figure)],
) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    std::fs::write(
        dir.join("design.json"),
        serde_json::to_string_pretty(outcome)?,
    )
    .with_context(|| format!("cannot write {}", dir.join("design.json").display()))?;
    let mut text = String::new();
    let path = match format {
        ReportFormat::Html => {
            let _ = write!(
                text,
                "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
                 <title>{t}</title><style>body{{font-family:sans-serif;max-width:1200px;margin:2em auto;\
                 padding:0 1em;color:#222}}table{{border-collapse:collapse;margin:1em 0}}\
                 td,th{{border:1px solid #ccc;padding:4px 10px;text-align:left}}\
                 figure{{margin:2em 0}}figure svg{{width:100%;height:auto}}\
                 .no{{color:#b00;font-weight:bold}}</style></head><body>\n<h1>{t}</h1>\n",
                t = html_escape(title)
            );
            let table = |text: &mut String, head: &str, rows: &[(&str, String)]| {
                let _ = write!(text, "<h2>{}</h2>\n<table>\n", html_escape(head));
                for (k, v) in rows {
                    let _ = writeln!(
                        text,
                        "<tr><th>{}</th><td>{}</td></tr>",
                        html_escape(k),
                        html_escape(v)
                    );
                }
                text.push_str("</table>\n");
            };
            table(&mut text, "Chosen design", &summary_rows(outcome));
            table(&mut text, "Specification (steps 2–3)", &spec_rows(spec));
            text.push_str("<h2>Steps and reasons</h2>\n<ol>\n");
            for n in &outcome.notes {
                let _ = writeln!(
                    text,
                    "<li value=\"{}\">step {}: {}</li>",
                    n.step,
                    n.step,
                    html_escape(&n.text)
                );
            }
            text.push_str("</ol>\n");
            for SweepTable { head, cols, rows } in sweep_tables(outcome) {
                let _ = write!(text, "<h2>{}</h2>\n<table>\n<tr>", html_escape(head));
                for c in &cols {
                    let _ = write!(text, "<th>{}</th>", html_escape(c));
                }
                text.push_str("</tr>\n");
                for r in &rows {
                    text.push_str("<tr>");
                    for c in r {
                        let _ = write!(text, "<td>{}</td>", html_escape(c));
                    }
                    text.push_str("</tr>\n");
                }
                text.push_str("</table>\n<p>◀ the grid point nearest the choice.</p>\n");
            }
            text.push_str("<h2>Plots</h2>\n");
            for (_, caption, fig) in figs {
                let svg = plot::render_svg(fig)?;
                let _ = write!(
                    text,
                    "<figure>\n{svg}\n<figcaption>{}</figcaption></figure>\n",
                    html_escape(caption)
                );
            }
            text.push_str(
                "<p><small>Estimates: the closed-form approximations of the report (Appendices \
                 B and C), vertical launcher. design.json beside this page holds every number.\
                 </small></p>\n</body></html>\n",
            );
            dir.join("design-report.html")
        }
        ReportFormat::Md => {
            let _ = writeln!(text, "# {title}\n");
            let table = |text: &mut String, head: &str, rows: &[(&str, String)]| {
                let _ = writeln!(text, "## {head}\n\n| | |\n|---|---|");
                for (k, v) in rows {
                    let _ = writeln!(text, "| {k} | {v} |");
                }
                text.push('\n');
            };
            table(&mut text, "Chosen design", &summary_rows(outcome));
            table(&mut text, "Specification (steps 2–3)", &spec_rows(spec));
            text.push_str("## Steps and reasons\n\n");
            for n in &outcome.notes {
                let _ = writeln!(text, "- **Step {}**: {}", n.step, n.text);
            }
            for SweepTable { head, cols, rows } in sweep_tables(outcome) {
                let _ = writeln!(text, "\n## {head}\n\n| {} |", cols.join(" | "));
                let _ = writeln!(text, "|{}", "---:|".repeat(cols.len()));
                for r in &rows {
                    let _ = writeln!(text, "| {} |", r.join(" | "));
                }
                text.push_str("\n◀ the grid point nearest the choice.\n");
            }
            text.push_str("\n## Plots\n\n");
            for (stem, caption, fig) in figs {
                let file = format!("{stem}.svg");
                plot::render(fig, &dir.join(&file))?;
                let _ = writeln!(text, "![{caption}]({file})\n\n*{caption}*\n");
            }
            dir.join("design-report.md")
        }
    };
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

fn run_report(args: &ReportArgs) -> anyhow::Result<()> {
    let loaded = args.rocket.load()?;
    let rocket = args.rocket.apply_overrides(&loaded.rocket)?;
    let text = std::fs::read_to_string(&args.spec)
        .with_context(|| format!("cannot read {}", args.spec.display()))?;
    let mut spec = DesignSpec::from_toml_str(&text, &args.spec.display().to_string())?;
    if let Some(r) = &args.turn_loss {
        spec.constants.turn_loss = TurnLoss::from_name("--turn-loss", r)?;
    }
    let outcome = design_procedure(&rocket, &loaded.motor, &spec)?;
    let figs = report_figures(&outcome, &rocket, &loaded.motor)?;
    let title = format!(
        "Design report: {} with {}{}",
        rocket.name,
        loaded.motor.designation,
        spec.name
            .as_deref()
            .map(|n| format!(" ({n})"))
            .unwrap_or_default()
    );
    let path = write_report(&args.out, args.format, &title, &spec, &outcome, &figs)?;
    if args.json {
        return print_json(&json!({
            "title": title,
            "report": path.display().to_string(),
            "outcome": outcome,
        }));
    }
    println!("{title}");
    for (k, v) in summary_rows(&outcome) {
        println!("  {k:<38} {v}");
    }
    for n in outcome.notes.iter().filter(|n| n.step >= 4) {
        println!("  step {}: {}", n.step, n.text);
    }
    println!("  report: {}", path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use tipoff_estimator::design::DesignPoint;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(subcommand)]
        cmd: DesignCommand,
    }

    const ROCKET: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../config/rockets/report-validation.toml"
    );

    fn parse(args: &[&str]) -> DesignCommand {
        Cli::try_parse_from(std::iter::once("design").chain(args.iter().copied()))
            .expect("flags parse")
            .cmd
    }

    /// A sweep row's estimate is "—" where the margin is not positive or the estimate has
    /// diverged below the ground (issue 23: "estimate Ymax −513.2 m" at 0.00 cal).
    #[test]
    fn sweep_rows_print_no_estimate_where_it_is_undefined() {
        let point = |value: f64, ymax_m: f64, margin: f64| -> DesignPoint {
            serde_json::from_value(serde_json::json!({
                "value": value, "ymax_m": ymax_m, "apogee_m": 300.0, "alpha_peak_rad": 0.1,
                "alpha_crit_rad": 0.4, "alpha_limit_rad": 0.26, "static_margin_cal": margin,
                "cd0": 0.3, "v_tip_mps": 20.0, "gamma_rad": 0.0, "turn_loss_m": 1.0,
                "liftoff_mass_kg": 0.01, "feasible": margin > 0.0 && ymax_m > 0.0,
                "apogee_3dof_m": 267.1, "outcome_3dof": "apogee"
            }))
            .expect("a design point")
        };
        let sweep = Sweep {
            variable: Variable::FinSpan,
            points: vec![
                point(0.014, 276.2, -0.23),
                point(0.016, -513.2, 0.0),
                point(0.017, -40.0, 0.05),
                point(0.020, 259.8, 0.36),
            ],
            optimum: None,
            optimum_3dof: None,
        };
        let (_, rows) = sweep_rows(&sweep, 0.020);
        let est: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
        assert_eq!(est, ["—", "—", "—", "259.8"]);
        let diff: Vec<&str> = rows.iter().map(|r| r[3].as_str()).collect();
        assert_eq!(diff, ["—", "—", "—", "+7.3"]);
        // The flight is shown either way.
        assert!(rows.iter().all(|r| r[2] == "267.1"), "{rows:?}");
    }

    #[test]
    fn fins_json_has_points_and_optimum() {
        let DesignCommand::Fins(args) = parse(&[
            "fins",
            "--rocket",
            ROCKET,
            "--airframe-error",
            "0",
            "--thrust-misalignment",
            "-0.011",
            "--from",
            "0.012",
            "--to",
            "0.040",
            "--steps",
            "15",
        ]) else {
            panic!("fins");
        };
        let loaded = args.rocket.load().expect("load");
        let cond = args
            .conditions
            .conditions(&args.rocket)
            .expect("conditions");
        let (rocket, scenario) = prepare(&loaded.rocket, &loaded.motor, &cond).expect("prepare");
        assert_eq!(scenario.thrust_misalignment_rad, -0.011);
        let problem = Problem {
            rocket,
            motor: loaded.motor,
            scenario,
            variable: Variable::FinSpan,
            alpha_max_rad: 15f64.to_radians(),
        };
        let s = sweep(&problem, &linspace(0.012, 0.040, 15), None, &mut |_, _| {}).expect("sweep");
        let v = sweep_json(&problem, &s);
        let points = v["points"].as_array().expect("points");
        assert_eq!(points.len(), 15);
        for key in [
            "fin_span_m",
            "ymax_m",
            "alpha_peak_rad",
            "static_margin_cal",
        ] {
            assert!(points[0][key].is_number(), "{key}");
        }
        assert!(points[0].get("apogee_3dof_m").is_none());
        assert_eq!(v["optimum"]["kind"], "interior");
        // The optimum against figures derived elsewhere, each relative to its expected value:
        // - docs/validation.md ("Altitude against fin span") prints this case (β −0.011 rad
        //   alone, 0.914 m, the default induced turn loss) as 19.69 mm and 259.8 m: half a unit
        //   of the last printed digit;
        // - the 3DOF, another model of the same flight, flies that span within 2 % of the
        //   estimate (docs: 1–2 % apart above the stable edge; the report: about 1 m).
        let rel = |got: f64, want: f64| ((got - want) / want).abs();
        let span_m = v["optimum"]["fin_span_m"].as_f64().expect("span");
        let ymax_m = v["optimum"]["ymax_m"].as_f64().expect("ymax");
        assert!(
            rel(span_m, 0.019_69) <= 0.000_005 / 0.019_69,
            "span {span_m} m"
        );
        assert!(rel(ymax_m, 259.8) <= 0.05 / 259.8, "Ymax {ymax_m} m");
        let flown = sweep(
            &problem,
            &[span_m, span_m + 1e-3],
            Some(&SimConfig::default()),
            &mut |_, _| {},
        )
        .expect("3DOF sweep");
        let apogee_m = flown.points[0].apogee_3dof_m.expect("3DOF apogee");
        assert!(
            rel(ymax_m, apogee_m) <= 0.02,
            "estimate {ymax_m} m vs 3DOF {apogee_m} m"
        );
        run(&DesignCommand::Fins(args)).expect("runs");
    }

    #[test]
    fn bad_range_is_refused_by_flag() {
        let cmd = parse(&["launcher", "--rocket", ROCKET, "--from", "2", "--to", "1"]);
        let err = run(&cmd).expect_err("reversed range");
        assert!(format!("{err:#}").contains("--to"), "{err:#}");
        let cmd = parse(&["fins", "--rocket", ROCKET, "--steps", "2"]);
        let err = run(&cmd).expect_err("two steps");
        assert!(format!("{err:#}").contains("--steps"), "{err:#}");
    }

    #[test]
    fn report_writes_html_and_markdown() {
        let dir = std::env::temp_dir().join(format!("tipoff-design-report-{}", std::process::id()));
        let spec = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../config/design/report-validation.toml"
        );
        let out = dir.to_str().expect("utf-8 temp dir");
        run(&parse(&[
            "report", "--rocket", ROCKET, "--spec", spec, "--out", out,
        ]))
        .expect("html");
        let html = std::fs::read_to_string(dir.join("design-report.html")).expect("html");
        assert!(html.contains("<svg") && html.contains("worst-case CG"));
        assert!(html.matches("<svg").count() >= 3);
        run(&parse(&[
            "report", "--rocket", ROCKET, "--spec", spec, "--out", out, "--format", "md",
        ]))
        .expect("md");
        let md = std::fs::read_to_string(dir.join("design-report.md")).expect("md");
        assert!(md.contains("(fin-span.svg)") && md.contains("Step 5"));
        assert!(dir.join("fin-span.svg").exists() && dir.join("design.json").exists());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn report_judges_the_launcher_by_the_flight() {
        // Issue 18: the report's spec does not end on the shortest launcher tried (0.30 m),
        // and the report shows the estimate and the 3DOF side by side for each length.
        let dir = std::env::temp_dir().join(format!("tipoff-design-judge-{}", std::process::id()));
        let spec = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../config/design/report-validation.toml"
        );
        let out = dir.to_str().expect("utf-8 temp dir");
        run(&parse(&[
            "report", "--rocket", ROCKET, "--spec", spec, "--out", out, "--format", "md",
        ]))
        .expect("md");
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("design.json")).expect("json"))
                .expect("JSON");
        let l = v["launcher_m"].as_f64().expect("launcher");
        assert!(l > 0.35, "{l} m: {}", v["notes"]);
        assert_eq!(v["turn_loss"], "induced");
        assert!(
            v["launcher_choice"]["reason"]
                .as_str()
                .expect("reason")
                .contains("3DOF")
        );
        let pts = v["launcher_sweep"]["points"].as_array().expect("points");
        assert!(pts.iter().all(|p| p["apogee_3dof_m"].is_number()));
        let md = std::fs::read_to_string(dir.join("design-report.md")).expect("md");
        assert!(
            md.contains("each launcher length, the estimate and the 3DOF"),
            "{md}"
        );
        assert!(md.contains("3DOF apogee (m)"));
        if v["launcher_choice"]["rises_to_range_end"] == true {
            assert!(
                md.contains("longer is better up to the longest you would use"),
                "{md}"
            );
        }
        // The printed reading is still there for reproducing the report.
        run(&parse(&[
            "report",
            "--rocket",
            ROCKET,
            "--spec",
            spec,
            "--out",
            out,
            "--turn-loss",
            "printed",
        ]))
        .expect("printed");
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("design.json")).expect("json"))
                .expect("JSON");
        assert_eq!(v["turn_loss"], "printed");
        assert!(
            v["launcher_m"].as_f64().expect("launcher") > 0.35,
            "{}",
            v["notes"]
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
