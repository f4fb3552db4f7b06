//! The report's figures built from the estimator and the 3DOF:
//!
//! - Figure 1, pitching moment `Cm(α)` with `α_crit` marked ([`fig1`]);
//! - Figures 3–5, time histories of α, θ, γ and Vx for one disturbance, the estimate marked at
//!   the peaks as the report's dots ([`time_history`]);
//! - Figure 6, altitude against fin span, estimate and 3DOF ([`sweep_figure`] on a fin sweep);
//! - Figure 7, altitude against launcher length ([`sweep_figure`] on launcher sweeps);
//! - Figure B1, Monte Carlo estimate against 3DOF ([`figb1`]).
//!
//! Angles are drawn in degrees (the report quotes radians; captions give both where useful),
//! spans in mm, masses in g: what reads at a glance.

use tipoff_estimator::design::{DesignPoint, Optimum, OptimumKind, Sweep, Variable};
use tipoff_estimator::estimates::{FlightEstimate, Scenario, estimate_flight};
use tipoff_estimator::large_angle::LargeAngleModel;
use tipoff_estimator::montecarlo::MonteCarloReport;
use tipoff_estimator::motor::Motor;
use tipoff_estimator::rocket::Rocket;
use tipoff_estimator::sim::{Launch, SimConfig, SimResult, simulate};
use tipoff_estimator::stability::stability_at_cg;

use super::{Color, Figure, Legend, Marker, Panel, Series, VLine};

/// Figure 1: pitching moment coefficient against angle of attack for the rocket's fin span and
/// a smaller and a larger one, each `α_crit` marked where `Cm` turns positive.
pub fn fig1(rocket: &Rocket, motor: &Motor) -> anyhow::Result<Figure> {
    let cg = rocket.liftoff(motor)?.cg_m;
    let d = rocket.reference_diameter_m();
    let span = rocket.fins.span_m;
    let mut p = Panel::new(
        format!(
            "CG {:.1} mm from the nose tip, Cm about the CG (ref. diameter)",
            cg * 1e3
        ),
        "angle of attack α (deg)",
        "pitching moment coefficient Cm",
    );
    p.zero_line = true;
    p.x_range = Some((0.0, 90.0));
    p.legend = Legend::LowerRight;
    for (factor, color) in [
        (0.8, Color::ORANGE),
        (1.0, Color::BLUE),
        (1.25, Color::GREEN),
    ] {
        let r = rocket.with_fin_span(span * factor)?;
        let st = stability_at_cg(&r, cg);
        let model = LargeAngleModel::new(&r, &st);
        let pts = (0..=180)
            .map(|i| {
                let a_deg = f64::from(i) * 0.5;
                (a_deg, model.cm(a_deg.to_radians(), d))
            })
            .collect();
        p.series.push(Series::line(
            format!(
                "span {:.1} mm, margin {:.2} cal",
                r.fins.span_m * 1e3,
                st.static_margin_cal
            ),
            pts,
            color,
        ));
        let crit = model.alpha_crit_rad();
        if crit > 0.0 && crit < std::f64::consts::FRAC_PI_2 {
            p.markers.push(Marker {
                at: (crit.to_degrees(), 0.0),
                label: Some(format!("α_crit {:.1}°", crit.to_degrees())),
                color,
            });
        }
    }
    p.vlines.push(VLine {
        x: rocket.aero.stall_deg,
        label: format!("fin stall {:.0}°", rocket.aero.stall_deg),
        color: Color::GREY,
    });
    Ok(Figure::single(
        format!("Figure 1: pitching moment, {}", rocket.name),
        p,
    ))
}

/// Which of the report's disturbances a time-history figure shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Disturbance {
    /// Figure 3: a cross wind (m/s, +x heading).
    Wind(f64),
    /// Figure 4: an airframe error ψ (rad).
    Airframe(f64),
    /// Figure 5: a thrust misalignment β (rad).
    Thrust(f64),
}

