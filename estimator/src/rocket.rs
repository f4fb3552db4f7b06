//! The rocket: geometry, mass and aerodynamic inputs, read from TOML and validated.
//!
//! A rocket is a nose cone, a body tube of one diameter, an optional transition (shoulder or
//! boattail) and one trapezoidal fin set. Stations are measured aft from the nose tip (m).
//! Launch lugs and rail buttons are ignored.
//!
//! Mass is given for the **airframe** (everything but the motor): mass, CG and pitch inertia, and
//! the station of the motor's aft end (the nozzle exit). The **loaded** CG and inertia are
//! recomputed for any motor, the motor being a uniform cylinder ending at that station and its
//! propellant burning out over the thrust curve. A file may instead pin the loaded CG and inertia
//! for its reference motor, as the report's Table 1 does; the airframe values are then derived
//! from them and the reference motor, so both paths agree for that motor.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::motor::{Catalog, Motor};

/// Shape of the nose cone. The profile `r(x)` of each shape is in [`NoseShape::radius_at`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoseShape {
    /// Straight cone.
    Conical,
    /// Tangent ogive.
    #[serde(alias = "tangent_ogive")]
    Ogive,
    /// Paraboloid `r = R·sqrt(x/L)` (Barrowman's "parabola", Cp at L/2).
    Parabolic,
    /// Half ellipsoid.
    Elliptical,
    /// Power series `r = R·(x/L)^n`, `n` = `shape_parameter` (default 0.5).
    PowerSeries,
    /// Haack series, `C` = `shape_parameter` (0 = LD-Haack/Von Kármán, 1/3 = LV-Haack).
    Haack,
    /// OpenRocket's parabolic series `r = R·(2ξ − Kξ²)/(2 − K)`, `K` = `shape_parameter` in
    /// [0, 1] (0 = cone, 1 = full parabola, tangent at the base).
    ParabolicSeries,
}

impl NoseShape {
    /// Local radius at `x` (0 ≤ x ≤ L) of a nose of length `l` and base radius `r`.
    pub fn radius_at(self, x: f64, l: f64, r: f64, parameter: f64) -> f64 {
        let xi = (x / l).clamp(0.0, 1.0);
        match self {
            NoseShape::Conical => r * xi,
            NoseShape::Ogive => {
                let rho = (r * r + l * l) / (2.0 * r);
                let dx = l - x.clamp(0.0, l);
                ((rho * rho - dx * dx).max(0.0)).sqrt() + r - rho
            }
            NoseShape::Parabolic => r * xi.sqrt(),
            NoseShape::Elliptical => r * (1.0 - (1.0 - xi) * (1.0 - xi)).max(0.0).sqrt(),
            NoseShape::PowerSeries => r * xi.powf(parameter),
            NoseShape::Haack => {
                let theta = (1.0 - 2.0 * xi).clamp(-1.0, 1.0).acos();
                let s = theta - (2.0 * theta).sin() / 2.0 + parameter * theta.sin().powi(3);
                r * (s.max(0.0) / std::f64::consts::PI).sqrt()
            }
            NoseShape::ParabolicSeries => {
                let k = parameter.clamp(0.0, 1.0);
                r * (2.0 * xi - k * xi * xi) / (2.0 - k)
            }
        }
    }

    fn default_parameter(self) -> f64 {
        match self {
            NoseShape::PowerSeries => 0.5,
            NoseShape::ParabolicSeries => 1.0,
            _ => 0.0,
        }
    }
}

/// Nose cone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nose {
    /// Profile shape.
    pub shape: NoseShape,
    /// Length from tip to shoulder (m).
    pub length_m: f64,
    /// Base diameter (m); also the reference diameter of the rocket (report: "nose diameter").
    pub diameter_m: f64,
    /// Power-series exponent or Haack `C`; defaults per shape.
    #[serde(default)]
    pub shape_parameter: Option<f64>,
}

impl Nose {
    /// The shape parameter in force.
    pub fn parameter(&self) -> f64 {
        self.shape_parameter
            .unwrap_or_else(|| self.shape.default_parameter())
    }
}

/// Body tube behind the nose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Length of the tube from the nose shoulder to the aft end (m).
    pub length_m: f64,
    /// Outer diameter (m). Must equal the nose diameter within 0.1 mm.
    pub diameter_m: f64,
}

/// A conical transition (shoulder when it grows, boattail when it shrinks) inside the body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transition {
    /// Station of its front (m from the nose tip).
    pub position_m: f64,
    /// Length (m). Zero is allowed and contributes nothing (Table 1).
    pub length_m: f64,
    /// Diameter at the front (m); defaults to the body diameter.
    #[serde(default)]
    pub fore_diameter_m: Option<f64>,
    /// Diameter at the rear (m).
    pub aft_diameter_m: f64,
}

/// One trapezoidal fin set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fins {
    /// Number of fins, 3 to 8.
    pub count: u32,
    /// Root chord (m).
    pub root_chord_m: f64,
    /// Tip chord (m).
    pub tip_chord_m: f64,
    /// Semi-span, root to tip (m).
    pub span_m: f64,
    /// Leading-edge offset of the tip behind the root leading edge (m), Table 1's "distance to
    /// fin tip". Give this or `sweep_angle_deg`.
    #[serde(default)]
    pub sweep_m: Option<f64>,
    /// Leading-edge sweep angle (deg); the offset is then `span·tan(angle)`, so it follows the
    /// span when the span is swept (Table 1: 30°, `Xs = 0.577·span`).
    #[serde(default)]
    pub sweep_angle_deg: Option<f64>,
    /// Station of the root leading edge (m from the nose tip).
    pub position_m: f64,
}

impl Fins {
    /// Leading-edge offset of the tip (m).
    pub fn sweep_offset_m(&self) -> f64 {
        match (self.sweep_m, self.sweep_angle_deg) {
            (Some(s), _) => s,
            (None, Some(a)) => self.span_m * a.to_radians().tan(),
            (None, None) => 0.0,
        }
    }
}

