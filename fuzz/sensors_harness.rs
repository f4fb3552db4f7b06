//! The checks behind the sensor fuzz targets (`nmea`, `gill`, `tempest`, `ecowitt`), shared
//! with the bounded proptest run of the normal test suite (`tests/tests/integration/fuzz.rs`).
//!
//! For any bytes: no panic; every reading is in range (speed finite `0 ..= 75` m/s, direction
//! `0 ..< 360` deg or none, gust in range) and becomes a valid `WindSample` through a
//! `Mounting`; every reject has a short, printable reason (it goes to the log and the status
//! topic); a stream fed in two pieces gives the same events as fed whole.

#![allow(dead_code)]

use tipoff_msgs::Time;
use tipoff_sensors::gill::GillDecoder;
use tipoff_sensors::nmea::NmeaDecoder;
use tipoff_sensors::tempest::TempestDecoder;
use tipoff_sensors::{Event, Mounting, ecowitt};

/// Longest reject reason allowed (characters).
pub const MAX_REASON_CHARS: usize = 400;

fn check_event(e: &Event) {
    match e {
        Event::Reading(r) => {
            assert!(
                r.speed_mps.is_finite() && (0.0..=75.0).contains(&r.speed_mps),
                "{r:?}"
            );
            if let Some(d) = r.direction_deg {
                assert!((0.0..360.0).contains(&d), "{r:?}");
            }
            if let Some(g) = r.gust_mps {
                assert!(g.is_finite() && (0.0..=75.0).contains(&g), "{r:?}");
            }
            let m = Mounting::new(123.4, -7.5, Some(3.0)).expect("valid mounting");
            let now = Time::from_secs_f64(1.7e9);
            let s = m
                .apply(r, "fuzz", now, 30.0)
                .expect("a reading makes a valid sample");
            assert!((0.0..360.0).contains(&s.direction_from_deg), "{s:?}");
        }
        Event::Reject(r) => {
            assert!(!r.reason.is_empty());
            assert!(r.reason.chars().count() <= MAX_REASON_CHARS, "{}", r.reason);
            assert!(
                r.reason.chars().all(|c| !c.is_control()),
                "reason must be printable: {:?}",
                r.reason
            );
        }
    }
}

/// The split point of a stream: the first byte picks it.
fn split(data: &[u8]) -> usize {
    data.first()
        .map_or(0, |&b| usize::from(b) * data.len() / 256)
}

/// NMEA: any bytes, whole and in two pieces, strict and lenient.
pub fn check_nmea(data: &[u8]) {
    for lenient in [false, true] {
        let whole = NmeaDecoder::new(lenient).decode(data);
        whole.iter().for_each(check_event);
        let mut d = NmeaDecoder::new(lenient);
        let (a, b) = data.split_at(split(data));
        let mut parts = d.decode(a);
        parts.extend(d.decode(b));
        assert_eq!(whole, parts);
    }
}

/// Gill: any bytes, whole and in two pieces.
pub fn check_gill(data: &[u8]) {
    let whole = GillDecoder::new().decode(data);
    whole.iter().for_each(check_event);
    let mut d = GillDecoder::new();
    let (a, b) = data.split_at(split(data));
    let mut parts = d.decode(a);
    parts.extend(d.decode(b));
    assert_eq!(whole, parts);
}

/// Tempest: the bytes as one datagram, then split at newlines as several (with and without
/// a serial filter; the duplicate memory is exercised across them).
pub fn check_tempest(data: &[u8]) {
    for serial in [None, Some("ST-00055227".to_string())] {
        let mut d = TempestDecoder::new(serial);
        check_event(&d.decode(data));
        for datagram in data.split(|&b| b == b'\n') {
            check_event(&d.decode(datagram));
        }
    }
}

/// Ecowitt: the bytes as a body, and as an HTTP request whose body, when complete, is decoded.
pub fn check_ecowitt(data: &[u8]) {
    check_event(&ecowitt::decode_body(data));
    match ecowitt::parse_request(data) {
        Ok(ecowitt::Parsed::Complete(req)) => {
            assert!(req.consumed <= data.len());
            assert!(req.body.len() <= ecowitt::MAX_BODY_LEN);
            check_event(&ecowitt::decode_body(&req.body));
        }
        Ok(ecowitt::Parsed::Partial) => {}
        Err(r) => check_event(&Event::Reject(r)),
    }
}
