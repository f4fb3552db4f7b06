//! The large-angle normal-force model (Appendix A, "Dynamic Normal Force Coefficient", from the
//! authors' "Extending the Barrowman Method to Large Angles of Attack").
//!
//! Below the fin stall angle the total `CNα` stays at its Barrowman value while the Cp moves aft
//! as `Cpf = Cpo + sin|α|·(CLA − Cpob)`. Above stall the fins' moment freezes at its stall value
//! and the body alone carries on, its `CNα` blending from Barrowman toward the cross-flow
//! ("cutout") value, `Cnab = Cnaob + sin|α|·(Cnac − Cnaob)`, and its Cp toward the planform
//! centroid `CLA`. `Cnac = Cd_cutout·A_planform/Sref` and `CLA` is the planform centroid
//! (READING-NOTES).
//!
//! The report writes the result as a coefficient normalised by `MNF = −|Cg − Cpo|`. We keep the
//! moment un-normalised, `M̂(α) = Cn·MNF·sin α` (a pitching-moment coefficient times the
//! reference diameter, m), which is the printed model multiplied out and stays finite at zero
//! margin, where the normalised form divides by zero (READING-NOTES: guard that case). The
//! pitching moment about the CG is `Q·Sref·M̂(α)`; `M̂ < 0` for `α > 0` is restoring.
//!
//! For the normal force (lift and drag of the 3DOF) we use the physical normal-force
//! coefficient of the same model, `N(α) = CNα·sin α` below stall and
//! `Cnab(α)·sin α + sign(α)·(CNα − Cnab(stall))·sin(stall)` above, rather than the printed
//! normalised `CNa_alpha`: the latter is a moment divided by `|Zs|`, which flips sign for an
//! unstable rocket and diverges at zero margin. Both agree at small angles for a stable rocket.

use serde::Serialize;

use crate::rocket::Rocket;
use crate::stability::Stability;

/// The model's constants for one rocket configuration (CG fixed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LargeAngleModel {
    /// Total Barrowman `CNα` (1/rad): `Cna`.
    pub cna: f64,
    /// Total Cp at α = 0 (m): `Cpo`.
    pub cpo_m: f64,
    /// CG (m).
    pub cg_m: f64,
    /// Body-alone Barrowman `CNα` (1/rad): `Cnaob`.
    pub cnaob: f64,
    /// Body-alone Cp (m): `Cpob`.
    pub cpob_m: f64,
    /// Body-alone normal-force coefficient at 90° by the cutout method: `Cnac`.
    pub cnac: f64,
    /// Centroid of the body planform (m): `CLA`.
    pub cla_m: f64,
    /// Fin stall angle (rad).
    pub stall_rad: f64,
}

impl LargeAngleModel {
    /// The model for `rocket` with the stability computed at its CG.
    pub fn new(rocket: &Rocket, st: &Stability) -> Self {
        let (planform_m2, cla_m) = rocket.body_planform();
        LargeAngleModel {
            cna: st.cna_per_rad,
            cpo_m: st.cp_m,
            cg_m: st.cg_m,
            cnaob: st.cna_body_per_rad,
            cpob_m: st.cp_body_m,
            cnac: rocket.aero.cutout_cd * planform_m2 / st.sref_m2,
            cla_m,
            stall_rad: rocket.aero.stall_deg.to_radians(),
        }
    }

    /// Cp with fins attached below stall, `Cpf = Cpo + sin|α|·(CLA − Cpob)` (m).
    pub fn cp_with_fins_m(&self, alpha: f64) -> f64 {
        self.cpo_m + alpha.abs().sin() * (self.cla_m - self.cpob_m)
    }

    /// Body-alone `Cnab = Cnaob + sin|α|·(Cnac − Cnaob)`.
    pub fn cna_body(&self, alpha: f64) -> f64 {
        self.cnaob + alpha.abs().sin() * (self.cnac - self.cnaob)
    }