/// Mass properties of the airframe and, optionally, the loaded rocket with its reference motor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassSpec {
    /// Airframe mass without motor (kg).
    pub airframe_mass_kg: f64,
    /// Airframe CG (m from the nose tip), without motor.
    #[serde(default)]
    pub airframe_cg_m: Option<f64>,
    /// Airframe pitch inertia about its own CG (kg·m²).
    #[serde(default)]
    pub airframe_inertia_kg_m2: Option<f64>,
    /// Loaded CG with the reference motor (m), pinned as Table 1 does.
    #[serde(default)]
    pub loaded_cg_m: Option<f64>,
    /// Loaded pitch inertia with the reference motor (kg·m²).
    #[serde(default)]
    pub loaded_inertia_kg_m2: Option<f64>,
    /// Station of the motor's aft end / nozzle exit (m); defaults to the aft end of the body.
    #[serde(default)]
    pub motor_aft_m: Option<f64>,
}

/// Zero-angle drag coefficient: a constant, tied to fin span (`Cd = base + per_span·span`,
/// the report's `0.29 + 4.5·span` for the validation rocket), or OpenRocket's component
/// buildup as a function of Mach and Reynolds number ([`crate::drag`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragModel {
    /// Constant Cd0; when given, the span terms are ignored.
    #[serde(default)]
    pub cd0: Option<f64>,
    /// `base` of `base + per_span_per_m·span`.
    #[serde(default)]
    pub base: Option<f64>,
    /// Slope of Cd0 with fin span (1/m).
    #[serde(default)]
    pub per_span_per_m: Option<f64>,
    /// Component buildup (an imported OpenRocket design); alone, without the constants.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buildup: Option<crate::drag::Buildup>,
}

/// Speed at which a buildup's `Cdo` is quoted for the closed-form estimates (m/s), in the
/// standard sea-level atmosphere: Mach 0.2, the middle of a model rocket's boost. The 3DOF
/// evaluates the buildup at every step instead.
pub const BUILDUP_REFERENCE_SPEED_MPS: f64 = 68.0;

/// Aerodynamic inputs beyond Barrowman.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    /// Zero-angle drag model.
    pub drag: DragModel,
    /// Fin stall angle of attack (deg), Table 1: 11°.
    pub stall_deg: f64,
    /// Drag coefficient of the body in cross flow ("cutout" method), Table 1: 0.42.
    pub cutout_cd: f64,
}

/// The rocket's reference motor: a catalog name or a generic constant-thrust motor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Catalog name (designation or common name), e.g. `C6`.
    #[serde(default)]
    pub name: Option<String>,
    /// Manufacturer, where the name alone is ambiguous.
    #[serde(default)]
    pub manufacturer: Option<String>,
    /// Ejection delay (s) of the motor as flown; `None` when plugged or not given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_s: Option<f64>,
    /// A generic constant-thrust motor instead of a catalog one.
    #[serde(default)]
    pub constant: Option<ConstantMotorSpec>,
}

/// A generic constant-thrust motor (the report's validation case).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantMotorSpec {
    /// Name shown for it.
    pub designation: String,
    /// Thrust (N).
    pub thrust_n: f64,
    /// Burn time (s).
    pub burn_time_s: f64,
    /// Loaded motor mass (kg).
    pub total_mass_kg: f64,
    /// Propellant mass (kg).
    pub propellant_mass_kg: f64,
    /// Diameter (m).
    pub diameter_m: f64,
    /// Length (m).
    pub length_m: f64,
}

/// The motor mount (`[motor_mount]`): the tube the motor goes in. A pad node checks a flight
/// card's (or a selection's) motor against it ([`MotorMount::check`]); a rocket file without one
/// has its motors' size unchecked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorMount {
    /// Inner diameter (m): the casing it takes, e.g. 0.018 for an 18 mm mount.
    pub diameter_m: f64,
    /// Length of the tube (m).
    pub length_m: f64,
    /// How far a motor may stick out aft of the tube (m), OpenRocket's overhang; default 0. The
    /// motor's aft end is at `mass.motor_aft_m`, so a longer motor than tube plus overhang would
    /// reach forward past the tube's end (its engine block).
    #[serde(default)]
    pub overhang_m: f64,
}

/// Slack on a mount's diameter (m): data files round a casing to the millimetre (an Estes
/// 18 mm motor is listed as 18, a BT-20 mount's bore is 18.0 mm).
pub const MOUNT_DIAMETER_SLACK_M: f64 = 0.5e-3;
/// Slack on the length (m), for the same rounding.
pub const MOUNT_LENGTH_SLACK_M: f64 = 1.0e-3;
/// A motor narrower than its mount by more than this (m) flies only in an adapter: a warning.
pub const MOUNT_ADAPTER_GAP_M: f64 = 2.0e-3;

/// Millimetres as a flyer writes them: `18 mm`, `123.8 mm`.
fn mm(v_m: f64) -> String {
    format!("{} mm", (v_m * 1e4).round() / 10.0)
}

impl MotorMount {
    /// Whether a motor `designation` of casing `diameter_m` × `length_m` fits: `Ok(None)`,
    /// `Ok(Some(warning))` when narrower than the mount (it needs an adapter), or the reason it
    /// does not fit, naming the motor, its size and the mount's. A NaN size does not fit (hence
    /// the negated comparisons).
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn check(
        &self,
        designation: &str,
        diameter_m: f64,
        length_m: f64,
    ) -> std::result::Result<Option<String>, String> {
        if !(diameter_m <= self.diameter_m + MOUNT_DIAMETER_SLACK_M) {
            return Err(format!(
                "{designation} is {} across and does not fit the {} motor mount",
                mm(diameter_m),
                mm(self.diameter_m)
            ));
        }
        let room = self.length_m + self.overhang_m;
        if !(length_m <= room + MOUNT_LENGTH_SLACK_M) {
            return Err(format!(
                "{designation} is {} long and does not fit the motor mount, which takes {} \
                 (a {} tube, {} overhang)",
                mm(length_m),
                mm(room),
                mm(self.length_m),
                mm(self.overhang_m)
            ));
        }
        Ok(
            (diameter_m < self.diameter_m - MOUNT_ADAPTER_GAP_M).then(|| {
                format!(
                    "{designation} is {} across in a {} motor mount: it flies only in an adapter",
                    mm(diameter_m),
                    mm(self.diameter_m)
                )
            }),
        )
    }
}

/// Most recovery devices a rocket file may list.
pub const MAX_RECOVERY_DEVICES: usize = 8;

