//! Ecowitt (and Ambient Weather) "custom server" uploads: an HTTP POST whose body is
//! `application/x-www-form-urlencoded`, e.g. `PASSKEY=…&stationtype=WH2650A_V1.6.8&dateutc=
//! 2021-12-24+11:31:57&…&winddir=261&windspeedmph=8.95&windgustmph=14.76&…&model=WH2650`.
//!
//! Always imperial: `windspeedmph` and `windgustmph` in statute mph, `winddir` in degrees from
//! the station's north mark, `dateutc` UTC (`now` from some Ambient firmware means "no stamp").
//! [`parse_request`] frames the HTTP request (head through [`httparse`], body bounded by
//! `Content-Length`); [`decode_body`] turns the body into a reading. The passkey and every other
//! field are never logged. A body without wind fields (a station with no wind sensor) is ignored.

use crate::units::MPS_PER_MPH;
use crate::{
    Event, Reading, Reference, Reject, check_direction, check_speed, excerpt, parse_number,
};

/// Largest request head (bytes).
pub const MAX_HEAD_LEN: usize = 4096;
/// Largest body (bytes); a full Ecowitt upload is about 1 KiB.
pub const MAX_BODY_LEN: usize = 8192;
/// Headers parsed at most.
const MAX_HEADERS: usize = 32;

/// One complete HTTP request.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Request {
    /// `POST`, `GET`, …
    pub method: String,
    /// The path as sent, e.g. `/data/report/`.
    pub path: String,
    /// The body (`Content-Length` bytes).
    pub body: Vec<u8>,
    /// Bytes of the buffer this request used (head and body).
    pub consumed: usize,
}

/// What the bytes received so far hold.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Parsed {
    /// Not a whole request yet: read more (the buffer stays under the bounds).
    Partial,
    /// A whole request.
    Complete(Request),
}

/// Frames one HTTP/1.x request from the start of `buf`. Errors (counted as invalid) for a
/// malformed head, a head over [`MAX_HEAD_LEN`], a body over [`MAX_BODY_LEN`] or chunked
/// transfer encoding (stations send `Content-Length`).
pub fn parse_request(buf: &[u8]) -> Result<Parsed, Reject> {
    let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
    let mut req = httparse::Request::new(&mut headers);
    let head_len = match req.parse(buf) {
        Ok(httparse::Status::Complete(n)) => n,
        Ok(httparse::Status::Partial) if buf.len() > MAX_HEAD_LEN => {
            return Err(Reject::invalid(format!(
                "HTTP head longer than {MAX_HEAD_LEN} bytes"
            )));
        }
        Ok(httparse::Status::Partial) => return Ok(Parsed::Partial),
        Err(e) => return Err(Reject::invalid(format!("not an HTTP request: {e}"))),
    };
    if head_len > MAX_HEAD_LEN {
        return Err(Reject::invalid(format!(
            "HTTP head longer than {MAX_HEAD_LEN} bytes"
        )));
    }
    let mut content_length = 0usize;
    for h in req.headers.iter() {
        if h.name.eq_ignore_ascii_case("content-length") {
            content_length = std::str::from_utf8(h.value)
                .ok()
                .and_then(|v| v.trim().parse().ok())
                .ok_or_else(|| {
                    Reject::invalid(format!(
                        "Content-Length must be a number, got {:?}",
                        excerpt(h.value)
                    ))
                })?;
        } else if h.name.eq_ignore_ascii_case("transfer-encoding") {
            return Err(Reject::invalid(
                "chunked transfer encoding is not supported (send Content-Length)",
            ));
        }
    }
    if content_length > MAX_BODY_LEN {
        return Err(Reject::invalid(format!(
            "body of {content_length} bytes is over {MAX_BODY_LEN}"
        )));
    }
    let end = head_len + content_length;
    if buf.len() < end {
        return Ok(Parsed::Partial);
    }
    Ok(Parsed::Complete(Request {
        method: req.method.unwrap_or_default().to_string(),
        path: req.path.unwrap_or_default().chars().take(256).collect(),
        body: buf[head_len..end].to_vec(),
        consumed: end,
    }))
}

