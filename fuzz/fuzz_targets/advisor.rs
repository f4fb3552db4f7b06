//! Fuzz target: see `fuzz/harness.rs` (`fuzz_advisor`). Counts the runs that produced a GO, and
//! those that produced a GO with a recovery field configured (each such GO passed the oracle's
//! field check), and prints them at each power of two from 4096 runs; from 262 144 runs it
//! fails (panics) when fewer than 0.5 % had a GO or fewer than 0.01 % a GO with a field: a
//! stream that never yields GO checks nothing.
#![no_main]

#[path = "../harness.rs"]
mod harness;

static GO: harness::GoCounter = harness::GoCounter::new();

/// Runs with a GO, per mille, below which the target fails.
const GO_FLOOR_PER_MILLE: u64 = 5;

/// Runs with a GO under a recovery field, per million, below which the target fails.
const FIELD_GO_FLOOR_PPM: u64 = 100;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let counts = GO.add(harness::fuzz_advisor(data));
    let (runs, with_go, go) = counts;
    if runs >= 4096 && runs.is_power_of_two() {
        let field = GO.field();
        eprintln!(
            "advisor: {with_go} of {runs} runs produced a GO ({go} GO advice); {} of the {} runs with a field did",
            field.2, field.1
        );
        if runs >= 262_144 {
            harness::assert_go_floor("advisor fuzz target", counts, GO_FLOOR_PER_MILLE);
            harness::assert_field_go_floor("advisor fuzz target", field, FIELD_GO_FLOOR_PPM);
        }
    }
});
