//! The node's memory, as the status reports it: the heap it holds and its resident set.
//!
//! RSS alone says little about whether the node keeps what it receives: glibc keeps freed
//! memory in per-thread arenas and its high-water mark steps up when threads contend (measured
//! here: 22 → 48 MiB RSS during a 10 kHz wind flood on a busy machine, flat at 26 MiB on an idle
//! one, for the same bounded queues). The `tipoff` binary therefore installs `stats_alloc`'s
//! counting wrapper of the system allocator as its global allocator (see `main.rs`), and the
//! status reports the bytes allocated and not yet freed — exact, and independent of the
//! allocator's caching. Cost: a few atomic adds per allocation.

use std::alloc::System;

use stats_alloc::{INSTRUMENTED_SYSTEM, StatsAlloc};

/// The allocator the `tipoff` binary installs (`#[global_allocator]` in `main.rs`).
pub static COUNTING: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Heap bytes held now; 0 when [`COUNTING`] is not the global allocator (nothing passes
/// through its counters then, as in unit tests).
pub fn heap_live_bytes() -> u64 {
    let s = COUNTING.stats();
    // stats_alloc books a realloc's growth in `bytes_allocated` and its shrinking in
    // `bytes_deallocated` (and the net again in `bytes_reallocated`, not added here).
    s.bytes_allocated.saturating_sub(s.bytes_deallocated) as u64
}

/// The process's resident set size in bytes (Linux `/proc/self/status`, `VmRSS`); 0 elsewhere.
pub fn rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| {
            status
                .lines()
                .find_map(|l| l.strip_prefix("VmRSS:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or(0, |kib| kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_the_counting_allocator_the_heap_reads_zero() {
        // Unit tests run under the default allocator.
        assert_eq!(heap_live_bytes(), 0);
    }

    #[test]
    fn rss_is_reported_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(rss_bytes() > 1024 * 1024, "{}", rss_bytes());
        }
    }
}
