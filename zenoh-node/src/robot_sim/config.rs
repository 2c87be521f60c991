//! The `esc-robot-sim` file: the virtual robots, the pace and the clock, and their checks.

use crate::config::{
    build_scenario, check_name, invalid, read_document, resolve, CmdVelType, ConfigError, RobotModel,
    ScenarioOverrides, TransportConfig, DEFAULT_PRESET,
};
use crate::transport::keys::Flavour;
use esc_core::Scenario;
use serde::Deserialize;
use std::path::Path;

/// The sensor a virtual robot carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    /// No sensor.
    None,
    /// A std_msgs/Float32 reading.
    Float32,
    /// A std_msgs/Float64 reading.
    Float64,
}

/// One virtual robot.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimRobotConfig {
    /// ROS namespace of the robot's topics (empty for none).
    pub namespace: String,
    /// The robot model: speed limits and command quantisation.
    pub model: RobotModel,
    /// The message type of cmd_vel.
    pub cmd_vel_type: CmdVelType,
    /// The cmd_vel topic, relative to the namespace.
    pub cmd_vel_topic: String,
    /// The nav_msgs/Odometry topic, relative to the namespace.
    pub odom_topic: String,
    /// Odometry rate, Hz (of simulated time).
    pub odom_rate_hz: f64,
    /// Also publish a geometry_msgs/PoseStamped (frame `map`) on this topic.
    pub pose_topic: Option<String>,
    /// The sensor carried.
    pub sensor: Sensor,
    /// The sensor topic, relative to the namespace.
    pub sensor_topic: String,
    /// Sensor rate, Hz (of simulated time).
    pub sensor_rate_hz: f64,
    /// Commands take effect this long after they arrive, s.
    pub command_delay: f64,
    /// Without a command for this long the robot stops (TurtleBot3: 0.5 s), s.
    pub command_timeout: f64,
    /// The core preset: initial pose (`robot.x0`…), objective, noise (`measurement.*`).
    pub preset: String,
    /// Core scenario keys by section over the preset.
    pub scenario: ScenarioOverrides,
}

impl Default for SimRobotConfig {
    fn default() -> Self {
        Self {
            namespace: String::new(),
            model: RobotModel::Burger,
            cmd_vel_type: CmdVelType::Twist,
            cmd_vel_topic: "cmd_vel".into(),
            odom_topic: "odom".into(),
            odom_rate_hz: 20.0,
            pose_topic: None,
            sensor: Sensor::None,
            sensor_topic: "light".into(),
            sensor_rate_hz: 50.0,
            command_delay: 0.0,
            command_timeout: 0.5,
            preset: DEFAULT_PRESET.into(),
            scenario: ScenarioOverrides::new(),
        }
    }
}

/// The whole `esc-robot-sim` file.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// How the process reaches zenoh (the file's top-level keys).
    #[serde(flatten)]
    pub transport: TransportConfig,
    /// Simulated seconds per wall-clock second.
    pub speedup: f64,
    /// Integration and clock step, simulated s.
    pub step: f64,
    /// Publish the simulated time on `clock_topic`.
    pub publish_clock: bool,
    /// Stop after this much simulated time, s.
    pub t_end: Option<f64>,
    /// At this rate (the controller's), wait after the clock for each robot's command before
    /// stepping on (at most 1 s of wall time): a command then acts from the step it answers,
    /// whatever the machine's load, like a sampled-data loop without transport delay. Time
    /// also holds at 0, republished every 50 ms, until every robot's first command (at most
    /// `lockstep_start_timeout`), so that a run from a node started later is the core's
    /// sampled simulation.
    pub lockstep_hz: Option<f64>,
    /// Wall seconds a lockstep simulator holds t = 0 for the first commands.
    pub lockstep_start_timeout: f64,
    /// The virtual robots.
    pub robots: Vec<SimRobotConfig>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            transport: TransportConfig::default(),
            speedup: 1.0,
            step: 0.01,
            publish_clock: true,
            t_end: None,
            lockstep_hz: None,
            lockstep_start_timeout: 60.0,
            robots: vec![SimRobotConfig::default()],
        }
    }
}

fn positive(field: String, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "must be a finite number > 0"))
    }
}

impl SimConfig {
    /// Reads an `esc-robot-sim` file; `zenoh_config` is resolved relative to it.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let mut c: SimConfig = read_document(path)?;
        c.transport.zenoh_config = resolve(path, c.transport.zenoh_config.take());
        Ok(c)
    }

    /// Checks everything; each robot's scenario.
    pub fn validate(&self) -> Result<(Flavour, Vec<Scenario>), ConfigError> {
        let flavour = self.transport.flavour()?;
        positive("speedup".into(), self.speedup)?;
        positive("step".into(), self.step)?;
        if let Some(t) = self.t_end {
            positive("t_end".into(), t)?;
        }
        if let Some(hz) = self.lockstep_hz {
            positive("lockstep_hz".into(), hz)?;
        }
        positive("lockstep_start_timeout".into(), self.lockstep_start_timeout)?;
        if self.robots.is_empty() {
            return Err(invalid("robots", "[]", "list at least one robot"));
        }
        let mut scenarios = Vec::new();
        for (i, r) in self.robots.iter().enumerate() {
            let f = |k: &str| format!("robots[{i}].{k}");
            check_name(&f("namespace"), &r.namespace, true)?;
            check_name(&f("cmd_vel_topic"), &r.cmd_vel_topic, false)?;
            check_name(&f("odom_topic"), &r.odom_topic, false)?;
            check_name(&f("sensor_topic"), &r.sensor_topic, false)?;
            if let Some(p) = &r.pose_topic {
                check_name(&f("pose_topic"), p, false)?;
            }
            positive(f("odom_rate_hz"), r.odom_rate_hz)?;
            positive(f("sensor_rate_hz"), r.sensor_rate_hz)?;
            positive(f("command_timeout"), r.command_timeout)?;
            if !(r.command_delay.is_finite() && r.command_delay >= 0.0) {
                return Err(invalid(
                    f("command_delay"),
                    r.command_delay,
                    "must be a finite number ≥ 0",
                ));
            }
            scenarios.push(build_scenario(
                &f("scenario"),
                &r.preset,
                r.model,
                50.0,
                &r.scenario,
            )?);
        }
        Ok((flavour, scenarios))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_errors_name_the_field() {
        let c: SimConfig = toml::from_str("speedup = 0.0").unwrap();
        assert!(c.validate().unwrap_err().to_string().starts_with("`speedup` = 0"));
        let c: SimConfig = toml::from_str("[[robots]]\ncommand_delay = -1.0").unwrap();
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("robots[0].command_delay"));
        let c: SimConfig = toml::from_str("[[robots]]\nsensor = \"float64\"").unwrap();
        assert!(c.validate().is_ok());
    }
}
