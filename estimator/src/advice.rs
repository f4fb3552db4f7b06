//! Pad advice: tilt angle and azimuth, critical wind speed and GO/NO-GO, from the estimates.
//!
//! The launcher is tilted **downwind** (toward the wind heading) by the wind's flight path
//! angle `|γ_wind|`: the rocket weathercocks into the wind and then flies straight up
//! ("tilt with the wind", report's Design Procedure and Figure 2; READING-NOTES). Tilt is from
//! vertical; azimuth is degrees clockwise from north; wind direction is where it blows from.
//!
//! The safety verdict is decided in one place, [`verdict`]: every caller (the CLI, the node's
//! advisor, replay) goes through it. The inputs (the pad's [`Conditions`], their defaults and
//! [`prepare`]) are [`crate::conditions`]'.

use serde::{Deserialize, Serialize};

use crate::conditions::{Conditions, prepare, scenario_for};
use crate::error::{Error, Result, require_non_negative, require_positive};
use crate::estimates::{
    FlightEstimate, Scenario, critical_wind_speed, estimate_flight, max_altitude,
};
use crate::field::FieldCheck;
use crate::motor::Motor;
use crate::rocket::Rocket;

/// Default largest angle of attack (deg), design procedure step 3.
pub const DEFAULT_ALPHA_MAX_DEG: f64 = 15.0;
/// Default largest launcher tilt (deg).
pub const DEFAULT_MAX_TILT_DEG: f64 = 20.0;
/// Default site wind limit (m/s): the 20 mph of the NAR safety code.
pub const DEFAULT_SITE_WIND_LIMIT_MPS: f64 = 8.94;
/// Default least tip-off velocity (m/s), about the common 30 ft/s rule rounded up.
pub const DEFAULT_MIN_TIP_OFF_MPS: f64 = 10.0;

/// Limits of the site and the design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Largest angle of attack to allow (deg); the smaller of this and α_crit is used.
    pub alpha_max_deg: f64,
    /// Largest launcher tilt the site allows (deg).
    pub max_tilt_deg: f64,
    /// Site wind limit (m/s) for mean wind and gusts.
    pub site_wind_limit_mps: f64,
    /// Least tip-off velocity (m/s).
    pub min_tip_off_mps: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            alpha_max_deg: DEFAULT_ALPHA_MAX_DEG,
            max_tilt_deg: DEFAULT_MAX_TILT_DEG,
            site_wind_limit_mps: DEFAULT_SITE_WIND_LIMIT_MPS,
            min_tip_off_mps: DEFAULT_MIN_TIP_OFF_MPS,
        }
    }
}

impl Limits {
    /// Checks each limit.
    pub fn validate(&self) -> Result<()> {
        require_positive("limits.alpha_max_deg", "deg", self.alpha_max_deg)?;
        if self.alpha_max_deg >= 90.0 {
            return Err(Error::out_of_range(
                "limits.alpha_max_deg",
                "must be < 90 deg",
                self.alpha_max_deg,
            ));
        }
        require_non_negative("limits.max_tilt_deg", "deg", self.max_tilt_deg)?;
        if self.max_tilt_deg >= 90.0 {
            return Err(Error::out_of_range(
                "limits.max_tilt_deg",
                "must be < 90 deg",
                self.max_tilt_deg,
            ));
        }
        require_positive(
            "limits.site_wind_limit_mps",
            "m/s",
            self.site_wind_limit_mps,
        )?;
        require_non_negative("limits.min_tip_off_mps", "m/s", self.min_tip_off_mps)?;
        Ok(())
    }
}

/// Least samples the wind window must hold for GO (issue 23): a gust of one sample is that
/// sample, and a window of two is one reading against another.
pub const MIN_GO_WIND_SAMPLES: u32 = 3;

/// Least time (s) the wind window's samples must cover for GO: WMO's gust is a 3-second mean
/// ([`crate::wind_window::WMO_GUST_S`]), so a window over less has not seen one.
pub const MIN_GO_WIND_COVER_S: f64 = crate::wind_window::WMO_GUST_S;

