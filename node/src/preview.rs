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

/// The previewer of the `tipoff` binary: none until the estimator's 3DOF is wired in here.
pub fn default_previewer() -> Option<Arc<dyn Previewer>> {
    None
}

/// The message for a computed preview.
pub fn preview_message(
    request: &PreviewRequest,
    now: Time,
    summary: TrajectorySummary,
    samples: Vec<TrajectorySample>,
) -> TrajectoryPreview {
    TrajectoryPreview {
        stamp: now,
        site: request.site.clone(),
        pad: request.pad.clone(),
        advice_seq: request.advice_seq,
        tilt_deg: request.estimate.tilt_deg,
        tilt_azimuth_deg: request.estimate.tilt_azimuth_deg,
        summary,
        samples,
    }
}
