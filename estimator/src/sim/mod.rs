//! The 3DOF flight simulation of the report's Appendix A: pitch, downrange `x` and altitude `y`
//! (zero roll), from ignition to apogee.
//!
//! # Model
//! - **Launcher.** The rocket waits on the pad until the thrust exceeds the weight component
//!   along the launcher, then slides along it (tilt `τ` from vertical, toward +x): thrust, axial
//!   drag (`Cdo`) and `m·g·cos τ` along the rail; no rotation, no normal force, no friction.
//!   Wind, airframe error ψ and thrust misalignment β act on the attitude only from tip-off
//!   (Appendix A: "errors are zero until tip off"); the wind does act on the axial drag.
//! - **Free flight.** The report's equations with the large-angle model
//!   ([`LargeAngleModel`](crate::large_angle::LargeAngleModel)): `Cd(α)`, `Cl(α)` from the
//!   normal-force coefficient `N(α)`, the pitching moment `Q·Sref·M̂(α)`, aerodynamic damping
//!   `Q/Vt·DMC` and jet damping `ṁ·Ln²`, the real thrust curve and mass flow, the 1976
//!   atmosphere through [`Site`], a constant wind.
//! - **Mass.** `m(t)` follows the propellant burnt; CG, inertia, `Ln`, `Zs` and `DMC` stay at
//!   their lift-off values, as in the report's 3DOF and in the estimator.
//! - No compressibility (the report's rockets stay below Mach 0.9), no roll, no weathercocking
//!   out of the plane.
//!
//! # Signs (see the crate's conventions)
//! The launch plane is the vertical plane of the tilt azimuth; +x points toward the azimuth the
//! launcher leans to (downwind when the launcher is tilted with the wind). θ, γ and α are from
//! vertical, positive toward +x. The wind is the component of the wind *heading* along +x
//! ([`wind_in_plane_mps`]); the cross component is neglected, which a 3DOF cannot represent
//! (it would turn the rocket out of the plane). The airframe error enters as an
//! angle-of-attack offset: the aerodynamics see `α = θ − γt + ψ`, so the airframe trims at
//! `θ − γt = −ψ`, and a positive ψ deflects the flight like a positive (+x) wind: both turn a
//! stable rocket toward −x, as in the estimator. A thrust misalignment β gives the moment
//! `F·Ln·tan β` (positive β: positive θ''), so the report's β = −0.011 rad also deflects it
//! toward −x. The angle of attack reported (`alpha_rad`, `alpha_peak_rad`) is the effective
//! one, `θ − γt + ψ`: the report's α_airframe = ψ at tip-off is this angle.
//!
//! # Integrators
//! [`Integrator::Euler`] is the report's: fixed step, forces from the state at the start of the
//! step, velocities updated first and positions and angle from the updated velocities (the
//! order the report lists them). [`Integrator::DormandPrince`] (the default, "accurate") is an
//! adaptive 5(4) pair and [`Integrator::Rk4`] a fixed-step classic Runge–Kutta; both land
//! exactly on the thrust curve's points (so burnout is a step boundary) and locate tip-off and
//! apogee by bisection on a cubic Hermite interpolant.
//!
//! # Outcomes
//! A flight ends at apogee ([`Outcome::Nominal`]), at a tumble ([`Outcome::Tumble`]: the
//! effective |α| passes 90°, or the pitching moment does not restore at small angles at
//! tip-off, i.e. no positive static margin), or when the time or step cap is reached
//! ([`Outcome::Truncated`]). It never hangs.

mod integrate;
mod model;

use serde::{Deserialize, Serialize};

use crate::advice::{Conditions, prepare};
use crate::atmosphere::Site;
use crate::error::{Error, Result, require_finite, require_positive};
use crate::estimates::Scenario;
use crate::motor::Motor;
use crate::rocket::Rocket;

use integrate::{Segment, dopri_step, rk4_step};
use model::{Model, OM, Phase, State, TH, VX, VY, X, Y};

