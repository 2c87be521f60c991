//! How the process reaches zenoh and which ROS 2 flavour it speaks.

use super::document::{invalid, ConfigError};
use crate::transport::keys::{Distro, Flavour};
use crate::transport::session::{self, SessionError, SessionFlags};
use serde::Deserialize;
use std::path::PathBuf;

/// How the process reaches zenoh and which ROS 2 flavour it speaks (shared by all robots).
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TransportConfig {
    /// A zenoh configuration file (json5), passed to zenoh untouched; relative to this file.
    pub zenoh_config: Option<PathBuf>,
    /// `ros2dds` (zenoh-bridge-ros2dds) or `rmw_zenoh`.
    pub flavour: String,
    /// rmw_zenoh: the ROS domain id.
    pub domain_id: u32,
    /// rmw_zenoh: `humble` or `jazzy` (type hashes).
    pub distro: Distro,
    /// Follow the clock topic instead of the wall clock.
    pub use_sim_time: bool,
    /// The clock topic followed with `use_sim_time`.
    pub clock_topic: String,
    /// SCHED_FIFO priority of the wall-clock control loop (1..=99; 0: normal scheduling).
    pub realtime_priority: u8,
}

impl Default for TransportConfig {
    fn default() -> Self {
        Self {
            zenoh_config: None,
            flavour: "ros2dds".into(),
            domain_id: 0,
            distro: Distro::Jazzy,
            use_sim_time: false,
            clock_topic: "/clock".into(),
            realtime_priority: 10,
        }
    }
}

impl TransportConfig {
    /// The ROS 2 flavour named by `flavour`, with `domain_id` (0..=232) and `distro` for rmw_zenoh.
    pub fn flavour(&self) -> Result<Flavour, ConfigError> {
        match self.flavour.as_str() {
            "ros2dds" => Ok(Flavour::Ros2dds),
            "rmw_zenoh" => {
                if self.domain_id > 232 {
                    return Err(invalid("domain_id", self.domain_id, "must be 0..=232"));
                }
                Ok(Flavour::RmwZenoh {
                    domain_id: self.domain_id,
                    distro: self.distro,
                })
            }
            other => Err(invalid("flavour", other, "must be `ros2dds` or `rmw_zenoh`")),
        }
    }

    /// Checks that `realtime_priority` is in 0..=99.
    pub fn check_priority(&self) -> Result<(), ConfigError> {
        if self.realtime_priority > 99 {
            return Err(invalid(
                "realtime_priority",
                self.realtime_priority,
                "must be 0..=99",
            ));
        }
        Ok(())
    }
}

/// The flags both binaries take over their file's transport keys and zenoh configuration.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct TransportFlags {
    /// A zenoh configuration file (json5), used untouched; overrides the one the config names.
    #[arg(long)]
    pub zenoh_config: Option<PathBuf>,
    /// `ros2dds` or `rmw_zenoh`.
    #[arg(long)]
    pub flavour: Option<String>,
    /// The zenoh session's overrides.
    #[command(flatten)]
    pub session: SessionFlags,
}

impl TransportFlags {
    /// The zenoh configuration of `transport` (its file, after [`TransportFlags::apply`]) with
    /// the session flags over it.
    pub fn zenoh_config(&self, transport: &TransportConfig) -> Result<zenoh::Config, SessionError> {
        session::zenoh_config(transport.zenoh_config.as_deref(), &self.session)
    }

    /// Sets the flags given over `transport`.
    pub fn apply(&self, transport: &mut TransportConfig) {
        if let Some(z) = &self.zenoh_config {
            transport.zenoh_config = Some(z.clone());
        }
        if let Some(f) = &self.flavour {
            transport.flavour = f.clone();
        }
    }
}
