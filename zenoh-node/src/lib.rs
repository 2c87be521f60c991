//! # esc-zenoh-node: the ESC controller on a ROS 2 robot over zenoh
//!
//! * [`cdr`], [`msgdefs`], [`record`]: the CDR codec, the message definitions and the MCAP
//!   recorder, from `esc-ros` (shared with `esc simulate --mcap`).
//! * [`config`]: the node's and the virtual robot's configuration files.
//! * [`transport`]: how both processes reach ROS 2 over zenoh: the keys of zenoh-bridge-ros2dds
//!   and rmw_zenoh, the session, the publisher.
//! * [`node`]: `esc-node`, one robot's step, failing safe to zero velocity, and what it
//!   publishes (cmd_vel, telemetry, visualisation, the source estimate), on the wall clock or
//!   the clock topic.
//! * [`ros_graph`]: the node as ROS 2 sees it: rmw_zenoh's graph tokens (`ros2 node list`),
//!   `<ns>/esc/params` and the `rcl_interfaces` parameter services (`ros2 param`).
//! * [`robot_sim`]: the `esc-robot-sim` virtual robot.
//! * [`logging`]: `tracing` to stderr, filtered by `RUST_LOG`; [`process`]: the binaries'
//!   exit statuses and stop signals; [`sync`]: the lock helper.

pub use esc_ros::{cdr, msgdefs, record};

pub mod config;
pub mod logging;
pub mod node;
pub mod process;
pub mod robot_sim;
pub mod ros_graph;
pub mod sync;
pub mod transport;
