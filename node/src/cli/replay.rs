//! `tipoff replay FILE`: re-runs today's advisor over a flight-line record and reports every
//! recorded advice that would now differ (and any that breaks a safety invariant). A record cut
//! short (no footer: a node killed) is replayed up to its last whole message, with a warning.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;

use crate::config::NodeConfig;
use crate::daemon;
use crate::record::{Record, ReplayReport, replay};

/// Arguments of `tipoff replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The MCAP file a node wrote (`tipoff run --record-dir DIR`).
    pub file: PathBuf,
    /// Replay with this node config (rocket, motors, limits, window) instead of the record's own.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tipoff replay`; exit code 1 when an advice differs or breaks an invariant.
pub fn run(args: &ReplayArgs) -> anyhow::Result<ExitCode> {
    let record = Record::read(&args.file)
        .with_context(|| format!("reading the record {}", args.file.display()))?;
    let advisor = match &args.config {
        Some(path) => {
            let config = NodeConfig::from_file(path)
                .with_context(|| format!("reading the node config {}", path.display()))?;
            daemon::load_advisor(&config, record.started())?
        }
        None => record
            .advisor()
            .context("rebuilding the advisor from the record")?,
    };
    // A record cut short (a node killed, the power lost) is read up to its last whole message:
    // say so, and how much was dropped, before the report (stderr, so --json stays one object).
    if let Some(cut) = &record.cut_short {
        eprintln!("warning: {}: {cut}", args.file.display());
    }
    let report = replay(&record, advisor);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(
        if report.differences.is_empty() && report.violations.is_empty() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

fn print_report(r: &ReplayReport) {
    let total: u64 = r.counts.values().sum();
    println!("record: {total} messages");
    for (topic, n) in &r.counts {
        println!("  {topic}: {n}");
    }
    println!(
        "replayed {} inputs; compared {} advice; {} differ; {} break a safety invariant",
        r.inputs,
        r.advice_compared,
        r.differences.len(),
        r.violations.len()
    );
    for d in &r.differences {
        let now = d
            .replayed_go
            .map_or("no advice", |g| if g { "GO" } else { "NO-GO" });
        let was = if d.recorded_go { "GO" } else { "NO-GO" };
        println!("t = {:.3} s, seq {}: {was} then, {now} now", d.t_s, d.seq);
        for f in &d.fields {
            println!("    {}: {} -> {}", f.field, f.recorded, f.replayed);
        }
    }
    for v in &r.violations {
        println!(
            "t = {:.3} s, seq {}: VIOLATION {}",
            v.t_s,
            v.seq,
            v.what.join("; ")
        );
    }
}