/// What the wind window held when the advice's wind came from one (the node's advisor).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WindHeld {
    /// Samples in the window.
    pub samples: u32,
    /// Time from its oldest to its newest sample (s).
    pub covered_s: f64,
}

/// NO-GO reason while a field is configured and no landing ellipse is known yet (the
/// dispersion runs at a bounded rate, after the advice it belongs to).
pub const LANDING_ELLIPSE_PENDING_REASON: &str =
    "landing ellipse not computed yet (the field check needs the dispersion)";

/// Everything the safety verdict looks at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VerdictInputs {
    /// Mean wind (m/s).
    pub wind_mps: f64,
    /// Gust (m/s).
    pub gust_mps: f64,
    /// Critical wind speed (m/s).
    pub critical_wind_mps: f64,
    /// Tip-off velocity (m/s).
    pub v_tip_mps: f64,
    /// Static margin (cal).
    pub static_margin_cal: f64,
    /// Tilt the wind calls for before clamping (deg).
    pub tilt_needed_deg: f64,
    /// Whether the wind data are older than the staleness limit.
    pub wind_stale: bool,
    /// Whether a motor is selected.
    pub motor_selected: bool,
    /// The recovery field's check, when a field is configured.
    pub field: Option<FieldCheck>,
    /// What the wind window held, when the wind came from one (none: a wind given by hand, as
    /// `tipoff estimate --wind --gust` takes it).
    pub wind_held: Option<WindHeld>,
}

/// The safety verdict: GO only when no reason applies. The one place where GO is decided.
/// Non-finite numbers count against GO.
pub fn verdict(v: &VerdictInputs, limits: &Limits) -> (bool, Vec<String>) {
    let mut reasons = Vec::new();
    if !v.motor_selected {
        reasons.push("no motor selected".to_string());
    }
    if v.wind_stale {
        reasons.push("wind data stale".to_string());
    }
    if let Some(h) = &v.wind_held
        && (h.samples < MIN_GO_WIND_SAMPLES
            || h.covered_s.is_nan()
            || h.covered_s < MIN_GO_WIND_COVER_S)
    {
        reasons.push(format!(
            "wind window too young for a gust: {} samples over {:.1} s (GO needs {MIN_GO_WIND_SAMPLES} over {MIN_GO_WIND_COVER_S:.0} s)",
            h.samples, h.covered_s
        ));
    }
    let bad = |x: f64| !x.is_finite();
    if bad(v.gust_mps) || bad(v.critical_wind_mps) || v.gust_mps >= v.critical_wind_mps {
        reasons.push(format!(
            "gust {:.1} m/s reaches the critical wind speed {:.1} m/s",
            v.gust_mps, v.critical_wind_mps
        ));
    }
    if bad(v.wind_mps) || v.wind_mps >= limits.site_wind_limit_mps {
        reasons.push(format!(
            "wind {:.1} m/s reaches the site limit {:.2} m/s",
            v.wind_mps, limits.site_wind_limit_mps
        ));
    }
    if v.gust_mps.is_finite() && v.gust_mps >= limits.site_wind_limit_mps {
        reasons.push(format!(
            "gust {:.1} m/s reaches the site limit {:.2} m/s",
            v.gust_mps, limits.site_wind_limit_mps
        ));
    }
    if bad(v.v_tip_mps) || v.v_tip_mps < limits.min_tip_off_mps {
        reasons.push(format!(
            "tip-off velocity {:.1} m/s is below the minimum {:.1} m/s",
            v.v_tip_mps, limits.min_tip_off_mps
        ));
    }
    if bad(v.static_margin_cal) || v.static_margin_cal <= 0.0 {
        reasons.push(format!(
            "static margin {:.2} cal is not positive",
            v.static_margin_cal
        ));
    }
    if bad(v.tilt_needed_deg) || v.tilt_needed_deg > limits.max_tilt_deg {
        reasons.push(format!(
            "tilt needed {:.1}° exceeds the site maximum {:.1}°",
            v.tilt_needed_deg, limits.max_tilt_deg
        ));
    }
    if let Some(f) = &v.field {
        // A NaN margin (no landing predicted) is not inside.
        if !f.landing_inside() {
            reasons.push(format!(
                "predicted landing outside the field (ellipse included: margin {:.0} m)",
                f.margin_m
            ));
        }
        if !f.ellipse_included {
            reasons.push(LANDING_ELLIPSE_PENDING_REASON.to_string());
        }
        let big_enough = f.dimension_m.is_finite()
            && f.required_dimension_m.is_finite()
            && f.dimension_m >= f.required_dimension_m;
        if !big_enough {
            reasons.push(format!(
                "field too small for the motor's total impulse ({:.0} m across, the safety code asks {:.0} m)",
                f.dimension_m, f.required_dimension_m
            ));
        }
    }
    (reasons.is_empty(), reasons)
}

