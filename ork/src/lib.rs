//! # tipoff-ork
//!
//! OpenRocket `.ork` import: the bytes of a file in, the estimator's [`Rocket`] and a list of
//! everything approximated or ignored (by component name) out. No I/O: the caller reads the
//! file (the node's CLI, a flight card from the network).
//!
//! - **Container** ([`container`]): plain XML, gzip, or zip with an entry named `*.ork`, each
//!   decompressed in memory with a bound on its size; the XML parser refuses DTDs (so no entity
//!   expansion) and stops at [`MAX_XML_NODES`] nodes.
//! - **Tree**: `<openrocket version="1.0"…"1.10">` → `<rocket>` → one `<stage>` → nose cone,
//!   body tubes and transitions, each with its inner and attached components. Axial positions by
//!   every method (top, middle, bottom, after, absolute, and the legacy `<position>`), `auto`
//!   radii recomputed from the neighbours (the cached number can be stale).
//! - **Mass**: every component from its material (bulk kg/m³, surface kg/m², line kg/m) or its
//!   given mass, with mass and CG overrides (and their subcomponent flags); the motor is left
//!   out (the estimator adds the one flown) and its aft end is the mount's plus the overhang.
//! - **Aerodynamics**: Barrowman through the estimator's model (freeform and elliptical fins as
//!   the trapezoid of the same span, area, root chord and mean-aerodynamic-chord position), and
//!   the drag buildup of [`tipoff_estimator::drag`] filled from the real geometry.
//! - **Refused**, with the component named: several stages, pods, parallel boosters, tube fins,
//!   motor clusters, flipped nose cones, body diameters the estimator's model cannot hold.

pub mod container;
pub mod digest;
pub mod stored;

mod aero;
mod mass;
mod tree;

use std::fmt;

use roxmltree::{Document, ParsingOptions};
use serde::Serialize;
use tipoff_estimator::rocket::Rocket;

use tree::Parser;
pub(crate) use tree::{child, text};

/// Most XML nodes accepted (elements, text, attributes count once each in roxmltree).
pub const MAX_XML_NODES: u32 = 2_000_000;
/// Most components in the rocket tree.
pub(crate) const MAX_COMPONENTS: usize = 2_000;
/// Most points of a freeform fin.
pub(crate) const MAX_FIN_POINTS: usize = 1_000;
/// Deepest component nesting.
pub(crate) const MAX_DEPTH: usize = 16;

/// Why a file was not imported.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// Past a size bound.
    #[error("{what} is larger than the limit of {limit_bytes} bytes")]
    TooLarge {
        /// What was too large.
        what: &'static str,
        /// The bound.
        limit_bytes: usize,
    },
    /// The gzip or zip container.
    #[error("{message}")]
    Container {
        /// What is wrong.
        message: String,
    },
    /// Not well-formed XML, a DTD, too many nodes.
    #[error("XML line {line}: {message}")]
    Xml {
        /// Line (1-based).
        line: u32,
        /// The parser's message.
        message: String,
    },
    /// A malformed or missing value.
    #[error("{path} (line {line}): {message}")]
    Value {
        /// Element path, components by name.
        path: String,
        /// Line (1-based).
        line: u32,
        /// What is wrong.
        message: String,
    },
    /// Something a single-stage 3DOF cannot fly.
    #[error("{component} (line {line}): {message}")]
    Unsupported {
        /// The component, by kind and name.
        component: String,
        /// Line (1-based).
        line: u32,
        /// Why.
        message: String,
    },
    /// The rocket built does not validate.
    #[error("the imported rocket is not valid: {0}")]
    Rocket(#[from] tipoff_estimator::Error),
}

/// Something approximated or ignored.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// The component, by kind and name (or `rocket`).
    pub component: String,
    /// What was done.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.component, self.message)
    }
}

/// When a recovery device opens.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeployEvent {
    /// At the motor's ejection charge.
    Ejection,
    /// At apogee.
    Apogee,
    /// At an altitude on the way down.
    Altitude,
    /// At launch.
    Launch,
    /// When a lower stage separates.
    LowerStageSeparation,
    /// Never.
    Never,
}

/// A parachute or streamer, as the file gives it (for the landing work).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecoveryDevice {
    /// Component name.
    pub name: String,
    /// `parachute` or `streamer`.
    pub kind: &'static str,
    /// Drag coefficient (on `area_m2`).
    pub cd: f64,
    /// Reference area: the canopy's `π d²/4` or the strip's length × width (m²).
    pub area_m2: f64,
    /// Canopy diameter (m), parachutes.
    pub diameter_m: Option<f64>,
    /// Deploy event.
    pub deploy_event: DeployEvent,
    /// Deploy altitude (m above the pad) for [`DeployEvent::Altitude`].
    pub deploy_altitude_m: f64,
    /// Delay after the event (s).
    pub deploy_delay_s: f64,
}

/// The default motor configuration's motor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotorChoice {
    /// Manufacturer.
    pub manufacturer: String,
    /// Designation, e.g. `C6`.
    pub designation: String,
    /// Ejection delay (s); `None` when plugged.
    pub delay_s: Option<f64>,
    /// Whether our catalog has it (else the rocket has no reference motor).
    pub in_catalog: bool,
    /// The catalog's data file flown for it, when in the catalog.
    pub catalog_file: Option<String>,
    /// Whether that file's curve is the one the .ork was simulated with (its OpenRocket
    /// digest, [`digest::openrocket_digest`], equals the file's `<digest>`); `false` when the
    /// file gives none or the catalog has the motor by name only.
    pub digest_matched: bool,
}

/// An imported rocket.
#[derive(Debug, Clone, Serialize)]
pub struct Import {
    /// The rocket as tipoff sees it.
    pub rocket: Rocket,
    /// Everything approximated or ignored.
    pub warnings: Vec<Warning>,
    /// Parachutes and streamers.
    pub recovery: Vec<RecoveryDevice>,
    /// The default configuration's motor.
    pub motor: Option<MotorChoice>,
    /// OpenRocket's reference area (m²), which its stored coefficients use.
    pub openrocket_reference_area_m2: f64,
    /// The file's format version.
    pub format_version: String,
}

/// Whether `bytes` look like an .ork file (zip, gzip, or XML with an `<openrocket` root).
pub fn looks_like_ork(bytes: &[u8]) -> bool {
    if bytes.starts_with(&[0x1f, 0x8b]) || bytes.starts_with(b"PK\x03\x04") {
        return true;
    }
    let head = &bytes[..bytes.len().min(512)];
    String::from_utf8_lossy(head).contains("<openrocket")
}

/// Imports an .ork file's bytes with its default motor configuration. `file_name` names the
/// rocket when the file has no name.
pub fn import(bytes: &[u8], file_name: &str) -> Result<Import, ImportError> {
    import_config(bytes, file_name, None)
}

/// [`import`] with the motor configuration `config_id` (none: the file's default).
pub fn import_config(
    bytes: &[u8],
    file_name: &str,
    config_id: Option<&str>,
) -> Result<Import, ImportError> {
    let text = container::xml_text(bytes)?;
    let doc = Document::parse_with_options(
        &text,
        ParsingOptions {
            allow_dtd: false,
            nodes_limit: MAX_XML_NODES,
        },
    )
    .map_err(|e| ImportError::Xml {
        line: e.pos().row,
        message: e.to_string(),
    })?;
    let mut p = Parser {
        doc: &doc,
        warnings: Vec::new(),
        components: 0,
        config_id,
        mount: None,
    };
    p.run(file_name)
}

#[cfg(test)]
mod tests;
