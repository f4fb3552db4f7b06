//! The .ork container: plain XML, gzip, or zip with an entry named `*.ork`, decompressed in
//! memory with a bound on the output (zip bombs end in an error, not an allocation).

use std::io::Read;

use crate::ImportError;

/// Largest .ork file accepted (bytes, compressed).
pub const MAX_FILE_BYTES: usize = 8 << 20;
/// Largest decompressed XML accepted (bytes). OpenRocket's examples hold 0.3 to 1.7 MB, most
/// of it stored simulation data.
pub const MAX_XML_BYTES: usize = 24 << 20;
/// Most zip entries looked at.
const MAX_ZIP_ENTRIES: usize = 64;

/// The XML text of an .ork file.
pub fn xml_text(bytes: &[u8]) -> Result<String, ImportError> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(ImportError::TooLarge {
            what: "file",
            limit_bytes: MAX_FILE_BYTES,
        });
    }
    let raw = if bytes.starts_with(&[0x1f, 0x8b]) {
        bounded(flate2::read::GzDecoder::new(bytes), "gzip stream")?
    } else if bytes.starts_with(b"PK\x03\x04") || bytes.starts_with(b"PK\x05\x06") {
        from_zip(bytes)?
    } else {
        bytes.to_vec()
    };
    let text = String::from_utf8(raw).map_err(|e| ImportError::Container {
        message: format!(
            "the XML is not UTF-8 (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })?;
    Ok(text
        .strip_prefix('\u{feff}')
        .map(str::to_string)
        .unwrap_or(text))
}

/// Reads at most [`MAX_XML_BYTES`] from `r`, an error past that.
fn bounded(r: impl Read, what: &str) -> Result<Vec<u8>, ImportError> {
    let mut out = Vec::new();
    let n = r
        .take(MAX_XML_BYTES as u64 + 1)
        .read_to_end(&mut out)
        .map_err(|e| ImportError::Container {
            message: format!("cannot decompress the {what}: {e}"),
        })?;
    if n > MAX_XML_BYTES {
        return Err(ImportError::TooLarge {
            what: "decompressed XML",
            limit_bytes: MAX_XML_BYTES,
        });
    }
    Ok(out)
}

/// The first entry whose name ends in `.ork` (any directory, absolute paths included: it is
/// only read by name, never written anywhere).
fn from_zip(bytes: &[u8]) -> Result<Vec<u8>, ImportError> {
    let mut archive =
        zip::ZipArchive::new(std::io::Cursor::new(bytes)).map_err(|e| ImportError::Container {
            message: format!("not a readable zip archive: {e}"),
        })?;
    let count = archive.len().min(MAX_ZIP_ENTRIES);
    for i in 0..count {
        let entry = archive.by_index(i).map_err(|e| ImportError::Container {
            message: format!("zip entry {i}: {e}"),
        })?;
        if entry.is_file() && entry.name().to_ascii_lowercase().ends_with(".ork") {
            // The declared size is not trusted; the read itself is bounded.
            return bounded(entry, "zip entry");
        }
    }
    Err(ImportError::Container {
        message: format!(
            "the zip archive holds no entry named *.ork (looked at {count} of {})",
            archive.len()
        ),
    })
}
