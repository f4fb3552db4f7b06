//! The tree: the XML walked from `<rocket>` through its stages and components, positions
//! and radii resolved, each component's mass and aerodynamic geometry collected, the estimator's
//! rocket assembled.

use roxmltree::{Document, Node};
use tipoff_estimator::Catalog;
use tipoff_estimator::drag::{BodyPart, ButtonPart, CrossSection, LugPart};
use tipoff_estimator::rocket::{
    AeroSpec, Body, DragModel, Fins, MassSpec, MotorSpec, Nose, NoseShape, Rocket, Transition,
};

use crate::aero::{FinPart, FinSet};
use crate::mass::{Mass, combine};
use crate::{
    DeployEvent, Import, ImportError, MAX_COMPONENTS, MAX_DEPTH, MotorChoice, RecoveryDevice,
    Warning, digest,
};
use tipoff_estimator::drag::Buildup;

/// Axial position method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Method {
    Top,
    Middle,
    Bottom,
    After,
    Absolute,
}

/// A radius given or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Radius {
    Auto,
    Value(f64),
}

/// A body component (nose cone, body tube, transition) at stage level, resolved.
#[derive(Debug, Clone)]
pub(crate) struct BodyComp<'a, 'i> {
    pub(crate) node: Node<'a, 'i>,
    pub(crate) label: String,
    pub(crate) tag: &'a str,
    pub(crate) x: f64,
    pub(crate) length: f64,
    pub(crate) fore: Radius,
    pub(crate) aft: Radius,
    pub(crate) fore_r: f64,
    pub(crate) aft_r: f64,
    pub(crate) shape: Option<(NoseShape, f64, &'static str)>,
    pub(crate) thickness: Option<f64>,
}

pub(crate) struct Parser<'a, 'i> {
    pub(crate) doc: &'a Document<'i>,
    pub(crate) warnings: Vec<Warning>,
    pub(crate) components: usize,
    pub(crate) config_id: Option<&'a str>,
    /// The motor mount: the one holding the chosen motor, else the first one seen.
    pub(crate) mount: Option<tipoff_estimator::rocket::MotorMount>,
}

pub(crate) fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && c.has_tag_name(tag))
}

pub(crate) fn text<'a>(n: Node<'a, '_>, tag: &str) -> Option<&'a str> {
    child(n, tag).map(|c| c.text().unwrap_or("").trim())
}

pub(crate) fn label(n: Node) -> String {
    let name = text(n, "name").unwrap_or("");
    let name: String = name.chars().filter(|c| !c.is_control()).take(80).collect();
    format!("{} '{}'", n.tag_name().name(), name)
}

pub(crate) const PI: f64 = std::f64::consts::PI;

impl<'a, 'i> Parser<'a, 'i> {
    pub(crate) fn line(&self, n: Node) -> u32 {
        self.doc.text_pos_at(n.range().start).row
    }

    pub(crate) fn path(&self, n: Node) -> String {
        let mut parts: Vec<String> = n
            .ancestors()
            .filter(|a| a.is_element() && !a.has_tag_name("subcomponents"))
            .map(|a| {
                if child(a, "name").is_some() && !a.has_tag_name("openrocket") {
                    label(a)
                } else {
                    a.tag_name().name().to_string()
                }
            })
            .collect();
        parts.reverse();
        parts.join("/")
    }

    pub(crate) fn value_err(&self, n: Node, message: impl Into<String>) -> ImportError {
        ImportError::Value {
            path: self.path(n),
            line: self.line(n),
            message: message.into(),
        }
    }

    pub(crate) fn unsupported(&self, n: Node, message: impl Into<String>) -> ImportError {
        ImportError::Unsupported {
            component: label(n),
            line: self.line(n),
            message: message.into(),
        }
    }

    pub(crate) fn warn(&mut self, n: Node, message: impl Into<String>) {
        self.warnings.push(Warning {
            component: label(n),
            message: message.into(),
        });
    }

    pub(crate) fn parse_num(&self, n: Node, s: &str) -> Result<f64, ImportError> {
        let v: f64 = s.trim().parse().map_err(|_| {
            self.value_err(
                n,
                format!(
                    "'{}' is not a number",
                    s.chars().take(40).collect::<String>()
                ),
            )
        })?;
        if !v.is_finite() {
            return Err(self.value_err(n, format!("{s} is not a finite number")));
        }
        Ok(v)
    }

    /// An optional number child.
    pub(crate) fn num(&self, n: Node, tag: &str) -> Result<Option<f64>, ImportError> {
        match child(n, tag) {
            None => Ok(None),
            Some(c) => self.parse_num(c, c.text().unwrap_or("")).map(Some),
        }
    }

    /// A required number child.
    pub(crate) fn req(&self, n: Node, tag: &str) -> Result<f64, ImportError> {
        self.num(n, tag)?
            .ok_or_else(|| self.value_err(n, format!("<{tag}> is missing")))
    }

    /// A required non-negative length.
    pub(crate) fn len(&self, n: Node, tag: &str) -> Result<f64, ImportError> {
        let v = self.req(n, tag)?;
        if !(0.0..=1000.0).contains(&v) {
            let c = child(n, tag).unwrap_or(n);
            return Err(self.value_err(c, format!("{v} m is not a length in [0, 1000] m")));
        }
        Ok(v)
    }

    pub(crate) fn opt_len(&self, n: Node, tag: &str) -> Result<f64, ImportError> {
        if child(n, tag).is_some() {
            self.len(n, tag)
        } else {
            Ok(0.0)
        }
    }

    pub(crate) fn radius(&self, n: Node, tag: &str) -> Result<Option<Radius>, ImportError> {
        let Some(c) = child(n, tag) else {
            return Ok(None);
        };
        let t = c.text().unwrap_or("").trim();
        if let Some(rest) = t.strip_prefix("auto") {
            // The cached number after `auto` may be stale: recomputed from the neighbours.
            if !rest.trim().is_empty() {
                self.parse_num(c, rest)?;
            }
            return Ok(Some(Radius::Auto));
        }
        let v = self.parse_num(c, t)?;
        if !(0.0..=100.0).contains(&v) {
            return Err(self.value_err(c, format!("{v} m is not a radius in [0, 100] m")));
        }
        Ok(Some(Radius::Value(v)))
    }