/// The estimate and advice for one set of pad conditions: the `estimate --json` object and
/// the fields a dashboard shows, under the same names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Motor designation used.
    pub motor: String,
    /// Tip-off velocity (m/s), (C1).
    pub v_tip_mps: f64,
    /// Time on the launcher (s).
    pub t_tip_s: f64,
    /// Burnout velocity (m/s), (C2).
    pub v_burnout_mps: f64,
    /// Burnout altitude (m), (C3).
    pub y_burnout_m: f64,
    /// Coast altitude (m), (C4).
    pub y_coast_m: f64,
    /// Apogee straight up, Ya (m), (C6).
    pub apogee_m: f64,
    /// Time to apogee (s).
    pub time_to_apogee_s: f64,
    /// Natural frequency with the translational axis (rad/s), (3).
    pub natural_freq_rad_s: f64,
    /// Damping ratio with the translational axis, (4).
    pub damping_ratio: f64,
    /// Mandell's damping ratio (C3 = 0).
    pub damping_ratio_mandell: f64,
    /// α from the mean wind (rad), (B3).
    pub alpha_wind_rad: f64,
    /// α from airframe error (rad).
    pub alpha_airframe_rad: f64,
    /// Peak α from thrust misalignment (rad), (12).
    pub alpha_thrust_rad: f64,
    /// Combined peak α (rad), (21).
    pub alpha_peak_rad: f64,
    /// Vx from wind (m/s), negative = upwind.
    pub vx_wind_mps: f64,
    /// Vx from airframe error (m/s).
    pub vx_airframe_mps: f64,
    /// Vx from thrust misalignment (m/s).
    pub vx_thrust_mps: f64,
    /// γ from wind (rad), negative = upwind.
    pub gamma_wind_rad: f64,
    /// Total γ (rad).
    pub gamma_rad: f64,
    /// Turn-loss altitude (m), (C11).
    pub turn_loss_m: f64,
    /// Ymax with a vertical launcher (m), (2).
    pub ymax_m: f64,
    /// Ymax with the launcher tilted as advised (wind part of γ cancelled) (m).
    pub ymax_tilted_m: f64,
    /// Advised tilt from vertical (deg), `|γ_wind|` clamped to the site maximum.
    pub tilt_deg: f64,
    /// Advised tilt azimuth (deg clockwise from north): downwind, wind-from + 180°.
    pub tilt_azimuth_deg: f64,
    /// Critical wind speed (m/s), (B4).
    pub critical_wind_mps: f64,
    /// The α_max used for it (deg): the smaller of the limit and α_crit.
    pub alpha_max_used_deg: f64,
    /// α_crit of the large-angle model (deg).
    pub alpha_crit_deg: f64,
    /// Static margin (cal).
    pub static_margin_cal: f64,
    /// Mean wind used (m/s).
    pub wind_speed_mps: f64,
    /// Gust used (m/s).
    pub gust_mps: f64,
    /// Wind direction used (from, deg).
    pub wind_from_deg: f64,
    /// Airframe error used (rad).
    pub airframe_error_rad: f64,
    /// Thrust misalignment used (rad).
    pub thrust_misalignment_rad: f64,
    /// Launcher length used (m).
    pub launcher_m: f64,
    /// GO when no reason applies.
    pub go: bool,
    /// Every NO-GO reason that applies.
    pub reasons: Vec<String>,
    /// The predicted landing (the 3DOF to the ground), when the caller flew it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing: Option<crate::field::LandingPoint>,
    /// The recovery field's check, when a field is configured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<FieldCheck>,
    /// The landing ellipse the field check used, when one is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing_ellipse: Option<crate::sim::dispersion::LandingEllipse>,
}