/// The answer a station expects to any upload (it retries on anything but 2xx).
pub const RESPONSE_OK: &[u8] =
    b"HTTP/1.1 200 OK\r\nContent-Type: text/plain\r\nContent-Length: 2\r\nConnection: close\r\n\r\nOK";
/// The answer to a request that is not an upload.
pub const RESPONSE_BAD_REQUEST: &[u8] =
    b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\nConnection: close\r\n\r\n";

/// One upload body (form-encoded).
pub fn decode_body(body: &[u8]) -> Event {
    match decode_inner(body) {
        Ok(r) => Event::Reading(r),
        Err(r) => Event::Reject(r),
    }
}

fn decode_inner(body: &[u8]) -> Result<Reading, Reject> {
    if body.len() > MAX_BODY_LEN {
        return Err(Reject::invalid(format!(
            "body of {} bytes is over {MAX_BODY_LEN}",
            body.len()
        )));
    }
    let (mut speed, mut gust, mut dir, mut date) = (None, None, None, None);
    for (k, v) in form_urlencoded::parse(body) {
        let slot = match &*k {
            "windspeedmph" => &mut speed,
            "windgustmph" => &mut gust,
            "winddir" => &mut dir,
            "dateutc" => &mut date,
            _ => continue,
        };
        *slot = Some(v.into_owned());
    }
    let (Some(speed), Some(dir)) = (speed, dir) else {
        return Err(Reject::ignored(
            "upload without windspeedmph and winddir (no wind sensor?)",
        ));
    };
    let field = |name: &str, v: &str| {
        parse_number(v).ok_or_else(|| {
            Reject::invalid(format!(
                "{name} must be a number, got {:?}",
                excerpt(v.as_bytes())
            ))
        })
    };
    let speed_mps = check_speed("windspeedmph", field("windspeedmph", &speed)? * MPS_PER_MPH)?;
    let direction = check_direction("winddir", field("winddir", &dir)?)?;
    let mut r = Reading::new(speed_mps, Some(direction), Reference::Sensor);
    if let Some(g) = gust.filter(|g| !g.is_empty()) {
        r.gust_mps = Some(check_speed(
            "windgustmph",
            field("windgustmph", &g)? * MPS_PER_MPH,
        )?);
    }
    if let Some(d) = date.filter(|d| d != "now" && !d.is_empty()) {
        r.epoch_s = Some(parse_dateutc(&d).ok_or_else(|| {
            Reject::invalid(format!(
                "dateutc must be YYYY-MM-DD HH:MM:SS, got {:?}",
                excerpt(d.as_bytes())
            ))
        })?);
    }
    Ok(r)
}

