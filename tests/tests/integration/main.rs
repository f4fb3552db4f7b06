//! Integration tests: one binary, a module per area.
mod plots;
mod zenoh_node;
