//! # esc-ros: ROS 2 wire formats without a middleware
//!
//! Shared by the zenoh node and `esc simulate --mcap`, so the `esc` command needs no zenoh.
//!
//! * [`cdr`]: the XCDR1 codec of the messages esc speaks (Twist, TwistStamped, Odometry,
//!   PoseStamped, Float32, Float64, Clock, PointStamped, Path).
//! * [`msgdefs`]: their `ros2msg` definitions, as MCAP schemas.
//! * [`record`]: an MCAP writer with the `ros2` profile that Foxglove and rosbag2 open.

pub mod cdr;
pub mod msgdefs;
pub mod record;
