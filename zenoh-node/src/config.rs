//! The node's and the virtual robot's configuration: one file (TOML or json5, by extension)
//! plus flags. Robot parameters use the core `Scenario` names (`law.c`, `filter.e`, …) over a
//! preset; every error names the field and the value, and comes before anything is published.

use crate::cdr::{Float32, Float64, Odometry, PoseStamped, Twist, TwistStamped};
use crate::control::SecondSource;
use crate::delay::DelayCompensation;
use crate::keys::{Distro, Flavour, MessageType};
use esc_core::{preset, Scenario, ScenarioError};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read {path}: {reason}")]
    Read { path: PathBuf, reason: String },
    #[error("{path}: {reason}")]
    Syntax { path: PathBuf, reason: String },
    #[error("`{field}` = {value}: {reason}")]
    Invalid {
        field: String,
        value: String,
        reason: String,
    },
    #[error("`{field}`: {source}")]
    Scenario {
        field: String,
        #[source]
        source: ScenarioError,
    },
}

pub(crate) fn invalid(field: impl Into<String>, value: impl std::fmt::Display, reason: &str) -> ConfigError {
    ConfigError::Invalid {
        field: field.into(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

/// Reads a TOML (`.toml`) or json5 (anything else) document into `T`.
pub fn read_document<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Read {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    let syntax = |reason: String| ConfigError::Syntax {
        path: path.to_path_buf(),
        reason,
    };
    if path.extension().is_some_and(|e| e == "toml") {
        toml::from_str(&text).map_err(|e| syntax(e.message().to_string()))
    } else {
        json5::from_str(&text).map_err(|e| syntax(e.to_string()))
    }
}

/// The robot model: speed limits and command quantisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotModel {
    /// TurtleBot3 Burger: 0.22 m/s, 2.84 rad/s, commands truncated to 0.01.
    Burger,
    /// TurtleBot3 Waffle Pi: 0.26 m/s, 1.82 rad/s, commands truncated to 0.01.
    WafflePi,
    /// No limits (tests of the bare law).
    Unlimited,
}

impl RobotModel {
    /// `(v_max, omega_max, quantum)`.
    pub fn limits(self) -> (f64, f64, f64) {
        match self {
            RobotModel::Burger => (0.22, 2.84, 0.01),
            RobotModel::WafflePi => (0.26, 1.82, 0.01),
            RobotModel::Unlimited => (f64::INFINITY, f64::INFINITY, 0.0),
        }
    }
}

/// The message type of cmd_vel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum CmdVelType {
    Twist,
    TwistStamped,
}

impl CmdVelType {
    pub fn message_type(self) -> MessageType {
        match self {
            CmdVelType::Twist => MessageType::of::<Twist>(),
            CmdVelType::TwistStamped => MessageType::of::<TwistStamped>(),
        }
    }
}

impl PoseSource {
    pub fn message_type(self) -> MessageType {
        match self {
            PoseSource::Odom => MessageType::of::<Odometry>(),
            PoseSource::Pose => MessageType::of::<PoseStamped>(),
        }
    }
}

impl MeasurementSource {
    /// The measurement topic's type; None when J comes from the pose.
    pub fn message_type(self) -> Option<MessageType> {
        match self {
            MeasurementSource::Known => None,
            MeasurementSource::Float32 => Some(MessageType::of::<Float32>()),
            MeasurementSource::Float64 => Some(MessageType::of::<Float64>()),
        }
    }
}

/// Where the robot's pose comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseSource {
    /// nav_msgs/Odometry.
    Odom,
    /// geometry_msgs/PoseStamped.
    Pose,
}

/// Where J comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MeasurementSource {
    /// J computed from the pose with the scenario's objective (motion capture).
    Known,
    /// A std_msgs/Float32 topic (a light sensor).
    Float32,
    /// A std_msgs/Float64 topic.
    Float64,
}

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

