//! Rocket files: our TOML or an OpenRocket `.ork` (zip, gzip or plain XML), from a file or
//! from bytes (a flight card). The only place the node turns rocket bytes into a [`Rocket`];
//! the parsing itself is the estimator's (TOML) and `tipoff-ork`'s (no I/O in either).

use std::path::Path;

use tipoff_estimator::rocket::Rocket;
use tipoff_ork::{Import, ImportError};

use crate::error::{Error, Result};

/// Largest rocket file read (bytes): the importer's own bound on a compressed .ork.
pub const MAX_ROCKET_FILE_BYTES: usize = tipoff_ork::container::MAX_FILE_BYTES;

/// A rocket and what its import approximated or ignored (empty for TOML).
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The rocket.
    pub rocket: Rocket,
    /// The .ork import, when it was one.
    pub import: Option<Import>,
}

/// Whether `name` and `bytes` are an .ork file (by extension, else by content).
pub fn is_ork(name: &str, bytes: &[u8]) -> bool {
    name.to_ascii_lowercase().ends_with(".ork") || tipoff_ork::looks_like_ork(bytes)
}

/// A rocket from the bytes of a file named `name` (TOML or .ork).
pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Loaded> {
    if is_ork(name, bytes) {
        let import = tipoff_ork::import(bytes, name).map_err(|e| ork_error(name, e))?;
        return Ok(Loaded {
            rocket: import.rocket.clone(),
            import: Some(import),
        });
    }
    let text = std::str::from_utf8(bytes).map_err(|e| Error::Config {
        file: name.to_string(),
        message: format!(
            "a rocket file is TOML (UTF-8) or .ork; invalid UTF-8 at byte {}",
            e.valid_up_to()
        ),
    })?;
    Ok(Loaded {
        rocket: Rocket::from_toml_str(text, name)?,
        import: None,
    })
}

fn ork_error(name: &str, e: ImportError) -> Error {
    match e {
        ImportError::Rocket(e) => Error::Config {
            file: name.to_string(),
            message: format!("the imported rocket is not valid: {e}"),
        },
        e => Error::Config {
            file: name.to_string(),
            message: e.to_string(),
        },
    }
}

/// Reads `path` (bounded) and loads its rocket.
pub fn load(path: &Path) -> Result<Loaded> {
    let bytes = read_bounded(path)?;
    from_bytes(&bytes, &path.display().to_string())
}

/// A file's bytes, refused past [`MAX_ROCKET_FILE_BYTES`].
pub fn read_bounded(path: &Path) -> Result<Vec<u8>> {
    let io = |e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.len() > MAX_ROCKET_FILE_BYTES as u64 {
        return Err(Error::Io {
            path: path.to_path_buf(),
            message: format!(
                "{} bytes is larger than the {MAX_ROCKET_FILE_BYTES}-byte limit of a rocket file",
                meta.len()
            ),
        });
    }
    std::fs::read(path).map_err(io)
}

/// The rocket as tipoff's TOML (what `tipoff import --out` writes and the record keeps).
pub fn to_toml(rocket: &Rocket) -> String {
    toml::to_string(rocket).expect("a rocket serializes to TOML")
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPORT: &str = include_str!("../../config/rockets/tipoff-sport.ork");

    #[test]
    fn ork_round_trips_through_our_toml() {
        let a = from_bytes(SPORT.as_bytes(), "tipoff-sport.ork").expect("ork");
        assert!(a.import.is_some());
        let text = to_toml(&a.rocket);
        let b = from_bytes(text.as_bytes(), "sport.toml").expect("toml");
        assert_eq!(a.rocket, b.rocket);
        assert!(b.import.is_none());
    }

    #[test]
    fn bad_ork_names_the_file() {
        let e = from_bytes(b"<openrocket version=\"1.10\"/>", "x.ork")
            .expect_err("no rocket")
            .to_string();
        assert!(
            e.starts_with("x.ork: ") && e.contains("<rocket> is missing"),
            "{e}"
        );
    }
}
