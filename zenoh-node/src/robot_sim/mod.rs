//! `esc-robot-sim`: a virtual TurtleBot on the same topics and formats as a real one. It
//! takes cmd_vel (with the model's limits and 0.01 truncation, an optional command delay and
//! the 500 ms heartbeat), integrates the unicycle exactly over each step, and publishes odom,
//! an optional PoseStamped, an optional sensor reading of a core objective (with noise) and
//! the clock, at a chosen multiple of real time.

mod config;
mod run;
mod sim_robot;

pub use config::{Sensor, SimConfig, SimRobotConfig};
pub use run::run;
pub use sim_robot::SimRobot;