    pub(crate) fn count(&self, n: Node, tag: &str, default: u32) -> Result<u32, ImportError> {
        match self.num(n, tag)? {
            None => Ok(default),
            Some(v) if (1.0..=64.0).contains(&v) && v.fract() == 0.0 => Ok(v as u32),
            Some(v) => Err(self.value_err(
                child(n, tag).unwrap_or(n),
                format!("{v} is not a count in 1 to 64"),
            )),
        }
    }

    pub(crate) fn axial(&self, n: Node) -> Result<(Method, f64), ImportError> {
        let (c, attr) = if let Some(c) = child(n, "axialoffset") {
            (c, "method")
        } else if let Some(c) = child(n, "position") {
            (c, "type")
        } else {
            return Ok((Method::After, 0.0));
        };
        let m = match c.attribute(attr).unwrap_or("after") {
            "top" => Method::Top,
            "middle" => Method::Middle,
            "bottom" => Method::Bottom,
            "after" => Method::After,
            "absolute" => Method::Absolute,
            other => {
                return Err(self.value_err(
                    c,
                    format!(
                        "unknown position method '{}'",
                        other.chars().take(20).collect::<String>()
                    ),
                ));
            }
        };
        let v = self.parse_num(c, c.text().unwrap_or(""))?;
        Ok((m, v))
    }

    /// Front station of a child of length `own` placed in a parent at `parent_x` of length
    /// `parent_len`; `after` is where the previous sibling ends.
    pub(crate) fn front(
        &self,
        n: Node,
        parent_x: f64,
        parent_len: f64,
        own: f64,
        after: f64,
    ) -> Result<f64, ImportError> {
        let (m, o) = self.axial(n)?;
        Ok(match m {
            Method::Top => parent_x + o,
            Method::Middle => parent_x + o + (parent_len - own) / 2.0,
            Method::Bottom => parent_x + o + parent_len - own,
            Method::After => after + o,
            Method::Absolute => o,
        })
    }

    pub(crate) fn flag(n: Node, tag: &str) -> bool {
        text(n, tag).is_some_and(|t| t == "true")
    }