    /// Body-alone Cp `Cpb = Cpob + sin|α|·(CLA − Cpob)` (m).
    pub fn cp_body_m(&self, alpha: f64) -> f64 {
        self.cpob_m + alpha.abs().sin() * (self.cla_m - self.cpob_m)
    }

    /// Pitching-moment coefficient about the CG times the reference length, `M̂(α)` (m):
    /// the moment is `Q·Sref·M̂`. Negative for positive α when restoring. Valid for
    /// |α| ≤ 180°; symmetric in sign.
    pub fn moment_m(&self, alpha: f64) -> f64 {
        let a = alpha.abs();
        let sign = alpha.signum();
        if a <= self.stall_rad {
            self.cna * (self.cg_m - self.cp_with_fins_m(alpha)) * alpha.sin()
        } else {
            sign * self.above_stall().at(a.sin())
        }
    }

    /// Above stall, with `s = sin|α|`, `M̂ = sign(α)·p(s)`:
    /// `p(s) = Cnab(s)·(Cg − Cpb(s))·s + F·sin(stall)`, where the body's `Cnab` and `Cpb` are
    /// linear in `s` and `F` is the fins' share of the moment frozen at stall — a cubic in `s`.
    fn above_stall(&self) -> Cubic {
        let s = self.stall_rad;
        let fins_frozen = self.cna * (self.cg_m - self.cp_with_fins_m(s))
            - self.cna_body(s) * (self.cg_m - self.cp_body_m(s));
        // (A + B s)(D − E s) s + C
        let (a, b) = (self.cnaob, self.cnac - self.cnaob);
        let (d, e) = (self.cg_m - self.cpob_m, self.cla_m - self.cpob_m);
        Cubic([fins_frozen * s.sin(), a * d, b * d - a * e, -b * e])
    }

    /// Pitching-moment coefficient `Cm(α) = M̂/d` for a reference diameter `d_m` (Fig. 1).
    pub fn cm(&self, alpha: f64, d_m: f64) -> f64 {
        self.moment_m(alpha) / d_m
    }

    /// Physical normal-force coefficient `N(α)` (so that the normal force is `Q·Sref·N`).
    pub fn normal_coefficient(&self, alpha: f64) -> f64 {
        let a = alpha.abs();
        if a <= self.stall_rad {
            self.cna * alpha.sin()
        } else {
            let s = self.stall_rad;
            self.cna_body(alpha) * alpha.sin()
                + alpha.signum() * (self.cna - self.cna_body(s)) * s.sin()
        }
    }

    /// The report's normalised `CNa_alpha = Cn` (printed form), for comparison and plots.
    /// `None` where the normalisation `MNF = −|Cg − Cpo|` vanishes (zero margin) or at α = 0.
    pub fn cna_alpha_printed(&self, alpha: f64) -> Option<f64> {
        let mnf = -(self.cg_m - self.cpo_m).abs();
        if mnf.abs() < 1e-9 {
            return None;
        }
        if alpha == 0.0 {
            return Some(self.cna * (self.cg_m - self.cpo_m) / mnf);
        }
        Some(self.moment_m(alpha) / (mnf * alpha.sin()))
    }

