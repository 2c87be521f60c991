//! # esc-zenoh-node: the ESC controller on a ROS 2 robot over zenoh
//!
//! * [`cdr`], [`msgdefs`], [`record`]: the CDR codec, the message definitions and the MCAP
//!   recorder, from `esc-ros` (shared with `esc simulate --mcap`).
//! * [`keys`]: key expressions of zenoh-bridge-ros2dds and rmw_zenoh, type hashes, the
//!   rmw_zenoh attachment.
//! * [`config`]: the node's and the virtual robot's configuration files.
//! * [`graph`]: rmw_zenoh's ROS graph tokens (the node in `ros2 node list`).
//! * [`session`]: the zenoh session from a zenoh configuration file and flags; [`logging`]:
//!   `tracing` to stderr, filtered by `RUST_LOG`.
//! * [`clock`]: wall time or the clock topic.
//! * [`watchdog`], [`control`]: one robot's step, failing safe to zero velocity; [`delay`]:
//!   the pose age and the delay compensation measured from it.
//! * [`telemetry`], [`params`]: what the node tells and what it lets change; [`ros_params`]:
//!   the same parameters as ROS 2 parameter services (`ros2 param`) in the rmw_zenoh flavour;
//!   [`visualisation`]: J, J̃, the averaged path and the target for rviz2 and Foxglove;
//!   `--record FILE.mcap` through [`record`].
//! * [`node`]: the `esc-node` loops (wall clock, clock topic); [`realtime`]: SCHED_FIFO for
//!   the wall-clock loop; [`robot_sim`]: the `esc-robot-sim` virtual robot.

pub use esc_ros::{cdr, msgdefs, record};

pub mod clock;
pub mod config;
pub mod control;
pub mod delay;
pub mod graph;
pub mod keys;
pub mod logging;
pub mod node;
pub mod params;
pub mod publisher;
pub mod realtime;
pub mod robot_sim;
pub mod ros_params;
pub mod session;
pub mod source;
pub mod sync;
pub mod telemetry;
pub mod visualisation;
pub mod watchdog;
