//! The recovery field around the pad and the safety codes' minimum site dimensions.
//!
//! A field is a circle of `radius_m` about the pad, or a polygon of points in metres east and
//! north of the pad. Its *smallest dimension* is the circle's diameter, or the polygon's least
//! width (for a rectangle its shortest side), the reading of NFPA 1122 §4.9.1, which the NAR
//! Model Rocket Safety Code's table follows.
//!
//! **Minimum site dimensions** (facts from the codes):
//! - *NAR Model Rocket Safety Code*, Launch Site table, by installed total impulse:
//!   0–1.25 N·s (¼A, ½A) 50 ft; 1.26–2.50 (A) 100 ft; 2.51–5.00 (B) 200 ft; 5.01–10.00 (C)
//!   400 ft; 10.01–20.00 (D) 500 ft; 20.01–40.00 (E), 40.01–80.00 (F), 80.01–160.00 (G)
//!   1000 ft; 160.01–320.00 (two Gs) 1500 ft.
//! - *NAR High Power Rocketry Safety Code* and the *Tripoli* safety code (NFPA 1127), above
//!   320 N·s: at least one-half of the maximum altitude or 1500 ft, whichever is greater. We take
//!   the flight's predicted apogee as the maximum altitude (the site's waiver altitude is not
//!   known here).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, require_finite, require_positive};

/// One foot (m).
pub const FOOT_M: f64 = 0.3048;
/// Most polygon points a field may have.
pub const MAX_FIELD_POINTS: usize = 256;

/// NAR Model Rocket Safety Code: (upper total impulse N·s, minimum site dimension ft).
pub const NAR_MODEL_SITE_TABLE: [(f64, f64); 9] = [
    (1.25, 50.0),
    (2.50, 100.0),
    (5.00, 200.0),
    (10.00, 400.0),
    (20.00, 500.0),
    (40.00, 1000.0),
    (80.00, 1000.0),
    (160.00, 1000.0),
    (320.00, 1500.0),
];

/// The smallest site dimension (m) the codes ask for a motor of `total_impulse_ns` flying to
/// `apogee_m`, and which code says so.
pub fn required_site_dimension_m(total_impulse_ns: f64, apogee_m: f64) -> (f64, &'static str) {
    if !total_impulse_ns.is_finite() || total_impulse_ns < 0.0 {
        return (f64::INFINITY, "no finite total impulse");
    }
    for (upper, ft) in NAR_MODEL_SITE_TABLE {
        if total_impulse_ns <= upper {
            return (
                ft * FOOT_M,
                "NAR Model Rocket Safety Code, launch site table",
            );
        }
    }
    let half_apogee = if apogee_m.is_finite() {
        0.5 * apogee_m
    } else {
        f64::INFINITY
    };
    (
        (1500.0 * FOOT_M).max(half_apogee),
        "NAR High Power / Tripoli safety codes: half the altitude or 1500 ft",
    )
}

/// The recovery field (`[field]` in `node.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Field {
    /// A circle about the pad (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// A polygon, `[east_m, north_m]` points from the pad, in order around it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon_m: Option<Vec<[f64; 2]>>,
}

impl Field {
    /// A circle of `radius_m` about the pad.
    pub fn circle(radius_m: f64) -> Field {
        Field {
            radius_m: Some(radius_m),
            polygon_m: None,
        }
    }

    /// Checks it: exactly one of the two shapes, finite, at least 3 points.
    pub fn validate(&self) -> Result<()> {
        match (self.radius_m, &self.polygon_m) {
            (Some(r), None) => require_positive("field.radius_m", "m", r).map(|_| ()),
            (None, Some(p)) => {
                if p.len() < 3 || p.len() > MAX_FIELD_POINTS {
                    return Err(Error::out_of_range(
                        "field.polygon_m",
                        format!("must have 3 to {MAX_FIELD_POINTS} points"),
                        p.len() as f64,
                    ));
                }
                for pt in p {
                    require_finite("field.polygon_m", pt[0])?;
                    require_finite("field.polygon_m", pt[1])?;
                }
                if self.min_dimension_m() <= 0.0 {
                    return Err(Error::invalid(
                        "field.polygon_m",
                        "the points enclose no area",
                    ));
                }
                Ok(())
            }
            _ => Err(Error::invalid(
                "field",
                "give exactly one of radius_m or polygon_m",
            )),
        }
    }

