//! The transports a config selects (`transport = "zenoh" | "ros2" | "both"`, `[ros2] rmw_zenoh`),
//! started around one node and so one advisor.
//!
//! The Zenoh node ([`super::zenoh`]) always runs: its session is the node's bus. With
//! `transport = "ros2"` that session is made private (an ephemeral loopback port, no scouting, the
//! `[zenoh]` section unused); with `"zenoh"` or `"both"` it is the configured one. The ROS 2
//! bridge ([`super::ros2`]) and the rmw_zenoh keys ([`super::rmw_zenoh`]) attach to it.

use std::future::Future;

use tracing::info;

use crate::config::NodeConfig;
use crate::error::{Error, Result};
use crate::transport::rmw_zenoh::{self, RmwZenohBridge};
use crate::transport::ros2::{self, Ros2Bridge};
use crate::transport::zenoh::{self as zt, NodeHandle, NodeOptions};

/// A node with every transport its config selects.
#[derive(Debug)]
pub struct Running {
    node: NodeHandle,
    ros2: Option<Ros2Bridge>,
    rmw_zenoh: Option<RmwZenohBridge>,
}

impl Running {
    /// The Zenoh node (its session, locators and advisor).
    pub fn node(&self) -> &NodeHandle {
        &self.node
    }

    /// The ROS 2 side, when selected.
    pub fn ros2(&self) -> Option<&Ros2Bridge> {
        self.ros2.as_ref()
    }

    /// The rmw_zenoh side, when enabled.
    pub fn rmw_zenoh(&self) -> Option<&RmwZenohBridge> {
        self.rmw_zenoh.as_ref()
    }

    /// Stops the bridges (the ROS 2 node before its context), then the Zenoh node.
    pub async fn stop(self) -> Result<()> {
        if let Some(b) = self.rmw_zenoh {
            b.stop().await;
        }
        if let Some(b) = self.ros2 {
            b.stop().await;
        }
        self.node.stop().await
    }
}

/// The config the Zenoh node runs with: for `transport = "ros2"`, a private loopback session.
pub fn zenoh_node_config(config: &NodeConfig) -> NodeConfig {
    let mut c = config.clone();
    if !config.transport.has_zenoh() {
        c.zenoh = zt::loopback_peer(&[]);
    }
    c
}

/// Starts the node and the transports `config` selects; `options` as for the Zenoh node.
pub async fn start(config: &NodeConfig, options: NodeOptions) -> Result<Running> {
    if config.ros2.rmw_zenoh && !config.transport.has_zenoh() {
        return Err(Error::Ros2(
            "[ros2] rmw_zenoh needs a Zenoh network: set transport = \"zenoh\" or \"both\"".into(),
        ));
    }
    let node = crate::daemon::start(&zenoh_node_config(config), options).await?;
    let ros2 = if config.transport.has_ros2() {
        match ros2::start(config, node.session(), node.advisor()).await {
            Ok(b) => Some(b),
            Err(e) => {
                node.stop().await?;
                return Err(e);
            }
        }
    } else {
        None
    };
    let rmw = if config.ros2.rmw_zenoh {
        match rmw_zenoh::start(config, node.session()).await {
            Ok(b) => Some(b),
            Err(e) => {
                let partial = Running {
                    node,
                    ros2,
                    rmw_zenoh: None,
                };
                partial.stop().await?;
                return Err(e);
            }
        }
    } else {
        None
    };
    info!(transport = ?config.transport, rmw_zenoh = config.ros2.rmw_zenoh, "transports running");
    Ok(Running {
        node,
        ros2,
        rmw_zenoh: rmw,
    })
}

/// Runs until `shutdown` resolves, then stops everything cleanly.
pub async fn run(
    config: &NodeConfig,
    options: NodeOptions,
    shutdown: impl Future<Output = ()>,
) -> Result<()> {
    let running = start(config, options).await?;
    shutdown.await;
    info!("shutting down");
    running.stop().await
}
