//! The repair of thrust-curve points as real data files carry them: repeated and slightly
//! backward time points, common in RockSim and RASP files and read by OpenRocket.
//!
//! The rule (also in `docs/physics.md`, "Motor data files"), applied to the points of one curve
//! as read, in this order:
//! 1. **sort** by time, stably (a point whose time is before an earlier point's moves back in
//!    place; points at one time keep their order);
//! 2. **exact duplicates** (same time, same thrust) are dropped but one;
//! 3. of several points at **t = 0**, only the last is kept (the thrust at ignition: a vertical
//!    rise, as the curve's own invariant reads a first point `(0, F)`);
//! 4. of several points at the **last time**, the zero-thrust ones are dropped (a vertical drop
//!    at burnout, which the curve's last point `(tb, F)` already means);
//! 5. any other repeated time (a step inside the burn) is **refused**, naming the line and the
//!    time: it is left to the flyer to say which thrust holds there.
//!
//! Then the implicit `(0, 0)` start is added as ever by [`super::ThrustCurve::new`]. Every repair
//! is counted in [`Repairs`], so a folder's summary says how many points were changed.

use serde::Serialize;

/// One point as read: time (s), thrust (N) and the 1-based line it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawPoint {
    /// Time after ignition, s.
    pub t_s: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// 1-based line of the file.
    pub line: usize,
}

/// The repairs made to the curves of one file (or a folder's, summed).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Repairs {
    /// Points that came after a later point and were moved back in time order (rule 1).
    pub reordered: usize,
    /// Exact duplicate points dropped (rule 2).
    pub duplicates: usize,
    /// Points at t = 0 dropped before the last one there (rule 3).
    pub zero_time: usize,
    /// Zero-thrust points at the last time dropped (rule 4).
    pub final_zero: usize,
}

impl Repairs {
    /// Total number of points changed.
    pub fn total(&self) -> usize {
        self.reordered + self.duplicates + self.zero_time + self.final_zero
    }

    /// Adds another count.
    pub fn add(&mut self, other: &Repairs) {
        self.reordered += other.reordered;
        self.duplicates += other.duplicates;
        self.zero_time += other.zero_time;
        self.final_zero += other.final_zero;
    }

    /// Whether nothing was repaired.
    pub fn is_empty(&self) -> bool {
        self.total() == 0
    }
}

/// A repeated time the rule refuses: the line of the second point and the time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refused {
    /// 1-based line of the later point at that time.
    pub line: usize,
    /// The repeated time, s.
    pub t_s: f64,
}

/// Applies the module's rule to `points` (finite times and thrusts: the readers check those
/// first). Returns the `(t_s, thrust_n)` points in strictly increasing time, or the first
/// repeated time the rule refuses.
pub fn repair_points(
    mut points: Vec<RawPoint>,
    repairs: &mut Repairs,
) -> Result<Vec<(f64, f64)>, Refused> {
    // 1. Stable sort, counting the points that were out of order.
    let mut latest = f64::NEG_INFINITY;
    for p in &points {
        if p.t_s < latest {
            repairs.reordered += 1;
        }
        latest = latest.max(p.t_s);
    }
    if repairs.reordered > 0 {
        points.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    }
    // 2. Exact duplicates.
    let before = points.len();
    points.dedup_by(|b, a| a.t_s == b.t_s && a.thrust_n == b.thrust_n);
    repairs.duplicates += before - points.len();
    // 3. Several points at t = 0: the last stays.
    let at_zero = points.iter().take_while(|p| p.t_s == 0.0).count();
    if at_zero > 1 {
        points.drain(..at_zero - 1);
        repairs.zero_time += at_zero - 1;
    }
    // 4. Several points at the last time: the zero-thrust ones go (one point always stays).
    if let Some(last) = points.last().map(|p| p.t_s) {
        let group = points.iter().rev().take_while(|p| p.t_s == last).count();
        if group > 1 {
            let start = points.len() - group;
            let nonzero = points[start..].iter().filter(|p| p.thrust_n != 0.0).count();
            if nonzero > 0 {
                let mut i = start;
                while i < points.len() {
                    if points[i].thrust_n == 0.0 {
                        points.remove(i);
                        repairs.final_zero += 1;
                    } else {
                        i += 1;
                    }
                }
            } else {
                // All zero at the last time: exact duplicates, already gone.
            }
        }
    }
    // 5. Any repeated time left is refused.
    if let Some(w) = points.windows(2).find(|w| w[1].t_s <= w[0].t_s) {
        return Err(Refused {
            line: w[1].line,
            t_s: w[1].t_s,
        });
    }
    Ok(points.into_iter().map(|p| (p.t_s, p.thrust_n)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(points: &[(f64, f64)]) -> Vec<RawPoint> {
        points
            .iter()
            .enumerate()
            .map(|(i, &(t_s, thrust_n))| RawPoint {
                t_s,
                thrust_n,
                line: i + 2,
            })
            .collect()
    }

    fn repaired(points: &[(f64, f64)]) -> (Result<Vec<(f64, f64)>, Refused>, Repairs) {
        let mut r = Repairs::default();
        (repair_points(raw(points), &mut r), r)
    }

    #[test]
    fn clean_points_are_untouched() {
        let p = [(0.0, 0.0), (0.1, 5.0), (0.5, 0.0)];
        let (out, r) = repaired(&p);
        assert_eq!(out.expect("clean"), p);
        assert!(r.is_empty());
    }

    #[test]
    fn each_rule_counts_what_it_changed() {
        // Rule 1: a slightly backward point (as in a RockSim J1299 file: 0.61 then 0.605).
        let (out, r) = repaired(&[(0.6, 10.0), (0.61, 11.0), (0.605, 12.0), (0.7, 0.0)]);
        assert_eq!(
            out.expect("sorted"),
            [(0.6, 10.0), (0.605, 12.0), (0.61, 11.0), (0.7, 0.0)]
        );
        assert_eq!(r.reordered, 1);
        // Rule 2: an exact duplicate.
        let (out, r) = repaired(&[(0.1, 5.0), (0.2, 4.0), (0.2, 4.0), (0.3, 1.0)]);
        assert_eq!(out.expect("dedup").len(), 3);
        assert_eq!(r.duplicates, 1);
        // Rule 3: three points at t = 0, the last (the thrust at ignition) stays.
        let (out, r) = repaired(&[(0.0, 0.0), (0.0, 1.2), (0.0, 4.1), (0.1, 13.9)]);
        assert_eq!(out.expect("zero"), [(0.0, 4.1), (0.1, 13.9)]);
        assert_eq!(r.zero_time, 2);
        // Rule 4: two points at the last time, either order: the zero-thrust one goes.
        for p in [
            [(0.1, 9.0), (2.5, 0.0), (2.5, 49.85)],
            [(0.1, 9.0), (2.5, 49.85), (2.5, 0.0)],
        ] {
            let (out, r) = repaired(&p);
            assert_eq!(out.expect("final"), [(0.1, 9.0), (2.5, 49.85)]);
            assert_eq!(r.final_zero, 1);
            assert_eq!(r.total(), 1);
        }
    }

    #[test]
    fn a_step_inside_the_burn_is_refused_naming_its_line() {
        let (out, _) = repaired(&[(0.01, 35.0), (0.02, 64.0), (0.02, 78.0), (0.03, 85.0)]);
        assert_eq!(out.expect_err("step"), Refused { line: 4, t_s: 0.02 });
        // Two different non-zero thrusts at the last time: refused too.
        let (out, _) = repaired(&[(0.1, 9.0), (2.5, 3.0), (2.5, 4.0)]);
        assert!(out.is_err());
    }
}
