//! One robot the node drives, and the core scenario built from a robot's configuration.

use super::document::{check_name, invalid, ConfigError};
use super::options::{CmdVelType, MeasurementSource, PoseSource, RobotModel, SecondSource};
use crate::node::delay::DelayCompensation;
use esc_core::{preset, Scenario};
use serde::Deserialize;
use std::collections::BTreeMap;

/// The preset of a robot whose configuration names none: the bounded law on a Burger at
/// 50 Hz (a Gaussian light at Table 4's peak), which needs no model of the field and holds
/// with the bridge's 5–25 ms pose age; Table 2's third-order design (`preset = "table2"`)
/// crawls from 0.85 m to 0.80 m in 90 s behind the real bridge.
pub const DEFAULT_PRESET: &str = "burger-light-gaussian";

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
    /// The robot model: speed limits and command quantisation.
    pub model: RobotModel,
    /// The message type of cmd_vel.
    pub cmd_vel_type: CmdVelType,
    /// The cmd_vel topic, relative to the namespace.
    pub cmd_vel_topic: String,
    /// Where the pose comes from.
    pub pose_source: PoseSource,
    /// Default: `odom` or `pose` by source.
    pub pose_topic: Option<String>,
    /// Where J comes from.
    pub measurement: MeasurementSource,
    /// The measurement topic, relative to the namespace (with a `float32` or `float64` measurement).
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
            preset: DEFAULT_PRESET.into(),
            scenario: ScenarioOverrides::new(),
        }
    }
}

impl RobotConfig {
    /// The pose topic: `pose_topic`, or `odom` or `pose` by source.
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