    /// `α_crit` (rad): the smallest positive angle of attack at which the pitching moment stops
    /// restoring (`M̂(α) ≥ 0`). Zero when it never restores (statically unstable); π/2 when it
    /// restores all the way to 90°.
    ///
    /// Below stall the moment changes sign only where `Cpf(α)` crosses the CG, which is linear
    /// in `sin|α|` and solved in closed form; above stall the moment is a cubic in `sin α`,
    /// whose first sign change is bracketed between its turning points and found by safeguarded
    /// Newton steps to 1e-14 in `sin α`.
    pub fn alpha_crit_rad(&self) -> f64 {
        let restoring = |a: f64| self.moment_m(a) < 0.0;
        if !restoring(1e-4) {
            return 0.0;
        }
        // Below stall: M̂ < 0 while Cg < Cpo + sin α·(CLA − Cpob).
        let slope = self.cla_m - self.cpob_m;
        if slope < 0.0 {
            let s_cross = (self.cg_m - self.cpo_m) / slope;
            if s_cross <= self.stall_rad.sin() {
                return s_cross.clamp(0.0, 1.0).asin();
            }
        }
        // Above stall M̂ is a cubic in s = sin α (`above_stall`): split (sin stall, 1] where its
        // slope changes sign, take the first monotonic piece that ends non-restoring, and
        // bisect there (no trigonometry in the loop).
        let p = self.above_stall();
        let s0 = self.stall_rad.sin();
        let mut ends = [f64::NAN; 3];
        let mut n = 0;
        for r in p.turning_points() {
            if r > s0 && r < 1.0 {
                ends[n] = r;
                n += 1;
            }
        }
        ends[n] = 1.0;
        n += 1;
        let mut lo = s0;
        if p.at(lo) >= 0.0 {
            return self.stall_rad;
        }
        for &hi in &ends[..n] {
            if p.at(hi) >= 0.0 {
                return p.first_non_negative(lo, hi).asin();
            }
            lo = hi;
        }
        std::f64::consts::FRAC_PI_2
    }

    /// `α_crit` by brute force (0.01° scan), for tests of [`LargeAngleModel::alpha_crit_rad`].
    pub fn alpha_crit_scan_rad(&self) -> f64 {
        let step = 0.01_f64.to_radians();
        let mut a = step;
        while a <= std::f64::consts::FRAC_PI_2 {
            if self.moment_m(a) >= 0.0 {
                return a;
            }
            a += step;
        }
        std::f64::consts::FRAC_PI_2
    }
}

/// A cubic `c0 + c1·s + c2·s² + c3·s³`.
#[derive(Debug, Clone, Copy)]
struct Cubic([f64; 4]);

impl Cubic {
    fn at(&self, s: f64) -> f64 {
        let [c0, c1, c2, c3] = self.0;
        ((c3 * s + c2) * s + c1) * s + c0
    }

    fn slope(&self, s: f64) -> f64 {
        let [_, c1, c2, c3] = self.0;
        (3.0 * c3 * s + 2.0 * c2) * s + c1
    }

    /// The root in `[lo, hi]` of a cubic monotonic there, negative at `lo` and non-negative at
    /// `hi`, to 1e-14.
    fn first_non_negative(&self, lo: f64, hi: f64) -> f64 {
        crate::roots::newton_bracketed(|s| (self.at(s), self.slope(s)), lo, hi, true, 1e-14)
    }

