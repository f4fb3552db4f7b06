//! Gill WindSonic polar continuous output (the factory mode, M2).
//!
//! A frame is `<STX>Q,229,002.74,M,00,<ETX>16<CR><LF>`: STX 0x02, node address `A`–`Z`,
//! direction (3 digits, from the sensor's N mark; empty below 0.05 m/s), speed `sss.ss`, units
//! (`M` m/s, `N` knots, `P` mph, `K` km/h, `F` ft/min), a 2-digit status, each followed by a
//! comma, ETX 0x03, then the XOR of the bytes strictly between STX and ETX in two hex digits.
//!
//! Status `00` is a sample; every other code is an invalid reading with the manual's meaning
//! (`01` axis 1 failed, `02` axis 2 failed, `04` both axes failed, `08` NVM error, `09` ROM
//! error, `51` averaging still building). Error output padded with 9s (`999`, `999.99`) is
//! invalid too. Bytes outside a frame (the power-up banner, a stray CR/LF) are counted once per
//! run as ignored.

use crate::nmea::{checksum, parse_hex_byte};
use crate::units::speed_unit_factor;
use crate::{
    Event, Reading, Reference, Reject, check_direction, check_speed, excerpt, parse_number,
};

const STX: u8 = 0x02;
const ETX: u8 = 0x03;
/// Longest frame body kept (a frame is 18 bytes; Gill's other fields would still fit).
pub const MAX_FRAME_LEN: usize = 64;
/// Speeds below this carry no direction (m/s).
pub const CALM_MPS: f64 = 0.05;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    /// Outside a frame; `text` when bytes other than CR/LF were seen (banner, junk).
    Idle { text: bool },
    /// Between STX and ETX.
    Body,
    /// After ETX: the hex digits of the checksum read so far.
    Sum { n: u8, hex: [u8; 2] },
    /// A frame ran over [`MAX_FRAME_LEN`]: skip to the next STX.
    Skip,
}

/// Turns a byte stream into readings and counted rejects.
#[derive(Clone, Debug)]
pub struct GillDecoder {
    buf: Vec<u8>,
    state: State,
}

impl Default for GillDecoder {
    fn default() -> Self {
        Self::new()
    }
}

impl GillDecoder {
    /// A decoder waiting for the first STX.
    pub fn new() -> Self {
        Self {
            buf: Vec::with_capacity(MAX_FRAME_LEN),
            state: State::Idle { text: false },
        }
    }

    /// Feeds bytes, calling `out` with every event they complete.
    pub fn feed(&mut self, bytes: &[u8], out: &mut impl FnMut(Event)) {
        for &b in bytes {
            self.push(b, out);
        }
    }

    /// Feeds bytes and returns the events they complete.
    pub fn decode(&mut self, bytes: &[u8]) -> Vec<Event> {
        let mut v = Vec::new();
        self.feed(bytes, &mut |e| v.push(e));
        v
    }

    fn push(&mut self, b: u8, out: &mut impl FnMut(Event)) {
        match (self.state, b) {
            (State::Idle { text }, STX) => {
                if text {
                    out(Event::Reject(Reject::ignored(
                        "text outside a frame (power-up banner?)",
                    )));
                }
                self.begin();
            }
            (State::Idle { .. }, b'\r' | b'\n') => {}
            (State::Idle { .. }, _) => self.state = State::Idle { text: true },
            (State::Body, STX) => {
                out(Event::Reject(Reject::invalid(format!(
                    "frame cut off by the next STX: {}",
                    excerpt(&self.buf)
                ))));
                self.begin();
            }
            (State::Body, ETX) => self.state = State::Sum { n: 0, hex: [0; 2] },
            (State::Body, _) => {
                if self.buf.len() >= MAX_FRAME_LEN {
                    out(Event::Reject(Reject::invalid(format!(
                        "frame longer than {MAX_FRAME_LEN} bytes: {}",
                        excerpt(&self.buf)
                    ))));
                    self.buf.clear();
                    self.state = State::Skip;
                } else {
                    self.buf.push(b);
                }
            }
            (State::Sum { .. }, STX) => {
                out(Event::Reject(Reject::bad_checksum(format!(
                    "frame without its checksum: {}",
                    excerpt(&self.buf)
                ))));
                self.begin();
            }
            (State::Sum { n, mut hex }, _) => {
                hex[usize::from(n)] = b;
                if n == 1 {
                    out(frame(&self.buf, &hex));
                    self.buf.clear();
                    self.state = State::Idle { text: false };
                } else {
                    self.state = State::Sum { n: 1, hex };
                }
            }
            (State::Skip, STX) => self.begin(),
            (State::Skip, _) => {}
        }
    }

