//! Integration tests: one binary, a module per area.
mod cli;
mod common;
mod dashboard;
mod faults;
mod fuzz;
mod plots;
mod ros2_node;
mod safety;
mod zenoh_node;