    pub(crate) fn run(&mut self, file_name: &str) -> Result<Import, ImportError> {
        let root = self.doc.root_element();
        if !root.has_tag_name("openrocket") {
            return Err(ImportError::Xml {
                line: self.line(root),
                message: format!(
                    "the root element is <{}>, not <openrocket>",
                    root.tag_name().name().chars().take(40).collect::<String>()
                ),
            });
        }
        let version = root.attribute("version").unwrap_or("").to_string();
        let known = [
            "1.0", "1.1", "1.2", "1.3", "1.4", "1.5", "1.6", "1.7", "1.8", "1.9", "1.10",
        ];
        if !known.contains(&version.as_str()) {
            self.warnings.push(Warning {
                component: "rocket".into(),
                message: format!(
                    "format version '{}' is not one of 1.0 to 1.10: read as 1.10",
                    version.chars().take(20).collect::<String>()
                ),
            });
        }
        let rocket =
            child(root, "rocket").ok_or_else(|| self.value_err(root, "<rocket> is missing"))?;
        let name = text(rocket, "name")
            .filter(|s| !s.is_empty())
            .unwrap_or(file_name)
            .chars()
            .filter(|c| !c.is_control())
            .take(120)
            .collect::<String>();
        let stages: Vec<Node> = child(rocket, "subcomponents")
            .map(|s| s.children().filter(|c| c.is_element()).collect())
            .unwrap_or_default();
        let stage = match stages.as_slice() {
            [] => return Err(self.value_err(rocket, "the rocket has no stage")),
            [s] if s.has_tag_name("stage") => *s,
            [s] => {
                return Err(self.unsupported(*s, "a rocket's top level must be one stage"));
            }
            [_, second, ..] => {
                return Err(self.unsupported(
                    *second,
                    format!(
                        "{} stages: a single-stage 3DOF cannot fly several stages",
                        stages.len()
                    ),
                ));
            }
        };
        let default_config = self.config_id.map(str::to_string).or_else(|| {
            rocket
                .children()
                .filter(|c| c.has_tag_name("motorconfiguration"))
                .find(|c| c.attribute("default") == Some("true"))
                .and_then(|c| c.attribute("configid"))
                .map(str::to_string)
        });

        // Body components at stage level.
        let list: Vec<Node> = child(stage, "subcomponents")
            .map(|s| s.children().filter(|c| c.is_element()).collect())
            .unwrap_or_default();
        let mut bodies: Vec<BodyComp> = Vec::new();
        let mut end = 0.0;
        for n in &list {
            self.tick(*n)?;
            let tag = n.tag_name().name();
            match tag {
                "nosecone" | "bodytube" | "transition" => {}
                "podset" | "parallelstage" => {
                    return Err(self.unsupported(
                        *n,
                        "pods and parallel boosters cannot be flown by a single-stage 3DOF",
                    ));
                }
                _ => {
                    return Err(self.unsupported(
                        *n,
                        "only nose cones, body tubes and transitions may sit directly in a stage",
                    ));
                }
            }
            let length = self.len(*n, "length")?;
            let x = self.front(*n, 0.0, 0.0, length, end)?;
            let (fore, aft, shape) = match tag {
                "nosecone" => {
                    if Self::flag(*n, "isflipped") {
                        return Err(self.unsupported(*n, "a flipped nose cone (a tail cone) is not supported: model it as a transition"));
                    }
                    let aft = self
                        .radius(*n, "aftradius")?
                        .or(self.radius(*n, "radius")?)
                        .ok_or_else(|| self.value_err(*n, "<aftradius> is missing"))?;
                    (Radius::Value(0.0), aft, Some(self.shape(*n)?))
                }
                "bodytube" => {
                    let r = self
                        .radius(*n, "radius")?
                        .or(self.radius(*n, "outerradius")?)
                        .ok_or_else(|| self.value_err(*n, "<radius> is missing"))?;
                    (r, r, None)
                }
                _ => {
                    let f = self
                        .radius(*n, "foreradius")?
                        .ok_or_else(|| self.value_err(*n, "<foreradius> is missing"))?;
                    let a = self
                        .radius(*n, "aftradius")?
                        .ok_or_else(|| self.value_err(*n, "<aftradius> is missing"))?;
                    (f, a, Some(self.shape(*n)?))
                }
            };
            let thickness = match text(*n, "thickness") {
                Some("filled") | None => None,
                Some(_) => Some(self.len(*n, "thickness")?),
            };
            let thickness = if tag != "bodytube" && Self::flag(*n, "filled") {
                None
            } else {
                thickness
            };
            bodies.push(BodyComp {
                node: *n,
                label: label(*n),
                tag,
                x,
                length,
                fore,
                aft,
                fore_r: 0.0,
                aft_r: 0.0,
                shape,
                thickness,
            });
            end = x + length;
        }
        if bodies.is_empty() {
            return Err(self.value_err(stage, "the stage has no body components"));
        }
        self.resolve_radii(&mut bodies)?;

        // Aerodynamic geometry and mass.
        let mut mass: Vec<Mass> = Vec::new();
        let mut parts: Vec<BodyPart> = Vec::new();
        let mut fins: Vec<FinSet> = Vec::new();
        let mut lugs = Vec::new();
        let mut buttons = Vec::new();
        let mut recovery = Vec::new();
        let mut motor_aft: Option<(f64, Node)> = None;
        let mut motor: Option<(Node, String, String, Option<f64>)> = None;
        let mut override_cd_area = 0.0;
        let mut cd_overridden_nodes: Vec<Node> = Vec::new();
        let max_r = bodies
            .iter()
            .map(|b| b.fore_r.max(b.aft_r))
            .fold(0.0, f64::max);
        let or_ref_r = match text(rocket, "referencetype").unwrap_or("maximum") {
            "nosecone" => bodies
                .iter()
                .find(|b| b.tag == "nosecone")
                .map_or(max_r, |b| b.aft_r),
            "custom" => self
                .num(rocket, "customreference")?
                .map_or(max_r, |d| d / 2.0),
            _ => max_r,
        };
        let or_sref = PI * or_ref_r * or_ref_r;
        let mut stage_items: Vec<Mass> = Vec::new();
        for b in bodies.clone() {
            let n = b.node;
            let rough = self.roughness(n);
            let cd_override = self.num(n, "overridecd")?;
            let (wet, sin_phi, mut items) = self.body_mass(&b)?;
            if let Some((shape, param, _)) = b.shape
                && b.tag == "transition"
                && b.fore_r > b.aft_r
                && shape != NoseShape::Conical
            {
                self.warn(
                    n,
                    "a boattail's drag and mass use the profile of a growing transition reversed",
                );
                let _ = param;
            }
            parts.push(BodyPart {
                name: b.label.clone(),
                x_m: b.x,
                length_m: b.length,
                fore_radius_m: b.fore_r,
                aft_radius_m: b.aft_r,
                wet_area_m2: wet,
                roughness_m: rough,
                shape: b.shape.map(|s| s.0),
                shape_parameter: b.shape.map_or(0.0, |s| s.1),
                sin_phi,
                overridden: cd_override.is_some(),
            });
            if let Some(cd) = cd_override {
                override_cd_area += cd * or_sref;
                if Self::flag(n, "overridesubcomponentscd") {
                    cd_overridden_nodes.push(n);
                }
            }
            // Children.
            let inner_r = b.aft_r.min(b.fore_r).max(0.0) - b.thickness.unwrap_or(0.0).min(b.aft_r);
            let mut ctx = ChildCtx {
                fins: &mut fins,
                lugs: &mut lugs,
                buttons: &mut buttons,
                recovery: &mut recovery,
                motor_aft: &mut motor_aft,
                motor: &mut motor,
                default_config: default_config.as_deref(),
                or_sref,
                override_cd_area: &mut override_cd_area,
                cd_override_ancestor: cd_override.is_some()
                    && Self::flag(n, "overridesubcomponentscd"),
            };
            if let Some(mm) = child(n, "motormount") {
                self.motor_mount(n, mm, b.x, b.length, inner_r.max(0.0), &mut ctx)?;
            }
            let kids = self.children(n, b.x, b.length, inner_r.max(0.0), b.aft_r, 1, &mut ctx)?;
            items.extend(kids);
            let items = self.overrides(n, b.x, items)?;
            stage_items.extend(items);
        }
        mass.extend(self.overrides(stage, 0.0, stage_items)?);
        let air = combine(&mass);
        if air.m <= 0.0 {
            return Err(self.value_err(stage, "the rocket has no mass"));
        }
        let _ = cd_overridden_nodes;

        // The estimator's model: nose, one diameter (and a transition), fins.
        let nose_b = &bodies[0];
        if nose_b.tag != "nosecone" {
            return Err(
                self.unsupported(nose_b.node, "the first body component must be a nose cone")
            );
        }
        let (shape, param, _) = nose_b.shape.unwrap_or((NoseShape::Ogive, 1.0, "ogive"));
        let d = 2.0 * nose_b.aft_r;
        let mut transition: Option<Transition> = None;
        let mut cur_r = nose_b.aft_r;
        let mut body_len = 0.0;
        let mut x_end = nose_b.x + nose_b.length;
        for b in &bodies[1..] {
            if (b.x - x_end).abs() > 1e-4 {
                return Err(self.unsupported(
                    b.node,
                    format!(
                        "starts at {:.4} m, not where the previous body component ends ({:.4} m)",
                        b.x, x_end
                    ),
                ));
            }
            // A step in diameter: only into the (one) transition.
            if (b.fore_r - cur_r).abs() > 1e-4 && !(b.tag == "transition" && transition.is_none()) {
                return Err(self.unsupported(
                    b.node,
                    format!(
                        "a step from {:.1} mm to {:.1} mm in diameter: the estimator's model holds one body diameter and one transition",
                        2e3 * cur_r,
                        2e3 * b.fore_r
                    ),
                ));
            }
            if b.tag == "transition" && (b.fore_r - b.aft_r).abs() > 1e-6 {
                if transition.is_some() {
                    return Err(self.unsupported(
                        b.node,
                        "a second transition: the estimator's model holds one",
                    ));
                }
                if let Some((s, _, name)) = b.shape
                    && s != NoseShape::Conical
                {
                    self.warn(b.node, format!("{name} transition: Barrowman's conical transition used for its normal force"));
                }
                if (b.fore_r - cur_r).abs() > 1e-4 {
                    self.warn(b.node, format!(
                        "fore diameter {:.1} mm differs from the body's {:.1} mm: the step's normal force ignored",
                        2e3 * b.fore_r, 2e3 * cur_r
                    ));
                }
                transition = Some(Transition {
                    position_m: b.x,
                    length_m: b.length,
                    fore_diameter_m: Some(2.0 * b.fore_r),
                    aft_diameter_m: 2.0 * b.aft_r,
                });
            }
            cur_r = b.aft_r;
            body_len += b.length;
            x_end = b.x + b.length;
        }
        if body_len <= 0.0 {
            return Err(self.unsupported(
                nose_b.node,
                "a nose cone alone: the rocket needs a body tube",
            ));
        }
        if let Some(b) = bodies[1..].iter().find(|b| b.tag == "bodytube")
            && (2.0 * b.fore_r - d).abs() > 1e-4
        {
            return Err(self.unsupported(b.node, format!(
                "diameter {:.1} mm differs from the nose cone's {:.1} mm: the estimator's model needs the nose cone at the body's diameter",
                2e3 * b.fore_r, 1e3 * d
            )));
        }

        // Fin sets: identical sets at one station merge (single fins spaced round the body).
        let mut sets: Vec<FinSet> = Vec::new();
        for f in fins {
            if let Some(s) = sets.iter_mut().find(|s| {
                (s.2 - f.2).abs() < 1e-6
                    && (s.1.area - f.1.area).abs() < 1e-9
                    && (s.1.span - f.1.span).abs() < 1e-7
                    && (s.1.root - f.1.root).abs() < 1e-7
                    && (s.4 - f.4).abs() < 1e-7
            }) {
                s.3 += f.3;
                let n = f.0;
                self.warn(n, "merged with the identical fin set at the same station");
            } else {
                sets.push(f);
            }
        }
        let main = sets
            .iter()
            .enumerate()
            .filter(|(_, s)| (3..=8).contains(&s.3))
            .max_by(|a, b| {
                let ka = f64::from(a.1.3) * a.1.1.span.powi(2);
                let kb = f64::from(b.1.3) * b.1.1.span.powi(2);
                ka.total_cmp(&kb)
            })
            .map(|(i, _)| i)
            .ok_or_else(|| {
                self.unsupported(stage, "no fin set of 3 to 8 fins: the estimator needs one")
            })?;
        let to_fins = |s: &FinSet| Fins {
            count: s.3.min(8),
            root_chord_m: s.1.root,
            tip_chord_m: s.1.tip,
            span_m: s.1.span,
            sweep_m: Some(s.1.sweep),
            sweep_angle_deg: None,
            position_m: s.2,
        };
        let main_fins = to_fins(&sets[main]);
        let extra: Vec<Fins> = sets
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != main)
            .map(|(_, s)| to_fins(s))
            .collect();
        for (i, s) in sets.iter().enumerate() {
            if s.3 > 8 {
                return Err(self.unsupported(s.0, format!("{} fins: at most 8", s.3)));
            }
            if i != main && s.3 < 3 {
                self.warn(
                    s.0,
                    format!("{} fins: Barrowman's N/2 factor used as for 3 or more", s.3),
                );
            }
        }
        let l_aero = bodies
            .iter()
            .map(|b| b.x + b.length)
            .chain(sets.iter().map(|s| s.2 + s.1.max_x))
            .fold(0.0, f64::max);
        let fin_parts: Vec<FinPart> = sets
            .iter()
            .map(|s| FinPart {
                name: label(s.0),
                count: s.3,
                area_m2: s.1.area,
                mac_m: s.1.mac,
                span_m: s.1.span,
                thickness_m: s.4,
                cos_le_sweep: s.1.cos_le,
                cross_section: s.6,
                roughness_m: s.5,
                overridden: s.7,
            })
            .collect();

