//! A bounds check of a CDR payload against a message's field list, before the `cdr` crate
//! decodes it.
//!
//! Why: `cdr` allocates (and zero-fills) a string's length as read from the payload before it
//! checks that the bytes are there, so four bytes `ff ff ff ff` ask for 4 GiB (found by fuzzing
//! the decoders). This walk follows the `.msg` field types ([`Message::FIELDS`]) with CDR's
//! alignment (each primitive aligned to its size, counted from the end of the 4-byte
//! encapsulation header), and refuses any string or sequence whose length runs past the payload,
//! or a bounded sequence (`T[<=N]`) longer than `N`. It allocates nothing.

use crate::{Field, Message, TrajectorySample, TrajectorySummary, WindSourceStatus};

/// `builtin_interfaces/Time`.
const TIME_FIELDS: &[Field] = &[("sec", "int32"), ("nanosec", "uint32")];

fn nested(type_name: &str) -> Option<&'static [Field]> {
    match type_name {
        "builtin_interfaces/Time" => Some(TIME_FIELDS),
        "TrajectorySummary" | "tipoff_msgs/TrajectorySummary" => Some(TrajectorySummary::FIELDS),
        "TrajectorySample" | "tipoff_msgs/TrajectorySample" => Some(TrajectorySample::FIELDS),
        "WindSourceStatus" | "tipoff_msgs/WindSourceStatus" => Some(WindSourceStatus::FIELDS),
        _ => None,
    }
}

fn primitive_size(type_name: &str) -> Option<usize> {
    Some(match type_name {
        "bool" | "byte" | "char" | "int8" | "uint8" => 1,
        "int16" | "uint16" => 2,
        "int32" | "uint32" | "float32" => 4,
        "int64" | "uint64" | "float64" => 8,
        _ => return None,
    })
}

struct Walk<'a> {
    body: &'a [u8],
    pos: usize,
    little_endian: bool,
}

impl Walk<'_> {
    fn take(&mut self, size: usize, what: &str) -> Result<(), String> {
        let aligned = self.pos.div_ceil(size) * size;
        match aligned.checked_add(size) {
            Some(end) if end <= self.body.len() => {
                self.pos = end;
                Ok(())
            }
            _ => Err(format!(
                "payload ends inside {what} at offset {} ({} bytes)",
                aligned + 4,
                self.body.len() + 4
            )),
        }
    }

    fn length(&mut self, what: &str) -> Result<usize, String> {
        self.take(4, what)?;
        let b: [u8; 4] = self.body[self.pos - 4..self.pos]
            .try_into()
            .expect("take(4) leaves four bytes behind pos");
        let n = if self.little_endian {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        };
        Ok(usize::try_from(n).unwrap_or(usize::MAX))
    }

    fn element(&mut self, name: &str, type_name: &str) -> Result<(), String> {
        if let Some(size) = primitive_size(type_name) {
            return self.take(size, name);
        }
        if type_name == "string" || type_name.starts_with("string<=") {
            let len = self.length(name)?;
            let left = self.body.len() - self.pos;
            if len > left {
                return Err(format!(
                    "{name}: string of {len} bytes, only {left} left in the payload"
                ));
            }
            self.pos += len;
            return Ok(());
        }
        match nested(type_name) {
            Some(fields) => self.fields(fields),
            None => Err(format!(
                "{name}: type {type_name} is not known to the check"
            )),
        }
    }

    fn field(&mut self, name: &str, spelled: &str) -> Result<(), String> {
        let Some(open) = spelled.find('[') else {
            return self.element(name, spelled);
        };
        let (base, suffix) = (&spelled[..open], spelled[open + 1..].trim_end_matches(']'));
        let count = if suffix.is_empty() || suffix.starts_with("<=") {
            let n = self.length(name)?;
            if let Some(max) = suffix.strip_prefix("<=") {
                let max: usize = max.parse().unwrap_or(usize::MAX);
                if n > max {
                    return Err(format!("{name}: {n} elements, at most {max} allowed"));
                }
            }
            n
        } else {
            suffix.parse().unwrap_or(usize::MAX)
        };
        if let Some(size) = primitive_size(base) {
            // A sequence of primitives (a flight card's file bytes): one bounds check, no loop.
            if count == 0 {
                return Ok(());
            }
            let aligned = self.pos.div_ceil(size) * size;
            let left = self.body.len().saturating_sub(aligned);
            return match count.checked_mul(size) {
                Some(n) if n <= left => {
                    self.pos = aligned + n;
                    Ok(())
                }
                _ => Err(format!(
                    "{name}: {count} elements of {size} bytes, only {left} bytes left in the payload"
                )),
            };
        }
        for _ in 0..count {
            // Every element takes at least one byte, so a bad count ends here quickly.
            self.element(name, base)?;
        }
        Ok(())
    }

    fn fields(&mut self, fields: &[Field]) -> Result<(), String> {
        for (name, spelled) in fields {
            self.field(name, spelled)?;
        }
        Ok(())
    }
}