impl Estimate {
    /// The verdict inputs behind this estimate.
    pub fn verdict_inputs(&self) -> VerdictInputs {
        VerdictInputs {
            wind_mps: self.wind_speed_mps,
            gust_mps: self.gust_mps,
            critical_wind_mps: self.critical_wind_mps,
            v_tip_mps: self.v_tip_mps,
            static_margin_cal: self.static_margin_cal,
            tilt_needed_deg: self.gamma_wind_rad.abs().to_degrees(),
            wind_stale: false,
            motor_selected: true,
            field: self.field,
            wind_held: None,
        }
    }

    /// Re-decides GO/NO-GO with the node's input flags (stale wind), through [`verdict`].
    pub fn reassess(&mut self, limits: &Limits, wind_stale: bool) {
        self.reassess_held(limits, wind_stale, None);
    }

    /// [`Estimate::reassess`] with what the wind window held (the node's advisor).
    pub fn reassess_held(&mut self, limits: &Limits, wind_stale: bool, held: Option<WindHeld>) {
        let mut v = self.verdict_inputs();
        v.wind_stale = wind_stale;
        v.wind_held = held;
        let (go, reasons) = verdict(&v, limits);
        self.go = go;
        self.reasons = reasons;
    }
}

/// Advice from an already computed flight estimate (no recomputation of the physics).
pub fn advise(
    fe: &FlightEstimate,
    motor: &Motor,
    cond: &Conditions,
    scenario: &Scenario,
    limits: &Limits,
) -> Estimate {
    let alpha_crit_deg = fe.alpha_crit_rad.to_degrees();
    let alpha_max_deg = limits.alpha_max_deg.min(alpha_crit_deg);
    let critical = critical_wind_speed(alpha_max_deg.to_radians(), fe.v_tip_mps);
    let tilt_needed_deg = fe.gamma_wind_rad.abs().to_degrees();
    let tilt_deg = tilt_needed_deg.min(limits.max_tilt_deg);
    // The tilt cancels the wind's part of γ (up to the clamp); α_peak and the turn loss stay.
    let cancelled = fe.gamma_wind_rad.signum() * tilt_deg.to_radians();
    let ymax_tilted = max_altitude(fe.apogee_m, fe.gamma_rad - cancelled, fe.turn_loss_m);
    let gust = cond.gust_mps.max(cond.wind_speed_mps);
    let mut e = Estimate {
        motor: motor.designation.clone(),
        v_tip_mps: fe.v_tip_mps,
        t_tip_s: fe.t_tip_s,
        v_burnout_mps: fe.v_burnout_mps,
        y_burnout_m: fe.y_burnout_m,
        y_coast_m: fe.y_coast_m,
        apogee_m: fe.apogee_m,
        time_to_apogee_s: fe.time_to_apogee_s,
        natural_freq_rad_s: fe.natural_freq_rad_s,
        damping_ratio: fe.damping_ratio,
        damping_ratio_mandell: fe.damping_ratio_mandell,
        alpha_wind_rad: fe.alpha_wind_rad,
        alpha_airframe_rad: fe.alpha_airframe_rad,
        alpha_thrust_rad: fe.alpha_thrust_rad,
        alpha_peak_rad: fe.alpha_peak_rad,
        vx_wind_mps: fe.vx_wind_mps,
        vx_airframe_mps: fe.vx_airframe_mps,
        vx_thrust_mps: fe.vx_thrust_mps,
        gamma_wind_rad: fe.gamma_wind_rad,
        gamma_rad: fe.gamma_rad,
        turn_loss_m: fe.turn_loss_m,
        ymax_m: fe.ymax_m,
        ymax_tilted_m: ymax_tilted,
        tilt_deg,
        tilt_azimuth_deg: (cond.wind_from_deg + 180.0).rem_euclid(360.0),
        critical_wind_mps: critical,
        alpha_max_used_deg: alpha_max_deg,
        alpha_crit_deg,
        static_margin_cal: fe.stability.static_margin_cal,
        wind_speed_mps: cond.wind_speed_mps,
        gust_mps: gust,
        wind_from_deg: cond.wind_from_deg,
        airframe_error_rad: scenario.airframe_error_rad,
        thrust_misalignment_rad: scenario.thrust_misalignment_rad,
        launcher_m: cond.launcher_m,
        go: false,
        reasons: Vec::new(),
        landing: None,
        field: None,
        landing_ellipse: None,
    };
    e.reassess(limits, false);
    e
}