        // Motor.
        let mut motor_spec_name: Option<(String, String)> = None;
        let motor_choice = match motor {
            None => {
                self.warnings.push(Warning {
                    component: "rocket".into(),
                    message: "the default motor configuration has no motor: no reference motor"
                        .into(),
                });
                None
            }
            Some((n, manufacturer, designation, delay)) => {
                // The curve the file was simulated with, by its digest; else by name.
                let catalog = Catalog::bundled();
                let digest = text(n, "digest").filter(|d| !d.is_empty());
                let by_digest = digest.and_then(|d| {
                    catalog
                        .motors()
                        .iter()
                        .find(|m| digest::openrocket_digest(m).eq_ignore_ascii_case(d))
                });
                let by_name = catalog.find(&designation, Some(&manufacturer)).ok();
                // The catalog motor flown: the digest's, else the name's.
                let flown = match (by_digest, by_name) {
                    (Some(d), _) => Some(d),
                    (None, Some(m)) => {
                        if let Some(d) = digest {
                            self.warn(n, format!(
                                "motor {manufacturer} {designation}: flown with our curve {}, not the one the file was simulated with (OpenRocket digest {}): results may differ from the file's",
                                m.source,
                                d.chars().take(32).collect::<String>()
                            ));
                        }
                        Some(m)
                    }
                    (None, None) => {
                        self.warn(n, format!(
                            "motor {manufacturer} {designation} is not in the catalog: no reference motor (give one with --motor)"
                        ));
                        None
                    }
                };
                // The rocket names it so that the catalog finds that very curve: the file's
                // name when it does, else the catalog's (`B6` of a file simulated with the
                // `B6-0` curve).
                motor_spec_name = flown.map(|f| match by_name {
                    Some(m) if m.source == f.source => (manufacturer.clone(), designation.clone()),
                    _ => (f.manufacturer.clone(), f.designation.clone()),
                });
                let file = flown.map(|f| f.source.clone());
                Some(MotorChoice {
                    manufacturer,
                    designation,
                    delay_s: delay,
                    in_catalog: file.is_some(),
                    digest_matched: by_digest.is_some(),
                    catalog_file: file,
                })
            }
        };
        let motor_aft_m = match motor_aft {
            Some((x, _)) => Some(x),
            None => {
                self.warnings.push(Warning {
                    component: "rocket".into(),
                    message: "no motor mount: the motor's aft end put at the body's aft end".into(),
                });
                None
            }
        };
        self.warnings.push(Warning {
            component: "rocket".into(),
            message: "fin stall angle 11° and body cross-flow Cd 0.42 assumed (the report's Table 1; OpenRocket files hold neither)".into(),
        });
        if (or_ref_r - nose_b.aft_r).abs() > 1e-6 {
            self.warnings.push(Warning {
                component: "rocket".into(),
                message: format!(
                    "OpenRocket's reference diameter is {:.1} mm; tipoff's is the nose cone's {:.1} mm (coefficients scale by the area ratio)",
                    2e3 * or_ref_r,
                    1e3 * d
                ),
            });
        }

