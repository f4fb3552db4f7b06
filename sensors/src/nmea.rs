//! NMEA 0183 wind sentences from a byte stream: `MWV` and `MWD`, any talker.
//!
//! A sentence is `$TTSSS,f1,…*hh<CR><LF>`, `hh` the XOR of every byte between `$` and `*` in
//! hex (either case). `MWV` is `angle,R|T,speed,K|M|N|S|P|F,A|V`; on a fixed mast both `R`
//! (relative) and `T` ("theoretical", corrected for a vessel's motion, of which a mast has none)
//! are angles from the sensor's north mark, so both are [`Reference::Sensor`] (the pitfall of
//! reading a true wind *angle* as a true *direction*). `MWD` is
//! `dirT,T,dirM,M,knots,N,mps,M`: the true direction when given, else the magnetic one; the
//! m/s speed when given, else knots.
//!
//! Not samples, each counted: status `V`, an empty or out-of-range field, an unknown unit, a bad
//! or missing checksum (a missing one is accepted only when [`NmeaDecoder::allow_no_checksum`]),
//! proprietary (`$P…`) and every other sentence, `!` (AIS) sentences, binary noise between
//! sentences, and lines longer than [`MAX_LINE_LEN`]. Each of those resynchronises at the next
//! `$`; the buffer never holds more than [`MAX_LINE_LEN`] bytes.

use crate::units::speed_unit_factor;
use crate::{
    Event, Reading, Reference, Reject, check_direction, check_speed, excerpt, parse_number,
};

/// Longest sentence kept, `$` to the last byte before CR/LF. NMEA allows 82 bytes with `$` and
/// CRLF; some bridges go a little over, so we allow 120 and drop (and count) anything longer.
pub const MAX_LINE_LEN: usize = 120;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    /// Between sentences; `noise` when junk was seen since the last one (counted once).
    Idle { noise: bool },
    /// Inside a sentence (the buffer holds it from the byte after `$`).
    Sentence,
    /// A line ran over [`MAX_LINE_LEN`] or held a non-ASCII byte: skip to the next `$`.
    Skip,
}

/// Turns a byte stream into MWV/MWD readings and counted rejects.
#[derive(Clone, Debug)]
pub struct NmeaDecoder {
    buf: Vec<u8>,
    state: State,
    /// Accept sentences without `*hh` (DIY sensors that send none). Off by default.
    pub allow_no_checksum: bool,
}

impl Default for NmeaDecoder {
    fn default() -> Self {
        Self::new(false)
    }
}

impl NmeaDecoder {
    /// A decoder; `allow_no_checksum` accepts sentences without `*hh`.
    pub fn new(allow_no_checksum: bool) -> Self {
        Self {
            buf: Vec::with_capacity(MAX_LINE_LEN),
            state: State::Idle { noise: false },
            allow_no_checksum,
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

    /// Ends the stream (EOF, a UDP datagram's end): a sentence without CR/LF is parsed as if
    /// terminated, junk since the last sentence is counted.
    pub fn flush(&mut self, out: &mut impl FnMut(Event)) {
        match self.state {
            State::Sentence => self.finish(out),
            State::Idle { noise: true } => out(Event::Reject(Reject::invalid(
                "bytes outside a sentence (noise before the next '$')",
            ))),
            _ => {}
        }
        self.state = State::Idle { noise: false };
        self.buf.clear();
    }

    fn push(&mut self, b: u8, out: &mut impl FnMut(Event)) {
        match (self.state, b) {
            (State::Idle { noise }, b'$') => {
                if noise {
                    out(Event::Reject(Reject::invalid(
                        "bytes outside a sentence (noise before the next '$')",
                    )));
                }
                self.begin();
            }
            (State::Idle { .. }, b'\r' | b'\n') => {}
            (State::Idle { .. }, _) => self.state = State::Idle { noise: true },
            (State::Sentence, b'$') => {
                out(Event::Reject(Reject::invalid(format!(
                    "sentence cut off by the next '$': ${}",
                    excerpt(&self.buf)
                ))));
                self.begin();
            }
            (State::Sentence, b'\r' | b'\n') => {
                self.finish(out);
                self.state = State::Idle { noise: false };
            }
            (State::Sentence, 0x20..=0x7e) => {
                if self.buf.len() >= MAX_LINE_LEN {
                    out(Event::Reject(Reject::invalid(format!(
                        "line longer than {MAX_LINE_LEN} bytes: ${}",
                        excerpt(&self.buf)
                    ))));
                    self.buf.clear();
                    self.state = State::Skip;
                } else {
                    self.buf.push(b);
                }
            }
            (State::Sentence, _) => {
                out(Event::Reject(Reject::invalid(format!(
                    "byte 0x{b:02x} inside a sentence: ${}",
                    excerpt(&self.buf)
                ))));
                self.buf.clear();
                self.state = State::Skip;
            }
            (State::Skip, b'$') => self.begin(),
            (State::Skip, b'\r' | b'\n') => self.state = State::Idle { noise: false },
            (State::Skip, _) => {}
        }
    }

    fn begin(&mut self) {
        self.buf.clear();
        self.state = State::Sentence;
    }

    fn finish(&mut self, out: &mut impl FnMut(Event)) {
        if !self.buf.is_empty() {
            out(parse_sentence(&self.buf, self.allow_no_checksum));
        }
        self.buf.clear();
    }
}

/// The XOR of `bytes` (NMEA's checksum of the bytes between `$` and `*`).
pub fn checksum(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0, |a, b| a ^ b)
}

fn hex_digit(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'a'..=b'f' => Some(b - b'a' + 10),
        b'A'..=b'F' => Some(b - b'A' + 10),
        _ => None,
    }
}

