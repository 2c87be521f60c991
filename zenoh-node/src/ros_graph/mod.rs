//! The node as ROS 2 sees it: [`tokens`], rmw_zenoh's graph liveliness tokens (the node in
//! `ros2 node list`); [`params`], the parameters and their safe ranges, served on
//! `<ns>/esc/params`; [`services`], the same parameters as the `rcl_interfaces` services of
//! `ros2 param` in the rmw_zenoh flavour.

pub mod params;
pub mod services;
pub mod tokens;
