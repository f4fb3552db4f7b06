//! Logging: `tracing` to stderr, `RUST_LOG` respected, `info` for tipoff by default (zenoh at
//! `warn`), the `log` records of dependencies bridged (tracing-subscriber's `tracing-log`).

use std::io::IsTerminal;

use tracing_subscriber::EnvFilter;

/// The filter when `RUST_LOG` is unset.
pub const DEFAULT_FILTER: &str = "warn,tipoff_node=info,tipoff=info";

/// Installs the subscriber; a second call (tests) is a no-op.
pub fn init() {
    let filter =
        EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(DEFAULT_FILTER));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init();
}