/// Checks that every length in a CDR payload of `T` (with its encapsulation header) fits in the
/// payload; the message names the field and the numbers.
pub fn check<T: Message>(bytes: &[u8]) -> Result<(), String> {
    let Some(body) = bytes.get(4..) else {
        return Err("payload shorter than the encapsulation header".into());
    };
    let mut walk = Walk {
        body,
        pos: 0,
        little_endian: bytes[1] & 1 == 1,
    };
    walk.fields(T::FIELDS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        Encoding, FlightCard, LaunchAdvice, MotorSelection, TrajectoryPreview, WindSample,
    };

    #[test]
    fn own_encodings_pass() {
        let preview = TrajectoryPreview {
            site: "field".into(),
            pad: "pad1".into(),
            samples: vec![TrajectorySample::default(); 3],
            ..TrajectoryPreview::default()
        };
        let bytes = Encoding::Cdr.encode(&preview).expect("encodes");
        check::<TrajectoryPreview>(&bytes).expect("passes");
        let bytes = Encoding::Cdr
            .encode(&MotorSelection::new("C6"))
            .expect("encodes");
        check::<MotorSelection>(&bytes).expect("passes");
        let bytes = Encoding::Cdr
            .encode(&WindSample {
                gust_mps: Some(3.0),
                ..WindSample::new(2.0, 90.0)
            })
            .expect("encodes");
        check::<WindSample>(&bytes).expect("passes");
        let bytes = Encoding::Cdr
            .encode(&LaunchAdvice::default())
            .expect("encodes");
        check::<LaunchAdvice>(&bytes).expect("passes");
        let card = FlightCard::new("F", "r.toml", vec![7u8; 1001]).with_motor("C6-5");
        let bytes = Encoding::Cdr.encode(&card).expect("encodes");
        check::<FlightCard>(&bytes).expect("passes");
        // Cut inside the file's bytes.
        let e = check::<FlightCard>(&bytes[..bytes.len() - 100]).expect_err("truncated");
        assert!(
            e.starts_with("rocket: 1001 elements of 1 bytes, only "),
            "{e}"
        );
    }

    #[test]
    fn flight_card_longer_than_its_bound_refused() {
        // stamp, flyer "F", rocket_file "r", then a rocket claiming 2 MiB + 1 bytes.
        let mut bytes = vec![0x00, 0x01, 0x00, 0x00];
        bytes.extend_from_slice(&[0; 8]);
        bytes.extend_from_slice(&2u32.to_le_bytes());
        bytes.extend_from_slice(b"F\0\0\0");
        bytes.extend_from_slice(&2u32.to_le_bytes());
        bytes.extend_from_slice(b"r\0\0\0");
        bytes.extend_from_slice(&(2_097_153u32).to_le_bytes());
        let e = check::<FlightCard>(&bytes).expect_err("refused");
        assert_eq!(e, "rocket: 2097153 elements, at most 2097152 allowed");
    }

    #[test]
    fn huge_string_length_refused_without_allocating() {
        // stamp (8 bytes), then a motor name claiming 4 GiB.
        let mut bytes = vec![0x00, 0x01, 0x00, 0x00];
        bytes.extend_from_slice(&[0; 8]);
        bytes.extend_from_slice(&[0xff; 4]);
        let e = check::<MotorSelection>(&bytes).expect_err("refused");
        assert!(e.starts_with("motor: string of 4294967295 bytes"), "{e}");
        let e = Encoding::Cdr
            .decode::<MotorSelection>(&bytes)
            .expect_err("refused");
        assert!(e.to_string().contains("motor: string of"), "{e}");
    }

    #[test]
    fn bounded_sequence_too_long_refused() {
        // WindSample: stamp, speed, direction, then gust_mps[<=1] with 2 elements.
        let mut bytes = vec![0x00, 0x01, 0x00, 0x00];
        bytes.extend_from_slice(&[0; 24]);
        bytes.extend_from_slice(&2u32.to_le_bytes());
        bytes.extend_from_slice(&[0; 16]);
        let e = check::<WindSample>(&bytes).expect_err("refused");
        assert_eq!(e, "gust_mps: 2 elements, at most 1 allowed");
    }
}
