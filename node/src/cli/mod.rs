//! The `tipoff` command line (ripgrep style: `main` returns an `ExitCode`, delegates to
//! [`run`], and prints the error chain with `{:#}`).
//!
//! One module per command. Node commands: [`run`](mod@run) (the pad daemon, `--demo`), and the
//! harness commands [`pub`, `echo`, `get`](harness), all taking the zenoh flags of
//! [`common::ZenohArgs`]. Design-procedure commands sit beside them.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod anemometer;
pub mod certs;
pub mod common;
pub mod dashboard;
pub mod harness;
pub mod replay;
pub mod run;
// Design-procedure commands.
pub mod aloft;
pub mod design;
pub mod estimate;
pub mod import;
pub mod montecarlo;
pub mod motors;
pub mod plot;
pub mod scenario;
pub mod simulate;
pub mod stability;

/// Launch-pad advice for model rocketeers: tilt, azimuth and GO/NO-GO from the wind.
#[derive(Parser, Debug)]
#[command(name = "tipoff", version, about, propagate_version = true)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the pad node: wind, motor and flight cards in, launch advice out, over Zenoh.
    Run(run::RunArgs),
    /// Run the field's Zenoh router only (no pad, no advisor): TLS, access control by name.
    Router(run::RouterArgs),
    /// Read a field anemometer (NMEA, Gill, Tempest, Ecowitt) and publish its wind.
    Anemometer(anemometer::AnemometerArgs),
    /// Publish to a node: a wind sample, a motor selection, or a flight card (`pub rocket FILE`).
    #[command(subcommand)]
    Pub(harness::PubCommand),
    /// Serve the live dashboard of a site (every pad) to browsers, and optionally Foxglove.
    Dashboard(dashboard::DashboardArgs),
    /// Print the advice, status or previews a node publishes.
    Echo(harness::EchoArgs),
    /// Ask a node for its latest advice or preview.
    Get(harness::GetArgs),
    /// Make the field's CA and a certificate per device (mutual TLS, access by certificate name).
    Certs(certs::CertsArgs),
    /// Re-run the advisor over a flight-line record (MCAP) and report advice that would differ.
    Replay(replay::ReplayArgs),
    /// Barrowman static stability, margin and α_crit of a rocket with a motor.
    Stability(stability::StabilityArgs),
    /// The report's closed-form estimates and the pad advice (tilt, critical wind, GO/NO-GO).
    Estimate(estimate::EstimateArgs),
    /// List the motor catalog.
    Motors(motors::MotorsArgs),
    /// One motor of the catalog.
    #[command(subcommand)]
    Motor(motors::MotorCommand),
    /// The 3DOF flight (Appendix A) under the estimate's flags, from a tilted launcher.
    Simulate(Box<simulate::SimulateArgs>),
    /// Monte Carlo of the estimates against the 3DOF (Table 3) and the refit of Table 2.
    Montecarlo(montecarlo::MontecarloArgs),
    /// The report's design procedure: fin, launcher and mass sweeps, and the design report.
    #[command(subcommand)]
    Design(design::DesignCommand),
    /// The report's figures (1, 3–7, B1) for a rocket, as SVG or PNG.
    Plot(plot::PlotArgs),
    /// An OpenRocket .ork design as tipoff sees it, and what the import approximated.
    Import(import::ImportArgs),
    /// The wind aloft a sounding, CSV or ERA5 grid holds, per level, as tipoff reads it.
    Aloft(aloft::AloftArgs),
}

/// The binary's `main`: runs and maps errors to a failure exit code.
pub fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Parses the arguments, sets up logging and runs the command.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    crate::logging::init();
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Router(args) => run::router(args),
        Command::Dashboard(args) => dashboard::run(args),
        Command::Anemometer(args) => anemometer::run(args),
        Command::Pub(cmd) => harness::run_pub(cmd),
        Command::Echo(args) => harness::run_echo(args),
        Command::Get(args) => harness::run_get(args),
        Command::Certs(args) => certs::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Replay(args) => replay::run(&args),
        Command::Stability(args) => stability::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Estimate(args) => estimate::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Motors(args) => motors::run_list(&args).map(|()| ExitCode::SUCCESS),
        Command::Motor(cmd) => motors::run_motor(&cmd).map(|()| ExitCode::SUCCESS),
        Command::Simulate(args) => simulate::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Montecarlo(args) => montecarlo::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Design(cmd) => design::run(&cmd).map(|()| ExitCode::SUCCESS),
        Command::Plot(args) => plot::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Import(args) => import::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Aloft(args) => aloft::run(&args).map(|()| ExitCode::SUCCESS),
    }
}

/// A multi-threaded tokio runtime for the node commands (zenoh needs one).
pub(crate) fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    Ok(tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?)
}
