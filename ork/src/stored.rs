//! The simulations an .ork file stores with OpenRocket's results: launch conditions, the
//! summary OpenRocket writes in `<flightdata>`, the flight events, and the ground hit from the
//! last data row. For validation against OpenRocket (the examples of `tipoff-ork`); a rocket's
//! import does not need them.
//!
//! The same hostile-input bounds as the import apply (the container's size bounds, no DTD, at
//! most [`MAX_XML_NODES`] nodes); malformed numbers are named by simulation, element and line.
//! A stored value OpenRocket wrote as `NaN` is read as "not stored" (`None`).

use roxmltree::{Document, Node, ParsingOptions};
use serde::Serialize;
use tipoff_estimator::atmosphere::Site;
use tipoff_estimator::sim::{Launch, WindProfile, wind_cross_plane_mps, wind_in_plane_mps};

use crate::{ImportError, MAX_XML_NODES, child, container, text};

/// Most stored simulations read.
pub const MAX_SIMULATIONS: usize = 200;
/// Most events read per simulation.
const MAX_EVENTS: usize = 200;

/// One stored simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredSimulation {
    /// Its name (`Simulation 1`).
    pub name: String,
    /// The motor configuration flown (`<configid>`), for [`crate::import_config`].
    pub config_id: Option<String>,
    /// Whether it runs simulation extensions or scripts (our 3DOF flies none of them).
    pub uses_extensions: bool,
    /// Launch conditions.
    pub conditions: StoredConditions,
    /// OpenRocket's results, when the file stores them.
    pub flight: Option<StoredFlight>,
}

/// The launch conditions of a stored simulation (`<conditions>`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredConditions {
    /// Launch rod length (m).
    pub rod_length_m: f64,
    /// Rod angle from vertical (deg).
    pub rod_angle_deg: f64,
    /// Rod direction, the azimuth it leans to (deg clockwise from north).
    pub rod_direction_deg: f64,
    /// Whether OpenRocket turns the rod into the wind (then the rod leans upwind).
    pub launch_into_wind: bool,
    /// Mean wind speed (m/s).
    pub wind_mean_mps: f64,
    /// Turbulence intensity: the standard deviation of the wind speed over its mean.
    pub wind_turbulence: f64,
    /// Where the wind blows from (deg clockwise from north; the file stores radians).
    pub wind_from_deg: f64,
    /// Launch site altitude above sea level (m).
    pub launch_altitude_m: f64,
}

impl StoredConditions {
    /// The compass azimuth the rod leans to (deg): upwind (the wind's "from") when OpenRocket
    /// launches into the wind, else the stored rod direction.
    pub fn rod_azimuth_deg(&self) -> f64 {
        if self.launch_into_wind {
            self.wind_from_deg
        } else {
            self.rod_direction_deg
        }
    }

    /// The launch of these conditions for our 3DOF, with the motor's `ejection_delay_s`: +x
    /// along the rod's azimuth when the rod is tilted, else along the wind's heading (so the
    /// launch plane holds the whole wind); the mean wind uniform with height (OpenRocket's
    /// "Average" model), no airframe or thrust errors, a standard day at the site's altitude.
    pub fn launch(&self, ejection_delay_s: Option<f64>) -> Launch {
        let azimuth = if self.rod_angle_deg.abs() > 1e-9 {
            self.rod_azimuth_deg()
        } else {
            (self.wind_from_deg + 180.0).rem_euclid(360.0)
        };
        Launch {
            launcher_m: self.rod_length_m,
            tilt_rad: self.rod_angle_deg.to_radians(),
            wind_mps: wind_in_plane_mps(self.wind_mean_mps, self.wind_from_deg, azimuth),
            airframe_error_rad: 0.0,
            thrust_misalignment_rad: 0.0,
            site: Site {
                elevation_m: self.launch_altitude_m.max(0.0),
                ..Site::default()
            },
            wind_cross_mps: wind_cross_plane_mps(self.wind_mean_mps, self.wind_from_deg, azimuth),
            wind_profile: WindProfile::Uniform,
            tilt_azimuth_deg: azimuth,
            ejection_delay_s,
        }
    }
}

/// An event OpenRocket logged (`launch`, `burnout`, `apogee`, `recoverydevicedeployment`,
/// `groundhit`, …).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredEvent {
    /// Its type, as in the file.
    pub kind: String,
    /// Time after launch (s).
    pub time_s: f64,
}

