//! `tipoff`: thin main; everything is in the library's `cli`.

/// Counts the heap the node holds, for `NodeStatus.heap_live_bytes` (see `memory`).
#[global_allocator]
static GLOBAL: &stats_alloc::StatsAlloc<std::alloc::System> = tipoff_node::memory::COUNTING;

fn main() -> std::process::ExitCode {
    tipoff_node::cli::main()
}
