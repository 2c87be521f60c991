//! The robot's options: its model, the message types of its topics and where its inputs come
//! from.

use crate::cdr::{Float32, Float64, Odometry, PoseStamped, Twist, TwistStamped};
use crate::transport::keys::MessageType;
use serde::{Deserialize, Serialize};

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
    /// geometry_msgs/Twist.
    Twist,
    /// geometry_msgs/TwistStamped.
    TwistStamped,
}

impl CmdVelType {
    /// The cmd_vel topic's message type.
    pub fn message_type(self) -> MessageType {
        match self {
            CmdVelType::Twist => MessageType::of::<Twist>(),
            CmdVelType::TwistStamped => MessageType::of::<TwistStamped>(),
        }
    }
}

impl PoseSource {
    /// The pose topic's message type.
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

/// What a second publisher on one input does: a fault (zero velocity until the node restarts)
/// or only a warning, for setups that fan in on purpose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SecondSource {
    /// Zero velocity until the node restarts.
    #[default]
    Fault,
    /// A log line and the telemetry flag only.
    Warn,
}