/// Everything of the advice that does not depend on the wind, computed once per
/// configuration (rocket, motor, launcher, site, error specifications); [`PadModel::advise`]
/// then answers each wind sample by recomputing only the wind's share.
#[derive(Debug, Clone, PartialEq)]
pub struct PadModel {
    calm: FlightEstimate,
    motor: Motor,
    cond: Conditions,
    scenario: Scenario,
    limits: Limits,
}

impl PadModel {
    /// Prepares the configuration of `cond` (its wind fields are ignored).
    pub fn new(rocket: &Rocket, motor: &Motor, cond: &Conditions, limits: &Limits) -> Result<Self> {
        limits.validate()?;
        let calm_cond = Conditions {
            wind_speed_mps: 0.0,
            gust_mps: 0.0,
            wind_from_deg: 0.0,
            ..cond.clone()
        };
        let (r, scenario) = prepare(rocket, motor, &calm_cond)?;
        let calm = estimate_flight(&r, motor, &scenario)?;
        Ok(PadModel {
            calm,
            motor: motor.clone(),
            cond: calm_cond,
            scenario,
            limits: *limits,
        })
    }

    /// The advice for one wind: mean speed (m/s), direction it blows from (deg), gust (m/s).
    pub fn advise(
        &self,
        wind_speed_mps: f64,
        wind_from_deg: f64,
        gust_mps: f64,
    ) -> Result<Estimate> {
        let cond = Conditions {
            wind_speed_mps,
            wind_from_deg,
            gust_mps,
            ..self.cond.clone()
        };
        cond.validate_wind()?;
        let fe = self.calm.with_wind(wind_speed_mps);
        let mut scenario = self.scenario;
        scenario.wind_mps = wind_speed_mps;
        Ok(advise(&fe, &self.motor, &cond, &scenario, &self.limits))
    }

    /// The calm-air estimate behind the model.
    pub fn calm(&self) -> &FlightEstimate {
        &self.calm
    }

    /// The limits in force.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }
}

