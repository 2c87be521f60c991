//! The node's and the virtual robot's configuration: one file (TOML or json5, by extension)
//! plus flags. Robot parameters use the core `Scenario` names (`law.c`, `filter.e`, …) over a
//! preset; every error names the field and the value, and comes before anything is published.

mod document;
mod node_robot;
mod options;
mod transport;

pub(crate) use document::invalid;
pub use document::{check_name, read_document, resolve, ConfigError};
pub use node_robot::{build_scenario, RobotConfig, ScenarioOverrides, DEFAULT_PRESET};
pub use options::{CmdVelType, MeasurementSource, PoseSource, RobotModel, SecondSource};
pub use transport::{TransportConfig, TransportFlags};

use crate::transport::keys::Flavour;
use esc_core::Scenario;
use serde::Deserialize;
use std::path::Path;

/// The whole `esc-node` file.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NodeConfig {
    /// How the process reaches zenoh (the file's top-level keys).
    #[serde(flatten)]
    pub transport: TransportConfig,
    /// The robots the node drives.
    pub robots: Vec<RobotConfig>,
}

impl Default for NodeConfig {
    fn default() -> Self {
        Self {
            transport: TransportConfig::default(),
            robots: vec![RobotConfig::default()],
        }
    }
}

/// A validated robot: its configuration and the scenario it runs.
#[derive(Debug, Clone)]
pub struct ValidRobot {
    /// The robot's configuration.
    pub config: RobotConfig,
    /// The validated core scenario the robot runs.
    pub scenario: Scenario,
}

impl NodeConfig {
    /// Reads an `esc-node` file; `zenoh_config` is resolved relative to it.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let mut c: NodeConfig = read_document(path)?;
        c.transport.zenoh_config = resolve(path, c.transport.zenoh_config.take());
        Ok(c)
    }

    /// Checks everything; the scenarios of the robots in order.
    pub fn validate(&self) -> Result<(Flavour, Vec<ValidRobot>), ConfigError> {
        let flavour = self.transport.flavour()?;
        check_name("clock_topic", &self.transport.clock_topic, false)?;
        self.transport.check_priority()?;
        if self.robots.is_empty() {
            return Err(invalid("robots", "[]", "list at least one robot"));
        }
        let mut seen = std::collections::BTreeSet::new();
        let mut robots = Vec::new();
        for (i, r) in self.robots.iter().enumerate() {
            let field = format!("robots[{i}]");
            let scenario = r.scenario(&field)?;
            if !seen.insert(r.namespace.trim_matches('/').to_string()) {
                return Err(invalid(
                    format!("{field}.namespace"),
                    format!("{:?}", r.namespace),
                    "two robots share this namespace",
                ));
            }
            robots.push(ValidRobot {
                config: r.clone(),
                scenario,
            });
        }
        Ok((flavour, robots))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(toml_text: &str) -> NodeConfig {
        toml::from_str(toml_text).unwrap()
    }

    #[test]
    fn defaults_are_a_burger_on_the_bounded_law() {
        let (flavour, robots) = NodeConfig::default().validate().unwrap();
        assert_eq!(flavour, Flavour::Ros2dds);
        let s = &robots[0].scenario;
        assert_eq!(s.law.order, esc_core::law::Order::Bounded);
        assert_eq!(
            (
                s.law.speed_amplitude,
                s.control.rate_hz,
                s.robot.v_max,
                s.robot.v_quantum
            ),
            (0.21, 50.0, 0.22, 0.01)
        );
    }

    #[test]
    fn errors_name_the_field_and_value() {
        let c = parse("flavour = \"dds\"");
        assert_eq!(
            c.validate().unwrap_err().to_string(),
            "`flavour` = dds: must be `ros2dds` or `rmw_zenoh`"
        );
        let c = parse("[[robots]]\nrate_hz = -1.0");
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("`robots[0].rate_hz` = -1"));
        let c = parse("[[robots]]\n[robots.scenario.law]\nc = -2.0");
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("robots[0].scenario") && e.contains("law.c") && e.contains("-2"),
            "{e}"
        );
        let c = parse("[[robots]]\nnamespace = \"a b\"");
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("robots[0].namespace"));
        let c = parse("[[robots]]\nnamespace = \"a\"\n[[robots]]\nnamespace = \"/a\"");
        assert!(c.validate().unwrap_err().to_string().contains("share"));
        assert!(toml::from_str::<NodeConfig>("[[robots]]\nmodel = \"tank\"").is_err());
    }

    #[test]
    fn unlimited_model_and_overrides() {
        let c = parse("[[robots]]\nmodel = \"unlimited\"\n[robots.scenario.filter]\nenabled = false");
        let (_, r) = c.validate().unwrap();
        assert!(r[0].scenario.robot.v_max.is_infinite() && !r[0].scenario.filter.enabled);
        assert_eq!(r[0].scenario.robot.v_quantum, 0.0);
    }
}