/// Default step of the report's Euler integration (s). The report gives none; 0.5 ms resolves
/// the validation rocket's ≈ 10 Hz weathercocking with 200 steps a cycle and reproduces the
/// accurate apogee within 0.5 %.
pub const DEFAULT_EULER_DT_S: f64 = 0.0005;
/// Default step of the fixed-step RK4 (s).
pub const DEFAULT_RK4_DT_S: f64 = 0.001;
/// Default relative tolerance of the Dormand–Prince integrator. Apogee, Vx and α_peak of the
/// validation rocket agree with `1e-8` to 1e-5 (relative) at 40 % of the steps.
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default largest Dormand–Prince step (s).
pub const DEFAULT_MAX_STEP_S: f64 = 0.5;
/// Default cap on simulated time (s).
pub const DEFAULT_MAX_TIME_S: f64 = 600.0;
/// Default cap on integration steps.
pub const DEFAULT_MAX_STEPS: usize = 5_000_000;
/// Largest launcher tilt accepted (deg from vertical).
pub const MAX_TILT_DEG: f64 = 60.0;
/// Motor time offset used to evaluate the thrust just after a curve point (s), so that a step
/// starting at burnout sees the thrust already off.
const KNOT_NUDGE_S: f64 = 1e-10;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum Integrator {
    /// The report's fixed-step Euler (events at step resolution, no location).
    Euler {
        /// Step (s).
        dt_s: f64,
    },
    /// Classic fourth-order Runge–Kutta with a fixed step (shortened to land on curve points
    /// and events).
    Rk4 {
        /// Step (s).
        dt_s: f64,
    },
    /// Adaptive Dormand–Prince 5(4), the accurate default.
    DormandPrince {
        /// Relative tolerance of the error norm.
        rtol: f64,
        /// Largest step (s).
        max_step_s: f64,
    },
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::DormandPrince {
            rtol: DEFAULT_RTOL,
            max_step_s: DEFAULT_MAX_STEP_S,
        }
    }
}

impl Integrator {
    /// The integrator called `name` (`euler`, `rk4`, `accurate`/`dopri`), with step `dt_s`
    /// (for `accurate`: the largest step) or the default.
    pub fn from_name(name: &str, dt_s: Option<f64>) -> Result<Integrator> {
        if let Some(dt) = dt_s {
            require_positive("dt_s", "s", dt)?;
        }
        match name.trim().to_ascii_lowercase().as_str() {
            "euler" => Ok(Integrator::Euler {
                dt_s: dt_s.unwrap_or(DEFAULT_EULER_DT_S),
            }),
            "rk4" => Ok(Integrator::Rk4 {
                dt_s: dt_s.unwrap_or(DEFAULT_RK4_DT_S),
            }),
            "accurate" | "dopri" | "dormand_prince" => Ok(Integrator::DormandPrince {
                rtol: DEFAULT_RTOL,
                max_step_s: dt_s.unwrap_or(DEFAULT_MAX_STEP_S),
            }),
            other => Err(Error::invalid(
                "integrator",
                format!("unknown integrator '{other}' (euler, rk4 or accurate)"),
            )),
        }
    }

    /// Short name, as in JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Euler { .. } => "euler",
            Integrator::Rk4 { .. } => "rk4",
            Integrator::DormandPrince { .. } => "dormand_prince",
        }
    }

    fn validate(&self) -> Result<()> {
        match *self {
            Integrator::Euler { dt_s } | Integrator::Rk4 { dt_s } => {
                require_positive("dt_s", "s", dt_s)?;
                if dt_s > 0.1 {
                    return Err(Error::out_of_range("dt_s", "must be ≤ 0.1 s", dt_s));
                }
                Ok(())
            }
            Integrator::DormandPrince { rtol, max_step_s } => {
                require_positive("rtol", "", rtol)?;
                if rtol >= 1e-2 {
                    return Err(Error::out_of_range("rtol", "must be < 0.01", rtol));
                }
                require_positive("max_step_s", "s", max_step_s)?;
                Ok(())
            }
        }
    }
}

/// Settings of one simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Integration method.
    pub integrator: Integrator,
    /// Number of samples, evenly spaced in time from ignition to the end (0: none).
    pub samples: usize,
    /// Cap on simulated time (s).
    pub max_time_s: f64,
    /// Cap on integration steps.
    pub max_steps: usize,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            integrator: Integrator::default(),
            samples: 0,
            max_time_s: DEFAULT_MAX_TIME_S,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// The launch of one flight, in the launch plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Launch {
    /// Launcher length (m).
    pub launcher_m: f64,
    /// Launcher tilt from vertical toward +x (rad).
    pub tilt_rad: f64,
    /// Wind along +x (m/s): air moving toward +x.
    pub wind_mps: f64,
    /// Airframe error ψ (rad), positive deflects like a +x wind.
    pub airframe_error_rad: f64,
    /// Thrust misalignment β (rad), the moment is `F·Ln·tan β` (positive: θ'' > 0).
    pub thrust_misalignment_rad: f64,
    /// Launch site.
    pub site: Site,
}