impl Disturbance {
    /// The scenario with only this disturbance, on `launcher_m`, at `base`'s site.
    pub fn scenario(&self, base: &Scenario) -> Scenario {
        let mut s = Scenario {
            wind_mps: 0.0,
            airframe_error_rad: 0.0,
            thrust_misalignment_rad: 0.0,
            ..*base
        };
        match *self {
            Disturbance::Wind(w) => s.wind_mps = w,
            Disturbance::Airframe(p) => s.airframe_error_rad = p,
            Disturbance::Thrust(b) => s.thrust_misalignment_rad = b,
        }
        s
    }

    fn title(&self) -> String {
        match *self {
            Disturbance::Wind(w) => format!("Figure 3: wind performance, {w:.1} m/s cross wind"),
            Disturbance::Airframe(p) => {
                format!(
                    "Figure 4: airframe performance, ψ = {p:.3} rad ({:.1}°)",
                    p.to_degrees()
                )
            }
            Disturbance::Thrust(b) => format!(
                "Figure 5: thrust performance, β = {b:.4} rad ({:.2}°)",
                b.to_degrees()
            ),
        }
    }
}

/// The 3DOF flight of `scenario` from a vertical launcher, sampled finely.
pub fn flight(rocket: &Rocket, motor: &Motor, scenario: &Scenario) -> anyhow::Result<SimResult> {
    let config = SimConfig {
        samples: 4000,
        ..SimConfig::default()
    };
    Ok(simulate(
        rocket,
        motor,
        &Launch::from_scenario(scenario, 0.0),
        &config,
    )?)
}

/// Figures 3–5: α, θ, γ (deg) and Vx (m/s) of the 3DOF against time for one disturbance, with
/// the estimate's α_peak (at tip-off for wind and airframe, a quarter period later for thrust),
/// γ and Vx at burnout marked.
pub fn time_history(
    rocket: &Rocket,
    motor: &Motor,
    base: &Scenario,
    disturbance: Disturbance,
) -> anyhow::Result<Figure> {
    let scenario = disturbance.scenario(base);
    let est = estimate_flight(rocket, motor, &scenario)?;
    let sim = flight(rocket, motor, &scenario)?;
    let tb = est.burn_time_s;
    let t_end = (3.0 * tb).max(est.t_tip_s + 0.6);
    let window: Vec<_> = sim.samples.iter().filter(|s| s.t_s <= t_end).collect();
    let series = |f: &dyn Fn(&tipoff_estimator::sim::Sample) -> f64| -> Vec<(f64, f64)> {
        window.iter().map(|s| (s.t_s, f(s))).collect()
    };
    let mut angles = Panel::new(
        "Angles from vertical (3DOF lines, estimate dots)",
        "time after ignition (s)",
        "angle (deg)",
    );
    angles.zero_line = true;
    angles.x_range = Some((0.0, t_end));
    // α only from tip-off: on the launcher the relative wind of a rocket at rest is not an
    // angle of attack it flies at (the 3DOF holds the attitude there).
    let t_tip = est.t_tip_s.min(sim.summary.t_tip_s);
    angles.series.push(Series::line(
        "α angle of attack",
        series(&|s| {
            if s.t_s >= t_tip {
                s.alpha_rad.to_degrees()
            } else {
                f64::NAN
            }
        }),
        Color::BLUE,
    ));
    angles.series.push(Series::line(
        "θ body angle",
        series(&|s| s.theta_rad.to_degrees()),
        Color::GREEN,
    ));
    angles.series.push(Series::line(
        "γ flight path angle",
        series(&|s| s.gamma_rad.to_degrees()),
        Color::ORANGE,
    ));
    let (alpha_est, gamma_est, vx_est, t_alpha) = estimate_marks(&est, disturbance);
    angles.markers.push(Marker {
        at: (t_alpha, alpha_est.to_degrees()),
        label: Some(format!("α est. {:.3} rad", alpha_est)),
        color: Color::BLUE,
    });
    angles.markers.push(Marker {
        at: (tb, gamma_est.to_degrees()),
        label: Some(format!("γ est. {:.3} rad", gamma_est)),
        color: Color::ORANGE,
    });
    angles.vlines.push(VLine {
        x: est.t_tip_s,
        label: "tip-off".into(),
        color: Color::GREY,
    });
    angles.vlines.push(VLine {
        x: tb,
        label: "burnout".into(),
        color: Color::GREY,
    });
    let mut vx = Panel::new(
        "Horizontal velocity (3DOF line, estimate dot)",
        "time after ignition (s)",
        "horizontal velocity Vx (m/s)",
    );
    vx.zero_line = true;
    vx.x_range = Some((0.0, t_end));
    vx.series.push(Series::line(
        "Vx 3DOF",
        series(&|s| s.vx_mps),
        Color::PURPLE,
    ));
    vx.markers.push(Marker {
        at: (tb, vx_est),
        label: Some(format!("Vx est. {:.1} m/s", vx_est)),
        color: Color::PURPLE,
    });
    vx.vlines.push(VLine {
        x: tb,
        label: "burnout".into(),
        color: Color::GREY,
    });
    Ok(Figure {
        title: format!(
            "{} ({:.3} m launcher)",
            disturbance.title(),
            scenario.launcher_m
        ),
        panels: vec![angles, vx],
        cols: 2,
        size: (1600, 700),
    })
}

