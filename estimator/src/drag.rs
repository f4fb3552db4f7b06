//! Zero-angle drag by component buildup, as OpenRocket computes it (its technical
//! documentation, "Drag forces"; the reference notes `shared/reference/openrocket.md`).
//!
//! `CD = friction + pressure + base (+ overrides)`, all referenced to the caller's `Sref`, as a
//! function of Mach number and of the Reynolds number `Re = V·L/ν` over the aerodynamic length
//! `L` (the x-extent of every aerodynamic component, fin overhang included):
//!
//! - **Skin friction**, fully turbulent: `Cf = 1.48e-2` for `Re < 1e4`, else
//!   `1/(1.50·ln Re − 5.6)²`, times `1 − 0.1M²` below Mach 0.9 and `(1 + 0.15M²)^−0.58` above
//!   1.1 (linear between); the roughness limit of each surface finish
//!   `Cf_r = 0.032·(k/L)^0.2`, times `1 − 0.1M²` (`1/(1 + 0.18M²)` supersonic); each component
//!   uses `max(Cf, Cf_r)`. Bodies: `Σ Cf·A_wet/Sref·(1 + 1/(2·fB))`, `fB` the body fineness;
//!   fins: `Cf·(1 + 2t/MAC)·2A/Sref` per fin. Lugs and buttons have no friction.
//! - **Pressure**: noses and shoulders by shape (conical and ogive from the slope at the last
//!   1 % of the length; the other shapes from NASA TR-R-100's fineness-3 data, extrapolated in
//!   fineness); boattails `Cb·A/Sref × {1, (3 − γ)/2, 0}`; forward steps `q·ΔA/Sref` with the
//!   stagnation `q = 0.85(1 + M²/4 + M⁴/40)`; fin leading edges by cross-section (rounded and
//!   airfoil `(1 − M²)^−0.417 − 1`, square `q`) times `cos²Γ_LE`, trailing edges square `Cb`,
//!   rounded `Cb/2`, airfoil 0, times `span·t/Sref`; launch lugs `(f·L/d·A_in + 0.7(q + Cb)·A_ring)
//!   /Sref` (Swamee–Jain `f`); rail buttons a cylinder in the boundary layer (Gowen & Perkins).
//! - **Base**: `Cb = 0.12 + 0.13M²` (`0.25/M` supersonic) on the step down to the next body
//!   component (the whole aft end of the last one).
//!
//! Nothing here knows the file format: the importer fills a [`Buildup`] with dimensions.

use serde::{Deserialize, Serialize};

use crate::rocket::NoseShape;

/// Ratio of specific heats of air.
const GAMMA: f64 = 1.4;

/// One axisymmetric body component (nose cone, body tube, transition), front to back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyPart {
    /// Component name (for the breakdown).
    pub name: String,
    /// Station of its front (m from the nose tip).
    pub x_m: f64,
    /// Length (m).
    pub length_m: f64,
    /// Radius at the front (m).
    pub fore_radius_m: f64,
    /// Radius at the back (m).
    pub aft_radius_m: f64,
    /// Wetted (outer lateral) area (m²).
    pub wet_area_m2: f64,
    /// Surface roughness height of its finish (m).
    pub roughness_m: f64,
    /// Profile shape of a nose or transition (`None`: a tube).
    #[serde(default)]
    pub shape: Option<NoseShape>,
    /// Shape parameter (ogive 0–1, power exponent, Haack C, parabolic K).
    #[serde(default)]
    pub shape_parameter: f64,
    /// Sine of the profile's slope over its last 1 % of length (at the aft end).
    #[serde(default)]
    pub sin_phi: f64,
    /// Drag overridden (CD given in `override_cd`): no friction, pressure or base drag of its own.
    #[serde(default)]
    pub overridden: bool,
}

