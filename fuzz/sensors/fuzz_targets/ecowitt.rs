//! Fuzz target: see `fuzz/sensors_harness.rs` (`check_ecowitt`).
#![no_main]

#[path = "../../sensors_harness.rs"]
mod sensors_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    sensors_harness::check_ecowitt(data);
});
