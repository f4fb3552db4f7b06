//! # tipoff-node
//!
//! The `tipoff` binary's library: the pad-advice node over Zenoh and the command line.
//!
//! # Layout
//! - [`config`]: `config/node.toml`, raw → validated, every bad key reported at once.
//! - [`anemometer`]: field anemometers read by this process (serial, TCP, UDP, HTTP) through
//!   the decoders of `tipoff-sensors`; samples out on a channel, no Zenoh.
//! - [`advisor`]: the pure advisor state machine (no async, no clock: `now` is passed in).
//! - [`preview`]: the 3DOF preview hook ([`preview::Previewer`]).
//! - [`transport`]: the only code that touches Zenoh.
//! - [`daemon`]: loads rocket and motors, builds the advisor, `run(config, shutdown)`.
//! - [`demo`]: the synthetic anemometer and table of `run --demo`.
//! - [`cli`]: the command line; `main.rs` only calls [`cli::main`].
//! - [`logging`]: tracing setup.
//! - [`plot`]: the report's figures and the design plots, SVG and PNG (plotters).
//! - [`certs`]: the field's CA and device certificates (mutual TLS, `tipoff certs`).
//! - [`rocket_file`]: rocket files, our TOML or an OpenRocket `.ork` (through `tipoff-ork`).
//! - [`record`]: the flight-line record (MCAP, ROS 2 schemas) and its replay.
//! - [`card_state`]: the accepted flight card kept across a restart.
//! - [`wind_source`]: a fresh pad-specific wind wins over the site's (`tipoff/<site>/wind`).
//! - [`safety`]: an independent check of the safety invariants on published advice (the oracle
//!   of the fuzz and property tests, and of `tipoff replay`).
//!
//! # Conventions
//! Wind direction is where the wind blows **from**, degrees clockwise from north; tilt is from
//! vertical, toward the wind heading. Degrees only at the edges (messages, CLI, config).

pub mod advisor;
pub mod anemometer;
pub mod card_state;
pub mod certs;
pub mod cli;
pub mod config;
pub mod daemon;
pub mod demo;
pub mod error;
pub mod logging;
pub mod memory;
pub mod plot;
pub mod preview;
pub mod record;
pub mod rocket_file;
pub mod safety;
pub mod transport;
pub mod wind_source;

pub use error::{Error, Result};