/// Leading/trailing-edge shape of a fin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossSection {
    /// Flat plate with square edges.
    Square,
    /// Rounded edges.
    Rounded,
    /// Airfoil.
    Airfoil,
}

/// One fin set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinPart {
    /// Component name.
    pub name: String,
    /// Number of fins.
    pub count: u32,
    /// Planform area of one fin (m²).
    pub area_m2: f64,
    /// Mean aerodynamic chord (m).
    pub mac_m: f64,
    /// Span (root to tip) (m).
    pub span_m: f64,
    /// Thickness (m).
    pub thickness_m: f64,
    /// Cosine of the leading-edge sweep angle.
    pub cos_le_sweep: f64,
    /// Cross-section.
    pub cross_section: CrossSection,
    /// Surface roughness height (m).
    pub roughness_m: f64,
    /// Drag overridden (no drag of its own).
    #[serde(default)]
    pub overridden: bool,
}

/// One launch lug (a tube, air flows through it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LugPart {
    /// Component name.
    pub name: String,
    /// Number of lugs.
    pub count: u32,
    /// Length (m).
    pub length_m: f64,
    /// Outer radius (m).
    pub outer_radius_m: f64,
    /// Inner radius (m).
    pub inner_radius_m: f64,
    /// Roughness of its bore (m).
    pub roughness_m: f64,
}

/// One set of rail buttons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ButtonPart {
    /// Component name.
    pub name: String,
    /// Station of each button (m from the nose tip).
    pub x_m: Vec<f64>,
    /// Total height above the body (m).
    pub height_m: f64,
    /// Outer (flange) diameter (m).
    pub outer_diameter_m: f64,
    /// Inner (neck) diameter (m).
    pub inner_diameter_m: f64,
    /// Height of the neck (m).
    pub inner_height_m: f64,
}

/// A rocket's drag, component by component (dimensions only; coefficients on demand).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Buildup {
    /// Aerodynamic length `L` of the Reynolds number (m).
    pub length_m: f64,
    /// Body components, nose first.
    pub body: Vec<BodyPart>,
    /// Fin sets.
    #[serde(default)]
    pub fins: Vec<FinPart>,
    /// Launch lugs.
    #[serde(default)]
    pub lugs: Vec<LugPart>,
    /// Rail buttons.
    #[serde(default)]
    pub buttons: Vec<ButtonPart>,
    /// Overridden drag: Σ CD·Aref of the components whose CD is given (m²).
    #[serde(default)]
    pub override_cd_area_m2: f64,
}

/// The drag coefficient and its parts (referenced to `Sref`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DragBreakdown {
    /// Total `CD`.
    pub total: f64,
    /// Skin friction.
    pub friction: f64,
    /// Pressure (fore) drag.
    pub pressure: f64,
    /// Base drag.
    pub base: f64,
    /// Overridden components.
    pub overrides: f64,
}

/// Kinematic viscosity of air (m²/s) at `temperature_k` and `density_kg_m3` (the linear
/// dynamic-viscosity fit OpenRocket uses: `μ = 3.7291e-6 + 4.9944e-8·T`).
pub fn kinematic_viscosity_m2_s(temperature_k: f64, density_kg_m3: f64) -> f64 {
    (3.7291e-6 + 4.9944e-8 * temperature_k) / density_kg_m3
}

/// Stagnation-pressure drag coefficient of a blunt face.
pub fn stagnation_cd(m: f64) -> f64 {
    let p = if m <= 1.0 {
        1.0 + m * m / 4.0 + m.powi(4) / 40.0
    } else {
        1.84 - 0.76 / (m * m) + 0.166 / m.powi(4) + 0.035 / m.powi(6)
    };
    0.85 * p
}

/// Base drag coefficient.
pub fn base_cd(m: f64) -> f64 {
    if m <= 1.0 {
        0.12 + 0.13 * m * m
    } else {
        0.25 / m
    }
}