    fn begin(&mut self) {
        self.buf.clear();
        self.state = State::Body;
    }
}

/// One frame: the body between STX and ETX and the two checksum characters after ETX.
pub fn frame(body: &[u8], sum: &[u8; 2]) -> Event {
    let Some(want) = parse_hex_byte(sum) else {
        return Event::Reject(Reject::bad_checksum(format!(
            "checksum must be two hex digits, got {:?}",
            excerpt(sum)
        )));
    };
    let got = checksum(body);
    if got != want {
        return Event::Reject(Reject::bad_checksum(format!(
            "checksum {want:02X} does not match the frame's {got:02X}: {}",
            excerpt(body)
        )));
    }
    match parse_body(body) {
        Ok(r) => Event::Reading(r),
        Err(r) => Event::Reject(r),
    }
}

/// What a status code means (the WindSonic manual's table).
pub fn status_meaning(code: &str) -> &'static str {
    match code {
        "00" => "OK",
        "01" => "axis 1 failed",
        "02" => "axis 2 failed",
        "04" => "both axes failed",
        "08" => "NVM error",
        "09" => "ROM error",
        "51" => "averaging still building",
        _ => "unknown status code",
    }
}

fn parse_body(body: &[u8]) -> Result<Reading, Reject> {
    let text = std::str::from_utf8(body)
        .ok()
        .filter(|t| t.bytes().all(|b| (0x20..=0x7e).contains(&b)))
        .ok_or_else(|| {
            Reject::invalid(format!("frame holds non-ASCII bytes: {}", excerpt(body)))
        })?;
    let fields: Vec<&str> = text.split(',').take(8).collect();
    let [address, direction, speed, unit, status, ""] = fields[..] else {
        return Err(Reject::invalid(format!(
            "frame must be address,direction,speed,units,status, got {:?}",
            excerpt(body)
        )));
    };
    if address.len() != 1 || !address.bytes().all(|b| b.is_ascii_uppercase()) {
        return Err(Reject::invalid(format!(
            "node address must be one letter A-Z, got {:?}",
            excerpt(address.as_bytes())
        )));
    }
    if status != "00" {
        return Err(Reject::invalid(format!(
            "sensor status {}: {}",
            excerpt(status.as_bytes()),
            status_meaning(status)
        )));
    }
    let factor = speed_unit_factor(unit).ok_or_else(|| {
        Reject::invalid(format!(
            "units must be M, N, P, K or F, got {:?}",
            excerpt(unit.as_bytes())
        ))
    })?;
    let speed = parse_number(speed)
        .filter(|_| !speed.starts_with(['-', '+']))
        .ok_or_else(|| {
            Reject::invalid(format!(
                "speed must be a number, got {:?}",
                excerpt(speed.as_bytes())
            ))
        })?;
    if speed >= 999.0 {
        return Err(Reject::invalid(format!("speed {speed} is the error fill")));
    }
    let speed_mps = check_speed("speed", speed * factor)?;
    let direction_deg = if direction.is_empty() {
        if speed_mps >= CALM_MPS {
            return Err(Reject::invalid(format!(
                "direction is empty at {speed_mps} m/s (only below {CALM_MPS} m/s)"
            )));
        }
        None
    } else {
        let d = parse_number(direction)
            .filter(|_| direction.bytes().all(|b| b.is_ascii_digit()))
            .ok_or_else(|| {
                Reject::invalid(format!(
                    "direction must be digits, got {:?}",
                    excerpt(direction.as_bytes())
                ))
            })?;
        if d >= 999.0 {
            return Err(Reject::invalid(format!("direction {d} is the error fill")));
        }
        Some(check_direction("direction", d)?)
    };
    Ok(Reading::new(speed_mps, direction_deg, Reference::Sensor))
}

