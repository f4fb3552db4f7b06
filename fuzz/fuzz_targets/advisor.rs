//! Fuzz target: see `fuzz/harness.rs` (`fuzz_advisor`).
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::fuzz_advisor(data);
});