/// Kind of recovery device.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecoveryKind {
    /// A parachute: area from `diameter_m` (`π d²/4`, the nominal canopy) or `area_m2`.
    Parachute,
    /// A streamer: area from `length_m × width_m` or `area_m2`.
    Streamer,
}

/// When a recovery device comes out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DeployEvent {
    /// The motor's ejection charge: its delay after burnout (`C6-5`: 5 s); at apogee when
    /// no delay is known (and the flight says so).
    #[default]
    Ejection,
    /// At apogee (electronics).
    Apogee,
    /// Descending through `deploy_altitude_m` above the pad (electronics, dual deploy's main).
    Altitude,
}

/// One recovery device: its drag coefficient and the area it refers to, and its event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecoveryDevice {
    /// Parachute or streamer.
    pub kind: RecoveryKind,
    /// Drag coefficient on `area_m2()`.
    pub cd: f64,
    /// Reference area (m²); else from the dimensions below.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area_m2: Option<f64>,
    /// Parachute nominal diameter (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Streamer length (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Streamer width (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// When it deploys.
    #[serde(default)]
    pub deploy: DeployEvent,
    /// Altitude above the pad for `deploy = "altitude"` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deploy_altitude_m: Option<f64>,
}

impl RecoveryDevice {
    /// Reference area (m²): `area_m2`, else `π d²/4` (parachute) or `length × width`
    /// (streamer); 0 when neither is given (validation refuses that).
    pub fn area(&self) -> f64 {
        if let Some(a) = self.area_m2 {
            return a;
        }
        match self.kind {
            RecoveryKind::Parachute => self
                .diameter_m
                .map_or(0.0, |d| std::f64::consts::PI * d * d / 4.0),
            RecoveryKind::Streamer => match (self.length_m, self.width_m) {
                (Some(l), Some(w)) => l * w,
                _ => 0.0,
            },
        }
    }

    /// `Cd·A` (m²).
    pub fn cd_area_m2(&self) -> f64 {
        self.cd * self.area()
    }

    fn validate(&self, i: usize, errs: &mut Vec<Error>) {
        let f = |name: &str| format!("recovery[{i}].{name}");
        check_positive(errs, &f("cd"), "", self.cd);
        if self.cd.is_finite() && self.cd > 3.0 {
            errs.push(Error::out_of_range(f("cd"), "must be ≤ 3", self.cd));
        }
        for (name, unit, v) in [
            ("area_m2", "m²", self.area_m2),
            ("diameter_m", "m", self.diameter_m),
            ("length_m", "m", self.length_m),
            ("width_m", "m", self.width_m),
        ] {
            if let Some(v) = v {
                check_positive(errs, &f(name), unit, v);
            }
        }
        let a = self.area();
        if !(a.is_finite() && a > 0.0) {
            errs.push(Error::invalid(
                f("area_m2"),
                match self.kind {
                    RecoveryKind::Parachute => "give area_m2 or diameter_m",
                    RecoveryKind::Streamer => "give area_m2 or length_m and width_m",
                },
            ));
        }
        match (self.deploy, self.deploy_altitude_m) {
            (DeployEvent::Altitude, None) => errs.push(Error::invalid(
                f("deploy_altitude_m"),
                "is required with deploy = \"altitude\"",
            )),
            (DeployEvent::Altitude, Some(h)) => {
                check_positive(errs, &f("deploy_altitude_m"), "m", h)
            }
            (_, Some(_)) => errs.push(Error::invalid(
                f("deploy_altitude_m"),
                "is only read with deploy = \"altitude\"",
            )),
            _ => {}
        }
    }
}

/// A validated rocket.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rocket {
    /// Name shown in reports.
    pub name: String,
    /// Nose cone.
    pub nose: Nose,
    /// Body tube.
    pub body: Body,
    /// Optional transition.
    #[serde(default)]
    pub transition: Option<Transition>,
    /// Fin set.
    pub fins: Fins,
    /// Further fin sets (an imported design's canards or control fins), 1 to 8 fins each;
    /// they add to the normal force and the drag, the design sweeps change only `fins`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra_fins: Vec<Fins>,
    /// Mass properties.
    pub mass: MassSpec,
    /// Aerodynamic inputs.
    pub aero: AeroSpec,
    /// Reference motor.
    #[serde(default)]
    pub motor: Option<MotorSpec>,
    /// The motor mount (`[motor_mount]`), for the check that a motor fits; none: unchecked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_mount: Option<MotorMount>,
    /// Recovery devices (`[[recovery]]`), in the order listed; none: the rocket lands
    /// ballistically.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub recovery: Vec<RecoveryDevice>,
    /// Loaded CG override (m) for every motor (the `--cg` flag); not read from files.
    #[serde(skip)]
    pub cg_override_m: Option<f64>,
    /// Airframe mass properties and the reference motor's identity, resolved once when the
    /// file is read (so the hot path never builds or looks up a motor).
    #[serde(skip)]
    resolved: Option<Resolved>,
}

/// What [`Rocket::resolve`] caches.
#[derive(Debug, Clone, PartialEq)]
struct Resolved {
    /// Airframe mass (kg), CG (m), inertia about its CG (kg·m²).
    airframe: (f64, f64, f64),
    /// Designation and source of the reference motor, if any.
    reference: Option<(String, String)>,
    /// The inputs it was resolved from: a cache is used only while they are unchanged, so a
    /// caller that edits the public mass or motor fields never sees stale values.
    key: (MassSpec, Option<MotorSpec>),
}

/// Mass, CG and pitch inertia of the loaded rocket at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassProperties {
    /// Total mass (kg).
    pub mass_kg: f64,
    /// CG station (m from nose tip).
    pub cg_m: f64,
    /// Pitch inertia about the CG (kg·m²).
    pub inertia_kg_m2: f64,
}

fn check_positive(errs: &mut Vec<Error>, field: &str, unit: &str, v: f64) {
    if let Err(e) = crate::error::require_positive(field, unit, v) {
        errs.push(e);
    }
}

fn check_non_negative(errs: &mut Vec<Error>, field: &str, unit: &str, v: f64) {
    if let Err(e) = crate::error::require_non_negative(field, unit, v) {
        errs.push(e);
    }
}