/// The estimate's α at its peak, γ and Vx at burnout, and the time of the α peak.
fn estimate_marks(est: &FlightEstimate, d: Disturbance) -> (f64, f64, f64, f64) {
    match d {
        Disturbance::Wind(_) => (
            est.alpha_wind_rad,
            est.gamma_wind_rad,
            est.vx_wind_mps,
            est.t_tip_s,
        ),
        Disturbance::Airframe(_) => (
            est.alpha_airframe_rad,
            est.gamma_airframe_rad,
            est.vx_airframe_mps,
            est.t_tip_s,
        ),
        Disturbance::Thrust(_) => {
            // The report: the thrust peak comes about a quarter wavelength after tip-off.
            let quarter = if est.natural_freq_rad_s > 0.0 {
                std::f64::consts::FRAC_PI_2 / est.natural_freq_rad_s
            } else {
                0.0
            };
            (
                est.alpha_thrust_rad,
                est.gamma_thrust_rad,
                est.vx_thrust_mps,
                est.t_tip_s + quarter,
            )
        }
    }
}

/// How a sweep's variable is shown: scale from SI and the axis label.
pub fn axis(variable: &Variable) -> (f64, &'static str) {
    match variable {
        Variable::FinSpan => (1e3, "fin span (mm)"),
        Variable::Launcher => (1.0, "launcher length (m)"),
        Variable::LiftoffMass { .. } => (1e3, "lift-off mass (g)"),
    }
}

fn unit_shown(variable: &Variable) -> &'static str {
    match variable {
        Variable::FinSpan => "mm",
        Variable::Launcher => "m",
        Variable::LiftoffMass { .. } => "g",
    }
}

/// One curve of a sweep figure.
#[derive(Debug, Clone)]
pub struct Curve<'a> {
    /// Legend label.
    pub label: String,
    /// The sweep.
    pub sweep: &'a Sweep,
    /// Colour of the estimate.
    pub color: Color,
    /// Colour of the 3DOF dots.
    pub sim_color: Color,
    /// Mark the optima (estimate and 3DOF).
    pub mark_optimum: bool,
}

fn optimum_marker(o: &Optimum, scale: f64, unit: &str, what: &str, color: Color) -> Marker {
    let digits = if unit == "m" { 2 } else { 1 };
    Marker {
        at: (o.value * scale, o.ymax_m),
        label: Some(format!(
            "{what} {:.1} m at {:.*} {unit}{}",
            o.ymax_m,
            digits,
            o.value * scale,
            match o.kind {
                OptimumKind::Interior => "",
                OptimumKind::Constraint => " (limit)",
                OptimumKind::RangeEnd => " (range end)",
            }
        )),
        color,
    }
}