/// Two hex digits, either case.
pub(crate) fn parse_hex_byte(s: &[u8]) -> Option<u8> {
    match s {
        [h, l] => Some(hex_digit(*h)? << 4 | hex_digit(*l)?),
        _ => None,
    }
}

/// One sentence, the bytes after `$` up to (not including) CR/LF; printable ASCII only.
pub fn parse_sentence(line: &[u8], allow_no_checksum: bool) -> Event {
    match parse_checked(line, allow_no_checksum) {
        Ok(r) => Event::Reading(r),
        Err(r) => Event::Reject(r),
    }
}

fn parse_checked(line: &[u8], allow_no_checksum: bool) -> Result<Reading, Reject> {
    let body = match line.iter().position(|&b| b == b'*') {
        Some(star) => {
            let (body, sum) = (&line[..star], &line[star + 1..]);
            let Some(want) = parse_hex_byte(sum) else {
                return Err(Reject::bad_checksum(format!(
                    "checksum must be two hex digits, got {:?}: ${}",
                    excerpt(sum),
                    excerpt(line)
                )));
            };
            let got = checksum(body);
            if got != want {
                return Err(Reject::bad_checksum(format!(
                    "checksum {want:02X} does not match the sentence's {got:02X}: ${}",
                    excerpt(line)
                )));
            }
            body
        }
        None if allow_no_checksum => line,
        None => {
            return Err(Reject::bad_checksum(format!(
                "no checksum (allow it with --allow-no-checksum): ${}",
                excerpt(line)
            )));
        }
    };
    // Printable ASCII only reaches here (the framer drops anything else).
    let text = std::str::from_utf8(body).map_err(|_| Reject::invalid("not ASCII"))?;
    let mut fields = text.split(',');
    let address = fields.next().unwrap_or_default();
    if address.starts_with('P') {
        return Err(Reject::ignored(format!(
            "proprietary sentence ${}",
            excerpt(address.as_bytes())
        )));
    }
    if address.len() != 5 || !address.bytes().all(|b| b.is_ascii_alphanumeric()) {
        return Err(Reject::invalid(format!(
            "address field must be a 2-letter talker and a 3-letter sentence, got {:?}",
            excerpt(address.as_bytes())
        )));
    }
    let fields: Vec<&str> = fields.take(16).collect();
    match &address[2..] {
        "MWV" => mwv(&fields, allow_no_checksum),
        "MWD" => mwd(&fields),
        other => Err(Reject::ignored(format!("sentence {other} is not wind"))),
    }
}

fn required<'a>(fields: &[&'a str], i: usize, name: &str) -> Result<&'a str, Reject> {
    match fields.get(i) {
        Some(f) if !f.is_empty() => Ok(f),
        Some(_) => Err(Reject::invalid(format!("{name} is empty"))),
        None => Err(Reject::invalid(format!("{name} is missing"))),
    }
}

