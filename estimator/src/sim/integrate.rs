//! Single steps of the integrators and the cubic Hermite interpolant used for events and
//! samples.

use super::model::{Model, N, Phase, State};

/// `a + k·b`, component-wise.
#[inline]
fn axpy(a: &State, k: f64, b: &State) -> State {
    let mut out = *a;
    for i in 0..N {
        out[i] += k * b[i];
    }
    out
}

/// One classic fourth-order Runge–Kutta step from `(t, y)` with `f0 = f(t, y)` given.
/// Returns `y(t + h)`.
pub(crate) fn rk4_step(
    m: &Model<'_>,
    phase: Phase,
    t: f64,
    y: &State,
    f0: &State,
    h: f64,
) -> State {
    let k1 = f0;
    let k2 = m.deriv(phase, t + 0.5 * h, &axpy(y, 0.5 * h, k1));
    let k3 = m.deriv(phase, t + 0.5 * h, &axpy(y, 0.5 * h, &k2));
    let k4 = m.deriv(phase, t + h, &axpy(y, h, &k3));
    let mut out = *y;
    for i in 0..N {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

// Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; Hairer, Nørsett & Wanner, Table 5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: fifth-order minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Scale of each state component for the error norm (m, m, m/s, m/s, rad, rad/s, m, m/s): the
/// error allowed in a component is `rtol·(scale + |value|)`.
const ERROR_SCALE: State = [1.0; N];
/// Components that move in any one phase (the ascent's six, or the point mass's six: the
/// frozen ones add no error), the divisor of the RMS error.
const ACTIVE: f64 = 6.0;

/// One Dormand–Prince 5(4) step. Returns `(y1, f1, err)`: the fifth-order solution, the
/// derivative there (first stage of the next step, FSAL), and the scaled RMS error estimate
/// (accept when ≤ 1).
pub(crate) fn dopri_step(
    m: &Model<'_>,
    phase: Phase,
    t: f64,
    y: &State,
    k1: &State,
    h: f64,
    rtol: f64,
) -> (State, State, f64) {
    let mut s = [0.0; N];
    for i in 0..N {
        s[i] = y[i] + h * A21 * k1[i];
    }
    let k2 = m.deriv(phase, t + C2 * h, &s);
    for i in 0..N {
        s[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    }
    let k3 = m.deriv(phase, t + C3 * h, &s);
    for i in 0..N {
        s[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    }
    let k4 = m.deriv(phase, t + C4 * h, &s);
    for i in 0..N {
        s[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    }
    let k5 = m.deriv(phase, t + C5 * h, &s);
    for i in 0..N {
        s[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    }
    let k6 = m.deriv(phase, t + h, &s);
    let mut y1 = [0.0; N];
    for i in 0..N {
        y1[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
    }
    let k7 = m.deriv(phase, t + h, &y1);
    let mut sum = 0.0;
    for i in 0..N {
        let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let tol = rtol * (ERROR_SCALE[i] + y[i].abs().max(y1[i].abs()));
        sum += (e / tol) * (e / tol);
    }
    (y1, k7, (sum / ACTIVE).sqrt())
}

/// One interval of the solution: end points and derivatives, for cubic Hermite interpolation
/// (fourth-order accurate, ample for the events and samples of a fifth- or fourth-order step).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Segment {
    pub t0: f64,
    pub t1: f64,
    pub y0: State,
    pub y1: State,
    pub f0: State,
    pub f1: State,
    pub phase: Phase,
}

impl Segment {
    /// The state at `t` in `[t0, t1]`.
    pub fn at(&self, t: f64) -> State {
        let h = self.t1 - self.t0;
        if h <= 0.0 {
            return self.y0;
        }
        let s = ((t - self.t0) / h).clamp(0.0, 1.0);
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        std::array::from_fn(|i| {
            h00 * self.y0[i] + h10 * h * self.f0[i] + h01 * self.y1[i] + h11 * h * self.f1[i]
        })
    }

    /// The time in `[t0, t1]` where `g(state)` crosses zero, given `g` has opposite signs (or
    /// zero) at the ends: bisection to 1e-12 s (at most 60 halvings). `g0` is `g` at `t0`.
    pub fn locate(&self, g0: f64, g: impl Fn(&State) -> f64) -> (f64, State) {
        let (mut lo, mut hi) = (self.t0, self.t1);
        let mut glo = g0;
        for _ in 0..60 {
            if hi - lo <= 1e-12 {
                break;
            }
            let mid = 0.5 * (lo + hi);
            let gm = g(&self.at(mid));
            if gm == 0.0 {
                return (mid, self.at(mid));
            }
            if (gm < 0.0) == (glo < 0.0) {
                lo = mid;
                glo = gm;
            } else {
                hi = mid;
            }
        }
        (hi, self.at(hi))
    }
}