/// `YYYY-MM-DD HH:MM:SS` (UTC) as seconds since the Unix epoch.
pub fn parse_dateutc(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    if b.len() != 19
        || b[4] != b'-'
        || b[7] != b'-'
        || !matches!(b[10], b' ' | b'T')
        || b[13] != b':'
        || b[16] != b':'
    {
        return None;
    }
    let n = |r: std::ops::Range<usize>| -> Option<i64> {
        let t = s.get(r)?;
        t.bytes()
            .all(|c| c.is_ascii_digit())
            .then(|| t.parse().ok())?
    };
    let (y, mo, d) = (n(0..4)?, n(5..7)?, n(8..10)?);
    let (h, mi, se) = (n(11..13)?, n(14..16)?, n(17..19)?);
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) || h > 23 || mi > 59 || se > 60 {
        return None;
    }
    Some((days_from_civil(y, mo, d) * 86_400 + h * 3600 + mi * 60 + se) as f64)
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RejectKind;

    const BODY: &str = "PASSKEY=0123456789ABCDEF&stationtype=WH2650A_V1.6.8&dateutc=2021-12-24+11:31:57&tempinf=71.6&humidityin=37&baromrelin=30.138&baromabsin=29.234&tempf=42.8&humidity=82&winddir=261&windspeedmph=8.95&windgustmph=14.76&maxdailygust=21.70&solarradiation=0.00&uv=0&rainratein=0.000&freq=915M&model=WH2650";

    #[test]
    fn reference_body_in_si() {
        let Event::Reading(r) = decode_body(BODY.as_bytes()) else {
            panic!("reading")
        };
        assert!((r.speed_mps - 8.95 * 0.44704).abs() < 1e-12);
        assert!((r.gust_mps.expect("gust") - 14.76 * 0.44704).abs() < 1e-12);
        assert_eq!(r.direction_deg, Some(261.0));
        // 2021-12-24T11:31:57Z.
        assert_eq!(r.epoch_s, Some(1_640_345_517.0));
    }

    #[test]
    fn dates() {
        assert_eq!(parse_dateutc("1970-01-01 00:00:00"), Some(0.0));
        assert_eq!(parse_dateutc("2000-03-01 00:00:00"), Some(951_868_800.0));
        for bad in [
            "",
            "2021-13-01 00:00:00",
            "2021-12-24+11:31:57",
            "2021-1-24 11:31:57",
            "now",
        ] {
            assert_eq!(parse_dateutc(bad), None, "{bad}");
        }
    }

    #[test]
    fn bad_bodies() {
        let kind = |b: &str| match decode_body(b.as_bytes()) {
            Event::Reject(r) => Some(r.kind),
            Event::Reading(_) => None,
        };
        assert_eq!(kind("tempf=42.8"), Some(RejectKind::Ignored));
        assert_eq!(
            kind("winddir=261&windspeedmph=abc"),
            Some(RejectKind::Invalid)
        );
        assert_eq!(
            kind("winddir=400&windspeedmph=1"),
            Some(RejectKind::Invalid)
        );
        assert_eq!(
            kind("winddir=40&windspeedmph=1000"),
            Some(RejectKind::Invalid)
        );
        assert_eq!(
            kind("winddir=40&windspeedmph=1&dateutc=yesterday"),
            Some(RejectKind::Invalid)
        );
        assert_eq!(
            kind("winddir=40&windspeedmph=1&dateutc=now&windgustmph="),
            None
        );
        // Ambient's field names are the same.
        assert_eq!(
            kind("MAC=00:11&dateutc=now&winddir=230&windspeedmph=12&windgustmph=12"),
            None
        );
    }

    #[test]
    fn http_framing() {
        let req = format!(
            "POST /data/report/ HTTP/1.1\r\nHost: 192.168.1.10\r\nContent-Type: application/x-www-form-urlencoded\r\nContent-Length: {}\r\n\r\n{BODY}",
            BODY.len()
        );
        let bytes = req.as_bytes();
        assert_eq!(parse_request(&bytes[..40]), Ok(Parsed::Partial));
        assert_eq!(
            parse_request(&bytes[..bytes.len() - 1]),
            Ok(Parsed::Partial)
        );
        let Ok(Parsed::Complete(r)) = parse_request(bytes) else {
            panic!("complete")
        };
        assert_eq!(
            (r.method.as_str(), r.path.as_str()),
            ("POST", "/data/report/")
        );
        assert_eq!(r.body, BODY.as_bytes());
        assert_eq!(r.consumed, bytes.len());
        for bad in [
            "GARBAGE\x00\r\n\r\n".to_string(),
            "POST / HTTP/1.1\r\nContent-Length: x\r\n\r\n".to_string(),
            format!(
                "POST / HTTP/1.1\r\nContent-Length: {}\r\n\r\n",
                MAX_BODY_LEN + 1
            ),
            "POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n".to_string(),
        ] {
            let e = parse_request(bad.as_bytes()).expect_err(&bad);
            assert_eq!(e.kind, RejectKind::Invalid);
        }
        let long = format!("POST /{} HTTP/1.1\r\n", "a".repeat(MAX_HEAD_LEN + 10));
        assert!(parse_request(long.as_bytes()).is_err());
    }
}