impl Launch {
    /// The estimator's scenario flown from a launcher tilted `tilt_rad` toward +x.
    pub fn from_scenario(s: &Scenario, tilt_rad: f64) -> Launch {
        Launch {
            launcher_m: s.launcher_m,
            tilt_rad,
            wind_mps: s.wind_mps,
            airframe_error_rad: s.airframe_error_rad,
            thrust_misalignment_rad: s.thrust_misalignment_rad,
            site: s.site,
        }
    }

    /// Checks every input, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        require_positive("launcher_m", "m", self.launcher_m)?;
        require_finite("tilt_deg", self.tilt_rad.to_degrees())?;
        if self.tilt_rad.to_degrees().abs() > MAX_TILT_DEG {
            return Err(Error::out_of_range(
                "tilt_deg",
                format!("must be within ±{MAX_TILT_DEG} deg"),
                self.tilt_rad.to_degrees(),
            ));
        }
        require_finite("wind_mps", self.wind_mps)?;
        for (f, v) in [
            ("airframe_error_rad", self.airframe_error_rad),
            ("thrust_misalignment_rad", self.thrust_misalignment_rad),
        ] {
            require_finite(f, v)?;
            if v.abs() >= 0.5 {
                return Err(Error::out_of_range(f, "must be within ±0.5 rad", v));
            }
        }
        self.site.validate()
    }
}

/// The component along the tilt azimuth of a wind of `speed_mps` blowing **from**
/// `wind_from_deg` (m/s): `speed·cos(heading − azimuth)`, heading = from + 180°. The cross
/// component is neglected (3DOF).
pub fn wind_in_plane_mps(speed_mps: f64, wind_from_deg: f64, tilt_azimuth_deg: f64) -> f64 {
    speed_mps
        * (wind_from_deg + 180.0 - tilt_azimuth_deg)
            .to_radians()
            .cos()
}

/// How a simulation ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// Reached apogee.
    Nominal,
    /// Tumbled at `t_s`: |α| passed 90°, or no restoring moment at tip-off.
    Tumble {
        /// Time (s).
        t_s: f64,
        /// Why.
        reason: String,
    },
    /// Stopped by the time or step cap at `t_s`.
    Truncated {
        /// Time (s).
        t_s: f64,
        /// Which cap.
        reason: String,
    },
}

impl Outcome {
    /// One word for messages: `apogee`, `tumble` or `truncated`.
    pub fn label(&self) -> &'static str {
        match self {
            Outcome::Nominal => "apogee",
            Outcome::Tumble { .. } => "tumble",
            Outcome::Truncated { .. } => "truncated",
        }
    }

    /// Whether the flight reached apogee.
    pub fn is_nominal(&self) -> bool {
        matches!(self, Outcome::Nominal)
    }
}

/// The key figures of one flight. Apogee, time and downrange are those of the highest point
/// reached when the flight did not end at apogee.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimSummary {
    /// Apogee above the pad (m).
    pub apogee_m: f64,
    /// Time from ignition to apogee (s).
    pub time_to_apogee_s: f64,
    /// Downrange position at apogee (m), + toward the tilt azimuth.
    pub downrange_m: f64,
    /// Speed at launcher exit (m/s).
    pub v_tip_mps: f64,
    /// Time of launcher exit after ignition (s).
    pub t_tip_s: f64,
    /// Largest effective |α| after tip-off (rad).
    pub alpha_peak_rad: f64,
    /// When it occurs (s after ignition).
    pub t_alpha_peak_s: f64,
    /// Horizontal velocity at burnout (m/s); none when the flight ended before.
    pub vx_burnout_mps: Option<f64>,
    /// Flight path angle `atan2(Vx, Vy)` from vertical at burnout (rad).
    pub gamma_burnout_rad: Option<f64>,
    /// Vertical velocity at burnout (m/s).
    pub vy_burnout_mps: Option<f64>,
    /// Altitude at burnout (m).
    pub y_burnout_m: Option<f64>,
    /// Burn time (s), the motor's.
    pub t_burnout_s: f64,
    /// How the flight ended.
    pub outcome: Outcome,
    /// Integrator used.
    pub integrator: String,
    /// Accepted integration steps.
    pub steps: usize,
    /// Rejected steps (adaptive integrator only).
    pub rejected_steps: usize,
}

