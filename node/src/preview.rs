//! The 3DOF preview hook.
//!
//! The advisor hands out a [`PreviewRequest`] after each recompute that changed the advice; the
//! transport runs a [`Previewer`] on it off the input path (a blocking task, at most
//! `preview.max_rate_hz`, latest request wins), publishes the [`TrajectoryPreview`] on
//! `tipoff/<site>/<pad>/preview` and serves the latest one on a `get`.
//!
//! [`default_previewer`] is the one place that says which 3DOF the binary uses.

use std::fmt::Debug;
use std::sync::Arc;

use tipoff_estimator::landing::{TiltPolicy, downwind_sign};
use tipoff_msgs::{Time, TrajectoryPreview, TrajectorySample, TrajectorySummary};

pub use crate::advisor::PreviewRequest;

/// Computes a trajectory preview for one advice. Runs on a blocking thread; may take
/// milliseconds. Errors are reported on the status topic and the previous preview is kept.
pub trait Previewer: Send + Sync + Debug {
    /// Summary and samples of the flight under `request`'s conditions, launched with the advised
    /// tilt toward the advised azimuth.
    fn preview(
        &self,
        request: &PreviewRequest,
    ) -> Result<(TrajectorySummary, Vec<TrajectorySample>), String>;
}

/// Any `Fn(&PreviewRequest) -> Result<…>` is a previewer (tests use closures).
#[derive(Clone)]
pub struct FnPreviewer<F>(pub F);

impl<F> Debug for FnPreviewer<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FnPreviewer")
    }
}

impl<F> Previewer for FnPreviewer<F>
where
    F: Fn(&PreviewRequest) -> Result<(TrajectorySummary, Vec<TrajectorySample>), String>
        + Send
        + Sync,
{
    fn preview(
        &self,
        request: &PreviewRequest,
    ) -> Result<(TrajectorySummary, Vec<TrajectorySample>), String> {
        (self.0)(request)
    }
}

/// Samples in a published preview: enough for a smooth plot, small on the wire (~13 kB CDR).
pub const PREVIEW_SAMPLES: usize = 200;

/// The estimator's 3DOF (Appendix A; accurate integrator), launched from the advised tilt toward
/// the advised azimuth in the advice's mean wind; and, when the request asks for it (a field is
/// configured), the landing ellipse of `[dispersion] flights` flights over the wind window and
/// Table 3's error ranges (`tipoff_estimator::sim::dispersion`), run in parallel here, off the
/// input path, at the preview's bounded rate.
#[derive(Debug, Clone, Copy, Default)]
pub struct SimPreviewer;

