//! Fuzz target: bytes into the RASP and RockSim readers (see `fuzz/motors_harness.rs`).
#![no_main]

#[path = "../../motors_harness.rs"]
mod motors_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| motors_harness::check_motor_bytes(data));
