//! How `esc-node` and `esc-robot-sim` reach ROS 2 over zenoh: [`keys`], the key expressions of
//! zenoh-bridge-ros2dds and rmw_zenoh with type hashes and rmw_zenoh's attachment;
//! [`session`], the zenoh session from a configuration file and flags; [`publisher`], a ROS 2
//! publisher of CDR samples.

pub mod keys;
pub mod publisher;
pub mod session;
