//! `FlightCard`: the rocket and motor of the next flight from a pad, as the range sends it.
//!
//! The card carries the rocket file itself (our TOML or an OpenRocket `.ork`, at most
//! [`MAX_ROCKET_BYTES`]), so one pad node serves every flight of the day. This module checks the
//! card's own fields; whether the file is a rocket the estimator can fly is the node's business
//! (it parses the bytes, and refuses the card naming what is wrong).

use serde::{Deserialize, Serialize};

use crate::Time;
use crate::error::{Error, Result, check_len};

/// Largest rocket file a card may carry (bytes), the bound of `uint8[<=2097152] rocket`.
pub const MAX_ROCKET_BYTES: usize = 2 << 20;
/// Largest payload a node decodes as a card (bytes): JSON spells each byte of the file as up to
/// four characters (`255,`), plus room for the other fields. Checked before decoding.
pub const MAX_PAYLOAD_BYTES: usize = 4 * MAX_ROCKET_BYTES + (64 << 10);
/// Longest flyer's name (bytes).
pub const MAX_FLYER_LEN: usize = 64;
/// Longest rocket file name (bytes).
pub const MAX_FILE_NAME_LEN: usize = 255;
/// Longest motor or manufacturer name, as for a motor selection (bytes).
pub const MAX_NAME_LEN: usize = crate::motor::MAX_NAME_LEN;
/// Longest `source`, as for wind and motor selections (bytes).
pub const MAX_SOURCE_LEN: usize = crate::wind::MAX_SOURCE_LEN;
/// Longest `card_id` (bytes).
pub const MAX_CARD_ID_LEN: usize = 64;

/// A flight card. Field order as in `FlightCard.msg`.
///
/// JSON example: `{"flyer": "A. Flyer", "rocket_file": "alpha3.toml", "rocket": [110, 97, …],
/// "motor": "C6-5", "source": "range-safety"}` (`rocket` is the file's bytes; `tipoff pub rocket
/// FILE` builds the card).
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FlightCard {
    /// When sent; zero means unstamped.
    #[serde(default)]
    pub stamp: Time,
    /// The flyer's name, 1 to [`MAX_FLYER_LEN`] bytes without control characters.
    pub flyer: String,
    /// The rocket file's name, e.g. `alpha3.ork`: `.ork` (else the content) tells an OpenRocket
    /// file from our TOML.
    pub rocket_file: String,
    /// The rocket file's bytes, 1 to [`MAX_ROCKET_BYTES`].
    pub rocket: Vec<u8>,
    /// Catalog name with its ejection delay, e.g. `C6-5`; empty: the rocket file's own motor and
    /// delay.
    #[serde(default)]
    pub motor: String,
    /// Manufacturer, to pick one of several motors of the same name.
    #[serde(default, with = "crate::optional")]
    pub motor_manufacturer: Option<String>,
    /// Who sent it, e.g. `range-safety`; a node with `[flight_card] allowed_sources` accepts a
    /// card only from one of those.
    #[serde(default)]
    pub source: String,
    /// Chosen by the sender (`tipoff pub rocket` makes one per card), at most
    /// [`MAX_CARD_ID_LEN`] bytes without control characters: the node's status names it with its
    /// verdict (`card_id`, `card_verdict`, `card_error`), so the sender can tell the fate of its
    /// own card. Empty: none.
    #[serde(default)]
    pub card_id: String,
}

/// Refuses a text with control characters (a name shown on the range's screens and logs).
fn check_printable(field: &'static str, value: &str) -> Result<()> {
    match value.chars().find(|c| c.is_control()) {
        Some(c) => Err(Error::invalid(
            field,
            "must not hold control characters",
            format!("{value:?} (has {c:?})"),
        )),
        None => Ok(()),
    }
}

/// Refuses an empty (or blank) text.
fn check_not_blank(field: &'static str, value: &str) -> Result<()> {
    if value.trim().is_empty() {
        Err(Error::invalid(
            field,
            "must not be empty",
            format!("{value:?}"),
        ))
    } else {
        Ok(())
    }
}

impl FlightCard {
    /// A card of `flyer` for the rocket file `rocket_file` with bytes `rocket`, the file's own
    /// motor, unsigned.
    pub fn new(
        flyer: impl Into<String>,
        rocket_file: impl Into<String>,
        rocket: impl Into<Vec<u8>>,
    ) -> Self {
        Self {
            flyer: flyer.into(),
            rocket_file: rocket_file.into(),
            rocket: rocket.into(),
            ..Self::default()
        }
    }

    /// The same card with motor `motor` (with its delay, e.g. `C6-5`).
    pub fn with_motor(self, motor: impl Into<String>) -> Self {
        Self {
            motor: motor.into(),
            ..self
        }
    }