impl Rocket {
    /// Parses and validates a rocket TOML document. `file_name` names it in errors.
    pub fn from_toml_str(text: &str, file_name: &str) -> Result<Rocket> {
        let rocket: Rocket = toml::from_str(text).map_err(|e| Error::toml(file_name, text, &e))?;
        let mut rocket = rocket;
        rocket.validate()?;
        rocket.resolve()?;
        Ok(rocket)
    }

    /// A rocket from its parts (an importer's), not yet validated: call [`Rocket::validate`]
    /// and [`Rocket::resolve`].
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts(
        name: String,
        nose: Nose,
        body: Body,
        transition: Option<Transition>,
        fins: Fins,
        extra_fins: Vec<Fins>,
        mass: MassSpec,
        aero: AeroSpec,
        motor: Option<MotorSpec>,
        recovery: Vec<RecoveryDevice>,
    ) -> Rocket {
        Rocket {
            name,
            nose,
            body,
            transition,
            fins,
            extra_fins,
            mass,
            aero,
            motor,
            motor_mount: None,
            recovery,
            cg_override_m: None,
            resolved: None,
        }
    }

    /// Resolves the reference motor and the airframe mass properties once and caches them.
    /// Called by [`Rocket::from_toml_str`]; after an edit of the mass or motor fields the
    /// cache is ignored (and the values recomputed each time) until `resolve` is called again.
    pub fn resolve(&mut self) -> Result<()> {
        self.resolved = None;
        let reference = self.reference_motor(&Catalog::new())?;
        let airframe = self.airframe_properties(reference.as_ref())?;
        self.resolved = Some(Resolved {
            airframe,
            reference: reference.map(|m| (m.designation, m.source)),
            key: (self.mass.clone(), self.motor.clone()),
        });
        Ok(())
    }

