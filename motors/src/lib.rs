//! `tipoff-motors`: a motor folder as flyers have one.
//!
//! [`load`] reads the bundled motors and every `.eng`, `.rasp` (RASP) and `.rse` (RockSim)
//! file under each folder given, recursively, with thrustcurve.org's `motors_metadata.json` and
//! `simfile_to_motor.json` wherever a folder carries them, into one
//! [`Catalog`](tipoff_estimator::motor::Catalog). A file that cannot be used is skipped and named
//! ([`Skipped`]: file, line, why) and never fails the catalog; repeated and backward time points
//! are repaired and counted (the rule: `tipoff_estimator::motor::repair`). [`search`] finds
//! motors by name, class, diameter and manufacturer.
//!
//! The estimator reads text; this crate is the one that walks folders and reads files.

mod metadata;
mod search;

use std::path::{Path, PathBuf};

use serde::Serialize;
use tipoff_estimator::Error as EstimatorError;
use tipoff_estimator::motor::{Catalog, Motor, Repairs, is_motor_file, read_file};
use walkdir::WalkDir;

pub use metadata::{Metadata, MotorRecord, SimfileRecord};
pub use search::{Filter, motor_class, search};

/// The largest motor file read, bytes: the largest of thrustcurve.org's is under 200 kB; a file
/// above this is skipped, not read.
pub const MAX_FILE_BYTES: u64 = 4 * 1024 * 1024;

/// The largest metadata file read, bytes (thrustcurve.org's whole set is under 1 MB).
pub const MAX_METADATA_BYTES: u64 = 64 * 1024 * 1024;

/// A folder that cannot be read at all (it does not exist, or is not a directory).
#[derive(Debug, thiserror::Error)]
#[error("motor folder {path}: {message}")]
pub struct FolderError {
    /// The folder as given.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

/// A file skipped, and why.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Skipped {
    /// The file.
    pub file: String,
    /// 1-based line of the problem; 0 when it is not one line's.
    pub line: usize,
    /// Why the file was skipped.
    pub reason: String,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: {}", self.file, self.line, self.reason)
        } else {
            write!(f, "{}: {}", self.file, self.reason)
        }
    }
}

/// What a load read, repaired and skipped.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LoadReport {
    /// Motor data files found under the folders.
    pub files_found: usize,
    /// Files read into the catalog.
    pub files_loaded: usize,
    /// Curves (motors of the files) read; a `.rse` may hold several.
    pub curves_loaded: usize,
    /// Files with at least one point repaired.
    pub files_repaired: usize,
    /// The points repaired, by rule.
    pub repairs: Repairs,
    /// Metadata files read (`motors_metadata.json`, `simfile_to_motor.json`).
    pub metadata_files: Vec<String>,
    /// Files skipped, in the order found.
    pub skipped: Vec<Skipped>,
    /// Motors in the catalog (bundled and folders, one per motor).
    pub motors: usize,
}

impl LoadReport {
    /// One summary line: `2981 files: 2968 loaded (3 .. curves), 120 repaired (...), 13 skipped`.
    pub fn summary(&self) -> String {
        let r = &self.repairs;
        format!(
            "{} motors; {} motor files found: {} loaded ({} curves), {} repaired ({} points: {} reordered, {} duplicates, {} at t = 0, {} zero at burnout), {} skipped",
            self.motors,
            self.files_found,
            self.files_loaded,
            self.curves_loaded,
            self.files_repaired,
            r.total(),
            r.reordered,
            r.duplicates,
            r.zero_time,
            r.final_zero,
            self.skipped.len()
        )
    }
}

/// The catalog of a load and its report.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// Bundled motors and the folders' motors.
    pub catalog: Catalog,
    /// What was read, repaired and skipped.
    pub report: LoadReport,
}

/// Reads a file's bytes as text: UTF-8, else Latin-1 (older RASP files carry `°` or `é` in
/// comments as single bytes).
fn decode(bytes: Vec<u8>) -> String {
    match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => e.into_bytes().iter().map(|&b| char::from(b)).collect(),
    }
}

/// What a walk of one folder found.
struct Walked {
    /// Motor data files.
    files: Vec<PathBuf>,
    /// thrustcurve.org metadata files.
    metadata: Vec<PathBuf>,
    /// Entries that could not be read.
    skipped: Vec<Skipped>,
}