impl Previewer for SimPreviewer {
    fn preview(
        &self,
        request: &PreviewRequest,
    ) -> Result<(TrajectorySummary, Vec<TrajectorySample>), String> {
        let e = &request.estimate;
        // The landing ellipse of `tilt` toward `azimuth`, when the request asks for one (a field
        // is configured).
        let ellipse_of = |tilt_deg: f64, tilt_azimuth_deg: f64| match &request.dispersion {
            Some(config) => tipoff_estimator::sim::dispersion::landing_ellipse(
                &request.rocket,
                &request.motor,
                &request.conditions,
                request.wind_from_spread_deg,
                tilt_deg,
                tilt_azimuth_deg,
                &request.landing,
                config,
            ),
            None => Ok(None),
        };
        // Under the recovery policy, search the tilt first (21 flights to the ground), with the
        // latest ellipse's shape carried to each candidate's landing, holding the tilt in force
        // unless another beats it, by an ellipse of its own, by more than RECOVERY_HOLD_M.
        let recovery = match request.tilt_policy {
            TiltPolicy::Altitude => None,
            TiltPolicy::Recovery => tipoff_estimator::landing::recovery_tilt_held(
                &request.rocket,
                &request.motor,
                &request.conditions,
                request.limits.max_tilt_deg,
                &request.landing,
                request.field.as_ref(),
                request.shape.as_ref(),
                request.recovery_in_force,
                |c| ellipse_of(c.tilt_deg, c.tilt_azimuth_deg),
            )
            .map_err(|err| format!("recovery tilt: {err}"))?,
        };
        let (tilt_deg, tilt_azimuth_deg) = recovery
            .as_ref()
            .map_or((e.tilt_deg, e.tilt_azimuth_deg), |(r, _)| {
                (r.tilt_deg, r.tilt_azimuth_deg)
            });
        let result = tipoff_estimator::sim::preview(
            &request.rocket,
            &request.motor,
            &request.conditions,
            tilt_deg,
            tilt_azimuth_deg,
            &request.landing,
            PREVIEW_SAMPLES,
        )
        .map_err(|err| format!("preview: {err}"))?;
        let s = &result.summary;
        // The 3DOF's plane points +x toward the tilt azimuth; the message's +x is downwind (the
        // wind heading). A launcher tilted upwind (the recovery policy) flies a plane whose +x is
        // upwind: its x, vx and angles (positive toward +x) change sign here, so a preview ends
        // downwind where its landing is, whichever way the launcher leans.
        let k = downwind_sign(request.conditions.wind_from_deg, tilt_azimuth_deg);
        let summary = TrajectorySummary {
            apogee_m: s.apogee_m,
            time_to_apogee_s: s.time_to_apogee_s,
            downrange_m: k * s.downrange_m,
            v_tip_mps: s.v_tip_mps,
            t_tip_s: s.t_tip_s,
            alpha_peak_rad: s.alpha_peak_rad,
            t_alpha_peak_s: s.t_alpha_peak_s,
            // 0 when the flight ended before burnout; `outcome` says so.
            vx_burnout_mps: k * s.vx_burnout_mps.unwrap_or(0.0),
            gamma_burnout_rad: k * s.gamma_burnout_rad.unwrap_or(0.0),
            outcome: s.outcome.label().to_string(),
            deploy_time_s: s.deploy_time_s.unwrap_or(0.0),
            landing_time_s: s.landing_time_s.unwrap_or(0.0),
            landing_speed_mps: s.landing_speed_mps.unwrap_or(0.0),
            landing_east_m: s.landing_east_m.unwrap_or(0.0),
            landing_north_m: s.landing_north_m.unwrap_or(0.0),
            landing_distance_m: s.landing_distance_m.unwrap_or(0.0),
            landing_bearing_deg: s.landing_bearing_deg.unwrap_or(0.0),
            ..TrajectorySummary::default()
        };
        let mut summary = summary;
        summary.tilt_policy = request.tilt_policy.name().to_string();
        if recovery.is_some() {
            summary.recovery_tilt_deg = tilt_deg;
            summary.recovery_tilt_azimuth_deg = tilt_azimuth_deg;
            let (alt, alt_az) = request.altitude_tilt_deg;
            let (_, apogee) = tipoff_estimator::landing::predict_landing(
                &request.rocket,
                &request.motor,
                &request.conditions,
                alt,
                alt_az,
                &request.landing,
            )
            .map_err(|err| format!("altitude tilt: {err}"))?;
            summary.altitude_tilt_apogee_m = apogee;
        }
        if let Some(config) = &request.dispersion {
            // Under the recovery policy the choice came with its own ellipse.
            let ellipse = match recovery {
                Some((_, ellipse)) => ellipse,
                None => ellipse_of(tilt_deg, tilt_azimuth_deg)
                    .map_err(|err| format!("landing ellipse: {err}"))?,
            };
            summary.ellipse_flights = u32::try_from(config.flights).unwrap_or(u32::MAX);
            if let Some(l) = ellipse {
                summary.ellipse_landed = u32::try_from(l.landed).unwrap_or(u32::MAX);
                summary.ellipse_east_m = l.east_m;
                summary.ellipse_north_m = l.north_m;
                summary.ellipse_semi_major_m = l.semi_major_m;
                summary.ellipse_semi_minor_m = l.semi_minor_m;
                summary.ellipse_major_bearing_deg = l.major_bearing_deg;
            }
        }
        let samples = result
            .samples
            .iter()
            .map(|p| TrajectorySample {
                t_s: p.t_s,
                x_m: k * p.x_m,
                y_m: p.y_m,
                vx_mps: k * p.vx_mps,
                vy_mps: p.vy_mps,
                theta_rad: k * p.theta_rad,
                alpha_rad: k * p.alpha_rad,
                gamma_rad: k * p.gamma_rad,
            })
            .collect();
        Ok((summary, samples))
    }
}