fn number(fields: &[&str], i: usize, name: &str) -> Result<f64, Reject> {
    let f = required(fields, i, name)?;
    parse_number(f).ok_or_else(|| {
        Reject::invalid(format!(
            "{name} must be a number, got {:?}",
            excerpt(f.as_bytes())
        ))
    })
}

/// `MWV,angle,R|T,speed,unit,status`. A status field missing entirely (DIY sensors) is taken
/// as valid only together with `allow_no_checksum`, the same leniency.
fn mwv(fields: &[&str], lenient: bool) -> Result<Reading, Reject> {
    match fields.get(4).copied() {
        Some("A") => {}
        Some("V") => return Err(Reject::invalid("MWV status V (data not valid)")),
        None if lenient => {}
        Some(s) => {
            return Err(Reject::invalid(format!(
                "MWV status must be A or V, got {:?}",
                excerpt(s.as_bytes())
            )));
        }
        None => return Err(Reject::invalid("MWV status is missing")),
    }
    match required(fields, 1, "MWV reference")? {
        "R" | "T" => {}
        r => {
            return Err(Reject::invalid(format!(
                "MWV reference must be R or T, got {:?}",
                excerpt(r.as_bytes())
            )));
        }
    }
    let angle = check_direction("MWV angle", number(fields, 0, "MWV angle")?)?;
    let unit = required(fields, 3, "MWV unit")?;
    let factor = speed_unit_factor(unit).ok_or_else(|| {
        Reject::invalid(format!(
            "MWV unit must be K, M, N, S, P or F, got {:?}",
            excerpt(unit.as_bytes())
        ))
    })?;
    let speed = check_speed("MWV speed", number(fields, 2, "MWV speed")? * factor)?;
    Ok(Reading::new(speed, Some(angle), Reference::Sensor))
}

/// `MWD,dirT,T,dirM,M,knots,N,mps,M`.
fn mwd(fields: &[&str]) -> Result<Reading, Reject> {
    let given = |i: usize| fields.get(i).is_some_and(|f| !f.is_empty());
    let (direction, reference) = if given(0) {
        unit_letter(fields, 1, "MWD true direction", "T")?;
        (number(fields, 0, "MWD true direction")?, Reference::True)
    } else if given(2) {
        unit_letter(fields, 3, "MWD magnetic direction", "M")?;
        (
            number(fields, 2, "MWD magnetic direction")?,
            Reference::Magnetic,
        )
    } else {
        return Err(Reject::invalid(
            "MWD direction is empty (true and magnetic)",
        ));
    };
    let direction = check_direction("MWD direction", direction)?;
    let speed = if given(6) {
        unit_letter(fields, 7, "MWD speed", "M")?;
        number(fields, 6, "MWD speed (m/s)")?
    } else if given(4) {
        unit_letter(fields, 5, "MWD speed", "N")?;
        number(fields, 4, "MWD speed (knots)")? * crate::units::MPS_PER_KNOT
    } else {
        return Err(Reject::invalid("MWD speed is empty (knots and m/s)"));
    };
    let speed = check_speed("MWD speed", speed)?;
    Ok(Reading::new(speed, Some(direction), reference))
}

