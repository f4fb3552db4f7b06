//! The flight card in force, kept across a restart (issue 23): `card-<pad>.json` in the node's
//! state folder (`[flight_card] state_dir`, `tipoff run --state-dir DIR`).
//!
//! Written when the advisor accepts a card (the card as it came, as JSON, written to a temporary
//! file and renamed over the old one, so a crash leaves the old card or the new, never half of
//! one). Read at start like any hostile file: bounded in size, decoded and validated as a
//! [`FlightCard`], then judged by the advisor as a card from the network is (allowed source,
//! rocket file, motor, delay). A file that fails any of it is named in a warning and ignored: the
//! node then advises for its config's rocket, and its status names the refusal.

use std::path::{Path, PathBuf};

use tipoff_msgs::{Encoding, FlightCard, Message};

use crate::error::{Error, Result};

/// The file of `pad`'s card in `dir`.
pub fn path(dir: &Path, pad: &str) -> PathBuf {
    dir.join(format!("card-{pad}.json"))
}

/// Keeps `card` as `pad`'s card in `dir` (made when missing); returns the file.
pub fn save(dir: &Path, pad: &str, card: &FlightCard) -> Result<PathBuf> {
    let file = path(dir, pad);
    let io = |p: &Path, e: std::io::Error| Error::Io {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let bytes = Encoding::Json.encode(card).map_err(|e| Error::Config {
        file: file.display().to_string(),
        message: format!("encoding the card: {e}"),
    })?;
    let tmp = dir.join(format!(".card-{pad}.json.tmp"));
    std::fs::write(&tmp, &bytes).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, &file).map_err(|e| io(&file, e))?;
    Ok(file)
}

/// The card kept in `file`: none when there is no file; an error naming the file when it is too
/// large, not a card, or a card whose fields are bad.
pub fn load(file: &Path) -> Result<Option<FlightCard>> {
    let bad = |message: String| Error::Config {
        file: file.display().to_string(),
        message,
    };
    let meta = match std::fs::metadata(file) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(Error::Io {
                path: file.to_path_buf(),
                message: e.to_string(),
            });
        }
    };
    let limit = tipoff_msgs::flight_card::MAX_PAYLOAD_BYTES as u64;
    if !meta.is_file() {
        return Err(bad("is not a file".into()));
    }
    if meta.len() > limit {
        return Err(bad(format!(
            "{} bytes is larger than the {limit}-byte limit of a kept flight card",
            meta.len()
        )));
    }
    let bytes = std::fs::read(file).map_err(|e| Error::Io {
        path: file.to_path_buf(),
        message: e.to_string(),
    })?;
    let card: FlightCard = Encoding::Json
        .decode(&bytes)
        .map_err(|e| bad(format!("not a flight card: {e}")))?;
    card.validate()
        .map_err(|e| bad(format!("a bad {}: {e}", FlightCard::NAME)))?;
    Ok(Some(card))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("tipoff-card-state-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_kept_card_reads_back_and_bad_files_are_named() {
        let d = dir("round");
        let card = FlightCard::new("A. Flyer", "a.toml", b"name = \"x\"".to_vec())
            .with_motor("C6-5")
            .with_card_id("pub-1-2");
        let file = save(&d, "pad1", &card).expect("saved");
        assert_eq!(file, d.join("card-pad1.json"));
        assert_eq!(load(&file).expect("reads"), Some(card));
        assert_eq!(load(&d.join("card-pad2.json")).expect("no file"), None);

        for (text, part) in [
            (&b"{\"flyer\": 1}"[..], "not a flight card"),
            (&b"\xff\xfe"[..], "not a flight card"),
            (
                &br#"{"flyer": "", "rocket_file": "a.toml", "rocket": [120]}"#[..],
                "a bad FlightCard: flyer must not be empty",
            ),
        ] {
            std::fs::write(&file, text).expect("write");
            let e = load(&file).expect_err(part).to_string();
            assert!(
                e.contains(&file.display().to_string()) && e.contains(part),
                "{part}: {e}"
            );
        }
        let huge = vec![b' '; tipoff_msgs::flight_card::MAX_PAYLOAD_BYTES + 1];
        std::fs::write(&file, huge).expect("write");
        let e = load(&file).expect_err("huge").to_string();
        assert!(e.contains("larger than"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
