//! The recovery tilt policy in a steady wind (issue 23, item 3): the pad node of
//! `config/node-field.toml` (the Estes Alpha III on a C6-5, `tilt_policy = "recovery"`, a
//! 450 × 300 m field) in a steady, slightly noisy 1.6 m/s wind, with the previewer run as the
//! transport runs it (at most `preview.max_rate_hz`, the latest request wins), must hold its
//! advised tilt: at most one change in 60 s of 1 Hz advices.

use std::path::Path;

use tipoff_msgs::{LaunchAdvice, Time, WindSample};
use tipoff_node::config::NodeConfig;
use tipoff_node::preview::{Previewer, SimPreviewer, preview_message};

fn t(s: f64) -> Time {
    Time::from_secs_f64(1_000_000.0 + s)
}

/// A small deterministic noise in [-1, 1] (a linear congruential generator: the same wind on
/// every machine).
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Runs the node of `config/node-field.toml` for `secs` s of wind at 2 Hz, `speed ± 0.2` m/s
/// from `from ± 5°`, previews at the config's rate; the advice at each whole second.
fn advices(speed: f64, from: f64, secs: u32) -> Vec<LaunchAdvice> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../config/node-field.toml");
    let config = NodeConfig::from_file(&path).expect("config/node-field.toml");
    let mut advisor = tipoff_node::daemon::load_advisor(&config, t(0.0)).expect("advisor");
    let period = 1.0 / config.preview.max_rate_hz;
    let mut noise = Noise(23);
    let mut pending = None;
    let mut next_preview = 0.0;
    let mut out = Vec::new();
    for i in 0..=(2 * secs) {
        let now = i as f64 * 0.5;
        let sample = WindSample {
            stamp: t(now),
            ..WindSample::new(speed + 0.2 * noise.next(), from + 5.0 * noise.next())
        };
        let u = advisor.on_wind(t(now), sample);
        if u.preview.is_some() {
            pending = u.preview;
        }
        if now >= next_preview
            && let Some(request) = pending.take()
        {
            next_preview = now + period;
            let (summary, samples) = SimPreviewer.preview(&request).expect("preview");
            let msg = preview_message(&request, t(now), summary, samples);
            let u = advisor.on_preview(t(now), &msg);
            if u.preview.is_some() {
                pending = u.preview;
            }
        }
        if i % 2 == 0 {
            out.push(advisor.tick(t(now)).advice.expect("an advice"));
        }
    }
    out
}

#[test]
fn the_recovery_tilt_holds_in_a_steady_wind() {
    let advices = advices(1.6, 270.0, 60);
    // The tilt signed along the wind (+ downwind, − upwind): its azimuth follows the window's
    // mean direction, as the altitude policy's does.
    let tilts: Vec<(f64, bool)> = advices
        .iter()
        .map(|a| {
            let side =
                tipoff_estimator::landing::downwind_sign(a.wind_from_deg, a.tilt_azimuth_deg);
            (side * a.tilt_deg, a.go)
        })
        .collect();
    for a in &advices {
        eprintln!(
            "{:>5.1} {:>6.2} toward {:>5.1} {} landing {:>6.1} E {:>6.1} N ellipse {:>6.1} E {:>6.1} N {:>5.1}x{:>5.1} {:?}",
            a.stamp.seconds_since(t(0.0)),
            a.tilt_deg,
            a.tilt_azimuth_deg,
            if a.go { "GO   " } else { "NO-GO" },
            a.landing_east_m,
            a.landing_north_m,
            a.landing_ellipse_east_m,
            a.landing_ellipse_north_m,
            a.landing_ellipse_semi_major_m,
            a.landing_ellipse_semi_minor_m,
            a.reasons
        );
    }
    let changes = tilts
        .windows(2)
        .filter(|w| (w[0].0 - w[1].0).abs() > 1e-9)
        .count();
    assert!(changes <= 1, "{changes} tilt changes in 60 s: {tilts:?}");
    // And the verdict with it: at most one change (from the first advices' NO-GO, if any).
    let flips = tilts.windows(2).filter(|w| w[0].1 != w[1].1).count();
    assert!(flips <= 1, "{flips} GO/NO-GO changes in 60 s: {tilts:?}");
    assert!(
        tilts.last().is_some_and(|t| t.1),
        "GO in the end: {tilts:?}"
    );
}