/// One sample of the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time after ignition (s).
    pub t_s: f64,
    /// Downrange (m).
    pub x_m: f64,
    /// Altitude above the pad (m).
    pub y_m: f64,
    /// Horizontal velocity (m/s).
    pub vx_mps: f64,
    /// Vertical velocity (m/s).
    pub vy_mps: f64,
    /// Body angle from vertical (rad).
    pub theta_rad: f64,
    /// Effective angle of attack (rad): `θ − γt + ψ` in flight, `θ − γt` on the launcher.
    pub alpha_rad: f64,
    /// Flight path angle `atan2(Vx, Vy)` from vertical (rad).
    pub gamma_rad: f64,
}

/// The result of one simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    /// Key figures.
    pub summary: SimSummary,
    /// Samples (empty unless asked for).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub samples: Vec<Sample>,
}

/// Simulates `rocket` with `motor` from `launch`.
///
/// Errors: invalid inputs (named), a motor too weak to lift off, or a launcher the rocket does
/// not leave before burnout.
pub fn simulate(
    rocket: &Rocket,
    motor: &Motor,
    launch: &Launch,
    config: &SimConfig,
) -> Result<SimResult> {
    config.integrator.validate()?;
    require_positive("max_time_s", "s", config.max_time_s)?;
    let model = Model::new(rocket, motor, launch)?;
    let mut run = Run::new(&model, config);
    match config.integrator {
        Integrator::Euler { dt_s } => run.euler(dt_s)?,
        Integrator::Rk4 { dt_s } => run.stepped(Stepper::Rk4 { dt_s })?,
        Integrator::DormandPrince { rtol, max_step_s } => {
            run.stepped(Stepper::Dopri { rtol, max_step_s })?
        }
    }
    Ok(run.finish())
}

/// The flight the node previews: `rocket` with `motor` under the pad conditions `cond`
/// (defaults and overrides applied as the estimator does, [`prepare`]), from a launcher tilted
/// `tilt_deg` from vertical toward `tilt_azimuth_deg` (clockwise from north), the mean wind
/// resolved into that plane, the accurate integrator, `samples` samples.
pub fn preview(
    rocket: &Rocket,
    motor: &Motor,
    cond: &Conditions,
    tilt_deg: f64,
    tilt_azimuth_deg: f64,
    samples: usize,
) -> Result<SimResult> {
    require_finite("tilt_deg", tilt_deg)?;
    require_finite("tilt_azimuth_deg", tilt_azimuth_deg)?;
    let (r, scenario) = prepare(rocket, motor, cond)?;
    let mut launch = Launch::from_scenario(&scenario, tilt_deg.to_radians());
    launch.wind_mps = wind_in_plane_mps(cond.wind_speed_mps, cond.wind_from_deg, tilt_azimuth_deg);
    let config = SimConfig {
        samples,
        ..SimConfig::default()
    };
    simulate(&r, motor, &launch, &config)
}

#[derive(Debug, Clone, Copy)]
enum Stepper {
    Rk4 { dt_s: f64 },
    Dopri { rtol: f64, max_step_s: f64 },
}

/// Bookkeeping of one run: events, peaks, the stored solution.
#[derive(Debug)]
struct Run<'m, 'a> {
    m: &'m Model<'a>,
    config: &'m SimConfig,
    integrator: &'static str,
    t_tip: f64,
    v_tip: f64,
    burnout: Option<(f64, State)>,
    alpha_peak: f64,
    cos_alpha_peak: f64,
    t_alpha_peak: f64,
    top: (f64, f64, f64),
    outcome: Option<Outcome>,
    segments: Vec<Segment>,
    steps: usize,
    rejected: usize,
    t_end: f64,
    /// Whether α is watched (peak, tumble): from tip-off until, after burnout, the air speed
    /// falls below the tip-off speed. Near apogee the air speed goes to zero and α swings
    /// freely (to 180° straight up) with no moment worth the name: that is not the turn.
    watching: bool,
}