    /// Checks every field, reporting all problems at once.
    pub fn validate(&self) -> Result<()> {
        let mut errs = Vec::new();
        let n = &self.nose;
        check_positive(&mut errs, "nose.length_m", "m", n.length_m);
        check_positive(&mut errs, "nose.diameter_m", "m", n.diameter_m);
        if let Some(p) = n.shape_parameter {
            let ok = match n.shape {
                NoseShape::PowerSeries => p.is_finite() && p > 0.0 && p <= 1.0,
                NoseShape::Haack => p.is_finite() && (0.0..=2.0 / 3.0).contains(&p),
                NoseShape::ParabolicSeries => p.is_finite() && (0.0..=1.0).contains(&p),
                _ => true,
            };
            if !ok {
                errs.push(Error::out_of_range(
                    "nose.shape_parameter",
                    "must be in (0, 1] for power_series, [0, 2/3] for haack or [0, 1] for \
                     parabolic_series",
                    p,
                ));
            }
        }
        check_positive(&mut errs, "body.length_m", "m", self.body.length_m);
        check_positive(&mut errs, "body.diameter_m", "m", self.body.diameter_m);
        if (self.body.diameter_m - n.diameter_m).abs() > 1e-4 {
            errs.push(Error::out_of_range(
                "body.diameter_m",
                format!("must equal nose.diameter_m ({} m)", n.diameter_m),
                self.body.diameter_m,
            ));
        }
        let total = self.total_length_m();
        if let Some(t) = &self.transition {
            check_non_negative(&mut errs, "transition.length_m", "m", t.length_m);
            check_positive(
                &mut errs,
                "transition.aft_diameter_m",
                "m",
                t.aft_diameter_m,
            );
            if let Some(d) = t.fore_diameter_m {
                check_positive(&mut errs, "transition.fore_diameter_m", "m", d);
            }
            if !(t.position_m >= n.length_m && t.position_m + t.length_m <= total + 1e-9) {
                errs.push(Error::out_of_range(
                    "transition.position_m",
                    format!("must lie within the body ({} m to {} m)", n.length_m, total),
                    t.position_m,
                ));
            }
        }
        let f = &self.fins;
        if !(3..=8).contains(&f.count) {
            errs.push(Error::out_of_range(
                "fins.count",
                "must be 3 to 8",
                f64::from(f.count),
            ));
        }
        check_positive(&mut errs, "fins.root_chord_m", "m", f.root_chord_m);
        check_non_negative(&mut errs, "fins.tip_chord_m", "m", f.tip_chord_m);
        check_positive(&mut errs, "fins.span_m", "m", f.span_m);
        if let Some(s) = f.sweep_m
            && !s.is_finite()
        {
            errs.push(Error::out_of_range(
                "fins.sweep_m",
                "must be a finite number",
                s,
            ));
        }
        if let Some(a) = f.sweep_angle_deg
            && !(a.is_finite() && a > -80.0 && a < 80.0)
        {
            errs.push(Error::out_of_range(
                "fins.sweep_angle_deg",
                "must be within (-80, 80) deg",
                a,
            ));
        }
        if f.sweep_m.is_some() && f.sweep_angle_deg.is_some() {
            errs.push(Error::invalid(
                "fins",
                "give sweep_m or sweep_angle_deg, not both",
            ));
        }
        if !(f.position_m.is_finite()
            && f.position_m >= n.length_m
            && f.position_m + f.root_chord_m <= total + 1e-9)
        {
            errs.push(Error::out_of_range(
                "fins.position_m",
                format!(
                    "must put the root chord ({} m) on the body, between {} m and {} m",
                    f.root_chord_m, n.length_m, total
                ),
                f.position_m,
            ));
        }
        let m = &self.mass;
        check_positive(&mut errs, "mass.airframe_mass_kg", "kg", m.airframe_mass_kg);
        for (field, v) in [
            ("mass.airframe_cg_m", m.airframe_cg_m),
            ("mass.loaded_cg_m", m.loaded_cg_m),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0 && v < total)
            {
                errs.push(Error::out_of_range(
                    field,
                    format!("must lie inside the body (0 to {total} m)"),
                    v,
                ));
            }
        }
        for (field, v) in [
            ("mass.airframe_inertia_kg_m2", m.airframe_inertia_kg_m2),
            ("mass.loaded_inertia_kg_m2", m.loaded_inertia_kg_m2),
        ] {
            if let Some(v) = v {
                check_positive(&mut errs, field, "kg·m²", v);
            }
        }
        if let Some(v) = m.motor_aft_m
            && !(v.is_finite() && v > 0.0 && v <= total + 0.05)
        {
            errs.push(Error::out_of_range(
                "mass.motor_aft_m",
                format!("must be within the body (0 to {total} m, +50 mm overhang)"),
                v,
            ));
        }
        if let Some(mount) = &self.motor_mount {
            check_positive(&mut errs, "motor_mount.diameter_m", "m", mount.diameter_m);
            check_positive(&mut errs, "motor_mount.length_m", "m", mount.length_m);
            check_non_negative(&mut errs, "motor_mount.overhang_m", "m", mount.overhang_m);
        }
        let has_airframe = m.airframe_cg_m.is_some() && m.airframe_inertia_kg_m2.is_some();
        let has_loaded = m.loaded_cg_m.is_some() && m.loaded_inertia_kg_m2.is_some();
        if !has_airframe && !has_loaded {
            errs.push(Error::invalid(
                "mass",
                "give airframe_cg_m and airframe_inertia_kg_m2, or loaded_cg_m and \
                 loaded_inertia_kg_m2 with a reference [motor]",
            ));
        }
        if !has_airframe && has_loaded && self.motor.is_none() {
            errs.push(Error::invalid(
                "mass.loaded_cg_m",
                "pinned loaded values need a reference [motor]",
            ));
        }
        for (i, e) in self.extra_fins.iter().enumerate() {
            if !(1..=8).contains(&e.count) {
                errs.push(Error::out_of_range(
                    format!("extra_fins[{i}].count"),
                    "must be 1 to 8",
                    f64::from(e.count),
                ));
            }
            check_positive(
                &mut errs,
                &format!("extra_fins[{i}].root_chord_m"),
                "m",
                e.root_chord_m,
            );
            check_non_negative(
                &mut errs,
                &format!("extra_fins[{i}].tip_chord_m"),
                "m",
                e.tip_chord_m,
            );
            check_positive(&mut errs, &format!("extra_fins[{i}].span_m"), "m", e.span_m);
            if !(e.position_m.is_finite() && e.position_m >= 0.0 && e.position_m <= total) {
                errs.push(Error::out_of_range(
                    format!("extra_fins[{i}].position_m"),
                    format!("must lie on the rocket (0 to {total} m)"),
                    e.position_m,
                ));
            }
        }
        let d = &self.aero.drag;
        match (d.cd0, d.base, d.per_span_per_m) {
            _ if d.buildup.is_some() => {
                if d.cd0.is_some() || d.base.is_some() || d.per_span_per_m.is_some() {
                    errs.push(Error::invalid(
                        "aero.drag",
                        "give a buildup alone, without cd0, base or per_span_per_m",
                    ));
                }
                if let Some(Err(e)) = d.buildup.as_ref().map(|b| b.validate()) {
                    errs.push(e);
                }
            }
            (Some(c), _, _) => check_positive(&mut errs, "aero.drag.cd0", "", c),
            (None, Some(b), Some(k)) => {
                check_non_negative(&mut errs, "aero.drag.base", "", b);
                check_non_negative(&mut errs, "aero.drag.per_span_per_m", "1/m", k);
            }
            _ => errs.push(Error::invalid(
                "aero.drag",
                "give cd0, or base and per_span_per_m, or a buildup",
            )),
        }
        if !(self.aero.stall_deg.is_finite()
            && self.aero.stall_deg > 0.0
            && self.aero.stall_deg < 90.0)
        {
            errs.push(Error::out_of_range(
                "aero.stall_deg",
                "must be in (0, 90) deg",
                self.aero.stall_deg,
            ));
        }
        check_non_negative(&mut errs, "aero.cutout_cd", "", self.aero.cutout_cd);
        if let Some(ms) = &self.motor {
            match (&ms.name, &ms.constant) {
                (Some(_), Some(_)) | (None, None) => errs.push(Error::invalid(
                    "motor",
                    "give either name or [motor.constant]",
                )),
                (None, Some(c)) => {
                    check_positive(&mut errs, "motor.constant.thrust_n", "N", c.thrust_n);
                    check_positive(&mut errs, "motor.constant.burn_time_s", "s", c.burn_time_s);
                    check_positive(
                        &mut errs,
                        "motor.constant.total_mass_kg",
                        "kg",
                        c.total_mass_kg,
                    );
                    check_non_negative(
                        &mut errs,
                        "motor.constant.propellant_mass_kg",
                        "kg",
                        c.propellant_mass_kg,
                    );
                    check_positive(&mut errs, "motor.constant.diameter_m", "m", c.diameter_m);
                    check_positive(&mut errs, "motor.constant.length_m", "m", c.length_m);
                }
                _ => {}
            }
        }
        if self.recovery.len() > MAX_RECOVERY_DEVICES {
            errs.push(Error::out_of_range(
                "recovery",
                format!("at most {MAX_RECOVERY_DEVICES} devices"),
                self.recovery.len() as f64,
            ));
        }
        for (i, d) in self.recovery.iter().enumerate() {
            d.validate(i, &mut errs);
        }
        if let Some(cg) = self.cg_override_m
            && !(cg.is_finite() && cg > 0.0 && cg < total)
        {
            errs.push(Error::out_of_range(
                "cg",
                format!("must lie inside the body (0 to {total} m)"),
                cg,
            ));
        }
        match errs.len() {
            0 => Ok(()),
            1 => Err(errs.remove(0)),
            _ => Err(Error::Many(errs)),
        }
    }

    /// Overall length, nose tip to aft end of the body (m).
    pub fn total_length_m(&self) -> f64 {
        self.nose.length_m + self.body.length_m
    }

    /// Reference diameter (m): the nose diameter, as the report's `Sref`.
    pub fn reference_diameter_m(&self) -> f64 {
        self.nose.diameter_m
    }

    /// Reference area `Sref = π d²/4` (m²), Appendix A.
    pub fn reference_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.nose.diameter_m.powi(2) / 4.0
    }

    /// Zero-angle drag coefficient Cdo at the current fin span; a buildup quoted at
    /// [`BUILDUP_REFERENCE_SPEED_MPS`] at sea level.
    pub fn cd0(&self) -> f64 {
        let d = &self.aero.drag;
        if let Some(b) = &d.buildup {
            let air = crate::atmosphere::standard_atmosphere(0.0);
            return b.cd_at(
                BUILDUP_REFERENCE_SPEED_MPS,
                air.temperature_k,
                air.density_kg_m3,
                air.speed_of_sound_mps,
                self.reference_area_m2(),
            );
        }
        match d.cd0 {
            Some(c) => c,
            None => d.base.unwrap_or(0.0) + d.per_span_per_m.unwrap_or(0.0) * self.fins.span_m,
        }
    }

    /// A copy with another fin span (the sweep follows when given as an angle), validated.
    pub fn with_fin_span(&self, span_m: f64) -> Result<Rocket> {
        let mut r = self.clone();
        r.fins.span_m = span_m;
        r.validate()
            .map_err(|e| rename_field(e, "fins.span_m", "fin span"))?;
        Ok(r)
    }

    /// A copy with the loaded CG pinned at `cg_m` for every motor, validated.
    pub fn with_cg(&self, cg_m: f64) -> Result<Rocket> {
        let mut r = self.clone();
        r.cg_override_m = Some(cg_m);
        r.validate()?;
        Ok(r)
    }

    /// A copy with `ballast_kg` added at station `at_m` (design mass sweeps; the report: keep the
    /// ballast as far forward as possible). Negative ballast removes mass.
    pub fn with_ballast(&self, ballast_kg: f64, at_m: f64) -> Result<Rocket> {
        let (m0, cg0, i0) = self.airframe()?;
        let m1 = m0 + ballast_kg;
        crate::error::require_positive("ballast (airframe mass after ballast)", "kg", m1)?;
        let cg1 = (m0 * cg0 + ballast_kg * at_m) / m1;
        let i1 = i0 + m0 * (cg0 - cg1).powi(2) + ballast_kg * (at_m - cg1).powi(2);
        let mut r = self.clone();
        r.mass.airframe_mass_kg = m1;
        r.mass.airframe_cg_m = Some(cg1);
        r.mass.airframe_inertia_kg_m2 = Some(i1.max(1e-12));
        r.mass.loaded_cg_m = None;
        r.mass.loaded_inertia_kg_m2 = None;
        r.validate()?;
        r.resolve()?;
        Ok(r)
    }

    /// Station of the motor's aft end (nozzle exit), m.
    pub fn motor_aft_m(&self) -> f64 {
        self.mass
            .motor_aft_m
            .unwrap_or_else(|| self.total_length_m())
    }

    /// The rocket's reference motor, if the file names one. Catalog names are looked up in
    /// `catalog` and then in the bundled catalog.
    pub fn reference_motor(&self, catalog: &Catalog) -> Result<Option<Motor>> {
        let Some(ms) = &self.motor else {
            return Ok(None);
        };
        if let Some(c) = &ms.constant {
            return Motor::constant(
                &c.designation,
                c.thrust_n,
                c.burn_time_s,
                c.total_mass_kg,
                c.propellant_mass_kg,
                c.diameter_m,
                c.length_m,
            )
            .map(Some);
        }
        let name = ms.name.as_deref().unwrap_or_default();
        let found = catalog
            .find(name, ms.manufacturer.as_deref())
            .cloned()
            .or_else(|_| {
                Catalog::bundled()
                    .find(name, ms.manufacturer.as_deref())
                    .cloned()
            })?;
        Ok(Some(found))
    }

    /// The ejection delay (s) the reference motor's name carries (`C6-5` → 5), if any.
    pub fn reference_delay_s(&self) -> Option<f64> {
        let m = self.motor.as_ref()?;
        m.delay_s.or_else(|| {
            m.name
                .as_deref()
                .and_then(crate::motor::ejection_delay_from_name)
        })
    }

    /// The cache, if it was resolved from the current mass and motor fields.
    fn fresh_cache(&self) -> Option<&Resolved> {
        self.resolved
            .as_ref()
            .filter(|r| r.key.0 == self.mass && r.key.1 == self.motor)
    }

    /// Airframe mass (kg), CG (m) and pitch inertia about its CG (kg·m²), the motor excluded.
    pub fn airframe(&self) -> Result<(f64, f64, f64)> {
        match self.fresh_cache() {
            Some(r) => Ok(r.airframe),
            None => {
                let reference = self.reference_motor(&Catalog::new())?;
                self.airframe_properties(reference.as_ref())
            }
        }
    }

    /// Motor (mass, CG, inertia about its own CG) at time `t`, the motor a uniform cylinder
    /// ending at [`Rocket::motor_aft_m`].
    fn motor_properties(&self, motor: &Motor, t_s: f64) -> (f64, f64, f64) {
        let m = motor.mass_at(t_s);
        let cg = self.motor_aft_m() - motor.length_m / 2.0;
        let r = motor.diameter_m / 2.0;
        let i = m * (3.0 * r * r + motor.length_m * motor.length_m) / 12.0;
        (m, cg, i)
    }

    /// Airframe mass, CG and inertia about its own CG, derived from the pinned loaded values
    /// and the reference motor when the file gives no airframe values.
    fn airframe_properties(&self, reference: Option<&Motor>) -> Result<(f64, f64, f64)> {
        let m = &self.mass;
        if let (Some(cg), Some(i)) = (m.airframe_cg_m, m.airframe_inertia_kg_m2) {
            return Ok((m.airframe_mass_kg, cg, i));
        }
        let (Some(lcg), Some(li), Some(motor)) = (m.loaded_cg_m, m.loaded_inertia_kg_m2, reference)
        else {
            return Err(Error::invalid(
                "mass",
                "airframe CG/inertia unknown: give them or pin loaded values with a reference motor",
            ));
        };
        let (mm, mcg, mi) = self.motor_properties(motor, 0.0);
        let ma = m.airframe_mass_kg;
        let acg = ((ma + mm) * lcg - mm * mcg) / ma;
        let ai = li - mi - mm * (mcg - lcg).powi(2) - ma * (acg - lcg).powi(2);
        if ai <= 0.0 {
            return Err(Error::out_of_range(
                "mass.loaded_inertia_kg_m2",
                "is too small for the motor and airframe it holds",
                li,
            ));
        }
        Ok((ma, acg, ai))
    }

    /// Loaded mass properties with `motor` at time `t_s` after ignition (propellant burning
    /// out over the curve). With the reference motor and pinned loaded values, `t = 0`
    /// reproduces the pinned values exactly. A `--cg` override pins the CG at every instant.
    pub fn mass_properties(&self, motor: &Motor, t_s: f64) -> Result<MassProperties> {
        let resolved;
        let res = match self.fresh_cache() {
            Some(r) => r,
            None => {
                let mut copy = self.clone();
                copy.resolve()?;
                resolved = copy.resolved.expect("resolve() sets it");
                &resolved
            }
        };
        let is_reference = res
            .reference
            .as_ref()
            .is_some_and(|(d, s)| *d == motor.designation && *s == motor.source);
        let (ma, acg, ai) = res.airframe;
        let (mm, mcg, mi) = self.motor_properties(motor, t_s);
        let mass = ma + mm;
        let mut cg = (ma * acg + mm * mcg) / mass;
        let mut inertia = ai + ma * (acg - cg).powi(2) + mi + mm * (mcg - cg).powi(2);
        if is_reference
            && t_s <= 0.0
            && let (Some(lcg), Some(li)) = (self.mass.loaded_cg_m, self.mass.loaded_inertia_kg_m2)
        {
            cg = lcg;
            inertia = li;
        }
        if let Some(c) = self.cg_override_m {
            cg = c;
        }
        Ok(MassProperties {
            mass_kg: mass,
            cg_m: cg,
            inertia_kg_m2: inertia,
        })
    }

    /// Lift-off mass properties (t = 0).
    pub fn liftoff(&self, motor: &Motor) -> Result<MassProperties> {
        self.mass_properties(motor, 0.0)
    }

    /// Nose planform (side-view) area (m²), its centroid station (m) and the nose volume (m³).
    /// Closed forms for the power-series family (cone, paraboloid) and the ellipsoid; a
    /// 200-point midpoint rule for the ogive and Haack profiles.
    pub fn nose_integrals(&self) -> (f64, f64, f64) {
        let n = &self.nose;
        let (l, r) = (n.length_m, n.diameter_m / 2.0);
        let pi = std::f64::consts::PI;
        let power = |e: f64| {
            (
                2.0 * r * l / (e + 1.0),
                l * (e + 1.0) / (e + 2.0),
                pi * r * r * l / (2.0 * e + 1.0),
            )
        };
        match n.shape {
            NoseShape::Conical => power(1.0),
            NoseShape::Parabolic => power(0.5),
            NoseShape::PowerSeries => power(n.parameter()),
            NoseShape::Elliptical => (
                pi * r * l / 2.0,
                l * (1.0 - 4.0 / (3.0 * pi)),
                2.0 / 3.0 * pi * r * r * l,
            ),
            NoseShape::Ogive | NoseShape::Haack | NoseShape::ParabolicSeries => {
                let steps = 200;
                let h = l / f64::from(steps);
                let (mut area, mut moment, mut volume) = (0.0, 0.0, 0.0);
                for k in 0..steps {
                    let x = (f64::from(k) + 0.5) * h;
                    let y = n.shape.radius_at(x, l, r, n.parameter());
                    area += 2.0 * y * h;
                    moment += 2.0 * y * h * x;
                    volume += pi * y * y * h;
                }
                (area, moment / area, volume)
            }
        }
    }

    /// Planform (side-view) area of nose, body and transition (m²) and its centroid station
    /// (m): the body's cross-flow ("cutout") area and `CLA` of Appendix A.
    pub fn body_planform(&self) -> (f64, f64) {
        let (nose_area, nose_x, _) = self.nose_integrals();
        let (mut area, mut moment) = (nose_area, nose_area * nose_x);
        // Body tube, with the transition's diameter change: after a transition the diameter
        // is the aft diameter.
        let n = &self.nose;
        let d = self.body.diameter_m;
        let start = n.length_m;
        let end = self.total_length_m();
        match &self.transition {
            None => {
                let a = d * (end - start);
                area += a;
                moment += a * (start + end) / 2.0;
            }
            Some(t) => {
                let d1 = t.fore_diameter_m.unwrap_or(d);
                let d2 = t.aft_diameter_m;
                let segs = [
                    (start, t.position_m, d, d),
                    (t.position_m, t.position_m + t.length_m, d1, d2),
                    (t.position_m + t.length_m, end, d2, d2),
                ];
                for (x0, x1, da, db) in segs {
                    let l = x1 - x0;
                    if l <= 0.0 {
                        continue;
                    }
                    let a = (da + db) / 2.0 * l;
                    let xc = if da + db > 0.0 {
                        x0 + l * (da + 2.0 * db) / (3.0 * (da + db))
                    } else {
                        x0 + l / 2.0
                    };
                    area += a;
                    moment += a * xc;
                }
            }
        }
        (area, moment / area)
    }

    /// Nose volume (m³), for the Barrowman Cp `Xn = L − V/A_base`.
    pub fn nose_volume_m3(&self) -> f64 {
        self.nose_integrals().2
    }
}