/// Altitude against the swept variable: the estimate's Ymax as a solid line over the feasible
/// points (dashed where the rocket is stable but α_peak exceeds the limit), the 3DOF apogee as
/// dots joined by a thin line where it was computed, and the optima marked.
pub fn sweep_figure(title: impl Into<String>, curves: &[Curve<'_>]) -> Figure {
    let variable = curves
        .first()
        .map(|c| c.sweep.variable)
        .unwrap_or(Variable::FinSpan);
    let (scale, x_label) = axis(&variable);
    let unit = unit_shown(&variable);
    let any_3dof = curves
        .iter()
        .any(|c| c.sweep.points.iter().any(|pt| pt.apogee_3dof_m.is_some()));
    let mut p = Panel::new(
        if any_3dof {
            "Maximum altitude (estimate: lines; 3DOF: dots)"
        } else {
            "Maximum altitude (estimate)"
        },
        x_label,
        "maximum altitude Ymax (m)",
    );
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut x_min = f64::INFINITY;
    let mut x_max = f64::NEG_INFINITY;
    for c in curves {
        for pt in &c.sweep.points {
            x_min = x_min.min(pt.value * scale);
            x_max = x_max.max(pt.value * scale);
            if pt.feasible {
                lo = lo.min(pt.ymax_m);
                hi = hi.max(pt.ymax_m);
            }
            if let Some(a) = nominal_3dof(pt) {
                lo = lo.min(a);
                hi = hi.max(a);
            }
        }
    }
    if lo.is_finite() && hi.is_finite() {
        let pad = (hi - lo).max(1.0) * 0.08;
        p.y_range = Some((lo - pad, hi + pad));
    }
    if x_min.is_finite() && x_max > x_min {
        p.x_range = Some((x_min, x_max));
    }
    let (y_lo, y_hi) = p.y_range.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let mut over_named = false;
    for c in curves {
        let feasible: Vec<(f64, f64)> = c
            .sweep
            .points
            .iter()
            .map(|pt| {
                (
                    pt.value * scale,
                    if pt.feasible { pt.ymax_m } else { f64::NAN },
                )
            })
            .collect();
        // Split at infeasible points so the line does not bridge a gap.
        let mut first = true;
        for run in feasible.split(|(_, y)| y.is_nan()) {
            if run.is_empty() {
                continue;
            }
            let name = if first {
                format!("{} (estimate)", c.label)
            } else {
                String::new()
            };
            first = false;
            p.series.push(Series::line(name, run.to_vec(), c.color));
        }
        let over: Vec<(f64, f64)> = c
            .sweep
            .points
            .iter()
            .filter(|pt| !pt.feasible && pt.static_margin_cal > 0.0)
            .filter(|pt| pt.ymax_m >= y_lo && pt.ymax_m <= y_hi)
            .map(|pt| (pt.value * scale, pt.ymax_m))
            .collect();
        if !over.is_empty() {
            let name = if over_named {
                String::new()
            } else {
                "estimate, α_peak over the limit".to_string()
            };
            over_named = true;
            p.series.push(Series::dashed(name, over, Color::GREY));
        }
        let sim: Vec<(f64, f64)> = c
            .sweep
            .points
            .iter()
            .filter_map(|pt| nominal_3dof(pt).map(|a| (pt.value * scale, a)))
            .collect();
        if !sim.is_empty() {
            p.series.push(Series::points(
                format!("{} (3DOF)", c.label),
                sim,
                c.sim_color,
            ));
        }
        if c.mark_optimum {
            if let Some(o) = &c.sweep.optimum {
                p.markers
                    .push(optimum_marker(o, scale, unit, "estimate max", c.color));
                if o.kind == OptimumKind::Constraint {
                    p.vlines.push(VLine {
                        x: o.value * scale,
                        label: "feasible edge".into(),
                        color: Color::GREY,
                    });
                }
            }
            if let Some(o) = &c.sweep.optimum_3dof {
                p.markers
                    .push(optimum_marker(o, scale, unit, "3DOF max", Color::BLACK));
            }
        }
    }
    Figure::single(title, p)
}

fn nominal_3dof(pt: &DesignPoint) -> Option<f64> {
    match (&pt.outcome_3dof, pt.apogee_3dof_m) {
        (Some(o), Some(a)) if o == "apogee" => Some(a),
        _ => None,
    }
}

/// A panel of the static margin against the swept variable (for the design report), with the
/// margin at the worst-case CG and the least margin required when given.
pub fn margin_panel(
    sweep: &Sweep,
    worst_case: Option<&[(f64, f64)]>,
    required_cal: Option<f64>,
) -> Panel {
    let (scale, x_label) = axis(&sweep.variable);
    let mut p = Panel::new("Static margin", x_label, "static margin (cal)");
    p.zero_line = true;
    if let (Some(req), Some(first), Some(last)) =
        (required_cal, sweep.points.first(), sweep.points.last())
    {
        p.series.push(Series::dashed(
            format!("required at the worst-case CG ({req:.2} cal)"),
            vec![(first.value * scale, req), (last.value * scale, req)],
            Color::GREY,
        ));
    }
    p.series.push(Series::line(
        "nominal CG",
        sweep
            .points
            .iter()
            .map(|pt| (pt.value * scale, pt.static_margin_cal))
            .collect(),
        Color::BLUE,
    ));
    if let Some(w) = worst_case {
        p.series.push(Series::dashed(
            "worst-case CG",
            w.iter().map(|&(x, m)| (x * scale, m)).collect(),
            Color::RED,
        ));
    }
    p.legend = Legend::LowerRight;
    p
}

/// Figure B1: the Monte Carlo's estimates against the 3DOF, Vx at burnout and Ymax, over the
/// runs that count in its statistics, with the line `3DOF = estimate`.
pub fn figb1(report: &MonteCarloReport) -> Figure {
    let runs: Vec<_> = report
        .records
        .iter()
        .filter(|r| r.nominal() && r.static_margin_cal >= report.min_static_margin_cal)
        .collect();
    let panel = |title: String, label: &str, unit: &str, pairs: Vec<(f64, f64)>| {
        let lo = pairs
            .iter()
            .flat_map(|&(a, b)| [a, b])
            .fold(f64::INFINITY, f64::min);
        let hi = pairs
            .iter()
            .flat_map(|&(a, b)| [a, b])
            .fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() && hi > lo {
            let pad = 0.05 * (hi - lo);
            (lo - pad, hi + pad)
        } else {
            (0.0, 1.0)
        };
        let mut p = Panel::new(
            title,
            format!("estimate {label} ({unit})"),
            format!("3DOF {label} ({unit})"),
        );
        p.x_range = Some((lo, hi));
        p.y_range = Some((lo, hi + 0.1 * (hi - lo)));
        p.series.push(Series::dashed(
            "3DOF = estimate",
            vec![(lo, lo), (hi, hi)],
            Color::GREY,
        ));
        p.series.push(Series::points("runs", pairs, Color::BLUE));
        p.legend = Legend::UpperLeft;
        p
    };
    let vx = panel(
        format!(
            "Vx at burnout: r² {:.3}, error std {:.2} m/s",
            report.vx.r2, report.vx.error_std
        ),
        "Vx",
        "m/s",
        runs.iter().map(|r| (r.est_vx_mps, r.sim_vx_mps)).collect(),
    );
    let ymax = panel(
        format!(
            "Maximum altitude: r² {:.3}, error std {:.1} m",
            report.ymax.r2, report.ymax.error_std
        ),
        "Ymax",
        "m",
        runs.iter().map(|r| (r.est_ymax_m, r.sim_ymax_m)).collect(),
    );
    Figure {
        title: format!(
            "Figure B1: Monte Carlo validation, {} runs (seed {}), {} compared",
            report.runs, report.seed, report.compared
        ),
        panels: vec![vx, ymax],
        cols: 2,
        size: (1600, 760),
    }
}
