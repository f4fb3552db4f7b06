//! `tipoff anemometer`: reads a field anemometer and publishes its `WindSample`s, on the site
//! key `tipoff/<site>/wind` (every pad of the site) or, with `--pad`, on that pad's key; with
//! `--transport ros2` on the ROS 2 topic `/tipoff/wind` (or `/tipoff/<pad>/wind`) instead. For
//! the machine the sensor is plugged into; the device I/O is [`crate::anemometer`], the decoders
//! `tipoff-sensors`.

use std::process::ExitCode;
use std::time::Duration;

use clap::{ArgGroup, Args};
use tipoff_msgs::{Encoding, WindSample, keys};
use tipoff_sensors::Mounting;
use tokio::sync::mpsc;
use tracing::{info, warn};

use super::common::{ZenohArgs, parse_encoding};
use crate::anemometer::{
    DEFAULT_GILL_BAUD, DEFAULT_NMEA_BAUD, DEFAULT_TEMPEST_ADDR, Driver, Input, SensorSpec,
};
use crate::transport::ros2::{self, ros2_client, settings::Ros2Settings};
use crate::transport::zenoh::{self as zt, Role};

/// How often the counters are logged (s).
pub const STATS_PERIOD_S: f64 = 10.0;

/// Arguments of `tipoff anemometer`.
#[derive(Args, Debug)]
#[command(group(ArgGroup::new("input").required(true).args(["nmea", "gill", "tempest", "ecowitt"])))]
pub struct AnemometerArgs {
    /// NMEA 0183 (MWV, MWD): a serial DEVICE, tcp:HOST:PORT or udp:ADDR:PORT (10110).
    #[arg(long, value_name = "DEVICE|tcp:HOST:PORT|udp:ADDR:PORT")]
    pub nmea: Option<String>,
    /// Gill WindSonic polar continuous on a serial DEVICE.
    #[arg(long, value_name = "DEVICE")]
    pub gill: Option<String>,
    /// WeatherFlow Tempest UDP broadcasts [default: udp:0.0.0.0:50222].
    #[arg(long, value_name = "udp:ADDR:PORT", num_args = 0..=1, default_missing_value = "")]
    pub tempest: Option<String>,
    /// Ecowitt/Ambient custom-server uploads: the HTTP address to listen on.
    #[arg(long, value_name = "http:ADDR:PORT")]
    pub ecowitt: Option<String>,
    /// Serial baud rate, 8N1 [default: 4800 for NMEA, 9600 for Gill].
    #[arg(long)]
    pub baud: Option<u32>,
    /// NMEA: accept sentences without a checksum (DIY sensors).
    #[arg(long)]
    pub allow_no_checksum: bool,
    /// Tempest: only this station (ST-…).
    #[arg(long, value_name = "ST-…")]
    pub serial: Option<String>,
    /// Bearing of the sensor's north mark from true north (deg, clockwise).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_hyphen_values = true,
        value_name = "DEG"
    )]
    pub north_offset_deg: f64,
    /// Magnetic declination, east positive (deg), for magnetic directions (NMEA MWD).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_hyphen_values = true,
        value_name = "DEG"
    )]
    pub declination_deg: f64,
    /// Height of the sensor above the ground (m).
    #[arg(long, value_name = "M")]
    pub height_m: Option<f64>,
    /// Source name carried in every sample.
    #[arg(long, default_value = "anemometer")]
    pub source: String,
    /// Payload encoding: json or cdr.
    #[arg(long, default_value = "json", value_parser = parse_encoding)]
    pub encoding: Encoding,
    /// Where to publish: zenoh, or ros2 (DDS, topic /tipoff/wind or /tipoff/<pad>/wind).
    #[arg(long, default_value = "zenoh", value_parser = parse_transport)]
    pub transport: Transport,
    /// ROS 2: the DDS domain [default: ROS_DOMAIN_ID, else 0].
    #[arg(long, value_name = "ID")]
    pub ros_domain_id: Option<u16>,
    /// ROS 2: an interface address DDS may use (repeatable) [default: 127.0.0.1].
    #[arg(long = "ros-interface", value_name = "IPV4")]
    pub ros_interfaces: Vec<std::net::Ipv4Addr>,
    /// Stop after this many seconds (default: until SIGINT or SIGTERM).
    #[arg(long, value_name = "SECONDS")]
    pub duration_s: Option<f64>,
    /// Zenoh flags (`--pad` publishes on that pad's key instead of the site's).
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// Where `tipoff anemometer` publishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// Zenoh (the key `tipoff/<site>/wind`).
    Zenoh,
    /// ROS 2 over DDS (the topic `/tipoff/wind`).
    Ros2,
}

pub(super) fn parse_transport(s: &str) -> Result<Transport, String> {
    match s {
        "zenoh" => Ok(Transport::Zenoh),
        "ros2" => Ok(Transport::Ros2),
        _ => Err(format!("transport must be zenoh or ros2, got {s:?}")),
    }
}

/// The publisher of one transport.
enum WindOut {
    Zenoh(zenoh::Session, zenoh::pubsub::Publisher<'static>),
    Ros2(Box<Ros2Out>),
}

/// The ROS 2 side of `tipoff anemometer`: the node is dropped before its context.
struct Ros2Out {
    publisher: ros2_client::Publisher<WindSample>,
    node: Option<ros2_client::Node>,
    spinner: tokio::task::JoinHandle<()>,
    _context: ros2_client::Context,
}

impl WindOut {
    async fn put(&self, encoding: Encoding, s: &WindSample) -> bool {
        match self {
            WindOut::Zenoh(_, p) => zt::put(p, encoding, s).await,
            WindOut::Ros2(r) => match r.publisher.async_publish(s.clone()).await {
                Ok(()) => true,
                Err(e) => {
                    warn!(error = ?e, "ROS 2 publish failed");
                    false
                }
            },
        }
    }

