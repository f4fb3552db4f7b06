//! What every test module needs: the repo root, the `tipoff` binary cargo built beside the test
//! binary, and a bound on every wait.

use std::future::IntoFuture;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Longest any single bounded wait may take.
pub const BOUND: Duration = Duration::from_secs(15);

/// `f`, or a panic naming `what` after [`BOUND`].
pub async fn bounded<T>(what: &str, f: impl IntoFuture<Output = T>) -> T {
    tokio::time::timeout(BOUND, f)
        .await
        .unwrap_or_else(|_| panic!("timed out waiting for {what}"))
}

/// The repo root (the tests crate's parent).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// The `tipoff` binary cargo built beside this test binary (target/<profile>/tipoff).
pub fn tipoff_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    exe.parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps/<test>")
        .join(format!("tipoff{}", std::env::consts::EXE_SUFFIX))
}