impl<'m, 'a> Run<'m, 'a> {
    fn new(m: &'m Model<'a>, config: &'m SimConfig) -> Self {
        Run {
            m,
            config,
            integrator: config.integrator.name(),
            t_tip: f64::NAN,
            v_tip: f64::NAN,
            burnout: None,
            alpha_peak: 0.0,
            cos_alpha_peak: 1.0,
            t_alpha_peak: f64::NAN,
            top: (0.0, 0.0, 0.0),
            outcome: None,
            segments: Vec::new(),
            steps: 0,
            rejected: 0,
            t_end: 0.0,
            watching: false,
        }
    }

    fn initial(&self) -> State {
        let mut y = [0.0; 6];
        y[TH] = self.m.tilt_rad;
        y
    }

    fn record(&mut self, seg: Segment) {
        if seg.y1[Y] > self.top.2 {
            self.top = (seg.t1, seg.y1[X], seg.y1[Y]);
        }
        self.t_end = seg.t1;
        if self.config.samples > 0 {
            self.segments.push(seg);
        }
    }

    /// Keeps the peak |α|, compared through `cos α` (monotone on [0, π]); the angle itself
    /// is computed only when the peak moves.
    fn track_alpha(&mut self, t: f64, y: &State) {
        let c = self.m.cos_alpha_free(y);
        if c < self.cos_alpha_peak || self.t_alpha_peak.is_nan() {
            self.cos_alpha_peak = c;
            self.alpha_peak = self.m.air(Phase::Free, y).alpha_rad.abs();
            self.t_alpha_peak = t;
        }
    }

    /// Closes the α window once the air speed has fallen below the tip-off speed after burnout.
    fn update_watch(&mut self, t: f64, y: &State) {
        if t > self.m.burn_time_s {
            let vt = (y[VX] - self.m.wind_mps).hypot(y[VY]);
            if vt < self.v_tip {
                self.watching = false;
            }
        }
    }

    /// Tip-off at `(t, y)`: switches to free flight. Returns false when the flight ends there
    /// (no restoring moment).
    fn tip_off(&mut self, t: f64, y: &mut State) -> bool {
        y[TH] = self.m.tilt_rad;
        y[OM] = 0.0;
        self.t_tip = t;
        self.v_tip = y[VX].hypot(y[VY]);
        self.watching = true;
        self.track_alpha(t, y);
        if !self.m.restores() {
            self.outcome = Some(Outcome::Tumble {
                t_s: t,
                reason: format!(
                    "the pitching moment never restores (static margin {:.2} cal)",
                    self.m.stability.static_margin_cal
                ),
            });
            return false;
        }
        true
    }

    fn check_left_launcher(&self, t: f64, y: &State) -> Result<()> {
        let v = y[VX] * self.m.sin_tilt + y[VY] * self.m.cos_tilt;
        if t > self.m.burn_time_s && v <= 0.0 {
            return Err(Error::out_of_range(
                "launcher_m",
                format!(
                    "must be reached before motor '{}' burns out (the rocket stops after {:.3} m)",
                    self.m.motor.designation,
                    self.m.rail_distance_m(y)
                ),
                self.m.launcher_m,
            ));
        }
        Ok(())
    }

    fn caps(&mut self, t: f64) -> bool {
        let reason = if t >= self.config.max_time_s {
            format!(
                "simulated time reached the cap of {} s",
                self.config.max_time_s
            )
        } else if self.steps >= self.config.max_steps {
            format!("step count reached the cap of {}", self.config.max_steps)
        } else {
            return false;
        };
        self.outcome = Some(Outcome::Truncated { t_s: t, reason });
        true
    }