/// Turbulent skin-friction coefficient with the compressibility correction.
pub fn friction_cf(mach: f64, re: f64) -> f64 {
    let cf = if re < 1.0e4 {
        1.48e-2
    } else {
        1.0 / (1.50 * re.ln() - 5.6).powi(2)
    };
    let c1 = 1.0 - 0.1 * mach * mach;
    let c2 = 1.0 / (1.0 + 0.15 * mach * mach).powf(0.58);
    cf * blend(mach, c1, c2)
}

/// `c_sub` below Mach 0.9, `c_sup` above 1.1, linear between.
fn blend(mach: f64, c_sub: f64, c_sup: f64) -> f64 {
    if mach < 0.9 {
        c_sub
    } else if mach < 1.1 {
        c_sup * (mach - 0.9) / 0.2 + c_sub * (1.1 - mach) / 0.2
    } else {
        c_sup
    }
}

/// Compressibility factor of the roughness-limited friction coefficient.
fn roughness_correction(mach: f64) -> f64 {
    if mach < 0.9 {
        1.0 - 0.1 * mach * mach
    } else if mach > 1.1 {
        1.0 / (1.0 + 0.18 * mach * mach)
    } else {
        let c1 = 1.0 - 0.1 * 0.81;
        let c2 = 1.0 / (1.0 + 0.18 * 1.21);
        c2 * (mach - 0.9) / 0.2 + c1 * (1.1 - mach) / 0.2
    }
}

/// Piecewise-linear interpolation in `(x, y)` points sorted by x, clamped at the ends.
fn interp(points: &[(f64, f64)], x: f64) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    if x <= first.0 {
        return first.1;
    }
    for w in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x <= x1 {
            return if x1 > x0 {
                y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            } else {
                y1
            };
        }
    }
    points[points.len() - 1].1
}

fn table(xs: &[f64], ys: &[f64]) -> Vec<(f64, f64)> {
    xs.iter().copied().zip(ys.iter().copied()).collect()
}

// NASA TR-R-100 (Collection of Zero-Lift Drag Data on Bodies of Revolution from Free-Flight
// Investigations), fineness-ratio-3 noses, pressure drag against Mach number.
fn ellipsoid_table() -> Vec<(f64, f64)> {
    table(
        &[1.2, 1.25, 1.3, 1.4, 1.6, 2.0, 2.4],
        &[0.110, 0.128, 0.140, 0.148, 0.152, 0.159, 0.162],
    )
}
fn power_quarter_table() -> Vec<(f64, f64)> {
    table(
        &[1.2, 1.3, 1.4, 1.6, 1.8, 2.2, 2.6, 3.0, 3.6],
        &[
            0.140, 0.156, 0.169, 0.192, 0.206, 0.227, 0.241, 0.249, 0.252,
        ],
    )
}
fn power_half_table() -> Vec<(f64, f64)> {
    table(
        &[0.925, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.7, 2.0],
        &[0.0, 0.014, 0.050, 0.060, 0.059, 0.081, 0.084, 0.085, 0.078],
    )
}
fn power_three_quarter_table() -> Vec<(f64, f64)> {
    table(
        &[0.8, 0.9, 1.0, 1.06, 1.2, 1.4, 1.6, 2.0, 2.8, 3.4],
        &[
            0.0, 0.015, 0.078, 0.121, 0.110, 0.098, 0.090, 0.084, 0.078, 0.074,
        ],
    )
}
fn von_karman_table() -> Vec<(f64, f64)> {
    table(
        &[0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0, 3.0],
        &[
            0.0, 0.010, 0.027, 0.055, 0.070, 0.081, 0.095, 0.097, 0.091, 0.083,
        ],
    )
}
fn lv_haack_table() -> Vec<(f64, f64)> {
    table(
        &[0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0],
        &[0.0, 0.010, 0.024, 0.066, 0.084, 0.100, 0.114, 0.117, 0.113],
    )
}
fn parabolic_table() -> Vec<(f64, f64)> {
    table(
        &[0.95, 0.975, 1.0, 1.05, 1.1, 1.2, 1.4, 1.7],
        &[0.0, 0.016, 0.041, 0.092, 0.109, 0.119, 0.113, 0.108],
    )
}
fn parabolic_half_table() -> Vec<(f64, f64)> {
    table(
        &[0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.3, 1.5, 1.8],
        &[0.0, 0.016, 0.042, 0.100, 0.126, 0.125, 0.100, 0.090, 0.088],
    )
}
fn parabolic_three_quarter_table() -> Vec<(f64, f64)> {
    table(
        &[0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.7],
        &[0.0, 0.023, 0.073, 0.098, 0.107, 0.106, 0.089, 0.082],
    )
}
fn blunt_table() -> Vec<(f64, f64)> {
    (0..60)
        .map(|k| {
            let m = f64::from(k) * 0.05;
            (m, stagnation_cd(m))
        })
        .collect()
}

