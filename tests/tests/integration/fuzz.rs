//! The bounded, in-CI equivalent of the cargo-fuzz targets (`fuzz/`): proptest feeds random
//! bytes to every JSON and CDR decoder and random byte streams (a rocket variant, a motor,
//! settings and up to 256 operations) to the advisor, through the same checks
//! (`fuzz/harness.rs`): no panic, a named error for bad input, every advice within the safety
//! invariants; and the record reader with `tipoff replay` (`fuzz/record_harness.rs`, the
//! `record_read` target): random bytes, and well-formed records with extreme times, edge values
//! and corruption, end in a record or a named error and a replay report, never a panic. A few
//! seconds in total.

#[path = "../../../fuzz/harness.rs"]
pub(crate) mod harness;

#[path = "../../../fuzz/record_harness.rs"]
pub(crate) mod record_harness;

#[path = "../../../fuzz/motors_harness.rs"]
pub(crate) mod motors_harness;

use proptest::prelude::*;
use proptest::test_runner::Config;

/// `cases` random cases, or `TIPOFF_PROPTEST_SCALE` times as many (a longer run by hand:
/// `TIPOFF_PROPTEST_SCALE=50 cargo test -p tipoff-tests -- fuzz:: safety::`).
pub(crate) fn config(cases: u32) -> Config {
    let scale: u32 = std::env::var("TIPOFF_PROPTEST_SCALE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    Config {
        cases: cases.saturating_mul(scale.max(1)),
        failure_persistence: None,
        ..Config::default()
    }
}

/// JSON-looking text: braces, keys of the messages, numbers, strings, garbage.
fn jsonish() -> impl Strategy<Value = Vec<u8>> {
    let token = prop_oneof![
        Just("{".to_string()),
        Just("}".to_string()),
        Just(",".to_string()),
        Just(":".to_string()),
        Just("null".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just("\"speed_mps\"".to_string()),
        Just("\"direction_from_deg\"".to_string()),
        Just("\"gust_mps\"".to_string()),
        Just("\"motor\"".to_string()),
        Just("\"count\"".to_string()),
        Just("\"source\"".to_string()),
        Just("\"stamp\"".to_string()),
        Just("\"sec\"".to_string()),
        Just("\"nanosec\"".to_string()),
        Just("1e309".to_string()),
        Just("-0".to_string()),
        any::<f64>().prop_map(|f| f.to_string()),
        any::<u32>().prop_map(|n| n.to_string()),
        "\"[a-zA-Z0-9 ]{0,12}\"".prop_map(|s| s),
    ];
    prop::collection::vec(token, 0..40).prop_map(|t| t.concat().into_bytes())
}

proptest! {
    #![proptest_config(config(1500))]

    #[test]
    fn decoders_random_bytes_named_errors_no_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        harness::check_decoders(&bytes);
    }

    #[test]
    fn json_decoders_jsonish_text_named_errors_no_panic(bytes in jsonish()) {
        harness::check_json(&bytes);
    }
}

/// Runs with a GO under a recovery field, per million (2 %), below which the advisor streams
/// fail.
const FIELD_GO_FLOOR_PPM: u64 = 20_000;