/// Renames the field of a single out-of-range error (used for flags that map onto a file key).
fn rename_field(e: Error, from: &str, to: &str) -> Error {
    match e {
        Error::OutOfRange {
            field,
            requirement,
            value,
        } if field == from => Error::OutOfRange {
            field: to.to_string(),
            requirement,
            value,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn motor_mount_check_names_motor_and_sizes() {
        let mount = MotorMount {
            diameter_m: 0.018,
            length_m: 0.070,
            overhang_m: 0.003,
        };
        assert_eq!(mount.check("C6", 0.018, 0.070), Ok(None));
        assert_eq!(
            mount.check("C6", 0.0184, 0.0735),
            Ok(None),
            "within the rounding"
        );
        assert_eq!(
            mount.check("D12", 0.024, 0.070),
            Err("D12 is 24 mm across and does not fit the 18 mm motor mount".into())
        );
        assert_eq!(
            mount.check("X", 0.018, 0.095),
            Err(
                "X is 95 mm long and does not fit the motor mount, which takes 73 mm (a 70 mm \
                 tube, 3 mm overhang)"
                    .into()
            )
        );
        assert!(mount.check("N", f64::NAN, 0.07).is_err());
        let w = mount
            .check("1/2A3T", 0.013, 0.045)
            .expect("fits")
            .expect("a warning");
        assert!(w.contains("13 mm across in a 18 mm motor mount"), "{w}");
    }
    use super::*;
    use approx::assert_relative_eq;

    use crate::fixtures::{VALIDATION_TOML as VALIDATION, validation_rocket as validation};

    #[test]
    fn validation_rocket_matches_table_1() {
        let r = validation();
        assert_relative_eq!(r.total_length_m(), 0.111, epsilon = 1e-12);
        assert_relative_eq!(r.fins.sweep_offset_m(), 0.01154, max_relative = 2e-3);
        assert_relative_eq!(r.cd0(), 0.38, epsilon = 1e-12);
        let motor = r
            .reference_motor(&Catalog::new())
            .expect("motor")
            .expect("reference motor");
        let lo = r.liftoff(&motor).expect("liftoff");
        assert_relative_eq!(lo.mass_kg, 0.00986, max_relative = 1e-9);
        assert_relative_eq!(lo.cg_m, 0.0832, epsilon = 1e-12);
        assert_relative_eq!(lo.inertia_kg_m2, 1.3e-5, max_relative = 1e-12);
        // Just after ignition the recomputed path takes over and must be continuous.
        let t = r.mass_properties(&motor, 1e-9).expect("mass");
        assert_relative_eq!(t.cg_m, 0.0832, epsilon = 1e-9);
        assert_relative_eq!(t.inertia_kg_m2, 1.3e-5, max_relative = 1e-6);
        // Burnt out: lighter by the propellant, CG forward.
        let b = r.mass_properties(&motor, 1.0).expect("mass");
        assert_relative_eq!(b.mass_kg, 0.00786, max_relative = 1e-9);
        assert!(b.cg_m < 0.0832);
    }

    #[test]
    fn nose_profiles_reach_base_radius() {
        for shape in [
            NoseShape::Conical,
            NoseShape::Ogive,
            NoseShape::Parabolic,
            NoseShape::Elliptical,
            NoseShape::PowerSeries,
            NoseShape::Haack,
        ] {
            let p = shape.default_parameter();
            assert_relative_eq!(shape.radius_at(0.0, 0.1, 0.01, p), 0.0, epsilon = 1e-9);
            assert_relative_eq!(shape.radius_at(0.1, 0.1, 0.01, p), 0.01, epsilon = 1e-9);
        }
    }

    #[test]
    fn bad_rocket_reports_every_field() {
        let bad = VALIDATION
            .replace("span_m = 0.020", "span_m = -0.02")
            .replace("length_m = 0.031", "length_m = 0.0");
        let err = Rocket::from_toml_str(&bad, "bad.toml").expect_err("must fail");
        let text = err.to_string();
        assert!(
            text.contains("fins.span_m must be > 0 m, got -0.02"),
            "{text}"
        );
        assert!(
            text.contains("nose.length_m must be > 0 m, got 0"),
            "{text}"
        );
    }

    #[test]
    fn unknown_key_and_shape_are_named() {
        let bad = VALIDATION.replace("shape = \"parabolic\"", "shape = \"bullet\"");
        let text = Rocket::from_toml_str(&bad, "bad.toml")
            .expect_err("unknown shape")
            .to_string();
        assert!(
            text.contains("bad.toml:") && text.contains("bullet"),
            "{text}"
        );
        let bad = VALIDATION.replace("[fins]", "[fins]\nwingspan_m = 1.0");
        let text = Rocket::from_toml_str(&bad, "bad.toml")
            .expect_err("unknown key")
            .to_string();
        assert!(text.contains("wingspan_m"), "{text}");
    }

    #[test]
    fn fins_that_do_not_fit_are_rejected() {
        let bad = VALIDATION.replace("position_m = 0.094", "position_m = 0.105");
        let text = Rocket::from_toml_str(&bad, "bad.toml")
            .expect_err("fins overhang")
            .to_string();
        assert!(text.contains("fins.position_m"), "{text}");
        assert!(text.contains("0.105"), "{text}");
    }

    #[test]
    fn cg_outside_body_is_rejected() {
        let r = validation();
        let text = r.with_cg(0.2).expect_err("cg outside").to_string();
        assert!(text.contains("cg must lie inside the body"), "{text}");
    }

    #[test]
    fn closed_form_nose_integrals_match_numerical() {
        let base = validation();
        for (shape, p) in [
            (NoseShape::Conical, None),
            (NoseShape::Parabolic, None),
            (NoseShape::Elliptical, None),
            (NoseShape::PowerSeries, Some(0.7)),
        ] {
            let mut r = base.clone();
            r.nose.shape = shape;
            r.nose.shape_parameter = p;
            let (a, x, v) = r.nose_integrals();
            let (l, rr) = (r.nose.length_m, r.nose.diameter_m / 2.0);
            let steps = 20_000;
            let h = l / f64::from(steps);
            let (mut na, mut nm, mut nv) = (0.0, 0.0, 0.0);
            for k in 0..steps {
                let xx = (f64::from(k) + 0.5) * h;
                let y = shape.radius_at(xx, l, rr, r.nose.parameter());
                na += 2.0 * y * h;
                nm += 2.0 * y * h * xx;
                nv += std::f64::consts::PI * y * y * h;
            }
            assert_relative_eq!(a, na, max_relative = 1e-4);
            assert_relative_eq!(x, nm / na, max_relative = 1e-4);
            assert_relative_eq!(v, nv, max_relative = 1e-4);
        }
    }

    #[test]
    fn planform_of_paraboloid_nose_and_tube() {
        let r = validation();
        let (area, cla) = r.body_planform();
        // Paraboloid planform 4/3·R·L, centroid 0.6·L; tube d·l, centroid at its middle.
        let rr = 0.013818 / 2.0;
        let an = 4.0 / 3.0 * rr * 0.031;
        let ab = 0.013818 * 0.080;
        assert_relative_eq!(area, an + ab, max_relative = 2e-3);
        let expect = (an * 0.6 * 0.031 + ab * (0.031 + 0.040)) / (an + ab);
        assert_relative_eq!(cla, expect, max_relative = 2e-3);
    }
}