/// Cubic through `(x0, y0)`, `(x1, y1)` with slopes `d0`, `d1` there (Hermite form).
fn hermite(x: f64, x0: f64, x1: f64, y0: f64, y1: f64, d0: f64, d1: f64) -> f64 {
    let h = x1 - x0;
    let t = (x - x0) / h;
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * h * d0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * h * d1
}

/// Transonic/supersonic pressure drag of a conical (`param` 0) or ogive nose with aft slope
/// `sin_phi`: a cubic from Mach 1 to 1.3, then `2.1 sin²φ + 0.5 sinφ/√(M² − 1)`, times
/// `0.72(p − 0.5)² + 0.82`.
fn ogive_points(param: f64, sin_phi: f64) -> Vec<(f64, f64)> {
    let y1 = sin_phi;
    let y13 = 2.1 * sin_phi * sin_phi + 0.6019 * sin_phi;
    let d1 = 4.0 / (GAMMA + 1.0) * (1.0 - 0.5 * y1);
    let d13 = -1.1341 * sin_phi;
    let mul = 0.72 * (param - 0.5).powi(2) + 0.82;
    let mut pts = Vec::with_capacity(150);
    for k in 0..=15 {
        let m = 1.0 + 0.02 * f64::from(k);
        pts.push((m, mul * hermite(m, 1.0, 1.3, y1, y13, d1, d13)));
    }
    for k in 0..134 {
        let m = 1.32 + 0.02 * f64::from(k);
        pts.push((
            m,
            mul * (2.1 * sin_phi * sin_phi + 0.5 * sin_phi / (m * m - 1.0).max(0.0).sqrt()),
        ));
    }
    pts
}