    /// Where the slope `c1 + 2c2·s + 3c3·s²` vanishes, ascending (NaN when it does not).
    fn turning_points(&self) -> [f64; 2] {
        let [_, c1, c2, c3] = self.0;
        crate::roots::quadratic(3.0 * c3, 2.0 * c2, c1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::stability_at_cg;
    use approx::assert_relative_eq;

    fn model_at(cg: f64) -> (Rocket, LargeAngleModel) {
        let r = Rocket::from_toml_str(
            include_str!("../../config/rockets/report-validation.toml"),
            "v.toml",
        )
        .expect("rocket");
        let st = stability_at_cg(&r, cg);
        let m = LargeAngleModel::new(&r, &st);
        (r, m)
    }

    #[test]
    fn cutout_terms_by_hand() {
        // Planform: paraboloid nose 4/3·R·L = 2.8557e-4 m², tube 0.08·d = 1.10544e-3 m²;
        // Cnac = 0.42·1.39101e-3/1.49963e-4 = 3.8958; CLA = 0.060244 m.
        let (_, m) = model_at(0.0832);
        assert_relative_eq!(m.cnac, 3.8958, max_relative = 2e-3);
        assert_relative_eq!(m.cla_m, 0.060244, max_relative = 2e-3);
        assert_relative_eq!(m.cnaob, 2.0, epsilon = 1e-12);
        assert_relative_eq!(m.cpob_m, 0.0155, max_relative = 1e-3);
    }

    #[test]
    fn moment_is_continuous_at_stall_and_restoring_at_small_angles() {
        let (_, m) = model_at(0.0832);
        let s = m.stall_rad;
        assert_relative_eq!(m.moment_m(s - 1e-9), m.moment_m(s + 1e-9), epsilon = 1e-9);
        assert_relative_eq!(
            m.normal_coefficient(s - 1e-9),
            m.normal_coefficient(s + 1e-9),
            epsilon = 1e-7
        );
        assert!(m.moment_m(0.05) < 0.0);
        assert!(m.moment_m(-0.05) > 0.0);
        // At small α the printed normalised coefficient equals Barrowman's CNα.
        let c = m.cna_alpha_printed(1e-6).expect("stable");
        assert_relative_eq!(c, m.cna, max_relative = 1e-4);
    }

    #[test]
    fn alpha_crit_of_validation_rocket() {
        // With the printed Cg the moment turns positive at 24.9° (docs/physics.md), inside the
        // 20–40° the report quotes for slender bodies; it prints no value for its rocket, so ours
        // is held to 1e-4 (the 0.01° scan agrees to its step, `alpha_crit_agrees_with_brute_force`).
        let (_, m) = model_at(0.0832);
        let a = m.alpha_crit_rad().to_degrees();
        crate::pin::assert_rel("α_crit (deg)", a, 24.897_650_14, 1e-4);
        assert!(m.moment_m(m.alpha_crit_rad() + 0.01) > 0.0);
    }

    #[test]
    fn unstable_rocket_has_zero_alpha_crit_and_neutral_guard() {
        let (_, m) = model_at(0.095);
        assert_eq!(m.alpha_crit_rad(), 0.0);
        let (_, m) = model_at(m.cpo_m);
        assert!(m.cna_alpha_printed(0.1).is_none());
        assert!(m.moment_m(0.1).is_finite());
    }

    #[test]
    fn alpha_crit_agrees_with_brute_force() {
        for cg in [0.080, 0.0832, 0.085, 0.087, 0.088] {
            let (_, m) = model_at(cg);
            let fast = m.alpha_crit_rad();
            let slow = m.alpha_crit_scan_rad();
            assert!(
                (fast - slow).abs() <= 0.011_f64.to_radians(),
                "cg {cg}: {fast} vs {slow}"
            );
        }
        // A body whose planform centroid lies ahead of its Cp: the crossing is below stall.
        let (_, mut m) = model_at(0.0832);
        m.cla_m = 0.0;
        m.stall_rad = 60f64.to_radians();
        let fast = m.alpha_crit_rad();
        assert!((fast - m.alpha_crit_scan_rad()).abs() <= 0.011_f64.to_radians());
        assert!(fast < m.stall_rad);
    }

    proptest::proptest! {
        /// The cubic's bracketing finds the first non-restoring angle the 0.01° brute-force scan
        /// finds, for planform centroids, cutout coefficients, stall angles and CGs far from
        /// the validation rocket's (crossings below stall, above it, or none before 90°).
        #[test]
        fn alpha_crit_matches_brute_force_for_random_models(
            cg in 0.070..0.0878_f64,
            cla in 0.0..0.12_f64,
            cnac in 0.2..25.0_f64,
            stall_deg in 3.0..60.0_f64,
        ) {
            let (_, mut m) = model_at(cg);
            m.cla_m = cla;
            m.cnac = cnac;
            m.stall_rad = stall_deg.to_radians();
            // Statically stable at small angles (the unstable case is tested above).
            proptest::prop_assume!(m.moment_m(1e-4) < 0.0);
            let fast = m.alpha_crit_rad();
            let slow = m.alpha_crit_scan_rad();
            proptest::prop_assert!(
                (fast - slow).abs() <= 0.011_f64.to_radians(),
                "fast {} vs scan {} deg",
                fast.to_degrees(),
                slow.to_degrees()
            );
        }
    }

    #[test]
    fn smaller_margin_gives_smaller_alpha_crit() {
        let (_, a) = model_at(0.0832);
        let (_, b) = model_at(0.086);
        assert!(b.alpha_crit_rad() < a.alpha_crit_rad());
    }
}