        let mut rocket_out = Rocket::from_parts(
            name,
            Nose {
                shape,
                length_m: nose_b.length,
                diameter_m: d,
                shape_parameter: match shape {
                    NoseShape::PowerSeries | NoseShape::Haack | NoseShape::ParabolicSeries => {
                        Some(param)
                    }
                    _ => None,
                },
            },
            Body {
                length_m: body_len,
                diameter_m: d,
            },
            transition,
            main_fins,
            extra,
            MassSpec {
                airframe_mass_kg: air.m,
                airframe_cg_m: Some(air.x),
                airframe_inertia_kg_m2: Some(air.i.max(1e-12)),
                loaded_cg_m: None,
                loaded_inertia_kg_m2: None,
                motor_aft_m: motor_aft_m.map(|x| x.min(nose_b.length + body_len + 0.05)),
            },
            AeroSpec {
                drag: DragModel {
                    cd0: None,
                    base: None,
                    per_span_per_m: None,
                    buildup: Some(Buildup {
                        length_m: l_aero,
                        body: parts,
                        fins: fin_parts,
                        lugs,
                        buttons,
                        override_cd_area_m2: override_cd_area,
                    }),
                },
                stall_deg: 11.0,
                cutout_cd: 0.42,
            },
            motor_choice
                .as_ref()
                .zip(motor_spec_name)
                .map(|(m, (manufacturer, name))| MotorSpec {
                    name: Some(name),
                    manufacturer: Some(manufacturer),
                    delay_s: m.delay_s,
                    constant: None,
                }),
            Vec::new(),
        );
        rocket_out.recovery = self.recovery_for_sim(&recovery);
        rocket_out.motor_mount = self.mount;
        rocket_out.validate()?;
        rocket_out.resolve()?;
        Ok(Import {
            rocket: rocket_out,
            warnings: std::mem::take(&mut self.warnings),
            recovery,
            motor: motor_choice,
            openrocket_reference_area_m2: or_sref,
            format_version: version,
        })
    }

    /// The estimator's recovery devices (the landing work's): parachutes and streamers with an
    /// ejection, apogee or altitude event; the others listed as ignored.
    pub(crate) fn recovery_for_sim(
        &mut self,
        devices: &[RecoveryDevice],
    ) -> Vec<tipoff_estimator::rocket::RecoveryDevice> {
        use tipoff_estimator::rocket::{DeployEvent as E, RecoveryDevice as R, RecoveryKind};
        let mut out = Vec::new();
        for d in devices {
            let component = format!("{} '{}'", d.kind, d.name);
            let deploy = match d.deploy_event {
                DeployEvent::Ejection => E::Ejection,
                DeployEvent::Apogee => E::Apogee,
                DeployEvent::Altitude => E::Altitude,
                ref other => {
                    self.warnings.push(Warning {
                        component,
                        message: format!("deploy event {other:?}: not flown"),
                    });
                    continue;
                }
            };
            if d.deploy_delay_s != 0.0 {
                self.warnings.push(Warning {
                    component: component.clone(),
                    message: format!("deploy delay {} s ignored", d.deploy_delay_s),
                });
            }
            if out.len() >= tipoff_estimator::rocket::MAX_RECOVERY_DEVICES
                || !(d.cd > 0.0 && d.cd <= 3.0 && d.area_m2 > 0.0)
            {
                self.warnings.push(Warning {
                    component,
                    message: format!("Cd {} on {} m²: not flown", d.cd, d.area_m2),
                });
                continue;
            }
            let altitude = (deploy == E::Altitude).then_some(d.deploy_altitude_m.max(1.0));
            out.push(R {
                kind: if d.kind == "parachute" {
                    RecoveryKind::Parachute
                } else {
                    RecoveryKind::Streamer
                },
                cd: d.cd,
                area_m2: Some(d.area_m2),
                diameter_m: None,
                length_m: None,
                width_m: None,
                deploy,
                deploy_altitude_m: altitude,
            });
        }
        out
    }

    pub(crate) fn tick(&mut self, n: Node) -> Result<(), ImportError> {
        self.components += 1;
        if self.components > MAX_COMPONENTS {
            return Err(self.value_err(n, format!("more than {MAX_COMPONENTS} components")));
        }
        Ok(())
    }

    pub(crate) fn shape(&mut self, n: Node) -> Result<(NoseShape, f64, &'static str), ImportError> {
        let s = text(n, "shape").unwrap_or("ogive");
        let p = self.num(n, "shapeparameter")?;
        Ok(match s {
            "conical" => (NoseShape::Conical, 0.0, "conical"),
            "ogive" => {
                let p = p.unwrap_or(1.0);
                if p <= 1e-6 {
                    (NoseShape::Conical, 0.0, "conical")
                } else {
                    if (p - 1.0).abs() > 1e-6 {
                        self.warn(
                            n,
                            format!("secant ogive (parameter {p}): the tangent ogive used"),
                        );
                    }
                    (NoseShape::Ogive, p.clamp(0.0, 1.0), "ogive")
                }
            }
            "ellipsoid" => (NoseShape::Elliptical, 0.0, "ellipsoid"),
            "power" => {
                let p = p.unwrap_or(0.5);
                if !(p > 0.0 && p <= 1.0) {
                    return Err(
                        self.value_err(n, format!("power-series parameter {p} is not in (0, 1]"))
                    );
                }
                (NoseShape::PowerSeries, p, "power")
            }
            "parabolic" => {
                let p = p.unwrap_or(1.0);
                if !(0.0..=1.0).contains(&p) {
                    return Err(
                        self.value_err(n, format!("parabolic parameter {p} is not in [0, 1]"))
                    );
                }
                (NoseShape::ParabolicSeries, p, "parabolic")
            }
            "haack" => {
                let p = p.unwrap_or(0.0);
                if !(0.0..=2.0 / 3.0 + 1e-9).contains(&p) {
                    return Err(
                        self.value_err(n, format!("Haack parameter {p} is not in [0, 2/3]"))
                    );
                }
                (NoseShape::Haack, p.min(2.0 / 3.0), "haack")
            }
            other => {
                return Err(self.value_err(
                    child(n, "shape").unwrap_or(n),
                    format!(
                        "unknown shape '{}'",
                        other.chars().take(20).collect::<String>()
                    ),
                ));
            }
        })
    }

    /// `auto` radii: the previous body component's aft radius, else the next one's fore radius.
    pub(crate) fn resolve_radii(&self, b: &mut [BodyComp]) -> Result<(), ImportError> {
        let n = b.len();
        for _pass in 0..n + 1 {
            for c in b.iter_mut() {
                if let Radius::Value(v) = c.fore {
                    c.fore_r = v;
                }
                if let Radius::Value(v) = c.aft {
                    c.aft_r = v;
                }
            }
            let mut changed = false;
            for i in 0..n {
                let tube = b[i].tag == "bodytube";
                if b[i].fore == Radius::Auto {
                    let from_prev = if i > 0 {
                        known(&b[i - 1].aft, b[i - 1].aft_r)
                    } else {
                        None
                    };
                    let from_next = if tube && i + 1 < n {
                        known(&b[i + 1].fore, b[i + 1].fore_r)
                    } else {
                        None
                    };
                    if let Some(v) = from_prev.or(from_next) {
                        b[i].fore = Radius::Value(v);
                        if tube {
                            b[i].aft = Radius::Value(v);
                        }
                        changed = true;
                    }
                }
                if b[i].aft == Radius::Auto {
                    let from_next = if i + 1 < n {
                        known(&b[i + 1].fore, b[i + 1].fore_r)
                    } else {
                        None
                    };
                    let from_prev = if tube && i > 0 {
                        known(&b[i - 1].aft, b[i - 1].aft_r)
                    } else {
                        None
                    };
                    let v = if tube {
                        from_prev.or(from_next)
                    } else {
                        from_next
                    };
                    if let Some(v) = v {
                        b[i].aft = Radius::Value(v);
                        if tube {
                            b[i].fore = Radius::Value(v);
                        }
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        for c in b.iter() {
            if c.fore == Radius::Auto || c.aft == Radius::Auto {
                return Err(self.value_err(
                    c.node,
                    "an automatic radius with no neighbour to take it from",
                ));
            }
        }
        for c in b.iter_mut() {
            if let Radius::Value(v) = c.fore {
                c.fore_r = v;
            }
            if let Radius::Value(v) = c.aft {
                c.aft_r = v;
            }
        }
        Ok(())
    }

    /// The inner and attached components of a component at `px` of length `plen`, inner
    /// radius `inner_r` (for automatic outer radii) and outer radius `outer_r` (fin roots).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn children(
        &mut self,
        parent: Node<'a, 'i>,
        px: f64,
        plen: f64,
        inner_r: f64,
        outer_r: f64,
        depth: usize,
        ctx: &mut ChildCtx<'_, 'a, 'i>,
    ) -> Result<Vec<Mass>, ImportError> {
        if depth > MAX_DEPTH {
            return Err(
                self.value_err(parent, format!("components nested deeper than {MAX_DEPTH}"))
            );
        }
        let Some(subs) = child(parent, "subcomponents") else {
            return Ok(Vec::new());
        };
        let kids: Vec<Node<'a, 'i>> = subs.children().filter(|c| c.is_element()).collect();
        // Outer radius of inner tubes, for the centering rings' automatic inner radius.
        let mut tube_r = 0.0f64;
        for k in &kids {
            if k.has_tag_name("innertube")
                && let Some(Radius::Value(r)) = self.radius(*k, "outerradius")?
            {
                tube_r = tube_r.max(r);
            }
        }
        let mut out = Vec::new();
        let mut after = px;
        for k in kids {
            self.tick(k)?;
            let tag = k.tag_name().name();
            let mut items: Vec<Mass> = Vec::new();
            let len: f64;
            let x: f64;
            match tag {
                "trapezoidfinset" | "ellipticalfinset" | "freeformfinset" => {
                    let g = self.fin_geometry(k)?;
                    len = g.root;
                    x = self.front(k, px, plen, len, after)?;
                    let count =
                        self.count(k, "fincount", 0)?
                            .max(self.count(k, "instancecount", 1)?);
                    let t = self.len(k, "thickness")?;
                    let rho = self.density(k, "material", "bulk")?;
                    let rough = self.roughness(k);
                    let cs = match text(k, "crosssection").unwrap_or("square") {
                        "square" => CrossSection::Square,
                        "rounded" => CrossSection::Rounded,
                        "airfoil" => CrossSection::Airfoil,
                        other => {
                            return Err(self.value_err(
                                k,
                                format!(
                                    "unknown cross-section '{}'",
                                    other.chars().take(20).collect::<String>()
                                ),
                            ));
                        }
                    };
                    if let Some(c) = self.num(k, "cant")?
                        && c.abs() > 1e-9
                    {
                        self.warn(k, format!("cant {c}°: roll is not modelled (a 3DOF), the fins taken as uncanted"));
                    }
                    if self.num(k, "filletradius")?.unwrap_or(0.0) > 0.0 {
                        self.warn(k, "fillets ignored (mass and drag)");
                    }
                    if let Some(ro) = self.num(k, "radiusoffset")?
                        && ro.abs() > 1e-9
                    {
                        self.warn(
                            k,
                            format!("radius offset {ro} m ignored: roots on the body"),
                        );
                    }
                    if !g.exact_trapezoid {
                        self.warn(k, format!(
                            "{}: Barrowman on the trapezoid of the same span ({:.1} mm), area ({:.0} mm²), root chord and mean-aerodynamic-chord position",
                            tag, g.span * 1e3, g.area * 1e6
                        ));
                    }
                    let nfin = f64::from(count);
                    let m = rho * g.area * t * nfin;
                    let ry = outer_r + g.centroid_y;
                    items.push(Mass {
                        m,
                        x: x + g.centroid_x,
                        i: m * (ry * ry / 2.0 + g.root * g.root / 12.0),
                    });
                    let th = self.opt_len(k, "tabheight")?;
                    let tl = self.opt_len(k, "tablength")?;
                    if th > 0.0 && tl > 0.0 {
                        let mt = rho * th * tl * t * nfin;
                        items.push(Mass {
                            m: mt,
                            x: x + g.root / 2.0,
                            i: 0.0,
                        });
                        self.warn(k, "fin tabs: their mass at mid-root");
                    }
                    let overridden =
                        ctx.cd_override_ancestor || self.num(k, "overridecd")?.is_some();
                    if let Some(cd) = self.num(k, "overridecd")? {
                        *ctx.override_cd_area += cd * ctx.or_sref;
                    }
                    ctx.fins.push((k, g, x, count, t, rough, cs, overridden));
                }
                "tubefinset" => {
                    return Err(self.unsupported(
                        k,
                        "tube fins are not modelled (Barrowman has no tube-fin normal force)",
                    ));
                }
                "podset" | "parallelstage" => {
                    return Err(self.unsupported(
                        k,
                        "pods and parallel boosters cannot be flown by a single-stage 3DOF",
                    ));
                }
                "launchlug" => {
                    len = self.len(k, "length")?;
                    x = self.front(k, px, plen, len, after)?;
                    let r = self.len(k, "radius")?;
                    let t = self.len(k, "thickness")?.min(r);
                    let count = self.count(k, "instancecount", 1)?;
                    let sep = self.num(k, "instanceseparation")?.unwrap_or(0.0);
                    let rho = self.density(k, "material", "bulk")?;
                    let rough = self.roughness(k);
                    let v = PI * (r * r - (r - t).powi(2)) * len;
                    for j in 0..count {
                        let xc = x + len / 2.0 + f64::from(j) * sep;
                        let ry = outer_r + r;
                        items.push(Mass {
                            m: rho * v,
                            x: xc,
                            i: rho * v * (len * len / 12.0 + ry * ry / 2.0),
                        });
                    }
                    if !ctx.cd_override_ancestor && self.num(k, "overridecd")?.is_none() {
                        ctx.lugs.push(LugPart {
                            name: label(k),
                            count,
                            length_m: len,
                            outer_radius_m: r,
                            inner_radius_m: r - t,
                            roughness_m: rough,
                        });
                    }
                }
                "railbutton" => {
                    let od = self.len(k, "outerdiameter")?;
                    let id = self.len(k, "innerdiameter")?.min(od);
                    let h = self.len(k, "height")?;
                    let bh = self.opt_len(k, "baseheight")?;
                    let fh = self.opt_len(k, "flangeheight")?;
                    let ih = (h - bh - fh).max(0.0);
                    len = od;
                    x = self.front(k, px, plen, len, after)?;
                    let count = self.count(k, "instancecount", 1)?;
                    let sep = self.num(k, "instanceseparation")?.unwrap_or(0.0);
                    let rho = self.density(k, "material", "bulk")?;
                    let v = PI / 4.0 * (od * od * (bh + fh) + id * id * ih);
                    let mut xs = Vec::new();
                    for j in 0..count {
                        let xc = x + od / 2.0 + f64::from(j) * sep;
                        xs.push(xc);
                        items.push(Mass {
                            m: rho * v,
                            x: xc,
                            i: 0.0,
                        });
                    }
                    if !ctx.cd_override_ancestor && self.num(k, "overridecd")?.is_none() {
                        ctx.buttons.push(ButtonPart {
                            name: label(k),
                            x_m: xs,
                            height_m: h,
                            outer_diameter_m: od,
                            inner_diameter_m: id,
                            inner_height_m: ih,
                        });
                    }
                }
                "innertube" | "tubecoupler" | "bodytube" => {
                    if tag == "bodytube" {
                        return Err(
                            self.unsupported(k, "a body tube inside a component: not supported")
                        );
                    }
                    len = self.len(k, "length")?;
                    x = self.front(k, px, plen, len, after)?;
                    let ro = match self.radius(k, "outerradius")? {
                        Some(Radius::Value(v)) => v,
                        _ => inner_r,
                    };
                    let t = self.len(k, "thickness")?.min(ro);
                    if tag == "innertube" {
                        let cluster = text(k, "clusterconfiguration").unwrap_or("single");
                        if cluster != "single" {
                            return Err(self.unsupported(
                                k,
                                format!(
                                    "motor cluster '{}': a single-motor 3DOF cannot fly it",
                                    cluster.chars().take(20).collect::<String>()
                                ),
                            ));
                        }
                    }
                    let rho = self.density(k, "material", "bulk")?;
                    let v = PI * (ro * ro - (ro - t).powi(2)) * len;
                    items.push(Mass {
                        m: rho * v,
                        x: x + len / 2.0,
                        i: rho * v * ((ro * ro + (ro - t).powi(2)) / 4.0 + len * len / 12.0),
                    });
                    if let Some(mm) = child(k, "motormount") {
                        self.motor_mount(k, mm, x, len, (ro - t).max(0.0), ctx)?;
                    }
                    let kids = self.children(k, x, len, (ro - t).max(0.0), ro, depth + 1, ctx)?;
                    items.extend(kids);
                }
                "centeringring" | "bulkhead" | "engineblock" => {
                    len = self.len(k, "length")?;
                    x = self.front(k, px, plen, len, after)?;
                    let ro = match self.radius(k, "outerradius")? {
                        Some(Radius::Value(v)) => v,
                        _ => inner_r,
                    };
                    let ri = match tag {
                        "bulkhead" => 0.0,
                        "engineblock" => (ro - self.len(k, "thickness")?).max(0.0),
                        _ => match self.radius(k, "innerradius")? {
                            Some(Radius::Value(v)) => v.min(ro),
                            _ => tube_r.min(ro),
                        },
                    };
                    let count = self.count(k, "instancecount", 1)?;
                    let sep = self.num(k, "instanceseparation")?.unwrap_or(0.0);
                    let rho = self.density(k, "material", "bulk")?;
                    let v = PI * (ro * ro - ri * ri) * len;
                    for j in 0..count {
                        items.push(Mass {
                            m: rho * v,
                            x: x + len / 2.0 + f64::from(j) * sep,
                            i: rho * v * ((ro * ro + ri * ri) / 4.0 + len * len / 12.0),
                        });
                    }
                }
                "masscomponent" | "shockcord" | "parachute" | "streamer" => {
                    len = self.opt_len(k, "packedlength")?;
                    x = self.front(k, px, plen, len, after)?;
                    let xc = x + len / 2.0;
                    let m = match tag {
                        "masscomponent" => self.len(k, "mass")?,
                        "shockcord" => {
                            self.opt_len(k, "cordlength")? * self.density(k, "material", "line")?
                        }
                        "parachute" => {
                            let dia = self.len(k, "diameter")?;
                            let lines = f64::from(
                                self.num(k, "linecount")?.unwrap_or(0.0).clamp(0.0, 64.0) as u32,
                            );
                            let ll = self.opt_len(k, "linelength")?;
                            let canopy =
                                PI * dia * dia / 4.0 * self.density(k, "material", "surface")?;
                            let ld = if lines > 0.0 {
                                self.density(k, "linematerial", "line")?
                            } else {
                                0.0
                            };
                            let cd = self.recovery_cd(k, 0.8)?;
                            let dev =
                                self.deploy(k, "parachute", cd, PI * dia * dia / 4.0, Some(dia))?;
                            ctx.recovery.push(dev);
                            canopy + lines * ll * ld
                        }
                        _ => {
                            let sl = self.len(k, "striplength")?;
                            let sw = self.len(k, "stripwidth")?;
                            let cd = match text(k, "cd") {
                                Some("auto") | None => {
                                    self.warn(k, "automatic streamer Cd: 0.6 used");
                                    0.6
                                }
                                Some(_) => self.req(k, "cd")?,
                            };
                            let dev = self.deploy(k, "streamer", cd, sl * sw, None)?;
                            ctx.recovery.push(dev);
                            sl * sw * self.density(k, "material", "surface")?
                        }
                    };
                    let pr = match self.radius(k, "packedradius")? {
                        Some(Radius::Value(v)) => v,
                        Some(Radius::Auto) => inner_r,
                        None => 0.0,
                    };
                    items.push(Mass {
                        m,
                        x: xc,
                        i: m * (3.0 * pr * pr + len * len) / 12.0,
                    });
                }
                "name" | "id" => continue,
                _ => {
                    self.warn(k, "unknown component: ignored (no mass, no drag)");
                    continue;
                }
            }
            let items = self.overrides(k, x, items)?;
            out.extend(items);
            after = x + len;
        }
        Ok(out)
    }

    pub(crate) fn recovery_cd(&self, k: Node, auto: f64) -> Result<f64, ImportError> {
        match text(k, "cd") {
            Some("auto") | None => Ok(auto),
            Some(_) => {
                let v = self.req(k, "cd")?;
                if !(0.0..=10.0).contains(&v) {
                    return Err(self.value_err(k, format!("cd {v} is out of [0, 10]")));
                }
                Ok(v)
            }
        }
    }

    pub(crate) fn deploy(
        &self,
        k: Node,
        kind: &'static str,
        cd: f64,
        area: f64,
        dia: Option<f64>,
    ) -> Result<RecoveryDevice, ImportError> {
        let ev = match text(k, "deployevent").unwrap_or("ejection") {
            "ejection" => DeployEvent::Ejection,
            "apogee" => DeployEvent::Apogee,
            "altitude" => DeployEvent::Altitude,
            "launch" => DeployEvent::Launch,
            "lowerstageseparation" => DeployEvent::LowerStageSeparation,
            "never" => DeployEvent::Never,
            other => {
                return Err(self.value_err(
                    k,
                    format!(
                        "unknown deploy event '{}'",
                        other.chars().take(20).collect::<String>()
                    ),
                ));
            }
        };
        Ok(RecoveryDevice {
            name: text(k, "name").unwrap_or("").chars().take(80).collect(),
            kind,
            cd,
            area_m2: area,
            diameter_m: dia,
            deploy_event: ev,
            deploy_altitude_m: self.num(k, "deployaltitude")?.unwrap_or(0.0),
            deploy_delay_s: self.num(k, "deploydelay")?.unwrap_or(0.0),
        })
    }

    pub(crate) fn motor_mount(
        &mut self,
        k: Node<'a, 'i>,
        mm: Node<'a, 'i>,
        x: f64,
        len: f64,
        inner_r: f64,
        ctx: &mut ChildCtx<'_, 'a, 'i>,
    ) -> Result<(), ImportError> {
        let motors: Vec<Node> = mm.children().filter(|c| c.has_tag_name("motor")).collect();
        let chosen = match ctx.default_config {
            Some(id) => motors.iter().find(|m| m.attribute("configid") == Some(id)),
            None => motors.first(),
        };
        let overhang = self.num(mm, "overhang")?.unwrap_or(0.0);
        // The tube's bore and length, and the overhang OpenRocket allows the motor.
        if (chosen.is_some() || self.mount.is_none()) && inner_r > 0.0 && len > 0.0 {
            self.mount = Some(tipoff_estimator::rocket::MotorMount {
                diameter_m: 2.0 * inner_r,
                length_m: len,
                overhang_m: overhang.max(0.0),
            });
        }
        let Some(m) = chosen else {
            return Ok(());
        };
        if ctx.motor.is_some() {
            return Err(self.unsupported(
                k,
                "a second motor mount with a motor: a single-motor 3DOF cannot fly it",
            ));
        }
        *ctx.motor_aft = Some((x + len + overhang, k));
        let manufacturer: String = text(*m, "manufacturer")
            .unwrap_or("")
            .chars()
            .take(60)
            .collect();
        let designation: String = text(*m, "designation")
            .unwrap_or("")
            .chars()
            .take(60)
            .collect();
        if designation.is_empty() {
            return Err(self.value_err(*m, "the motor has no <designation>"));
        }
        let delay = match text(*m, "delay") {
            Some("none") | None => None,
            Some(_) => Some(self.req(*m, "delay")?),
        };
        *ctx.motor = Some((*m, manufacturer, designation, delay));
        Ok(())
    }
}

fn known(r: &Radius, _v: f64) -> Option<f64> {
    match r {
        Radius::Value(v) => Some(*v),
        Radius::Auto => None,
    }
}

/// What the walk over inner components collects.
pub(crate) struct ChildCtx<'c, 'a, 'i> {
    pub(crate) fins: &'c mut Vec<FinSet<'a, 'i>>,
    pub(crate) lugs: &'c mut Vec<LugPart>,
    pub(crate) buttons: &'c mut Vec<ButtonPart>,
    pub(crate) recovery: &'c mut Vec<RecoveryDevice>,
    pub(crate) motor_aft: &'c mut Option<(f64, Node<'a, 'i>)>,
    pub(crate) motor: &'c mut Option<(Node<'a, 'i>, String, String, Option<f64>)>,
    pub(crate) default_config: Option<&'c str>,
    pub(crate) or_sref: f64,
    pub(crate) override_cd_area: &'c mut f64,
    pub(crate) cd_override_ancestor: bool,
}