/// The ground hit, from the last data row of the flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StoredLanding {
    /// Time (s).
    pub time_s: f64,
    /// East of the launch point (m).
    pub east_m: f64,
    /// North of the launch point (m).
    pub north_m: f64,
    /// Horizontal distance from the launch point (m).
    pub distance_m: f64,
    /// Vertical velocity at the ground hit (m/s, negative down).
    pub vertical_velocity_mps: f64,
}

/// OpenRocket's results of one stored simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredFlight {
    /// Apogee (m).
    pub max_altitude_m: Option<f64>,
    /// Time to apogee (s).
    pub time_to_apogee_s: Option<f64>,
    /// Flight time, launch to ground hit (s).
    pub flight_time_s: Option<f64>,
    /// Total (ground-frame) speed at the ground hit (m/s).
    pub ground_hit_velocity_mps: Option<f64>,
    /// Speed leaving the rod (m/s).
    pub launch_rod_velocity_mps: Option<f64>,
    /// Speed at the first deployment (m/s).
    pub deployment_velocity_mps: Option<f64>,
    /// The events, in the order stored.
    pub events: Vec<StoredEvent>,
    /// The ground hit, when the last data row is on the ground (altitude ≤ 0.5 m after a
    /// `groundhit` event).
    pub landing: Option<StoredLanding>,
    /// East and north of the launch point at apogee (m): the data row nearest the `apogee`
    /// event.
    pub apogee_east_north_m: Option<(f64, f64)>,
}

impl StoredFlight {
    /// The time of the first event of `kind`, if logged.
    pub fn event_time_s(&self, kind: &str) -> Option<f64> {
        self.events
            .iter()
            .find(|e| e.kind == kind)
            .map(|e| e.time_s)
    }
}

/// Reads the stored simulations of an .ork file's bytes (zip, gzip or plain XML).
pub fn simulations(bytes: &[u8]) -> Result<Vec<StoredSimulation>, ImportError> {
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
    let reader = Reader { doc: &doc };
    let Some(sims) = doc
        .root_element()
        .children()
        .find(|c| c.has_tag_name("simulations"))
    else {
        return Ok(Vec::new());
    };
    sims.children()
        .filter(|c| c.has_tag_name("simulation"))
        .take(MAX_SIMULATIONS)
        .map(|s| reader.simulation(s))
        .collect()
}

struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
}

impl Reader<'_, '_> {
    fn err(&self, sim: &str, n: Node, message: String) -> ImportError {
        ImportError::Value {
            path: format!("simulation '{sim}'/{}", n.tag_name().name()),
            line: self.doc.text_pos_at(n.range().start).row,
            message,
        }
    }

    /// A number, `NaN` read as `None`.
    fn number(&self, sim: &str, n: Node, s: &str) -> Result<Option<f64>, ImportError> {
        let v: f64 = s.trim().parse().map_err(|_| {
            self.err(
                sim,
                n,
                format!(
                    "'{}' is not a number",
                    s.chars().take(40).collect::<String>()
                ),
            )
        })?;
        if v.is_nan() {
            return Ok(None);
        }
        if !v.is_finite() {
            return Err(self.err(sim, n, format!("{s} is not a finite number")));
        }
        Ok(Some(v))
    }

    /// A required finite number child of `<conditions>`, or `default` when absent.
    fn condition(
        &self,
        sim: &str,
        cond: Node,
        tag: &str,
        default: f64,
    ) -> Result<f64, ImportError> {
        match child(cond, tag) {
            None => Ok(default),
            Some(c) => self
                .number(sim, c, c.text().unwrap_or(""))?
                .ok_or_else(|| self.err(sim, c, "NaN is not a launch condition".into())),
        }
    }

    fn attribute(&self, sim: &str, n: Node, name: &str) -> Result<Option<f64>, ImportError> {
        match n.attribute(name) {
            None => Ok(None),
            Some(s) => self
                .number(sim, n, s)
                .map_err(|_| self.err(sim, n, format!("{name}=\"{s:.40}\" is not a number"))),
        }
    }