/// Blends two tables by `p` (0 → `a`, 1 → `b`) on the union of their Mach points.
fn mix(a: &[(f64, f64)], b: &[(f64, f64)], p: f64) -> Vec<(f64, f64)> {
    let mut xs: Vec<f64> = a.iter().chain(b.iter()).map(|q| q.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.into_iter()
        .map(|m| (m, p * interp(b, m) + (1.0 - p) * interp(a, m)))
        .collect()
}

/// Pressure drag coefficient (referenced to the component's frontal area) of a nose cone or a
/// growing transition at Mach `mach`.
pub fn nose_pressure_cd(
    shape: NoseShape,
    param: f64,
    fineness: f64,
    sin_phi: f64,
    mach: f64,
) -> f64 {
    let cone_of = |f: f64| 1.0 / (1.0 + 4.0 * f * f).sqrt();
    // Our paraboloid `R·sqrt(x/L)` is OpenRocket's power series of exponent 1/2.
    let (shape, param) = match shape {
        NoseShape::Parabolic => (NoseShape::PowerSeries, 0.5),
        s => (s, param),
    };
    let (direct, base_table): (bool, Vec<(f64, f64)>) = match shape {
        NoseShape::Conical => (true, ogive_points(0.0, sin_phi)),
        NoseShape::Ogive => (true, ogive_points(param, sin_phi)),
        NoseShape::Elliptical => (false, ellipsoid_table()),
        NoseShape::PowerSeries => {
            let t = if param <= 0.25 {
                mix(&blunt_table(), &power_quarter_table(), param * 4.0)
            } else if param <= 0.5 {
                mix(
                    &power_quarter_table(),
                    &power_half_table(),
                    (param - 0.25) * 4.0,
                )
            } else if param <= 0.75 {
                mix(
                    &power_half_table(),
                    &power_three_quarter_table(),
                    (param - 0.5) * 4.0,
                )
            } else {
                mix(
                    &power_three_quarter_table(),
                    &ogive_points(0.0, cone_of(fineness)),
                    ((param - 0.75) * 4.0).min(1.0),
                )
            };
            (false, t)
        }
        NoseShape::Parabolic | NoseShape::ParabolicSeries => {
            let t = if param <= 0.5 {
                mix(
                    &ogive_points(0.0, cone_of(fineness)),
                    &parabolic_half_table(),
                    param * 2.0,
                )
            } else if param <= 0.75 {
                mix(
                    &parabolic_half_table(),
                    &parabolic_three_quarter_table(),
                    (param - 0.5) * 4.0,
                )
            } else {
                mix(
                    &parabolic_three_quarter_table(),
                    &parabolic_table(),
                    ((param - 0.75) * 4.0).min(1.0),
                )
            };
            (false, t)
        }
        NoseShape::Haack => (
            false,
            mix(
                &von_karman_table(),
                &lv_haack_table(),
                (param * 3.0).min(1.0),
            ),
        ),
    };
    let mut pts = if direct {
        base_table
    } else {
        // Fineness-3 data extrapolated to this fineness: q·(cd3/q)^(ln(f + 1)/ln 4).
        let e = (fineness + 1.0).ln() / 4f64.ln();
        base_table
            .iter()
            .map(|&(m, c)| {
                let q = stagnation_cd(m);
                (m, q * (c / q).max(0.0).powf(e))
            })
            .collect()
    };
    // Subsonic: `a·M^b + 0.8 sin²φ` joined to the first tabulated point with its slope.
    let (m0, v0) = pts[0];
    if mach < m0 && v0 >= 0.001 {
        let cd_m0 = 0.8 * sin_phi * sin_phi;
        let slope = (interp(&pts, m0 + 0.01) - v0) / 0.01;
        if cd_m0 < v0 - 0.01 && slope > 0.01 {
            let b = m0 * slope / (v0 - cd_m0);
            let a = (v0 - cd_m0) / m0.powf(b);
            // OpenRocket tabulates this every 0.05 in Mach and interpolates linearly.
            let mut sub: Vec<(f64, f64)> = (0..)
                .map(|k| f64::from(k) * 0.05)
                .take_while(|&m| m < m0)
                .map(|m| (m, a * m.powf(b) + cd_m0))
                .collect();
            sub.append(&mut pts);
            pts = sub;
        }
    }
    interp(&pts, mach)
}

/// Mean Mach number over a rail button inside the boundary layer, and the button's drag
/// coefficient on its own frontal area (Gowen & Perkins, NACA TN 2960, fig. 7).
fn button_cd(mach: f64, re_per_m: f64, x_m: f64, height_m: f64) -> f64 {
    const CD: [(f64, f64); 12] = [
        (0.0, 1.2),
        (0.2, 1.22),
        (0.3, 1.25),
        (0.4, 1.3),
        (0.5, 1.4),
        (0.6, 1.5),
        (0.7, 1.6),
        (1.0, 2.1),
        (1.6, 1.5),
        (2.0, 1.45),
        (2.8, 1.33),
        (100.0, 1.33),
    ];
    if mach <= 1e-9 || height_m <= 0.0 {
        return 0.0;
    }
    let rex = (re_per_m * x_m).max(1.0);
    // Boundary layer thickness 0.37·x/Re_x^0.2.
    let delta = 0.37 * x_m.max(0.0) / rex.powf(0.2);
    let m = if height_m > delta {
        (height_m - 0.5 * delta) * mach / height_m
    } else {
        (height_m / 2.0) / delta * mach
    };
    interp(&CD, m) * (m / mach).powi(2)
}

impl Buildup {
    /// The drag coefficient at Mach `mach` and Reynolds number `re` (over [`Buildup::length_m`]),
    /// referenced to `sref_m2`, at zero angle of attack.
    pub fn coefficients(&self, mach: f64, re: f64, sref_m2: f64) -> DragBreakdown {
        let mach = mach.max(0.0);
        let l = self.length_m.max(1e-6);
        let q = stagnation_cd(mach);
        let cb = base_cd(mach);
        let cf = friction_cf(mach, re);
        let rough = roughness_correction(mach);
        let cf_of = |k: f64| cf.max(0.032 * (k / l).powf(0.2) * rough);

        // Friction.
        let (mut body_f, mut fin_f) = (0.0, 0.0);
        let (mut min_x, mut max_x, mut max_r) = (f64::MAX, f64::MIN, 0.0f64);
        for b in &self.body {
            if b.overridden {
                continue;
            }
            body_f += cf_of(b.roughness_m) * b.wet_area_m2;
            min_x = min_x.min(b.x_m);
            max_x = max_x.max(b.x_m + b.length_m);
            max_r = max_r.max(b.fore_radius_m.max(b.aft_radius_m));
        }
        let correction = if max_r > 0.0 && max_x > min_x {
            let fb = (max_x - min_x + 1e-4) / max_r;
            1.0 + 1.0 / (2.0 * fb)
        } else {
            1.0
        };
        for f in &self.fins {
            if f.overridden || f.area_m2 <= 0.0 || f.mac_m <= 0.0 {
                continue;
            }
            fin_f += f64::from(f.count)
                * cf_of(f.roughness_m)
                * (1.0 + 2.0 * f.thickness_m / f.mac_m)
                * 2.0
                * f.area_m2;
        }
        let friction = (body_f * correction + fin_f) / sref_m2;

        // Pressure and base.
        let (mut pressure, mut base) = (0.0, 0.0);
        let pi = std::f64::consts::PI;
        for (i, b) in self.body.iter().enumerate() {
            let (mut r1, mut r2) = (b.fore_radius_m, b.aft_radius_m);
            if b.length_m <= 0.0 {
                let r = r1.max(r2);
                (r1, r2) = (r, r);
            }
            if b.overridden {
                continue;
            }
            // The component's own pressure drag.
            if (r1 - r2).abs() > 1e-12 {
                let frontal = pi * (r1 * r1 - r2 * r2).abs();
                let cd = if b.length_m < 0.001 {
                    if r1 < r2 { q } else { cb }
                } else if r2 < r1 {
                    let fineness = b.length_m / (2.0 * (r1 - r2));
                    if fineness >= 3.0 {
                        0.0
                    } else if fineness <= 1.0 {
                        cb
                    } else {
                        cb * (3.0 - fineness) / 2.0
                    }
                } else {
                    let fineness = b.length_m / (2.0 * (r2 - r1));
                    nose_pressure_cd(
                        b.shape.unwrap_or(NoseShape::Conical),
                        b.shape_parameter,
                        fineness,
                        b.sin_phi,
                        mach,
                    )
                };
                pressure += cd * frontal;
            }
            // A step up from the previous component.
            let prev = if i > 0 {
                self.body[i - 1].aft_radius_m
            } else {
                0.0
            };
            if prev < r1 {
                pressure += q * pi * (r1 * r1 - prev * prev);
            }
            // A step down to the next one (or the open base).
            let next = self.body.get(i + 1).map_or(0.0, |n| n.fore_radius_m);
            if next < r2 {
                base += cb * pi * (r2 * r2 - next * next);
            }
        }
        for f in &self.fins {
            if f.overridden || f.area_m2 <= 0.0 {
                continue;
            }
            let le = match f.cross_section {
                CrossSection::Square => q,
                CrossSection::Rounded | CrossSection::Airfoil => {
                    if mach < 0.9 {
                        (1.0 - mach * mach).powf(-0.417) - 1.0
                    } else if mach < 1.0 {
                        1.0 - 1.785 * (mach - 0.9)
                    } else {
                        1.214 - 0.502 / (mach * mach) + 0.1095 / mach.powi(4)
                    }
                }
            };
            let te = match f.cross_section {
                CrossSection::Square => cb,
                CrossSection::Rounded => cb / 2.0,
                CrossSection::Airfoil => 0.0,
            };
            let cd = le * f.cos_le_sweep.powi(2) + te;
            pressure += f64::from(f.count) * cd * f.span_m * f.thickness_m;
        }
        let re_per_m = re / l;
        for g in &self.lugs {
            let inner = pi * g.inner_radius_m.powi(2);
            let ring = pi * g.outer_radius_m.powi(2) - inner;
            let mut tube = 0.0;
            let d = 2.0 * g.inner_radius_m;
            if inner > 1e-12 && mach > 0.0 {
                let red = (re_per_m * d).max(1.0);
                let f = 0.25
                    / (g.roughness_m / (3.7 * d) + 5.74 / red.powf(0.9))
                        .log10()
                        .powi(2);
                tube = f * g.length_m / d;
            }
            pressure += f64::from(g.count) * (tube * inner + 0.7 * (q + cb) * ring);
        }
        for b in &self.buttons {
            let area = b.height_m * b.outer_diameter_m
                - (b.outer_diameter_m - b.inner_diameter_m) * b.inner_height_m;
            for &x in &b.x_m {
                pressure += button_cd(mach, re_per_m, x, b.height_m) * q * area;
            }
        }
        let pressure = pressure / sref_m2;
        let base = base / sref_m2;
        let overrides = self.override_cd_area_m2 / sref_m2;
        DragBreakdown {
            total: friction + pressure + base + overrides,
            friction,
            pressure,
            base,
            overrides,
        }
    }

    /// The drag coefficient at air speed `speed_mps` in air of `temperature_k`, `density_kg_m3`
    /// and speed of sound `sound_mps`.
    pub fn cd_at(
        &self,
        speed_mps: f64,
        temperature_k: f64,
        density_kg_m3: f64,
        sound_mps: f64,
        sref_m2: f64,
    ) -> f64 {
        let nu = kinematic_viscosity_m2_s(temperature_k, density_kg_m3);
        let re = speed_mps.abs() * self.length_m / nu;
        self.coefficients(speed_mps.abs() / sound_mps, re, sref_m2)
            .total
    }

    /// Checks the dimensions, naming the first bad one.
    pub fn validate(&self) -> crate::Result<()> {
        use crate::error::{require_non_negative, require_positive};
        require_positive("aero.drag.buildup.length_m", "m", self.length_m)?;
        for b in &self.body {
            for (f, v) in [
                ("length_m", b.length_m),
                ("fore_radius_m", b.fore_radius_m),
                ("aft_radius_m", b.aft_radius_m),
                ("wet_area_m2", b.wet_area_m2),
                ("roughness_m", b.roughness_m),
            ] {
                require_non_negative(&format!("aero.drag.buildup.body '{}' {f}", b.name), "", v)?;
            }
        }
        for f in &self.fins {
            for (n, v) in [
                ("area_m2", f.area_m2),
                ("mac_m", f.mac_m),
                ("span_m", f.span_m),
                ("thickness_m", f.thickness_m),
                ("roughness_m", f.roughness_m),
            ] {
                require_non_negative(&format!("aero.drag.buildup.fins '{}' {n}", f.name), "", v)?;
            }
        }
        require_non_negative(
            "aero.drag.buildup.override_cd_area_m2",
            "m²",
            self.override_cd_area_m2,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn friction_laws() {
        assert_relative_eq!(friction_cf(0.0, 5e3), 1.48e-2);
        let re: f64 = 1e6;
        assert_relative_eq!(friction_cf(0.0, re), 1.0 / (1.5 * re.ln() - 5.6).powi(2));
        assert_relative_eq!(
            friction_cf(0.5, re),
            0.975 / (1.5 * re.ln() - 5.6).powi(2),
            max_relative = 1e-12
        );
        // Continuous through the transonic blend.
        let a = friction_cf(0.8999999, re);
        let b = friction_cf(0.9000001, re);
        assert_relative_eq!(a, b, max_relative = 1e-5);
    }

    #[test]
    fn tangent_ogive_has_no_subsonic_pressure_drag_and_a_cone_has() {
        assert!(nose_pressure_cd(NoseShape::Ogive, 1.0, 4.0, 0.0, 0.3).abs() < 1e-9);
        let sin = (0.5f64).atan2(3.0).sin();
        let c = nose_pressure_cd(NoseShape::Conical, 0.0, 3.0, sin, 0.3);
        assert!(c > 0.8 * sin * sin && c < 0.5, "{c}");
        // Haack and ellipsoid: zero well below the transonic tables.
        assert!(nose_pressure_cd(NoseShape::Haack, 0.0, 3.0, 0.0, 0.3) < 1e-9);
        assert!(nose_pressure_cd(NoseShape::Elliptical, 0.0, 1.0, 0.0, 1.5) > 0.05);
    }

    fn tube(x: f64, l: f64, r: f64) -> BodyPart {
        BodyPart {
            name: "tube".into(),
            x_m: x,
            length_m: l,
            fore_radius_m: r,
            aft_radius_m: r,
            wet_area_m2: 2.0 * std::f64::consts::PI * r * l,
            roughness_m: 60e-6,
            shape: None,
            shape_parameter: 0.0,
            sin_phi: 0.0,
            overridden: false,
        }
    }

    #[test]
    fn a_bare_tube_by_hand() {
        // A tube alone: a blunt face (stagnation), friction with the fineness correction,
        // and a full base.
        let r = 0.0125;
        let b = Buildup {
            length_m: 0.3,
            body: vec![tube(0.0, 0.3, r)],
            fins: vec![],
            lugs: vec![],
            buttons: vec![],
            override_cd_area_m2: 0.0,
        };
        let sref = std::f64::consts::PI * r * r;
        let (m, re) = (0.1, 6.0e5);
        let c = b.coefficients(m, re, sref);
        let cf = friction_cf(m, re).max(0.032 * (60e-6f64 / 0.3).powf(0.2) * (1.0 - 0.1 * m * m));
        let fb = (0.3 + 1e-4) / r;
        let wet = 2.0 * std::f64::consts::PI * r * 0.3;
        assert_relative_eq!(
            c.friction,
            cf * wet / sref * (1.0 + 1.0 / (2.0 * fb)),
            max_relative = 1e-12
        );
        assert_relative_eq!(c.pressure, stagnation_cd(m), max_relative = 1e-12);
        assert_relative_eq!(c.base, base_cd(m), max_relative = 1e-12);
        assert_relative_eq!(c.total, c.friction + c.pressure + c.base);
        // An overridden tube adds only its override.
        let mut o = b.clone();
        o.body[0].overridden = true;
        o.override_cd_area_m2 = 0.5 * sref;
        assert_relative_eq!(o.coefficients(m, re, sref).total, 0.5, max_relative = 1e-12);
    }
}
