//! Fuzz target: see `fuzz/harness.rs` (`fuzz_advisor`). Counts the runs that produced a GO
//! and prints them at each power of two from 4096 runs, and from 262 144 runs fails (panics)
//! when fewer than 0.5 % had one: a stream that never yields GO checks nothing.
#![no_main]

#[path = "../harness.rs"]
mod harness;

static GO: harness::GoCounter = harness::GoCounter::new();

/// Runs with a GO, per mille, below which the target fails.
const GO_FLOOR_PER_MILLE: u64 = 5;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let counts = GO.add(harness::fuzz_advisor(data));
    let (runs, with_go, go) = counts;
    if runs >= 4096 && runs.is_power_of_two() {
        eprintln!("advisor: {with_go} of {runs} runs produced a GO ({go} GO advice)");
        if runs >= 262_144 {
            harness::assert_go_floor("advisor fuzz target", counts, GO_FLOOR_PER_MILLE);
        }
    }
});
