//! Integration tests: one binary, a module per area.
mod cli;
mod plots;
mod ros2_node;
mod zenoh_node;