/// Core scenario keys by section (`law = { c = 20.0 }`), applied over the preset.
pub type ScenarioOverrides = BTreeMap<String, BTreeMap<String, toml::Value>>;

/// The core scenario of robot `field`: the preset, the model's limits, sampled control at
/// `rate_hz` (with error-feedback quantisation on a quantised robot), then the overrides.
pub fn build_scenario(
    field: &str,
    preset_name: &str,
    model: RobotModel,
    rate_hz: f64,
    overrides: &ScenarioOverrides,
) -> Result<Scenario, ConfigError> {
    let scenario_err = |source| ConfigError::Scenario {
        field: field.to_string(),
        source,
    };
    let base = preset(preset_name).map_err(scenario_err)?;
    let (v_max, omega_max, quantum) = model.limits();
    let mut assignments = vec![
        ("robot.v_max".to_string(), toml::Value::Float(v_max)),
        ("robot.omega_max".to_string(), toml::Value::Float(omega_max)),
        ("robot.v_quantum".to_string(), toml::Value::Float(quantum)),
        ("robot.omega_quantum".to_string(), toml::Value::Float(quantum)),
        ("control.mode".to_string(), toml::Value::String("sampled".into())),
        ("control.rate_hz".to_string(), toml::Value::Float(rate_hz)),
    ];
    if quantum > 0.0 {
        assignments.push((
            "control.quantisation".to_string(),
            toml::Value::String("error-feedback".into()),
        ));
    }
    for (section, keys) in overrides {
        for (key, value) in keys {
            assignments.push((format!("{section}.{key}"), value.clone()));
        }
    }
    base.with_overrides(assignments).map_err(scenario_err)
}

/// One robot the node drives.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotConfig {
    /// ROS namespace of the robot's topics (`tb3_0`; empty for none).
    pub namespace: String,
    pub model: RobotModel,
    pub cmd_vel_type: CmdVelType,
    pub cmd_vel_topic: String,
    pub pose_source: PoseSource,
    /// Default: `odom` or `pose` by source.
    pub pose_topic: Option<String>,
    pub measurement: MeasurementSource,
    pub measurement_topic: String,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// Input older than this is stale and commands zero, s.
    pub stale_timeout: f64,
    /// Start enabled (`<ns>/esc/enable` switches it).
    pub enabled: bool,
    /// The loop's known delay from pose to executed command, s: the law is evaluated this far
    /// ahead so that the dither phase the robot executes is the one the law meant.
    pub loop_delay: f64,
    /// τc of the law: the scenario's, or measured from the pose age (`"measured"`).
    pub delay_compensation: DelayCompensation,
    /// A pose whose header stamp is more than this before the node's clock is rejected and
    /// counted, s (0: stamps are not checked). The clock is the UNIX time, or the clock topic's
    /// with `use_sim_time`: the robot's clock must agree with it.
    pub stamp_max_age: f64,
    /// With `stamp_max_age`: a pose stamped more than this after the node's clock is rejected, s.
    pub stamp_max_future: f64,
    /// A second publisher on the pose or measurement (rmw_zenoh, whose samples name their
    /// publisher): `fault` (zero velocity until the node restarts) or `warn` (a log line and
    /// the telemetry flag only).
    pub second_source: SecondSource,
    /// Also publish J, J̃, the averaged path and the target for rviz2 and Foxglove
    /// (`<ns>/esc/j`, `j_tilde`, `path`, `target`); off by default: bandwidth on a robot.
    pub visualisation: bool,
    /// The core preset the scenario starts from.
    pub preset: String,
    /// Core scenario keys by section over the preset.
    pub scenario: ScenarioOverrides,
}

