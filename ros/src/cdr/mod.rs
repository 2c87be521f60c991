//! XCDR1 little-endian (the ROS 2 wire format) for the seven messages the node speaks.
//!
//! A sample is the 4-byte encapsulation header `00 01 00 00` and the body; primitives are
//! aligned to their size counting from the byte after the header; a string is a `u32` length
//! that includes the NUL, the bytes and the NUL; fixed arrays have no length prefix.
//!
//! The codec is split by responsibility: [`CdrError`] and the sample size limit, the
//! [`Writer`] and [`Reader`] of aligned primitives, the [`Message`] trait, and the messages by
//! ROS package (builtin_interfaces, std_msgs and rosgraph_msgs; geometry_msgs; nav_msgs).
//! Every item is re-exported here, at `cdr::Name`.

mod error;
mod geometry_msgs;
mod message;
mod nav_msgs;
mod reader;
mod std_msgs;
mod writer;

pub use error::{CdrError, MAX_SAMPLE_BYTES};
pub use geometry_msgs::{
    Covariance, PointStamped, Pose, PoseStamped, PoseWithCovariance, PoseWithCovarianceStamped, Quaternion,
    Twist, TwistStamped, TwistWithCovariance, Vector3,
};
pub use message::Message;
pub use nav_msgs::{Odometry, Path};
pub use reader::Reader;
pub use std_msgs::{Clock, Float32, Float64, Header, Time};
pub use writer::Writer;

#[cfg(test)]
mod tests;
