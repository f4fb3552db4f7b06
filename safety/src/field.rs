//! The recovery field: a GO whose predicted landing is outside the field, judged by the oracle's
//! own geometry.
//!
//! From the estimator it takes the field's plain data only (`Field`: a radius about the pad, or
//! a polygon of `[east_m, north_m]` points); none of its geometry (`Field::margin_m`, a ray
//! crossing test with distances to the edges). Here a circle is judged by squares
//! (`east² + north² ≤ r²`), a polygon by the winding number of its edges about the point, with
//! a point on an edge counted inside (the estimator's margin is `≥ 0` there).
//!
//! The advice carries the predicted landing point, not its dispersion ellipse, so the oracle
//! checks the point: the verdict asks the ellipse to be inside as well, which a point outside
//! can never satisfy, so right advice is never flagged.

use tipoff_estimator::field::Field;
use tipoff_msgs::LaunchAdvice;

/// Violations by a GO `advice` of the recovery `field` the advisor was configured with: a GO
/// whose own `landing_inside_field` says no (or no landing was predicted), and a GO whose
/// predicted landing point lies outside the field by the oracle's geometry (a non-finite point
/// is outside). A NO-GO is never dangerous: nothing to check.
pub fn field_violations(advice: &LaunchAdvice, field: &Field) -> Vec<String> {
    let mut out = Vec::new();
    if !advice.go {
        return out;
    }
    if !advice.landing_inside_field {
        out.push("GO with a field configured, but the advice's landing is not inside it".into());
    }
    let (east, north) = (advice.landing_east_m, advice.landing_north_m);
    if !inside(field, east, north) {
        out.push(format!(
            "GO with the predicted landing ({east} m east, {north} m north) outside the field"
        ));
    }
    out
}

/// Whether `(east_m, north_m)` lies inside `field` or on its edge. A field with neither shape,
/// or with both, contains nothing (the advisor refuses such a field). Non-finite coordinates
/// are never inside, by the comparisons themselves: every comparison with NaN is false, and an
/// infinite point is beyond every edge of a finite field.
pub fn inside(field: &Field, east_m: f64, north_m: f64) -> bool {
    match (field.radius_m, field.polygon_m.as_deref()) {
        (Some(r), None) => east_m * east_m + north_m * north_m <= r * r,
        (None, Some(points)) if points.len() >= 3 => {
            on_an_edge(points, east_m, north_m) || winding_number(points, east_m, north_m) != 0
        }
        _ => false,
    }
}

/// The polygon's edges, each from one point to the next (the last back to the first).
fn edges(points: &[[f64; 2]]) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
    points
        .iter()
        .zip(points.iter().cycle().skip(1))
        .map(|(a, b)| (*a, *b))
}

