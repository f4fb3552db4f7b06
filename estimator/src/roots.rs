//! Root finding shared by the launcher phase (`motor::launcher`) and the large-angle model's
//! α_crit (`large_angle`): the real roots of a quadratic, and Newton's method kept inside a
//! shrinking bracket.

/// The real roots of `a·x² + b·x + c = 0`, ascending, NaN where there is none (one root, then
/// NaN, when `a = 0`; both NaN when also `b = 0`). A double root is returned twice.
pub(crate) fn quadratic(a: f64, b: f64, c: f64) -> [f64; 2] {
    if a == 0.0 {
        return [if b != 0.0 { -c / b } else { f64::NAN }, f64::NAN];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [f64::NAN; 2];
    }
    // The numerically stable form of the quadratic formula.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    if r1 <= r2 { [r1, r2] } else { [r2, r1] }
}

/// The root in `[lo, hi]` of `f`, monotonic there (`increasing` or not) and changing sign:
/// Newton steps kept inside a bracket that shrinks with every evaluation, bisection when a step
/// would leave it. `f_df(x)` gives `(f(x), f'(x))`. Stops when a Newton step, the last move or
/// the bracket is below `rel_tol·(1 + |x|)`.
pub(crate) fn newton_bracketed(
    f_df: impl Fn(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    increasing: bool,
    rel_tol: f64,
) -> f64 {
    let tol = |x: f64| rel_tol * (1.0 + x.abs());
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let (f, slope) = f_df(x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == increasing {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - f / slope;
        // Converged: a Newton step below the tolerance. (Checked before the bracket: at the
        // root, rounding can put the step just outside it, and bisection from there would crawl
        // some 45 more halvings to the same answer.)
        if slope != 0.0 && (newton - x).abs() <= tol(x) {
            return newton.clamp(lo, hi);
        }
        let next = if slope != 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= tol(x) || hi - lo <= tol(hi) {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_roots_in_every_case() {
        assert_eq!(quadratic(1.0, -3.0, 2.0), [1.0, 2.0]);
        assert_eq!(quadratic(-1.0, 3.0, -2.0), [1.0, 2.0]);
        assert_eq!(quadratic(1.0, -2.0, 1.0), [1.0, 1.0]);
        assert!(quadratic(1.0, 0.0, 1.0).iter().all(|r| r.is_nan()));
        let lin = quadratic(0.0, 2.0, -1.0);
        assert_eq!(lin[0], 0.5);
        assert!(lin[1].is_nan());
        // Cancellation-prone: roots 1e-8 and 1e8.
        let [small, big] = quadratic(1.0, -(1e8 + 1e-8), 1.0);
        assert!((small - 1e-8).abs() < 1e-22 && (big - 1e8).abs() < 1e-6);
    }

    #[test]
    fn newton_bracketed_finds_roots_either_way_up() {
        let r = newton_bracketed(|x| (x * x - 2.0, 2.0 * x), 0.0, 2.0, true, 1e-15);
        assert!((r - 2f64.sqrt()).abs() < 1e-14, "{r}");
        let r = newton_bracketed(|x| (2.0 - x * x, -2.0 * x), 0.0, 2.0, false, 1e-15);
        assert!((r - 2f64.sqrt()).abs() < 1e-14, "{r}");
        // A flat start (zero slope at the midpoint) falls back to bisection.
        let r = newton_bracketed(
            |x| ((x - 1.0).powi(3), 3.0 * (x - 1.0).powi(2)),
            0.0,
            2.0,
            true,
            1e-12,
        );
        assert!((r - 1.0).abs() < 1e-4, "{r}");
    }
}