fn unit_letter(fields: &[&str], i: usize, name: &str, want: &str) -> Result<(), Reject> {
    match fields.get(i).copied() {
        Some(u) if u == want => Ok(()),
        u => Err(Reject::invalid(format!(
            "{name} must be followed by {want}, got {:?}",
            u.map(|u| excerpt(u.as_bytes()))
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RejectKind;
    use rstest::rstest;

    fn one(line: &str) -> Event {
        let mut d = NmeaDecoder::new(false);
        let mut ev = d.decode(format!("{line}\r\n").as_bytes());
        assert_eq!(ev.len(), 1, "{line}: {ev:?}");
        ev.remove(0)
    }

    fn reading(line: &str) -> Reading {
        match one(line) {
            Event::Reading(r) => r,
            e => panic!("{line}: {e:?}"),
        }
    }

    fn kind(line: &str) -> RejectKind {
        match one(line) {
            Event::Reject(r) => r.kind,
            e => panic!("{line}: {e:?}"),
        }
    }

    /// The reference notes' real lines (every checksum recomputed there).
    #[rstest]
    #[case("$WIMWV,041.1,R,01.0,N,A*16", 41.1, 1.0 * 1852.0 / 3600.0)]
    #[case("$WIMWV,045,R,011.63,N,A*09", 45.0, 11.63 * 1852.0 / 3600.0)]
    #[case("$WIMWV,39,R,1.3,M,A*06", 39.0, 1.3)]
    #[case("$IIMWV,338,R,16.36,N,A*29", 338.0, 16.36 * 1852.0 / 3600.0)]
    #[case("$WIMWV,311.67,R,4.00,N,A*25", 311.67, 4.0 * 1852.0 / 3600.0)]
    fn mwv_real_lines(#[case] line: &str, #[case] dir: f64, #[case] mps: f64) {
        let r = reading(line);
        assert_eq!(r.reference, Reference::Sensor);
        assert!((r.direction_deg.expect("direction") - dir).abs() < 1e-9);
        assert!((r.speed_mps - mps).abs() <= 1e-12 * mps.max(1.0), "{r:?}");
    }

    fn with_sum(body: &str) -> String {
        format!("${body}*{:02X}", checksum(body.as_bytes()))
    }

    #[rstest]
    #[case("K", 36.0, 10.0)]
    #[case("M", 10.0, 10.0)]
    #[case("N", 10.0, 5.144_444_444_444_445)]
    #[case("S", 10.0, 4.4704)]
    #[case("P", 10.0, 4.4704)]
    #[case("F", 1000.0, 5.08)]
    fn mwv_units(#[case] unit: &str, #[case] value: f64, #[case] mps: f64) {
        let r = reading(&with_sum(&format!("WIMWV,90.0,T,{value},{unit},A")));
        assert!((r.speed_mps - mps).abs() < 1e-9 * mps, "{unit}: {r:?}");
    }

    #[test]
    fn mwd_true_and_magnetic() {
        let r = reading("$WIMWD,270.0,T,268.5,M,12.4,N,6.4,M*63");
        assert_eq!(r.reference, Reference::True);
        assert_eq!(r.direction_deg, Some(270.0));
        assert_eq!(r.speed_mps, 6.4);
        let r = reading(&with_sum("WIMWD,,T,268.5,M,12.4,N,,M"));
        assert_eq!(r.reference, Reference::Magnetic);
        assert_eq!(r.direction_deg, Some(268.5));
        assert!((r.speed_mps - 12.4 * 1852.0 / 3600.0).abs() < 1e-12);
    }

    #[test]
    fn checksum_either_case_and_any_talker() {
        let body = "MLMWV,214.8,R,0.1,K,A";
        let sum = checksum(body.as_bytes());
        for s in [format!("${body}*{sum:02x}"), format!("${body}*{sum:02X}")] {
            assert!((reading(&s).speed_mps - 0.1 / 3.6).abs() < 1e-12);
        }
    }

    #[rstest]
    #[case::bad_sum("$WIMWV,041.1,R,01.0,N,A*17", RejectKind::BadChecksum)]
    #[case::short_sum("$WIMWV,041.1,R,01.0,N,A*1", RejectKind::BadChecksum)]
    #[case::hex_junk("$WIMWV,041.1,R,01.0,N,A*1G", RejectKind::BadChecksum)]
    #[case::no_sum("$WIMWV,214.8,R,0.1,K,A", RejectKind::BadChecksum)]
    #[case::status_v("$WIMWV,,R,,M,V*02", RejectKind::Invalid)]
    #[case::proprietary("$PLCJE81,0,0*00", RejectKind::Ignored)]
    #[case::xdr("$WIXDR,C,19.5,C,TEMP*1A", RejectKind::Ignored)]
    fn rejects(#[case] line: &str, #[case] want: RejectKind) {
        // Recompute sums where the case wants a good one.
        let line = match want {
            RejectKind::BadChecksum => line.to_string(),
            _ => with_sum(&line[1..line.find('*').expect("star")]),
        };
        assert_eq!(kind(&line), want, "{line}");
    }

    #[rstest]
    #[case::empty_angle("WIMWV,,R,5.0,M,A")]
    #[case::empty_speed("WIMWV,10,R,,M,A")]
    #[case::bad_unit("WIMWV,10,R,5.0,X,A")]
    #[case::bad_ref("WIMWV,10,X,5.0,M,A")]
    #[case::angle_range("WIMWV,361,R,5.0,M,A")]
    #[case::negative("WIMWV,10,R,-5.0,M,A")]
    #[case::too_fast("WIMWV,10,R,200,M,A")]
    #[case::exponent("WIMWV,1e2,R,5.0,M,A")]
    #[case::no_status("WIMWV,10,R,5.0,M")]
    #[case::bad_status("WIMWV,10,R,5.0,M,X")]
    #[case::short_address("WIMW,10,R,5.0,M,A")]
    #[case::mwd_empty("WIMWD,,T,,M,12.4,N,6.4,M")]
    #[case::mwd_no_speed("WIMWD,270,T,,M,,N,,M")]
    #[case::mwd_wrong_letter("WIMWD,270,M,,M,,N,6.4,M")]
    fn invalid_fields(#[case] body: &str) {
        assert_eq!(kind(&with_sum(body)), RejectKind::Invalid, "{body}");
    }

    #[test]
    fn no_checksum_allowed_when_asked() {
        let mut d = NmeaDecoder::new(true);
        let ev = d.decode(b"$WIMWV,214.8,R,0.1,K\r\n$WIMWV,10,R,2,M,A\r\n");
        assert!(
            matches!(&ev[..], [Event::Reading(_), Event::Reading(_)]),
            "{ev:?}"
        );
        // A wrong checksum is still wrong.
        let ev = d.decode(b"$WIMWV,041.1,R,01.0,N,A*17\r\n");
        assert!(matches!(&ev[..], [Event::Reject(r)] if r.kind == RejectKind::BadChecksum));
    }

    #[test]
    fn noise_and_long_lines_resync_at_next_dollar() {
        let good = "$WIMWV,39,R,1.3,M,A*06\r\n";
        let mut stream = Vec::new();
        stream.extend_from_slice(b"\x00\xff\xfe garbage ");
        stream.extend_from_slice(good.as_bytes());
        stream.extend_from_slice(b"$WIMWV,39,R\x00\x01junk*06\r\n");
        stream.extend_from_slice(good.as_bytes());
        stream.push(b'$');
        stream.extend(std::iter::repeat_n(b'A', 5000));
        stream.extend_from_slice(good.as_bytes());
        stream.extend_from_slice(b"$WIMWV,39,R,1"); // cut off by the next '$'
        stream.extend_from_slice(good.as_bytes());
        let mut d = NmeaDecoder::new(false);
        let ev = d.decode(&stream);
        let readings = ev.iter().filter(|e| matches!(e, Event::Reading(_))).count();
        let invalid = ev
            .iter()
            .filter(|e| matches!(e, Event::Reject(r) if r.kind == RejectKind::Invalid))
            .count();
        assert_eq!(readings, 4, "{ev:?}");
        assert_eq!(invalid, 4, "{ev:?}");
        assert!(d.buf.capacity() <= MAX_LINE_LEN.next_power_of_two());
    }

    #[test]
    fn split_feeds_give_the_same_events() {
        let s = b"junk$WIMWV,39,R,1.3,M,A*06\r\n$IIMWV,338,R,16.36,N,A*29\r\n$GPGGA,1*00\r\n";
        let whole = NmeaDecoder::new(false).decode(s);
        let mut d = NmeaDecoder::new(false);
        let mut parts = Vec::new();
        for chunk in s.chunks(3) {
            parts.extend(d.decode(chunk));
        }
        assert_eq!(whole, parts);
        assert_eq!(whole.len(), 4);
    }

    #[test]
    fn flush_ends_an_unterminated_datagram() {
        let mut d = NmeaDecoder::new(false);
        assert!(d.decode(b"$WIMWV,39,R,1.3,M,A*06").is_empty());
        let mut ev = Vec::new();
        d.flush(&mut |e| ev.push(e));
        assert!(matches!(&ev[..], [Event::Reading(_)]), "{ev:?}");
    }

    proptest::proptest! {
        #[test]
        fn any_bytes_never_panic_and_buffer_stays_bounded(
            bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..2000),
            lenient in proptest::prelude::any::<bool>(),
        ) {
            let mut d = NmeaDecoder::new(lenient);
            for e in d.decode(&bytes) {
                if let Event::Reading(r) = e {
                    proptest::prop_assert!(r.speed_mps.is_finite() && r.speed_mps >= 0.0);
                    let dir = r.direction_deg.expect("NMEA readings carry a direction");
                    proptest::prop_assert!((0.0..360.0).contains(&dir));
                }
            }
            proptest::prop_assert!(d.buf.len() <= MAX_LINE_LEN);
        }
    }
}