    /// The report's Euler integration.
    fn euler(&mut self, dt: f64) -> Result<()> {
        let m = self.m;
        let mut phase = Phase::Rail;
        let mut t = 0.0;
        let mut y = self.initial();
        loop {
            if self.caps(t) {
                return Ok(());
            }
            let a = m.deriv(phase, t, &y);
            let y0 = y;
            // Velocities first, then positions and angle from the updated rates.
            y[VX] += a[VX] * dt;
            y[VY] += a[VY] * dt;
            y[X] += y[VX] * dt;
            y[Y] += y[VY] * dt;
            y[OM] += a[OM] * dt;
            y[TH] += y[OM] * dt;
            let t1 = t + dt;
            self.steps += 1;
            let mut slope = [0.0; 6];
            for i in 0..6 {
                slope[i] = (y[i] - y0[i]) / dt;
            }
            self.record(Segment {
                t0: t,
                t1,
                y0,
                y1: y,
                f0: slope,
                f1: slope,
                phase,
            });
            if t < m.burn_time_s && t1 >= m.burn_time_s {
                self.burnout = Some((t1, y));
            }
            t = t1;
            match phase {
                Phase::Rail => {
                    if m.rail_distance_m(&y) >= m.launcher_m {
                        phase = Phase::Free;
                        if !self.tip_off(t, &mut y) {
                            return Ok(());
                        }
                    } else {
                        self.check_left_launcher(t, &y)?;
                    }
                }
                Phase::Free => {
                    if y[VY] <= 0.0 && y0[VY] > 0.0 {
                        self.outcome = Some(Outcome::Nominal);
                        return Ok(());
                    }
                    if self.watching {
                        self.track_alpha(t, &y);
                        if self.m.cos_alpha_free(&y) < 0.0 {
                            self.outcome = Some(tumble_90(t));
                            return Ok(());
                        }
                        self.update_watch(t, &y);
                    }
                }
            }
        }
    }

    /// RK4 or Dormand–Prince with curve points as step boundaries and located events.
    fn stepped(&mut self, stepper: Stepper) -> Result<()> {
        let m = self.m;
        let mut knots: Vec<f64> = m
            .motor
            .curve
            .points()
            .iter()
            .map(|p| p.0)
            .filter(|&t| t > 0.0)
            .collect();
        knots.push(m.burn_time_s);
        knots.sort_by(f64::total_cmp);
        knots.dedup();
        let mut k = 0;
        let mut phase = Phase::Rail;
        let mut t = 0.0;
        let mut y = self.initial();
        let mut f = m.deriv(phase, t, &y);
        let mut h = match stepper {
            Stepper::Rk4 { dt_s } => dt_s,
            Stepper::Dopri { max_step_s, .. } => max_step_s.min(1e-3),
        };
        loop {
            if self.caps(t) {
                return Ok(());
            }
            while k < knots.len() && knots[k] <= t + 1e-12 {
                k += 1;
            }
            let limit = knots.get(k).copied().unwrap_or(f64::INFINITY);
            let mut h_step = h;
            let mut hit_knot = false;
            if t + h_step >= limit - 1e-12 {
                h_step = limit - t;
                hit_knot = true;
            }
            let (y1, f1) = match stepper {
                Stepper::Rk4 { .. } => {
                    let y1 = rk4_step(m, phase, t, &y, &f, h_step);
                    (y1, m.deriv(phase, t + h_step, &y1))
                }
                Stepper::Dopri { rtol, max_step_s } => {
                    let (y1, f1, err) = dopri_step(m, phase, t, &y, &f, h_step, rtol);
                    let factor = if err == 0.0 {
                        5.0
                    } else {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    };
                    if err.is_nan() || err > 1.0 {
                        self.rejected += 1;
                        h = h_step * factor.min(0.9);
                        if h < 1e-12 {
                            self.outcome = Some(Outcome::Truncated {
                                t_s: t,
                                reason: "step size underflow".to_string(),
                            });
                            return Ok(());
                        }
                        continue;
                    }
                    // A step shortened to land on a curve point keeps the planned step.
                    if !hit_knot {
                        h = (h_step * factor).min(max_step_s);
                    }
                    (y1, f1)
                }
            };
            let t1 = if hit_knot { limit } else { t + h_step };
            self.steps += 1;
            let mut seg = Segment {
                t0: t,
                t1,
                y0: y,
                y1,
                f0: f,
                f1,
                phase,
            };
            match phase {
                Phase::Rail => {
                    let s1 = m.rail_distance_m(&y1);
                    if s1 >= m.launcher_m {
                        let g0 = m.rail_distance_m(&y) - m.launcher_m;
                        let (te, mut ye) = seg.locate(g0, |s| m.rail_distance_m(s) - m.launcher_m);
                        seg.t1 = te;
                        seg.y1 = ye;
                        seg.f1 = m.deriv(Phase::Rail, te, &ye);
                        self.record(seg);
                        if self.burnout.is_none() && te >= m.burn_time_s {
                            self.burnout = Some((te, ye));
                        }
                        phase = Phase::Free;
                        if !self.tip_off(te, &mut ye) {
                            return Ok(());
                        }
                        t = te;
                        y = ye;
                        f = m.deriv(phase, t, &y);
                        if let Stepper::Dopri { max_step_s, .. } = stepper {
                            h = max_step_s.min(1e-3);
                        }
                        continue;
                    }
                    self.check_left_launcher(t1, &y1)?;
                }
                Phase::Free => {
                    let apogee = y1[VY] <= 0.0 && y[VY] > 0.0;
                    if apogee {
                        let (te, ye) = seg.locate(y[VY], |s| s[VY]);
                        seg.t1 = te;
                        seg.f1 = m.deriv(phase, te, &ye);
                        seg.y1 = ye;
                    }
                    if self.watching {
                        // Peak |α|: the interpolant's midpoint and the end of the step.
                        let ti = 0.5 * (seg.t0 + seg.t1);
                        self.track_alpha(ti, &seg.at(ti));
                        self.track_alpha(seg.t1, &seg.y1);
                        if m.cos_alpha_free(&seg.y1) < 0.0 {
                            let g0 = m.cos_alpha_free(&y);
                            let (te, ye) = seg.locate(g0, |s| m.cos_alpha_free(s));
                            seg.t1 = te;
                            seg.y1 = ye;
                            self.record(seg);
                            self.outcome = Some(tumble_90(te));
                            return Ok(());
                        }
                        self.update_watch(seg.t1, &seg.y1);
                    }
                    if apogee {
                        let (te, ye) = (seg.t1, seg.y1);
                        self.record(seg);
                        if self.burnout.is_none() && te >= m.burn_time_s {
                            self.burnout = Some((te, ye));
                        }
                        self.top = (te, ye[X], ye[Y]);
                        self.outcome = Some(Outcome::Nominal);
                        return Ok(());
                    }
                }
            }
            self.record(seg);
            t = t1;
            y = y1;
            f = f1;
            if hit_knot {
                if t >= m.burn_time_s && self.burnout.is_none() {
                    self.burnout = Some((t, y));
                }
                f = m.deriv(phase, t + KNOT_NUDGE_S, &y);
            }
        }
    }

