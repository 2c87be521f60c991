//! The ROS 2 message definitions (`ros2msg`, with every dependency after a `MSG:` line, as
//! rosbag2 stores them) of the messages the node records: the MCAP schemas. Each dependency's
//! text is written once, as a macro that expands to its `MSG:` section.

/// The `MSG:` section of dependency `$name` with the field lines `$fields`.
macro_rules! section {
    ($name:literal, $fields:literal) => {
        concat!(
            "================================================================================\n",
            "MSG: ",
            $name,
            "\n",
            $fields
        )
    };
}

macro_rules! header {
    () => {
        section!(
            "std_msgs/Header",
            "builtin_interfaces/Time stamp\nstring frame_id\n"
        )
    };
}
macro_rules! time {
    () => {
        section!("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n")
    };
}
macro_rules! vector3 {
    () => {
        section!("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n")
    };
}
macro_rules! twist {
    () => {
        section!(
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"
        )
    };
}
macro_rules! point {
    () => {
        section!("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n")
    };
}
macro_rules! quaternion {
    () => {
        section!(
            "geometry_msgs/Quaternion",
            "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
        )
    };
}
/// geometry_msgs/Pose and what it needs.
macro_rules! pose {
    () => {
        concat!(
            section!(
                "geometry_msgs/Pose",
                "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"
            ),
            point!(),
            quaternion!()
        )
    };
}
macro_rules! pose_with_covariance {
    () => {
        concat!(
            section!(
                "geometry_msgs/PoseWithCovariance",
                "geometry_msgs/Pose pose\nfloat64[36] covariance\n"
            ),
            pose!()
        )
    };
}

/// `(ROS type, definition)`.
pub const DEFINITIONS: &[(&str, &str)] = &[
    (
        "geometry_msgs/msg/Twist",
        concat!(
            "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
            vector3!()
        ),
    ),
    (
        "geometry_msgs/msg/TwistStamped",
        concat!(
            "std_msgs/Header header\ngeometry_msgs/Twist twist\n",
            header!(),
            time!(),
            twist!(),
            vector3!()
        ),
    ),
    (
        "nav_msgs/msg/Odometry",
        concat!(
            "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n",
            "geometry_msgs/TwistWithCovariance twist\n",
            header!(),
            time!(),
            pose_with_covariance!(),
            section!(
                "geometry_msgs/TwistWithCovariance",
                "geometry_msgs/Twist twist\nfloat64[36] covariance\n"
            ),
            twist!(),
            vector3!()
        ),
    ),
    (
        "geometry_msgs/msg/PoseStamped",
        concat!(
            "std_msgs/Header header\ngeometry_msgs/Pose pose\n",
            header!(),
            time!(),
            pose!()
        ),
    ),
    (
        "geometry_msgs/msg/PoseWithCovarianceStamped",
        concat!(
            "std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n",
            header!(),
            time!(),
            pose_with_covariance!()
        ),
    ),
    ("std_msgs/msg/Float32", "float32 data\n"),
    ("std_msgs/msg/Float64", "float64 data\n"),
    (
        "rosgraph_msgs/msg/Clock",
        concat!("builtin_interfaces/Time clock\n", time!()),
    ),
    (
        "geometry_msgs/msg/PointStamped",
        concat!(
            "std_msgs/Header header\ngeometry_msgs/Point point\n",
            header!(),
            time!(),
            point!()
        ),
    ),
    (
        "nav_msgs/msg/Path",
        concat!(
            "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
            header!(),
            time!(),
            section!(
                "geometry_msgs/PoseStamped",
                "std_msgs/Header header\ngeometry_msgs/Pose pose\n"
            ),
            pose!()
        ),
    ),
];

/// The definition of `ros_type`.
pub fn definition(ros_type: &str) -> Option<&'static str> {
    DEFINITIONS.iter().find(|(t, _)| *t == ros_type).map(|(_, d)| *d)
}