/// The full estimate and pad advice for `rocket` with `motor` under `cond` and `limits`.
pub fn estimate(
    rocket: &Rocket,
    motor: &Motor,
    cond: &Conditions,
    limits: &Limits,
) -> Result<Estimate> {
    limits.validate()?;
    let fe;
    let scenario;
    if cond.fin_span_m.is_none() && cond.cg_m.is_none() {
        // No overrides: no copy of the rocket.
        cond.validate()?;
        scenario = scenario_for(motor, cond);
        fe = estimate_flight(rocket, motor, &scenario)?;
    } else {
        let (r, s) = prepare(rocket, motor, cond)?;
        scenario = s;
        fe = estimate_flight(&r, motor, &scenario)?;
    }
    Ok(advise(&fe, motor, cond, &scenario, limits))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conditions::DEFAULT_LAUNCHER_M;
    use crate::fixtures::validation;
    use crate::pin::assert_rel;
    use proptest::prelude::*;

    fn cond(wind: f64, from: f64, gust: f64, launcher: f64) -> Conditions {
        Conditions {
            launcher_m: launcher,
            wind_speed_mps: wind,
            wind_from_deg: from,
            gust_mps: gust,
            ..Conditions::default()
        }
    }

    #[test]
    fn pad_model_equals_a_fresh_estimate() {
        let (r, m) = validation();
        let pad = PadModel::new(&r, &m, &Conditions::default(), &Limits::default()).expect("pad");
        let c = cond(5.5, 200.0, 7.0, DEFAULT_LAUNCHER_M);
        let fresh = estimate(&r, &m, &c, &Limits::default()).expect("est");
        assert_eq!(pad.advise(5.5, 200.0, 7.0).expect("advice"), fresh);
        let err = pad.advise(f64::NAN, 0.0, 0.0).expect_err("NaN wind");
        assert!(err.to_string().contains("wind_speed_mps"), "{err}");
    }

    #[test]
    fn calm_day_is_go_with_zero_tilt() {
        let (r, m) = validation();
        let e = estimate(&r, &m, &cond(0.0, 90.0, 0.0, 0.914), &Limits::default()).expect("est");
        assert_eq!(e.tilt_deg, 0.0);
        assert!(e.go, "{:?}", e.reasons);
        // (B4) at min(15°, α_crit 24.9°) = 15°: Vtip·tan 15°, exact for the (C1) Vtip. The report
        // prints no critical wind for its rocket; ours is held to 1e-4 so a regression fails.
        assert_eq!(e.alpha_max_used_deg, 15.0);
        let c1 = (2.0 * 0.914 * (3.8 / 0.00986 - crate::G0_MPS2)).sqrt();
        assert_rel(
            "critical wind by hand (B4)",
            e.critical_wind_mps,
            c1 * 15f64.to_radians().tan(),
            1e-12,
        );
        assert_rel(
            "critical wind 0.914 m",
            e.critical_wind_mps,
            7.020_966_735,
            1e-4,
        );
        let long = estimate(&r, &m, &cond(0.0, 90.0, 0.0, 1.83), &Limits::default()).expect("est");
        assert_rel(
            "critical wind 1.83 m",
            long.critical_wind_mps,
            9.934_576_592,
            1e-4,
        );
    }

    #[test]
    fn report_case_tilt_and_azimuth() {
        // The report's 5 m/s wind, from the west (270°), on 0.914 m and 1.83 m, with the
        // advisor's default errors (ψ = +0.018 rad, β = −0.018 rad for black powder): the tilt
        // is |γ_wind| (the errors add to γ but are not tilted for), the azimuth downwind, 90°.
        // The report prints no tilt; ours is held to 1e-4 so a regression fails.
        let (r, m) = validation();
        for (launcher, tilt_deg) in [(0.914, 5.753_276_590), (1.83, 4.842_879_093)] {
            let e = estimate(&r, &m, &cond(5.0, 270.0, 5.0, launcher), &Limits::default())
                .expect("est");
            assert_eq!(e.tilt_azimuth_deg, 90.0);
            assert_eq!(e.tilt_deg, e.gamma_wind_rad.abs().to_degrees());
            assert_rel(
                &format!("tilt at {launcher} m (deg)"),
                e.tilt_deg,
                tilt_deg,
                1e-4,
            );
            assert!(e.go, "{:?}", e.reasons);
        }
    }

    #[test]
    fn wind_tilts_downwind() {
        let (r, m) = validation();
        let e = estimate(&r, &m, &cond(4.0, 270.0, 4.5, 0.914), &Limits::default()).expect("est");
        assert_eq!(e.tilt_azimuth_deg, 90.0);
        assert_rel("tilt 4 m/s (deg)", e.tilt_deg, 4.602_621_272, 1e-4);
        assert!(e.ymax_tilted_m > e.ymax_m);
    }

    #[test]
    fn every_reason_is_listed() {
        let (r, m) = validation();
        let limits = Limits {
            min_tip_off_mps: 30.0,
            max_tilt_deg: 1.0,
            ..Limits::default()
        };
        let e = estimate(&r, &m, &cond(9.0, 0.0, 12.0, 0.914), &limits).expect("est");
        assert!(!e.go);
        let all = e.reasons.join("\n");
        for needle in [
            "critical wind",
            "wind 9.0 m/s reaches the site limit",
            "gust 12.0 m/s reaches the site limit",
            "tip-off velocity",
            "tilt needed",
        ] {
            assert!(all.contains(needle), "missing {needle}: {all}");
        }
        let e = estimate(
            &r,
            &m,
            &Conditions {
                cg_m: Some(0.095),
                ..cond(1.0, 0.0, 1.0, 0.914)
            },
            &Limits::default(),
        )
        .expect("est");
        assert!(!e.go);
        assert!(
            e.reasons.join("\n").contains("static margin"),
            "{:?}",
            e.reasons
        );
    }

    #[test]
    fn stale_wind_and_missing_motor_are_no_go() {
        let (r, m) = validation();
        let mut e = estimate(&r, &m, &cond(1.0, 0.0, 1.0, 0.914), &Limits::default()).expect("est");
        assert!(e.go);
        e.reassess(&Limits::default(), true);
        assert!(!e.go);
        assert_eq!(e.reasons, vec!["wind data stale".to_string()]);
        let mut v = e.verdict_inputs();
        v.motor_selected = false;
        assert!(!verdict(&v, &Limits::default()).0);
    }

    #[test]
    fn bad_conditions_name_the_field() {
        let (r, m) = validation();
        for (c, needle) in [
            (
                cond(-1.0, 0.0, 0.0, 0.914),
                "wind_speed_mps must be >= 0 m/s, got -1",
            ),
            (cond(f64::NAN, 0.0, 0.0, 0.914), "wind_speed_mps"),
            (
                cond(1.0, 400.0, 0.0, 0.914),
                "wind_from_deg must be within 0–360 deg, got 400",
            ),
            (cond(1.0, 0.0, 0.0, 0.0), "launcher_m must be > 0 m, got 0"),
        ] {
            let err = estimate(&r, &m, &c, &Limits::default()).expect_err("bad input");
            assert!(err.to_string().contains(needle), "{err} vs {needle}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn azimuth_is_downwind(from in 0.0f64..360.0, wind in 0.0f64..8.0) {
            let (r, m) = validation();
            let e = estimate(&r, &m, &cond(wind, from, wind, 0.914), &Limits::default()).expect("est");
            let expect = (from + 180.0) % 360.0;
            prop_assert!((e.tilt_azimuth_deg - expect).abs() < 1e-9);
        }

        #[test]
        fn tilt_and_gamma_grow_with_wind(w1 in 0.0f64..8.0, dw in 0.05f64..3.0) {
            let (r, m) = validation();
            let a = estimate(&r, &m, &cond(w1, 0.0, w1, 0.914), &Limits { max_tilt_deg: 89.0, ..Limits::default() }).expect("est");
            let b = estimate(&r, &m, &cond(w1 + dw, 0.0, w1 + dw, 0.914), &Limits { max_tilt_deg: 89.0, ..Limits::default() }).expect("est");
            prop_assert!(b.tilt_deg > a.tilt_deg);
            prop_assert!(b.gamma_wind_rad.abs() > a.gamma_wind_rad.abs());
        }

        #[test]
        fn critical_wind_grows_with_launcher(l in 0.3f64..3.0, dl in 0.05f64..1.0) {
            let (r, m) = validation();
            let a = estimate(&r, &m, &cond(1.0, 0.0, 1.0, l), &Limits::default()).expect("est");
            let b = estimate(&r, &m, &cond(1.0, 0.0, 1.0, l + dl), &Limits::default()).expect("est");
            prop_assert!(b.critical_wind_mps > a.critical_wind_mps);
        }

        #[test]
        fn never_go_when_gust_reaches_critical_or_limit(wind in 0.0f64..12.0, extra in 0.0f64..6.0, l in 0.5f64..2.0) {
            let (r, m) = validation();
            let e = estimate(&r, &m, &cond(wind, 0.0, wind + extra, l), &Limits::default()).expect("est");
            if e.gust_mps >= e.critical_wind_mps || e.gust_mps >= DEFAULT_SITE_WIND_LIMIT_MPS {
                prop_assert!(!e.go);
            }
        }
    }
}
