//! Fuzz target: see `fuzz/record_harness.rs`. The first byte picks raw bytes into the record
//! reader (`check_record_bytes`) or a well-formed record with extreme times, edge values and
//! corruption (`fuzz_record`), both replayed when they read.
#![no_main]

#[path = "../record_harness.rs"]
mod record_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    match data.split_first() {
        Some((b, rest)) if b % 4 == 0 => record_harness::check_record_bytes(rest),
        Some((_, rest)) => record_harness::fuzz_record(rest),
        None => {}
    }
});