/// Builds a frame with its checksum (tests and simulators).
pub fn encode(body: &str) -> Vec<u8> {
    let mut v = vec![STX];
    v.extend_from_slice(body.as_bytes());
    v.push(ETX);
    v.extend_from_slice(format!("{:02X}\r\n", checksum(body.as_bytes())).as_bytes());
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RejectKind;

    #[test]
    fn reference_frame_and_checksum() {
        assert_eq!(checksum(b"Q,229,002.74,M,00,"), 0x16);
        let mut d = GillDecoder::new();
        let ev = d.decode(b"\x02Q,229,002.74,M,00,\x0316\r\n");
        assert_eq!(
            ev,
            vec![Event::Reading(Reading::new(
                2.74,
                Some(229.0),
                Reference::Sensor
            ))]
        );
    }

    #[test]
    fn calm_has_no_direction() {
        let ev = GillDecoder::new().decode(&encode("Q,,000.04,M,00,"));
        assert!(
            matches!(&ev[..], [Event::Reading(r)] if r.direction_deg.is_none() && r.speed_mps == 0.04),
            "{ev:?}"
        );
        let ev = GillDecoder::new().decode(&encode("Q,,001.04,M,00,"));
        assert!(matches!(&ev[..], [Event::Reject(r)] if r.kind == RejectKind::Invalid));
    }

    #[test]
    fn banner_skipped_then_frames() {
        let mut s = b"WindSonic\r\nGill Instruments Ltd\r\nV2.35\r\n".to_vec();
        s.extend(encode("Q,229,002.74,M,00,"));
        s.extend(encode("Q,180,010.00,N,00,"));
        let ev = GillDecoder::new().decode(&s);
        assert!(
            matches!(&ev[0], Event::Reject(r) if r.kind == RejectKind::Ignored),
            "{ev:?}"
        );
        assert!(
            matches!(&ev[2], Event::Reading(r) if (r.speed_mps - 10.0 * 1852.0 / 3600.0).abs() < 1e-12)
        );
        assert_eq!(ev.len(), 3);
    }

    #[test]
    fn status_codes_are_invalid_with_their_meaning() {
        for (code, meaning) in [
            ("01", "axis 1"),
            ("02", "axis 2"),
            ("04", "both"),
            ("08", "NVM"),
            ("09", "ROM"),
            ("51", "averaging"),
        ] {
            let ev = GillDecoder::new().decode(&encode(&format!("Q,999,999.99,M,{code},")));
            match &ev[..] {
                [Event::Reject(r)] => {
                    assert_eq!(r.kind, RejectKind::Invalid);
                    assert!(r.reason.contains(meaning), "{r}");
                }
                e => panic!("{code}: {e:?}"),
            }
        }
    }

    #[test]
    fn bad_frames_are_counted() {
        let cases: Vec<(Vec<u8>, RejectKind)> = vec![
            (
                b"\x02Q,229,002.74,M,00,\x0317\r\n".to_vec(),
                RejectKind::BadChecksum,
            ),
            (
                b"\x02Q,229,002.74,M,00,\x03zz\r\n".to_vec(),
                RejectKind::BadChecksum,
            ),
            (encode("Q,229,002.74,M,00"), RejectKind::Invalid),
            (encode("q,229,002.74,M,00,"), RejectKind::Invalid),
            (encode("Q,229,002.74,X,00,"), RejectKind::Invalid),
            (encode("Q,400,002.74,M,00,"), RejectKind::Invalid),
            (encode("Q,999,002.74,M,00,"), RejectKind::Invalid),
            (encode("Q,229,-02.74,M,00,"), RejectKind::Invalid),
            (encode("Q,22.9,002.74,M,00,"), RejectKind::Invalid),
        ];
        for (bytes, want) in cases {
            let ev = GillDecoder::new().decode(&bytes);
            assert!(
                matches!(&ev[..], [Event::Reject(r)] if r.kind == want),
                "{}: {ev:?}",
                excerpt(&bytes)
            );
        }
    }

    #[test]
    fn long_frame_resyncs() {
        let mut s = vec![STX];
        s.extend(std::iter::repeat_n(b'9', 1000));
        s.extend(encode("Q,229,002.74,M,00,"));
        let ev = GillDecoder::new().decode(&s);
        assert!(
            matches!(&ev[..], [Event::Reject(_), Event::Reading(_)]),
            "{ev:?}"
        );
    }

    proptest::proptest! {
        #[test]
        fn any_bytes_never_panic(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..2000)) {
            let mut d = GillDecoder::new();
            for e in d.decode(&bytes) {
                if let Event::Reading(r) = e {
                    proptest::prop_assert!(r.speed_mps.is_finite() && r.speed_mps >= 0.0);
                }
            }
            proptest::prop_assert!(d.buf.len() <= MAX_FRAME_LEN);
        }
    }
}