/// The previewer of the `tipoff` binary: the estimator's 3DOF.
pub fn default_previewer() -> Option<Arc<dyn Previewer>> {
    Some(Arc::new(SimPreviewer))
}

/// The message for a computed preview: the tilt flown is the advice's, or the recovery policy's
/// choice when the previewer searched one.
pub fn preview_message(
    request: &PreviewRequest,
    now: Time,
    summary: TrajectorySummary,
    samples: Vec<TrajectorySample>,
) -> TrajectoryPreview {
    let (tilt_deg, tilt_azimuth_deg) = if summary.tilt_policy == TiltPolicy::Recovery.name() {
        (summary.recovery_tilt_deg, summary.recovery_tilt_azimuth_deg)
    } else {
        (request.estimate.tilt_deg, request.estimate.tilt_azimuth_deg)
    };
    TrajectoryPreview {
        stamp: now,
        site: request.site.clone(),
        pad: request.pad.clone(),
        advice_seq: request.advice_seq,
        tilt_deg,
        tilt_azimuth_deg,
        summary,
        samples,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tipoff_estimator::advice::{Estimate, Limits, estimate};
    use tipoff_estimator::conditions::Conditions;
    use tipoff_estimator::motor::Catalog;
    use tipoff_estimator::rocket::Rocket;

    #[test]
    fn default_previewer_flies_the_3dof_from_the_advised_tilt() {
        let rocket = Rocket::from_toml_str(
            include_str!("../../config/rockets/report-validation.toml"),
            "report-validation.toml",
        )
        .expect("rocket");
        let motor = rocket
            .reference_motor(&Catalog::new())
            .expect("motor")
            .expect("reference motor");
        let conditions = Conditions {
            wind_speed_mps: 4.0,
            gust_mps: 4.0,
            wind_from_deg: 270.0,
            airframe_error_rad: Some(0.0),
            thrust_misalignment_rad: Some(0.0),
            ..Conditions::default()
        };
        let limits = Limits::default();
        let e = estimate(&rocket, &motor, &conditions, &limits).expect("estimate");
        let request = PreviewRequest {
            advice_seq: 7,
            site: "field".into(),
            pad: "pad1".into(),
            rocket: Arc::new(rocket),
            motor: Arc::new(motor),
            conditions,
            limits,
            estimate: e.clone(),
            landing: tipoff_estimator::sim::LandingOptions::default(),
            wind_from_spread_deg: 0.0,
            dispersion: None,
            tilt_policy: TiltPolicy::Altitude,
            altitude_tilt_deg: (e.tilt_deg, e.tilt_azimuth_deg),
            field: None,
            shape: None,
            recovery_in_force: None,
        };
        let previewer = default_previewer().expect("the binary has a 3DOF");
        let (summary, samples) = previewer.preview(&request).expect("preview");
        assert_eq!(summary.outcome, "landed");
        assert!(summary.landing_time_s > summary.time_to_apogee_s);
        // 4 m/s from the west: the streamer drifts east.
        assert!(summary.landing_east_m > 10.0, "{summary:?}");
        assert!(samples.len() > 50 && samples.len() <= PREVIEW_SAMPLES + 2);
        // Tilted downwind by |γ_wind|, the rocket weathercocks and flies close to straight up:
        // its apogee is near the estimate's tilted Ymax (the estimate is loose, and the 3DOF
        // tracks it within a few metres over the Monte Carlo: 15 % here).
        assert!(
            (summary.apogee_m - e.ymax_tilted_m).abs() / e.ymax_tilted_m < 0.15,
            "3DOF {} vs estimate {}",
            summary.apogee_m,
            e.ymax_tilted_m
        );
        let msg = preview_message(&request, Time::default(), summary, samples);
        assert_eq!(msg.advice_seq, 7);
        assert_eq!(msg.tilt_azimuth_deg, 90.0);
    }

    /// The trajectory's +x is downwind whichever way the launcher leans: a launcher tilted 20°
    /// upwind (the recovery policy's choice in a light wind) flies a 3DOF plane whose +x points
    /// upwind; its preview still ends where it lands, downwind (issue 23: a preview that ended at
    /// −176 m under a plan that said "lands 175 m toward 90° E").
    #[test]
    fn an_upwind_tilts_preview_ends_downwind_where_it_lands() {
        let rocket = Rocket::from_toml_str(
            include_str!("../../config/rockets/estes-alpha-iii.toml"),
            "estes-alpha-iii.toml",
        )
        .expect("rocket");
        let motor = rocket
            .reference_motor(&Catalog::bundled())
            .expect("motor")
            .expect("reference motor");
        let conditions = Conditions {
            wind_speed_mps: 4.0,
            gust_mps: 4.0,
            wind_from_deg: 270.0,
            ..Conditions::default()
        };
        let limits = Limits::default();
        let e = estimate(&rocket, &motor, &conditions, &limits).expect("estimate");
        let landing = tipoff_estimator::sim::LandingOptions {
            ejection_delay_s: rocket.reference_delay_s(),
            ..tipoff_estimator::sim::LandingOptions::default()
        };
        let request = |tilt_deg: f64, tilt_azimuth_deg: f64| PreviewRequest {
            advice_seq: 1,
            site: "field".into(),
            pad: "pad2".into(),
            rocket: Arc::new(rocket.clone()),
            motor: Arc::new(motor.clone()),
            conditions: conditions.clone(),
            limits,
            estimate: Estimate {
                tilt_deg,
                tilt_azimuth_deg,
                ..e.clone()
            },
            landing: landing.clone(),
            wind_from_spread_deg: 0.0,
            dispersion: None,
            tilt_policy: TiltPolicy::Altitude,
            altitude_tilt_deg: (e.tilt_deg, e.tilt_azimuth_deg),
            field: None,
            shape: None,
            recovery_in_force: None,
        };
        for (tilt, az) in [(20.0, 270.0), (e.tilt_deg, 90.0), (0.0, 90.0)] {
            let (s, samples) = SimPreviewer.preview(&request(tilt, az)).expect("preview");
            assert_eq!(s.outcome, "landed", "{s:?}");
            // The wind blows toward 90° (east): the landing's distance along it.
            let downwind_m = s.landing_east_m;
            assert!(downwind_m > 50.0, "tilt {tilt} toward {az}: {s:?}");
            let end = samples.last().expect("samples");
            // The same point: the plane's x at the ground is the landing along the wind (no
            // cross wind here; the sampled end is the last integration step, within a metre).
            assert!(
                (end.x_m - downwind_m).abs() < 1.0 && end.y_m.abs() < 1.0,
                "tilt {tilt} toward {az}: ends at x {} m, lands {downwind_m} m downwind",
                end.x_m
            );
            // An upwind tilt starts upwind: the first metres of the flight lean toward -x.
            if az == 270.0 {
                let early = samples.iter().find(|p| p.y_m > 0.5).expect("off the pad");
                assert!(early.theta_rad < 0.0 && early.x_m <= 0.0, "{early:?}");
            }
        }
        assert_eq!(downwind_sign(270.0, 90.0), 1.0);
        assert_eq!(downwind_sign(270.0, 270.0), -1.0);
        assert_eq!(downwind_sign(350.0, 175.0), 1.0);
    }
}
