//! What the OpenRocket examples share: the `.ork` files of the directory they are pointed at,
//! and the relative difference they print.

use std::path::PathBuf;

/// The `.ork` files, sorted, of the directory given as the first argument or in
/// `TIPOFF_ORK_EXAMPLES`.
pub fn ork_files() -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .or_else(|| std::env::var("TIPOFF_ORK_EXAMPLES").ok())
        .ok_or("give the examples directory (argument or TIPOFF_ORK_EXAMPLES)")?
        .into();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ork"))
        .collect();
    files.sort();
    Ok(files)
}

/// Ours against theirs, in percent of theirs (positive: ours is larger).
pub fn pct(ours: f64, theirs: f64) -> f64 {
    100.0 * (ours / theirs - 1.0)
}
