//! Fuzz target: see `fuzz/harness.rs` (`check_cdr`).
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::check_cdr(data);
});