    fn simulation(&self, s: Node) -> Result<StoredSimulation, ImportError> {
        let name: String = text(s, "name")
            .unwrap_or("")
            .chars()
            .filter(|c| !c.is_control())
            .take(80)
            .collect();
        let uses_extensions = s
            .descendants()
            .any(|n| n.has_tag_name("extension") || n.has_tag_name("listener"));
        let cond = child(s, "conditions")
            .ok_or_else(|| self.err(&name, s, "<conditions> is missing".into()))?;
        let config_id = text(cond, "configid")
            .filter(|t| !t.is_empty())
            .map(|t| t.chars().take(80).collect());
        let c = |tag: &str, default: f64| self.condition(&name, cond, tag, default);
        let conditions = StoredConditions {
            rod_length_m: c("launchrodlength", 1.0)?,
            rod_angle_deg: c("launchrodangle", 0.0)?,
            rod_direction_deg: c("launchroddirection", 0.0)?,
            launch_into_wind: text(cond, "launchintowind") == Some("true"),
            wind_mean_mps: c("windaverage", 0.0)?,
            wind_turbulence: c("windturbulence", 0.0)?,
            wind_from_deg: c("winddirection", 0.0)?.to_degrees().rem_euclid(360.0),
            launch_altitude_m: c("launchaltitude", 0.0)?,
        };
        let flight = match child(s, "flightdata") {
            None => None,
            Some(fd) => Some(self.flight(&name, fd)?),
        };
        Ok(StoredSimulation {
            name,
            config_id,
            uses_extensions,
            conditions,
            flight,
        })
    }

    fn flight(&self, sim: &str, fd: Node) -> Result<StoredFlight, ImportError> {
        let a = |name: &str| self.attribute(sim, fd, name);
        let mut flight = StoredFlight {
            max_altitude_m: a("maxaltitude")?,
            time_to_apogee_s: a("timetoapogee")?,
            flight_time_s: a("flighttime")?,
            ground_hit_velocity_mps: a("groundhitvelocity")?,
            launch_rod_velocity_mps: a("launchrodvelocity")?,
            deployment_velocity_mps: a("deploymentvelocity")?,
            events: Vec::new(),
            landing: None,
            apogee_east_north_m: None,
        };
        // The sustainer's branch: the first one.
        let Some(branch) = child(fd, "databranch") else {
            return Ok(flight);
        };
        for e in branch
            .children()
            .filter(|e| e.has_tag_name("event"))
            .take(MAX_EVENTS)
        {
            if let (Some(kind), Some(time_s)) =
                (e.attribute("type"), self.attribute(sim, e, "time")?)
            {
                flight.events.push(StoredEvent {
                    kind: kind.chars().take(40).collect(),
                    time_s,
                });
            }
        }
        let types: Vec<&str> = branch.attribute("types").unwrap_or("").split(',').collect();
        let col = |t: &str| types.iter().position(|c| c.trim() == t);
        let datapoints = || branch.children().filter(|c| c.has_tag_name("datapoint"));
        let last = datapoints().next_back();
        if let (Some(apogee), Some(ct), Some(ce), Some(cn)) = (
            flight.event_time_s("apogee"),
            col("Time"),
            col("Position East of launch"),
            col("Position North of launch"),
        ) {
            let mut best: Option<(f64, Node)> = None;
            for row in datapoints() {
                let t = row.text().unwrap_or("").split(',').nth(ct).unwrap_or("");
                if let Some(t) = self.number(sim, row, t)?
                    && best.is_none_or(|(b, _)| (t - apogee).abs() < (b - apogee).abs())
                {
                    best = Some((t, row));
                }
            }
            if let Some((_, row)) = best {
                let values: Vec<&str> = row.text().unwrap_or("").split(',').collect();
                let get = |i: usize| values.get(i).copied().unwrap_or("NaN");
                if let (Some(e), Some(n)) = (
                    self.number(sim, row, get(ce))?,
                    self.number(sim, row, get(cn))?,
                ) {
                    flight.apogee_east_north_m = Some((e, n));
                }
            }
        }
        if let (Some(row), Some(ground_hit)) = (last, flight.event_time_s("groundhit")) {
            let values: Vec<&str> = row.text().unwrap_or("").split(',').collect();
            let value = |column: Option<usize>| -> Result<Option<f64>, ImportError> {
                match column.and_then(|i| values.get(i)) {
                    Some(v) => self.number(sim, row, v),
                    None => Ok(None),
                }
            };
            let (time, altitude, east, north, distance, vz) = (
                value(col("Time"))?,
                value(col("Altitude"))?,
                value(col("Position East of launch"))?,
                value(col("Position North of launch"))?,
                value(col("Lateral distance"))?,
                value(col("Vertical velocity"))?,
            );
            if let (Some(time_s), Some(alt), Some(east_m), Some(north_m), Some(vz)) =
                (time, altitude, east, north, vz)
                && alt.abs() <= 0.5
                && time_s >= ground_hit - 1e-3
            {
                flight.landing = Some(StoredLanding {
                    time_s,
                    east_m,
                    north_m,
                    distance_m: distance.unwrap_or_else(|| east_m.hypot(north_m)),
                    vertical_velocity_mps: vz,
                });
            }
        }
        Ok(flight)
    }
}