impl Default for RobotConfig {
    fn default() -> Self {
        Self {
            namespace: String::new(),
            model: RobotModel::Burger,
            cmd_vel_type: CmdVelType::Twist,
            cmd_vel_topic: "cmd_vel".into(),
            pose_source: PoseSource::Odom,
            pose_topic: None,
            measurement: MeasurementSource::Known,
            measurement_topic: "light".into(),
            rate_hz: 50.0,
            stale_timeout: 0.5,
            enabled: true,
            loop_delay: 0.0,
            delay_compensation: DelayCompensation::Scenario,
            stamp_max_age: 0.0,
            stamp_max_future: 0.05,
            second_source: SecondSource::Fault,
            visualisation: false,
            preset: "table2".into(),
            scenario: ScenarioOverrides::new(),
        }
    }
}

impl RobotConfig {
    pub fn pose_topic(&self) -> &str {
        self.pose_topic.as_deref().unwrap_or(match self.pose_source {
            PoseSource::Odom => "odom",
            PoseSource::Pose => "pose",
        })
    }

    /// Checks the ranges and builds the robot's scenario; `field` prefixes the names.
    pub fn scenario(&self, field: &str) -> Result<Scenario, ConfigError> {
        let f = |k: &str| format!("{field}.{k}");
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= 10_000.0) {
            return Err(invalid(f("rate_hz"), self.rate_hz, "must be in (0, 10000] Hz"));
        }
        if !(self.stale_timeout.is_finite() && self.stale_timeout > 0.0) {
            return Err(invalid(
                f("stale_timeout"),
                self.stale_timeout,
                "must be a finite number > 0 s",
            ));
        }
        if !(self.loop_delay.is_finite() && (0.0..=1.0).contains(&self.loop_delay)) {
            return Err(invalid(f("loop_delay"), self.loop_delay, "must be in [0, 1] s"));
        }
        for (key, value) in [
            ("stamp_max_age", self.stamp_max_age),
            ("stamp_max_future", self.stamp_max_future),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(invalid(f(key), value, "must be a finite number >= 0 s"));
            }
        }
        check_name(&f("namespace"), &self.namespace, true)?;
        check_name(&f("cmd_vel_topic"), &self.cmd_vel_topic, false)?;
        check_name(&f("pose_topic"), self.pose_topic(), false)?;
        check_name(&f("measurement_topic"), &self.measurement_topic, false)?;
        let scenario = build_scenario(
            &f("scenario"),
            &self.preset,
            self.model,
            self.rate_hz,
            &self.scenario,
        )?;
        let j_from_pose = self.measurement == MeasurementSource::Known;
        match self
            .delay_compensation
            .unsupported(scenario.law.order, j_from_pose)
        {
            Some(why) => Err(invalid(f("delay_compensation"), "\"measured\"", why)),
            None => Ok(scenario),
        }
    }
}

/// A ROS name: letters, digits, `_` and `/` separators.
pub fn check_name(field: &str, name: &str, may_be_empty: bool) -> Result<(), ConfigError> {
    let ok_chars = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '/');
    let segments_ok = name.trim_matches('/').split('/').all(|s| !s.is_empty());
    if (name.is_empty() && may_be_empty) || (ok_chars && segments_ok) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("{name:?}"),
            "must be a ROS name: letters, digits, `_`, segments separated by `/`",
        ))
    }
}

/// The whole `esc-node` file.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NodeConfig {
    #[serde(flatten)]
    pub transport: TransportConfig,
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
    pub config: RobotConfig,
    pub scenario: Scenario,
}

impl NodeConfig {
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

/// A path in a config file is relative to that file.
pub fn resolve(file: &Path, p: Option<PathBuf>) -> Option<PathBuf> {
    p.map(|p| match file.parent() {
        Some(dir) if p.is_relative() => dir.join(p),
        _ => p,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(toml_text: &str) -> NodeConfig {
        toml::from_str(toml_text).unwrap()
    }

    #[test]
    fn defaults_are_a_burger_on_table2() {
        let (flavour, robots) = NodeConfig::default().validate().unwrap();
        assert_eq!(flavour, Flavour::Ros2dds);
        let s = &robots[0].scenario;
        assert_eq!(
            (s.law.a, s.law.c, s.robot.v_max, s.robot.v_quantum),
            (0.01121, 10.0, 0.22, 0.01)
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
