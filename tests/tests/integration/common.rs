//! What every test module needs: the repo root, the `tipoff` binary (built here when it is not
//! built yet), the venv's Python, a bound on every wait, and the one way a test may be skipped.

use std::future::IntoFuture;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::Duration;

/// Longest any single bounded wait may take.
pub const BOUND: Duration = Duration::from_secs(15);

/// `f`, or a panic naming `what` after [`BOUND`].
pub async fn bounded<T>(what: &str, f: impl IntoFuture<Output = T>) -> T {
    bounded_by(BOUND, what, f).await
}

/// `f`, or a panic naming `what` and `bound` after `bound` (for a wait that must be longer than
/// [`BOUND`]; the caller says why).
pub async fn bounded_by<T>(bound: Duration, what: &str, f: impl IntoFuture<Output = T>) -> T {
    tokio::time::timeout(bound, f)
        .await
        .unwrap_or_else(|_| panic!("timed out after {bound:?} waiting for {what}"))
}

/// The repo root (the tests crate's parent).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// The `tipoff` binary, built once per test run.
///
/// `cargo test` builds no binary of another package, so this asks cargo for it (escargot runs
/// `cargo build -p tipoff-node --bin tipoff` in this test binary's profile, honouring
/// `CARGO_TARGET_DIR`) and takes the path cargo reports. When it is up to date that costs a
/// fraction of a second; the first test to get here builds it, the others wait for it.
pub fn tipoff_bin() -> PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let run = escargot::CargoBuild::new()
            .manifest_path(repo().join("Cargo.toml"))
            .package("tipoff-node")
            .bin("tipoff")
            .current_release()
            .run()
            .unwrap_or_else(|e| panic!("cargo build -p tipoff-node --bin tipoff: {e}"));
        run.path().to_path_buf()
    })
    .clone()
}

/// `true` where the `CI` environment variable is set (`.ci/run` runs there).
pub fn in_ci() -> bool {
    std::env::var_os("CI").is_some()
}

/// A test that cannot run here because a tool it needs is missing (the venv, a namespace, a
/// browser). Under CI that is a failure: it panics. Elsewhere it says so on stderr. Either way
/// it appends a line to the file named by `TIPOFF_SKIP_LOG`, when set, so that `.ci/run` can
/// count the skips and fail on any.
pub fn skip(test: &str, why: &str) {
    let line = format!("skipped {test}: {why}");
    if let Some(log) = std::env::var_os("TIPOFF_SKIP_LOG") {
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&log)
            .unwrap_or_else(|e| panic!("TIPOFF_SKIP_LOG {}: {e}", Path::new(&log).display()));
        writeln!(f, "{line}").expect("append to TIPOFF_SKIP_LOG");
    }
    if in_ci() {
        panic!("{line} (CI is set: a missing tool fails the test)");
    }
    eprintln!("{line}");
}

/// The venv's Python (`TIPOFF_PYTHON`, else `.venv/bin/python`) when it can import every module
/// of `modules`; otherwise `None` after [`skip`] (which fails under CI).
pub fn python_with(test: &str, modules: &[&str]) -> Option<PathBuf> {
    let py = std::env::var_os("TIPOFF_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join(".venv/bin/python"));
    let import = format!("import {}", modules.join(", "));
    let ok = Command::new(&py)
        .args(["-c", &import])
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        return Some(py);
    }
    skip(
        test,
        &format!(
            "{} cannot `{import}` (python3 -m venv .venv && .venv/bin/pip install -r \
             tests/python/requirements.txt)",
            py.display()
        ),
    );
    None
}

/// A fresh scratch folder for one test: `<tmp>/tipoff-<module>-<pid>-<name>`, emptied first.
pub fn scratch(module: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tipoff-{module}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// The `tipoff` binary run to its end with `args`, in the repo root.
pub fn run_tipoff(args: &[&str]) -> std::process::Output {
    Command::new(tipoff_bin())
        .args(args)
        .current_dir(repo())
        .output()
        .expect("tipoff runs")
}

/// [`run_tipoff`], which must succeed (else a panic with the args and its stderr).
pub fn tipoff_ok(args: &[&str]) -> std::process::Output {
    let out = run_tipoff(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A loopback port the OS has just handed out (UDP or TCP); free again when this returns.
pub fn free_port(udp: bool) -> u16 {
    if udp {
        std::net::UdpSocket::bind("127.0.0.1:0")
            .and_then(|s| s.local_addr())
            .expect("udp port")
            .port()
    } else {
        std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|s| s.local_addr())
            .expect("tcp port")
            .port()
    }
}
