//! ROS 2 names: package, message type names (ROS and DDS spellings), topics.
//!
//! A tipoff message `T` is the ROS 2 type `tipoff_msgs/msg/<T::NAME>`, whose DDS type name is
//! `tipoff_msgs::msg::dds_::<T::NAME>_`. A pad's topics are `/tipoff/<pad>/<topic>`, DDS topic
//! `rt/tipoff/<pad>/<topic>`. Advice uses [`Qos::advice`]: reliable, keep-last 1, transient-local,
//! so a late dashboard gets the last advice at once.

use crate::Message;
use crate::keys::Topic;

/// The ROS 2 interface package, `msgs/ros2/tipoff_msgs` in this repository.
pub const PACKAGE: &str = "tipoff_msgs";

/// `tipoff_msgs/msg/<Name>`, e.g. `tipoff_msgs/msg/LaunchAdvice`.
pub fn type_name<T: Message>() -> String {
    format!("{PACKAGE}/msg/{}", T::NAME)
}

/// The DDS spelling, e.g. `tipoff_msgs::msg::dds_::LaunchAdvice_`.
pub fn dds_type_name<T: Message>() -> String {
    format!("{PACKAGE}::msg::dds_::{}_", T::NAME)
}

/// The ROS 2 topic of one pad, e.g. `/tipoff/pad1/advice`.
pub fn topic(pad: &str, topic: Topic) -> String {
    format!("/tipoff/{pad}/{topic}")
}

/// The DDS topic of one pad, e.g. `rt/tipoff/pad1/advice`.
pub fn dds_topic(pad: &str, topic: Topic) -> String {
    format!("rt/tipoff/{pad}/{topic}")
}

/// The ROS 2 topic of the site-wide wind (the field's anemometer for every pad).
pub const SITE_WIND_TOPIC: &str = "/tipoff/wind";

/// Reliability of a topic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reliability {
    /// Retransmit until acknowledged.
    Reliable,
    /// Send once.
    BestEffort,
}

/// Durability of a topic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Durability {
    /// Late joiners get the last `depth` samples.
    TransientLocal,
    /// Late joiners get nothing old.
    Volatile,
}

/// The QoS of a topic, chosen once here in named constructors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Qos {
    /// Reliability.
    pub reliability: Reliability,
    /// Durability.
    pub durability: Durability,
    /// History depth (keep-last).
    pub depth: u32,
}

impl Qos {
    /// Advice: reliable, keep-last 1, transient-local.
    pub const fn advice() -> Self {
        Qos {
            reliability: Reliability::Reliable,
            durability: Durability::TransientLocal,
            depth: 1,
        }
    }
    /// Preview: as advice (one preview per recompute, the last one matters).
    pub const fn preview() -> Self {
        Self::advice()
    }
    /// Status: reliable, keep-last 1, transient-local.
    pub const fn status() -> Self {
        Self::advice()
    }
    /// Sensor input (wind): best effort, keep-last 10, volatile.
    pub const fn sensor() -> Self {
        Qos {
            reliability: Reliability::BestEffort,
            durability: Durability::Volatile,
            depth: 10,
        }
    }
    /// Commands (motor selection, flight card): reliable, keep-last 1, transient-local.
    pub const fn command() -> Self {
        Self::advice()
    }
    /// The QoS of a pad topic.
    pub const fn of(topic: Topic) -> Self {
        match topic {
            Topic::Wind => Self::sensor(),
            Topic::Motor | Topic::Rocket => Self::command(),
            Topic::Advice => Self::advice(),
            Topic::Preview => Self::preview(),
            Topic::Status => Self::status(),
        }
    }
}
