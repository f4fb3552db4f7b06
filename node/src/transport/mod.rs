//! Transports: the only modules that touch a network.
//!
//! - [`zenoh`]: the node over Zenoh (session, subscribers, publishers, queryables, heartbeat)
//!   and the client side used by the harness commands, the demo and the tests.

pub mod zenoh;
