//! The node daemon: loads the rocket and the motors named by the config, builds the advisor and
//! runs it over Zenoh until a shutdown future resolves (mini-redis's `run(config, shutdown)`).

use std::future::Future;
use std::path::PathBuf;

use tipoff_estimator::motor::{Catalog, Motor};
use tipoff_estimator::rocket::Rocket;
use tipoff_msgs::Time;
use tracing::{info, warn};

use crate::advisor::{Advisor, AdvisorSettings};
use crate::config::NodeConfig;
use crate::error::{Error, Result};
use crate::preview::default_previewer;
use crate::transport::zenoh::{self as zt, NodeHandle, NodeOptions};

/// The bundled catalog and every motor file under `dirs` (`tipoff_motors::load`), read once at
/// start: each file skipped is one warning in the log (file, line, why), then one summary line.
/// Only a folder that cannot be read at all fails.
pub fn load_catalog(dirs: &[PathBuf]) -> Result<Catalog> {
    let loaded = tipoff_motors::load(dirs).map_err(|e| Error::Io {
        path: e.path.into(),
        message: e.message,
    })?;
    for skipped in &loaded.report.skipped {
        warn!(file = %skipped.file, line = skipped.line, "motor file skipped: {}", skipped.reason);
    }
    if !dirs.is_empty() {
        info!("motors: {}", loaded.report.summary());
    }
    Ok(loaded.catalog)
}

/// The advisor's default motor: `name` (of `manufacturer`) from the catalog, else the rocket
/// file's own, else none until a selection arrives.
pub fn default_motor(
    rocket: &Rocket,
    catalog: &Catalog,
    name: Option<&str>,
    manufacturer: Option<&str>,
) -> Result<Option<Motor>> {
    Ok(match name {
        Some(name) => Some(catalog.find(name, manufacturer)?.clone()),
        None => rocket.reference_motor(catalog)?,
    })
}

/// The advisor for `config`: its rocket, its catalog and its default motor (the config's, else
/// the rocket file's own, else none until a selection arrives).
pub fn load_advisor(config: &NodeConfig, now: Time) -> Result<Advisor> {
    Loaded::read(config)?.advisor(config, &config.pad, now)
}

/// One advisor per pad the config serves ([`NodeConfig::served_pads`]), each as
/// [`load_advisor`] makes the one pad's, with its own pad name. The rocket file, the motors and
/// the default motor are read once and shared out.
pub fn load_advisors(config: &NodeConfig, now: Time) -> Result<Vec<Advisor>> {
    config.check_pads().map_err(|message| Error::Config {
        file: "pads".into(),
        message,
    })?;
    let loaded = Loaded::read(config)?;
    config
        .served_pads()
        .iter()
        .map(|pad| loaded.advisor(config, pad, now))
        .collect()
}

/// What a node's config names on disk, read once: the rocket, the catalog, the default motor.
struct Loaded {
    rocket: Rocket,
    catalog: Catalog,
    motor: Option<Motor>,
}

impl Loaded {
    fn read(config: &NodeConfig) -> Result<Self> {
        let rocket = crate::rocket_file::load(&config.rocket)?.rocket;
        let catalog = load_catalog(&config.motor_dirs)?;
        let motor = default_motor(
            &rocket,
            &catalog,
            config.motor.as_deref(),
            config.motor_manufacturer.as_deref(),
        )?;
        Ok(Self {
            rocket,
            catalog,
            motor,
        })
    }

    /// The advisor of `pad` on this rocket, catalog and motor, with `config`'s settings.
    fn advisor(&self, config: &NodeConfig, pad: &str, now: Time) -> Result<Advisor> {
        let (rocket, motor) = (&self.rocket, &self.motor);
        info!(
            pad,
            rocket = %rocket.name,
            motor = motor.as_ref().map_or("none (waiting for a selection)", |m| m.designation.as_str()),
            "advisor loaded"
        );
        let settings = AdvisorSettings {
            site: config.site.clone(),
            pad: pad.to_string(),
            span_s: config.wind.span_s,
            staleness_s: config.wind.staleness_s,
            launcher_m: config.launch.launcher_m,
            airframe_error_rad: config.launch.airframe_error_deg.map(f64::to_radians),
            thrust_misalignment_rad: config.launch.thrust_misalignment_deg.map(f64::to_radians),
            atmosphere: config.atmosphere,
            limits: config.limits,
            preview: config.preview.enabled,
            allowed_motor_sources: config.motor_selection.allowed_sources.clone(),
            allowed_card_sources: config
                .flight_card
                .effective_sources(&config.motor_selection),
            landing: crate::advisor::LandingSettings {
                wind_profile: config.wind_profile.clone(),
                default_delay_s: match config.motor.as_deref() {
                    Some(name) => tipoff_estimator::motor::ejection_delay_from_name(name),
                    None => rocket.reference_delay_s(),
                },
                field: config.field.clone(),
                dispersion: config.dispersion,
                tilt_policy: config.tilt_policy,
            },
            gust: config.wind.gust,
        };
        Ok(Advisor::new(
            settings,
            rocket.clone(),
            self.catalog.clone(),
            motor.clone(),
            now,
        )?)
    }
}

/// The options of the `tipoff` binary: its previewer when previews are enabled.
pub fn default_options(config: &NodeConfig) -> NodeOptions {
    NodeOptions {
        previewer: if config.preview.enabled {
            default_previewer()
        } else {
            None
        },
    }
}

/// Starts a node for `config`, serving every pad it names (for tests and the demo, which need
/// its locators).
pub async fn start(config: &NodeConfig, options: NodeOptions) -> Result<NodeHandle> {
    let advisors = load_advisors(config, zt::now())?;
    zt::start_node_pads(config, advisors, options).await
}

/// Runs the node for `config` until `shutdown` resolves; then every task is awaited and the
/// session closed.
pub async fn run(config: NodeConfig, shutdown: impl Future<Output = ()>) -> Result<()> {
    let options = default_options(&config);
    config.check_pads().map_err(|message| Error::Config {
        file: "pads".into(),
        message,
    })?;
    if config.transport != crate::config::TransportKind::Zenoh || config.ros2.rmw_zenoh {
        // ROS 2 and/or rmw_zenoh around the same node (issue 7).
        return crate::transport::stack::run(&config, options, shutdown).await;
    }
    let advisors = load_advisors(&config, zt::now())?;
    zt::run_until(&config, advisors, options, shutdown).await
}