    /// The same card, signed by `source`.
    pub fn from_source(self, source: impl Into<String>) -> Self {
        Self {
            source: source.into(),
            ..self
        }
    }

    /// The same card, named `card_id` for its verdict.
    pub fn with_card_id(self, card_id: impl Into<String>) -> Self {
        Self {
            card_id: card_id.into(),
            ..self
        }
    }

    /// Checks every field; the error names the first bad one (texts are shown escaped).
    pub fn validate(&self) -> Result<()> {
        self.stamp.validate("stamp")?;
        check_not_blank("flyer", &self.flyer)?;
        check_len("flyer", &self.flyer, MAX_FLYER_LEN)?;
        check_printable("flyer", &self.flyer)?;
        check_not_blank("rocket_file", &self.rocket_file)?;
        check_len("rocket_file", &self.rocket_file, MAX_FILE_NAME_LEN)?;
        check_printable("rocket_file", &self.rocket_file)?;
        if self.rocket.is_empty() {
            return Err(Error::invalid("rocket", "must not be empty", "0 bytes"));
        }
        if self.rocket.len() > MAX_ROCKET_BYTES {
            return Err(Error::invalid(
                "rocket",
                format!("must be at most {MAX_ROCKET_BYTES} bytes long"),
                format!("{} bytes", self.rocket.len()),
            ));
        }
        check_len("motor", &self.motor, MAX_NAME_LEN)?;
        check_printable("motor", &self.motor)?;
        if let Some(m) = &self.motor_manufacturer {
            check_not_blank("motor_manufacturer", m)?;
            check_len("motor_manufacturer", m, MAX_NAME_LEN)?;
            check_printable("motor_manufacturer", m)?;
        }
        check_len("source", &self.source, MAX_SOURCE_LEN)?;
        check_printable("source", &self.source)?;
        check_len("card_id", &self.card_id, MAX_CARD_ID_LEN)?;
        check_printable("card_id", &self.card_id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn card() -> FlightCard {
        FlightCard::new("A. Flyer", "alpha3.toml", b"name = \"x\"".to_vec())
            .with_motor("C6-5")
            .from_source("range-safety")
    }

    #[test]
    fn validate_bad_fields_named_errors() {
        assert!(card().validate().is_ok());
        let cases: Vec<(FlightCard, &str)> = vec![
            (
                FlightCard {
                    flyer: " ".into(),
                    ..card()
                },
                "flyer must not be empty, got \" \"",
            ),
            (
                FlightCard {
                    flyer: "x".repeat(65),
                    ..card()
                },
                "flyer must be at most 64 bytes long, got 65 bytes",
            ),
            (
                FlightCard {
                    flyer: "Bob\u{1b}[2J".into(),
                    ..card()
                },
                "flyer must not hold control characters, got \"Bob\\u{1b}[2J\" (has '\\u{1b}')",
            ),
            (
                FlightCard {
                    rocket_file: String::new(),
                    ..card()
                },
                "rocket_file must not be empty, got \"\"",
            ),
            (
                FlightCard {
                    rocket: Vec::new(),
                    ..card()
                },
                "rocket must not be empty, got 0 bytes",
            ),
            (
                FlightCard {
                    rocket: vec![b' '; MAX_ROCKET_BYTES + 1],
                    ..card()
                },
                "rocket must be at most 2097152 bytes long, got 2097153 bytes",
            ),
            (
                FlightCard {
                    motor: "C6\n-5".into(),
                    ..card()
                },
                "motor must not hold control characters, got \"C6\\n-5\" (has '\\n')",
            ),
            (
                FlightCard {
                    motor_manufacturer: Some(String::new()),
                    ..card()
                },
                "motor_manufacturer must not be empty, got \"\"",
            ),
            (
                FlightCard {
                    source: "s".repeat(129),
                    ..card()
                },
                "source must be at most 128 bytes long, got 129 bytes",
            ),
            (
                FlightCard {
                    card_id: "c".repeat(65),
                    ..card()
                },
                "card_id must be at most 64 bytes long, got 65 bytes",
            ),
            (
                card().with_card_id("id\r"),
                "card_id must not hold control characters, got \"id\\r\" (has '\\r')",
            ),
        ];
        for (c, msg) in cases {
            assert_eq!(c.validate().expect_err(msg).to_string(), msg);
        }
        // The file's own motor: an empty motor name is a valid card.
        assert!(card().with_motor("").validate().is_ok());
    }

    #[test]
    fn json_minimal_card_decodes() {
        let c: FlightCard = crate::Encoding::Json
            .decode_valid(br#"{"flyer": "F", "rocket_file": "r.toml", "rocket": [120]}"#)
            .expect("minimal card");
        assert_eq!(c, FlightCard::new("F", "r.toml", b"x".to_vec()));
    }
}