    fn finish(self) -> SimResult {
        let samples = self.resample();
        let (t_top, x_top, y_top) = self.top;
        let b = self.burnout;
        SimResult {
            summary: SimSummary {
                apogee_m: y_top,
                time_to_apogee_s: t_top,
                downrange_m: x_top,
                v_tip_mps: self.v_tip,
                t_tip_s: self.t_tip,
                alpha_peak_rad: self.alpha_peak,
                t_alpha_peak_s: self.t_alpha_peak,
                vx_burnout_mps: b.map(|(_, s)| s[VX]),
                gamma_burnout_rad: b.map(|(_, s)| s[VX].atan2(s[VY])),
                vy_burnout_mps: b.map(|(_, s)| s[VY]),
                y_burnout_m: b.map(|(_, s)| s[Y]),
                t_burnout_s: self.m.burn_time_s,
                outcome: self.outcome.unwrap_or(Outcome::Nominal),
                integrator: self.integrator.to_string(),
                steps: self.steps,
                rejected_steps: self.rejected,
            },
            samples,
        }
    }

    /// `config.samples` samples evenly spaced over `[0, t_end]`, interpolated.
    fn resample(&self) -> Vec<Sample> {
        let n = self.config.samples;
        if n == 0 || self.segments.is_empty() {
            return Vec::new();
        }
        let t_end = self.t_end;
        (0..n)
            .map(|i| {
                let t = if n == 1 {
                    t_end
                } else {
                    t_end * i as f64 / (n - 1) as f64
                };
                let j = self
                    .segments
                    .partition_point(|s| s.t1 < t)
                    .min(self.segments.len() - 1);
                let seg = &self.segments[j];
                let s = seg.at(t);
                Sample {
                    t_s: t,
                    x_m: s[X],
                    y_m: s[Y],
                    vx_mps: s[VX],
                    vy_mps: s[VY],
                    theta_rad: s[TH],
                    alpha_rad: self.m.air(seg.phase, &s).alpha_rad,
                    gamma_rad: s[VX].atan2(s[VY]),
                }
            })
            .collect()
    }
}

fn tumble_90(t_s: f64) -> Outcome {
    Outcome::Tumble {
        t_s,
        reason: "the angle of attack passed 90°".to_string(),
    }
}

#[cfg(test)]
mod tests;
