//! Transports: the only modules that touch a network.
//!
//! - [`zenoh`]: the node over Zenoh (session, subscribers, publishers, queryables, heartbeat)
//!   and the client side used by the harness commands, the demo and the tests.
//! - [`ros2`]: the node on ROS 2 (DDS, ros2-client), bridged to the node's Zenoh session.
//! - [`rmw_zenoh`]: the node's topics under rmw_zenoh's key layout, with RIHS01 type hashes.
//! - [`stack`]: the transports a config selects, started around one advisor.

pub mod rmw_zenoh;
pub mod ros2;
pub mod stack;
pub mod zenoh;
