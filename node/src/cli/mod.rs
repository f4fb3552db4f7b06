//! The `tipoff` command line (ripgrep style: `main` returns an `ExitCode`, delegates to
//! [`run`], and prints the error chain with `{:#}`).
//!
//! One module per command. Node commands: [`run`](mod@run) (the pad daemon, `--demo`), and the
//! harness commands [`pub`, `echo`, `get`](harness), all taking the zenoh flags of
//! [`common::ZenohArgs`]. Design-procedure commands sit beside them.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod common;
pub mod harness;
pub mod run;
// Design-procedure commands (the lead adds their modules here):
// pub mod stability;
// pub mod estimate;
// pub mod motors;
// Later commands (other helpers):
// pub mod simulate;
// pub mod montecarlo;
// pub mod design;
// pub mod plot;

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
    /// Run the pad node: wind and motor in, launch advice out, over Zenoh.
    Run(run::RunArgs),
    /// Publish a wind sample or a motor selection to a node.
    #[command(subcommand)]
    Pub(harness::PubCommand),
    /// Print the advice, status or previews a node publishes.
    Echo(harness::EchoArgs),
    /// Ask a node for its latest advice or preview.
    Get(harness::GetArgs),
    // Design-procedure commands (the lead): Stability(stability::Args), Estimate(estimate::Args),
    // Motors(motors::Args), Motor(motors::MotorArgs).
    // Later (other helpers): Simulate(..), Montecarlo(..), Design(..), Plot(..).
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
        Command::Pub(cmd) => harness::run_pub(cmd),
        Command::Echo(args) => harness::run_echo(args),
        Command::Get(args) => harness::run_get(args),
        // Command::Stability(args) => stability::run(&args).map(|()| ExitCode::SUCCESS),
        // Command::Estimate(args) => …, Command::Motors(args) => …, Command::Motor(cmd) => …,
    }
}

/// A multi-threaded tokio runtime for the node commands (zenoh needs one).
pub(crate) fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    Ok(tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?)
}