/// The files under `dir`, sorted by name at each level (a stable order: the rank's last key is
/// the order of insertion), and the metadata files.
fn walk(dir: &Path) -> Result<Walked, FolderError> {
    let meta = std::fs::metadata(dir).map_err(|e| FolderError {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    if !meta.is_dir() {
        return Err(FolderError {
            path: dir.display().to_string(),
            message: "not a directory".into(),
        });
    }
    let mut files = Vec::new();
    let mut metadata = Vec::new();
    let mut skipped = Vec::new();
    for entry in WalkDir::new(dir).follow_links(true).sort_by_file_name() {
        match entry {
            Ok(e) if e.file_type().is_file() => {
                let name = e.file_name().to_string_lossy();
                if is_motor_file(&name) {
                    files.push(e.into_path());
                } else if name == "motors_metadata.json" || name == "simfile_to_motor.json" {
                    metadata.push(e.into_path());
                }
            }
            Ok(_) => {}
            Err(e) => skipped.push(Skipped {
                file: e
                    .path()
                    .map_or_else(|| dir.display().to_string(), |p| p.display().to_string()),
                line: 0,
                reason: format!("cannot be read: {e}"),
            }),
        }
    }
    Ok(Walked {
        files,
        metadata,
        skipped,
    })
}

/// Reads one file, at most `limit` bytes.
fn read_limited(path: &Path, limit: u64) -> Result<String, String> {
    let len = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if len > limit {
        return Err(format!(
            "{len} bytes, more than the {limit} a motor file may have"
        ));
    }
    std::fs::read(path).map(decode).map_err(|e| e.to_string())
}

/// Loads the bundled catalog and every motor file under `dirs` (see the crate doc).
///
/// # Errors
/// Only when a folder itself cannot be read (missing, not a directory): every problem of a file
/// inside is a [`Skipped`] of the report.
pub fn load(dirs: &[PathBuf]) -> Result<Loaded, FolderError> {
    let mut report = LoadReport::default();
    let mut metadata = Metadata::default();
    let mut all_files = Vec::new();
    for dir in dirs {
        let Walked {
            files,
            metadata: meta_files,
            skipped,
        } = walk(dir)?;
        report.skipped.extend(skipped);
        for path in meta_files {
            let shown = path.display().to_string();
            let read = read_limited(&path, MAX_METADATA_BYTES).and_then(|text| {
                if path.ends_with("motors_metadata.json") {
                    metadata.add_motors(&text)
                } else {
                    metadata.add_simfiles(&text)
                }
            });
            match read {
                Ok(_) => report.metadata_files.push(shown),
                Err(reason) => report.skipped.push(Skipped {
                    file: shown,
                    line: 0,
                    reason: format!("metadata not used: {reason}"),
                }),
            }
        }
        all_files.extend(files);
    }
    let mut catalog = Catalog::new();
    let bundled = Catalog::bundled();
    for motor in bundled.motors().iter().chain(bundled.others()) {
        let mut motor = motor.clone();
        metadata.enrich(&mut motor);
        catalog.insert_valid(motor);
    }
    report.files_found = all_files.len();
    for path in &all_files {
        let shown = path.display().to_string();
        let text = match read_limited(path, MAX_FILE_BYTES) {
            Ok(t) => t,
            Err(reason) => {
                report.skipped.push(Skipped {
                    file: shown,
                    line: 0,
                    reason: format!("cannot be read: {reason}"),
                });
                continue;
            }
        };
        match read_file(&text, &shown) {
            Ok(parsed) => {
                report.files_loaded += 1;
                report.curves_loaded += parsed.motors.len();
                if !parsed.repairs.is_empty() {
                    report.files_repaired += 1;
                    report.repairs.add(&parsed.repairs);
                }
                for motor in parsed.motors {
                    catalog.insert_valid(with_identity(motor, &metadata));
                }
            }
            Err(e) => report.skipped.push(skipped_of(&shown, e)),
        }
    }
    report.motors = catalog.len();
    Ok(Loaded { catalog, report })
}

/// Parses one file's text as [`load`] does (for a file given alone, e.g. a card's `--motor-file`):
/// the motors with their simfile id, and the repairs.
pub fn read_text(text: &str, name: &str) -> Result<(Vec<Motor>, Repairs), Skipped> {
    read_file(text, name)
        .map(|p| {
            let motors = p
                .motors
                .into_iter()
                .map(|m| with_identity(m, &Metadata::default()))
                .collect();
            (motors, p.repairs)
        })
        .map_err(|e| skipped_of(name, e))
}

/// The simfile id of the motor's file name, and what the metadata says of it.
fn with_identity(mut motor: Motor, metadata: &Metadata) -> Motor {
    motor.info.simfile_id =
        tipoff_estimator::motor::simfile_id_of(&motor.source).map(str::to_string);
    metadata.enrich(&mut motor);
    motor
}

fn skipped_of(file: &str, e: EstimatorError) -> Skipped {
    match e {
        EstimatorError::Parse { line, message, .. } => Skipped {
            file: file.to_string(),
            line,
            reason: message,
        },
        other => Skipped {
            file: file.to_string(),
            line: 0,
            reason: other.to_string(),
        },
    }
}