    async fn close(self) -> anyhow::Result<()> {
        match self {
            WindOut::Zenoh(session, p) => {
                drop(p);
                session
                    .close()
                    .await
                    .map_err(|e| anyhow::anyhow!("closing the session: {e}"))
            }
            WindOut::Ros2(r) => {
                let Ros2Out {
                    publisher,
                    mut node,
                    spinner,
                    _context,
                } = *r;
                drop(publisher);
                drop(node.take());
                let _ = tokio::time::timeout(ros2::SPINNER_STOP_TIMEOUT, spinner).await;
                Ok(())
            }
        }
    }
}

impl AnemometerArgs {
    /// The sensor these flags describe, validated.
    pub fn spec(&self) -> anyhow::Result<SensorSpec> {
        let input = if let Some(n) = &self.nmea {
            Input::nmea(n, self.baud.unwrap_or(DEFAULT_NMEA_BAUD))?
        } else if let Some(g) = &self.gill {
            Input::gill(g, self.baud.unwrap_or(DEFAULT_GILL_BAUD))?
        } else if let Some(t) = &self.tempest {
            let t = if t.is_empty() {
                format!("udp:{DEFAULT_TEMPEST_ADDR}")
            } else {
                t.clone()
            };
            Input::tempest(&t, self.serial.clone())?
        } else if let Some(e) = &self.ecowitt {
            Input::ecowitt(e)?
        } else {
            anyhow::bail!("one of --nmea, --gill, --tempest or --ecowitt is required");
        };
        tipoff_msgs::WindSample {
            source: self.source.clone(),
            ..WindSample::default()
        }
        .validate()?;
        Ok(SensorSpec {
            input,
            allow_no_checksum: self.allow_no_checksum,
            mounting: Mounting::new(self.north_offset_deg, self.declination_deg, self.height_m)?,
            source: self.source.clone(),
        })
    }
}

/// Runs `tipoff anemometer`.
pub fn run(args: AnemometerArgs) -> anyhow::Result<ExitCode> {
    let spec = args.spec()?;
    let site = args.zenoh.site()?;
    let pad = args
        .zenoh
        .pad
        .as_ref()
        .map(|_| args.zenoh.pad())
        .transpose()?;
    let key = match (args.transport, &pad) {
        (Transport::Ros2, p) => ros2::wind_topic(p.as_deref()),
        (Transport::Zenoh, Some(p)) => keys::key(&site, p, tipoff_msgs::Topic::Wind),
        (Transport::Zenoh, None) => keys::site_wind(&site),
    };
    let duration = match args.duration_s {
        Some(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s)),
        Some(s) => anyhow::bail!("--duration-s must be > 0 s, got {s}"),
        None => None,
    };
    super::runtime()?.block_on(async move {
        let out = match args.transport {
            Transport::Zenoh => {
                let session = zt::open_retrying(&args.zenoh.settings(), Role::Client).await?;
                let publisher =
                    zt::declare_publisher::<WindSample>(&session, key.clone(), args.encoding)
                        .await?;
                WindOut::Zenoh(session, publisher)
            }
            Transport::Ros2 => {
                let mut settings = Ros2Settings {
                    domain_id: args.ros_domain_id,
                    ..Ros2Settings::default()
                };
                if !args.ros_interfaces.is_empty() {
                    settings.interfaces = args.ros_interfaces.clone();
                }
                let context = ros2::context(&settings)?;
                let mut node = ros2::new_node(&context, "/", "tipoff_anemometer")?;
                let publisher = ros2::wind_publisher(&mut node, &settings, pad.as_deref())?;
                let spinner = ros2::spawn_spinner(&mut node)?;
                WindOut::Ros2(Box::new(Ros2Out {
                    publisher,
                    node: Some(node),
                    spinner,
                    _context: context,
                }))
            }
        };
        let (tx, mut rx) = mpsc::channel::<WindSample>(64);
        let driver = Driver::start(spec, tx).await?;
        info!(key = %key, source = %driver.source, "publishing wind");
        let shutdown = super::common::shutdown_signal(duration);
        tokio::pin!(shutdown);
        let mut tick = tokio::time::interval(Duration::from_secs_f64(STATS_PERIOD_S));
        tick.tick().await;
        loop {
            tokio::select! {
                _ = &mut shutdown => break,
                s = rx.recv() => match s {
                    Some(s) => {
                        if !out.put(args.encoding, &s).await {
                            warn!(key = %key, "wind sample not published");
                        }
                    }
                    None => break,
                },
                _ = tick.tick() => {
                    let s = driver.stats.snapshot();
                    info!(
                        samples = s.samples,
                        rate_hz = s.rate_hz,
                        last_sample_age_s = s.last_sample_age_s.unwrap_or(f64::NAN),
                        bad_checksum = s.bad_checksum,
                        invalid = s.invalid,
                        ignored = s.ignored,
                        last_error = s.last_error.as_deref().unwrap_or(""),
                        "anemometer"
                    );
                }
            }
        }
        let s = driver.stats.snapshot();
        driver.stop().await;
        eprintln!(
            "anemometer {}: {} samples, {} bad checksums, {} invalid, {} ignored",
            key, s.samples, s.bad_checksum, s.invalid, s.ignored
        );
        out.close().await?;
        Ok::<_, anyhow::Error>(())
    })?;
    Ok(ExitCode::SUCCESS)
}