/// Random byte streams through the advisor, every advice checked by the oracle; the runs that
/// produced a GO are counted and must be at least 10 % of them (about 2 in 10 are: 77 of 400,
/// since GO needs the window to hold 3 samples over 3 s; the harness repeats the last wind as a
/// steady anemometer would), or the check would be vacuous; so are the runs with a recovery field
/// (about 3 in 8 of the setups) that produced a GO, each of which passed the oracle's field
/// check, and they must be at least 2 % of the runs (15 of 400, of 150 with a field: a GO there
/// needs a landing ellipse from a preview that fits the field).
#[test]
fn advisor_random_operation_streams_keep_invariants() {
    let mut runner = proptest::test_runner::TestRunner::new(config(400));
    let counter = harness::GoCounter::new();
    let result = runner.run(&prop::collection::vec(any::<u8>(), 0..1500), |bytes| {
        counter.add(harness::fuzz_advisor(&bytes));
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let counts = counter.get();
    let field = counter.field();
    eprintln!(
        "advisor streams: {} of {} runs produced a GO ({} GO advice); {} of the {} runs with a recovery field did",
        counts.1, counts.0, counts.2, field.2, field.1
    );
    harness::assert_go_floor("advisor streams", counts, 100);
    harness::assert_field_go_floor("advisor streams", field, FIELD_GO_FLOOR_PPM);
}

proptest! {
    #![proptest_config(config(300))]

    #[test]
    fn record_reader_random_bytes_named_error_no_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        // Half the cases start with the MCAP magic, so the reader gets past its first check.
        let mut with_magic = b"\x89MCAP0\r\n".to_vec();
        with_magic.extend_from_slice(&bytes);
        record_harness::check_record_bytes(&bytes);
        record_harness::check_record_bytes(&with_magic);
    }

    #[test]
    fn record_reader_extreme_times_and_corruption_no_panic(bytes in prop::collection::vec(any::<u8>(), 0..800)) {
        record_harness::fuzz_record(&bytes);
    }
}

#[test]
fn record_reader_fuzz_findings_no_panic() {
    // The `record_read` target's finding (through its first byte, 85 % 4 = 1, `fuzz_record`):
    // a chunk whose inner record overran it made mcap 0.26 subtract with overflow; the reader
    // now checks the chunk's framing first and names the overrun.
    let crash: [u8; 24] = [
        85, 0, 0, 0, 0, 255, 24, 0, 0, 0, 0, 0, 0, 0, 255, 255, 255, 255, 99, 0, 0, 0, 193, 99,
    ];
    record_harness::fuzz_record(&crash[1..]);
}

#[test]
fn decoders_valid_messages_decode_and_survive() {
    use tipoff_msgs::{Encoding, MotorSelection, WindSample};
    let wind = br#"{"speed_mps": 3.0, "direction_from_deg": 270, "gust_mps": 5.0}"#;
    assert_eq!(
        harness::check_json(wind),
        1,
        "a wind sample decodes as WindSample only"
    );
    let cdr = Encoding::Cdr
        .encode(&MotorSelection::new("C6").from_source("range-safety"))
        .expect("encodes");
    assert!(harness::check_decoder::<MotorSelection>(
        Encoding::Cdr,
        &cdr
    ));
    let bad = br#"{"speed_mps": -1, "direction_from_deg": 270}"#;
    let e = Encoding::Json
        .decode_valid::<WindSample>(bad)
        .expect_err("negative speed");
    assert!(e.to_string().starts_with("speed_mps "), "{e}");
}

#[path = "../../../fuzz/sensors_harness.rs"]
pub(crate) mod sensors_harness;

/// NMEA-looking text: `$`, talkers, the wind sentences, fields, checksums, line ends, noise.
fn nmeaish() -> impl Strategy<Value = Vec<u8>> {
    let token = prop_oneof![
        Just(b"$".to_vec()),
        Just(b"WIMWV".to_vec()),
        Just(b"IIMWD".to_vec()),
        Just(b"PLCJ".to_vec()),
        Just(b",".to_vec()),
        Just(b"*".to_vec()),
        Just(b"\r\n".to_vec()),
        Just(b"R".to_vec()),
        Just(b"T".to_vec()),
        Just(b"A".to_vec()),
        Just(b"V".to_vec()),
        Just(b"N".to_vec()),
        Just(b"M".to_vec()),
        "[0-9A-Fa-f]{2}".prop_map(String::into_bytes),
        "[0-9]{1,3}(\\.[0-9]{1,2})?".prop_map(String::into_bytes),
        prop::collection::vec(any::<u8>(), 0..4),
    ];
    prop::collection::vec(token, 0..60).prop_map(|t| t.concat())
}

proptest! {
    #![proptest_config(config(1000))]

    #[test]
    fn sensor_decoders_random_bytes_no_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        sensors_harness::check_nmea(&bytes);
        sensors_harness::check_gill(&bytes);
        sensors_harness::check_tempest(&bytes);
        sensors_harness::check_ecowitt(&bytes);
    }

    #[test]
    fn nmea_decoder_nmeaish_text_no_panic(bytes in nmeaish()) {
        sensors_harness::check_nmea(&bytes);
    }
}

/// RASP- and RockSim-looking text: headers, points (repeated, backward, zero, negative, huge),
/// tags and attributes, CR and LF, comments, garbage (the `motor_files` target's inputs).
fn motor_text() -> impl Strategy<Value = Vec<u8>> {
    let token = prop_oneof![
        Just("K9Z 54 400 6-10-P 1.0 2.0 AT\n".to_string()),
        Just("X 13 45 0 0.002 0.0066 E\r\n".to_string()),
        Just("; comment\n".to_string()),
        Just("0 0\n".to_string()),
        Just("\n".to_string()),
        Just("\r\n".to_string()),
        Just(" ".to_string()),
        (0u8..30, 0u16..2000).prop_map(|(t, f)| format!("{} {}\n", f64::from(t) / 10.0, f)),
        Just("1e400 5\n".to_string()),
        Just("NaN 1\n".to_string()),
        Just("0.5 -3\n".to_string()),
        Just("<engine code=\"G9X\" mfg=\"CTI\" dia=\"29\" len=\"124\" initWt=\"121\" propWt=\"36\" delays=\"5,8\">".to_string()),
        Just("</engine>".to_string()),
        Just("<data>".to_string()),
        Just("<!-- c -->".to_string()),
        (0u8..30, 0u16..2000)
            .prop_map(|(t, f)| format!("<eng-data t=\"{}\" f=\"{}\"/>", f64::from(t) / 10.0, f)),
        Just("<eng-data t='x' f='1'/>".to_string()),
        Just("<".to_string()),
        Just("\"".to_string()),
        "[ -~]{0,8}".prop_map(|s| s),
    ];
    prop::collection::vec(token, 0..60).prop_map(|t| t.concat().into_bytes())
}

proptest! {
    #![proptest_config(config(600))]

    #[test]
    fn motor_readers_random_bytes_named_errors_no_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        motors_harness::check_motor_bytes(&bytes);
    }

    #[test]
    fn motor_readers_motorish_text_valid_curves_or_named_errors(bytes in motor_text()) {
        motors_harness::check_motor_bytes(&bytes);
    }
}

#[test]
fn motor_readers_seeds_read() {
    // The fuzz target's seeds (fuzz/motors/seeds/motor_files/) are files the readers take, with
    // repairs (two points at t = 0, a backward point, a zero at burnout).
    for seed in ["repaired.eng", "two.rse"] {
        let path = crate::common::repo()
            .join("fuzz/motors/seeds/motor_files")
            .join(seed);
        let text = std::fs::read_to_string(&path).expect("seed");
        let parsed = tipoff_estimator::motor::read_file(&text, seed)
            .unwrap_or_else(|e| panic!("{seed}: {e}"));
        assert!(!parsed.repairs.is_empty(), "{seed}");
        motors_harness::check_motor_bytes(text.as_bytes());
    }
}