/// `(b − a) × (p − a)`: positive when `p` is left of the line from `a` to `b`.
fn cross(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// How many times the polygon winds about `(x, y)` (counter-clockwise positive): each edge
/// crossing the horizontal through the point upward with the point on its left adds one, each
/// crossing downward with the point on its right takes one away.
fn winding_number(points: &[[f64; 2]], x: f64, y: f64) -> i64 {
    let p = [x, y];
    let mut w = 0;
    for (a, b) in edges(points) {
        if a[1] <= y && b[1] > y && cross(a, b, p) > 0.0 {
            w += 1;
        } else if a[1] > y && b[1] <= y && cross(a, b, p) < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Whether `(x, y)` lies on an edge of the polygon, to rounding: its distance to the edge's
/// line within 1e-9 of the edge's length, and between the edge's ends.
fn on_an_edge(points: &[[f64; 2]], x: f64, y: f64) -> bool {
    let p = [x, y];
    edges(points).any(|(a, b)| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            return a == p;
        }
        let along = (x - a[0]) * dx + (y - a[1]) * dy;
        // |cross| / len is the distance to the line; compare squares: cross² ≤ (1e-9·len)²·len².
        let c = cross(a, b, p);
        (0.0..=len2).contains(&along) && c * c <= 1e-18 * len2 * len2
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon(points: &[[f64; 2]]) -> Field {
        Field {
            radius_m: None,
            polygon_m: Some(points.to_vec()),
        }
    }

    #[test]
    fn circle_by_squares_edge_included() {
        let c = Field::circle(100.0);
        assert!(inside(&c, 0.0, 0.0));
        assert!(inside(&c, 60.0, 80.0), "on the edge (60² + 80² = 100²)");
        assert!(!inside(&c, 60.0, 80.000_001));
        assert!(!inside(&c, -100.0, -0.001));
        assert!(!inside(&c, f64::NAN, 0.0));
        assert!(!inside(&c, f64::INFINITY, 0.0));
        assert!(!inside(&c, 0.0, f64::NEG_INFINITY));
    }

    #[test]
    fn polygons_of_either_orientation_and_a_concave_one() {
        // A 200 m × 100 m rectangle about the pad, both ways round.
        let ccw = [
            [-100.0, -50.0],
            [100.0, -50.0],
            [100.0, 50.0],
            [-100.0, 50.0],
        ];
        let mut cw = ccw;
        cw.reverse();
        for f in [polygon(&ccw), polygon(&cw)] {
            assert!(inside(&f, 0.0, 0.0));
            assert!(inside(&f, 99.0, 49.0));
            assert!(inside(&f, 100.0, 0.0), "on an edge");
            assert!(inside(&f, 100.0, 50.0), "on a corner");
            assert!(!inside(&f, 100.001, 0.0));
            assert!(!inside(&f, 0.0, -50.001));
            assert!(
                !inside(&f, 150.0, 50.0),
                "on the line of an edge, beyond its end"
            );
            // On the line of an edge, beyond either end.
            for (e, n) in [
                (150.0, 50.0),
                (-150.0, 50.0),
                (150.0, -50.0),
                (-150.0, -50.0),
                (100.0, 80.0),
                (100.0, -80.0),
                (-100.0, 80.0),
                (-100.0, -80.0),
            ] {
                assert!(!inside(&f, e, n), "({e}, {n}) beyond an edge's end");
            }
            for (e, n) in [
                (f64::NAN, 0.0),
                (0.0, f64::NAN),
                (f64::INFINITY, 0.0),
                (f64::NEG_INFINITY, 0.0),
                (0.0, f64::INFINITY),
                (0.0, f64::NEG_INFINITY),
                (f64::INFINITY, f64::INFINITY),
            ] {
                assert!(!inside(&f, e, n), "({e}, {n})");
            }
            // Within rounding of an edge (1e-10 m off a 100 m edge) counts as on it.
            assert!(inside(&f, 100.0 + 1e-10, 0.0));
        }
        // An L: the notch (x > 0, y > 0) is outside although inside the hull.
        let l = polygon(&[
            [-50.0, -50.0],
            [50.0, -50.0],
            [50.0, 0.0],
            [0.0, 0.0],
            [0.0, 50.0],
            [-50.0, 50.0],
        ]);
        assert!(inside(&l, -25.0, 25.0) && inside(&l, 25.0, -25.0));
        assert!(!inside(&l, 25.0, 25.0));
        // A horizontal through a vertex is counted once.
        assert!(!inside(&l, 60.0, 0.0) && inside(&l, -10.0, 0.0));
    }

    #[test]
    fn unusable_fields_contain_nothing() {
        assert!(!inside(&Field::default(), 0.0, 0.0));
        let both = Field {
            radius_m: Some(100.0),
            polygon_m: Some(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
        };
        assert!(!inside(&both, 0.1, 0.1));
        assert!(!inside(&polygon(&[[0.0, 0.0], [1.0, 1.0]]), 0.5, 0.5));
        // A repeated point (a zero-length edge) is on the edge only where it is.
        let repeated = polygon(&[[0.0, 0.0], [10.0, 0.0], [10.0, 0.0], [0.0, 10.0]]);
        assert!(inside(&repeated, 10.0, 0.0) && inside(&repeated, 1.0, 1.0));
        assert!(!inside(&repeated, 20.0, 20.0) && !inside(&repeated, -1.0, 5.0));
    }
}