    /// Signed distance (m) from `(east, north)` to the field's edge: positive inside.
    pub fn margin_m(&self, east_m: f64, north_m: f64) -> f64 {
        if let Some(r) = self.radius_m {
            return r - east_m.hypot(north_m);
        }
        let Some(p) = &self.polygon_m else {
            return f64::NEG_INFINITY;
        };
        let mut inside = false;
        let mut d = f64::INFINITY;
        for i in 0..p.len() {
            let a = p[i];
            let b = p[(i + 1) % p.len()];
            if (a[1] > north_m) != (b[1] > north_m) {
                let x = a[0] + (north_m - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if east_m < x {
                    inside = !inside;
                }
            }
            d = d.min(segment_distance(east_m, north_m, a, b));
        }
        if inside { d } else { -d }
    }

    /// The smallest dimension (m): the circle's diameter, the polygon's least width.
    pub fn min_dimension_m(&self) -> f64 {
        if let Some(r) = self.radius_m {
            return 2.0 * r;
        }
        let Some(p) = &self.polygon_m else {
            return 0.0;
        };
        // Least width over the edge directions (attained with an edge flush for a convex set;
        // for a concave polygon this is the width of its hull).
        let mut best = f64::INFINITY;
        for i in 0..p.len() {
            let a = p[i];
            let b = p[(i + 1) % p.len()];
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            if len == 0.0 {
                continue;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for q in p {
                let s = ((q[0] - a[0]) * dy - (q[1] - a[1]) * dx) / len;
                lo = lo.min(s);
                hi = hi.max(s);
            }
            best = best.min(hi - lo);
        }
        if best.is_finite() { best } else { 0.0 }
    }
}

fn segment_distance(x: f64, y: f64, a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((x - a[0]) * dx + (y - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (x - a[0] - t * dx).hypot(y - a[1] - t * dy)
}

/// A predicted landing point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LandingPoint {
    /// East of the pad (m).
    pub east_m: f64,
    /// North of the pad (m).
    pub north_m: f64,
    /// Distance from the pad (m).
    pub distance_m: f64,
    /// Bearing from the pad (deg clockwise from north).
    pub bearing_deg: f64,
}

/// What the verdict needs of the field: whether the predicted landing (its ellipse included
/// when one is known) stays inside, and the field's size against the codes'.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FieldCheck {
    /// Least margin (m) of the landing point and its ellipse to the field's edge (positive:
    /// inside); NaN when no landing was predicted.
    pub margin_m: f64,
    /// The field's smallest dimension (m).
    pub dimension_m: f64,
    /// The codes' minimum for the motor (m).
    pub required_dimension_m: f64,
    /// Whether the margin includes the landing ellipse (the dispersion); without it the
    /// verdict is NO-GO ([`crate::advice::verdict`]): a point alone says nothing of the spread.
    #[serde(default)]
    pub ellipse_included: bool,
}

impl FieldCheck {
    /// Whether the landing is inside (a NaN margin is not).
    pub fn landing_inside(&self) -> bool {
        self.margin_m >= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_and_rectangle_margins_and_dimensions() {
        let c = Field::circle(100.0);
        c.validate().expect("circle");
        assert_eq!(c.margin_m(60.0, 0.0), 40.0);
        assert!(c.margin_m(80.0, 80.0) < 0.0);
        assert_eq!(c.min_dimension_m(), 200.0);
        let r = Field {
            radius_m: None,
            polygon_m: Some(vec![
                [-50.0, -20.0],
                [150.0, -20.0],
                [150.0, 80.0],
                [-50.0, 80.0],
            ]),
        };
        r.validate().expect("rectangle");
        assert!((r.min_dimension_m() - 100.0).abs() < 1e-9);
        assert!((r.margin_m(0.0, 0.0) - 20.0).abs() < 1e-9);
        assert!((r.margin_m(160.0, 0.0) + 10.0).abs() < 1e-9);
        let bad = Field {
            radius_m: Some(1.0),
            polygon_m: r.polygon_m.clone(),
        };
        assert!(
            bad.validate()
                .expect_err("both")
                .to_string()
                .contains("field")
        );
    }

    #[test]
    fn site_table_by_impulse() {
        let ft = |x: f64| x * FOOT_M;
        assert_eq!(required_site_dimension_m(1.2, 50.0).0, ft(50.0));
        assert_eq!(required_site_dimension_m(8.8, 300.0).0, ft(400.0)); // a C6
        assert_eq!(required_site_dimension_m(160.0, 900.0).0, ft(1000.0));
        assert_eq!(required_site_dimension_m(300.0, 900.0).0, ft(1500.0));
        // High power: half the apogee when that exceeds 1500 ft.
        assert_eq!(required_site_dimension_m(2000.0, 3000.0).0, 1500.0);
        assert_eq!(required_site_dimension_m(400.0, 300.0).0, ft(1500.0));
    }
}
