//! nav_msgs: Odometry and Path.

use serde::{Deserialize, Serialize};

use super::error::CdrError;
use super::geometry_msgs::{Covariance, Pose, PoseStamped, PoseWithCovariance, Twist, TwistWithCovariance};
use super::message::Message;
use super::reader::Reader;
use super::std_msgs::Header;
use super::writer::Writer;

/// nav_msgs/Odometry.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// `header`: stamp, and the frame of the pose.
    pub header: Header,
    /// `child_frame_id`: the frame of the twist.
    pub child_frame_id: String,
    /// `pose`, in the header's frame.
    pub pose: PoseWithCovariance,
    /// `twist`, in `child_frame_id`.
    pub twist: TwistWithCovariance,
}

impl Message for Odometry {
    const ROS_TYPE: &'static str = "nav_msgs/msg/Odometry";
    const DDS_TYPE: &'static str = "nav_msgs::msg::dds_::Odometry_";
    const SIZE_HINT: usize = 720;

    fn write(&self, w: &mut Writer) {
        self.header.write(w);
        w.string(&self.child_frame_id);
        self.pose.pose.write(w);
        self.pose.covariance.write(w);
        self.twist.twist.write(w);
        self.twist.covariance.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            child_frame_id: r.string("child_frame_id")?,
            pose: PoseWithCovariance {
                pose: Pose::read(r)?,
                covariance: Covariance::read(r, "pose.covariance")?,
            },
            twist: TwistWithCovariance {
                twist: Twist::read(r)?,
                covariance: Covariance::read(r, "twist.covariance")?,
            },
        })
    }
}

/// nav_msgs/Path.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    /// `header`: stamp and frame of the path.
    pub header: Header,
    /// `poses`: the waypoints, in order.
    pub poses: Vec<PoseStamped>,
}

impl Message for Path {
    const ROS_TYPE: &'static str = "nav_msgs/msg/Path";
    const DDS_TYPE: &'static str = "nav_msgs::msg::dds_::Path_";
    const SIZE_HINT: usize = 4096;

    fn write(&self, w: &mut Writer) {
        self.header.write(w);
        w.u32(u32::try_from(self.poses.len()).expect("a path of fewer than 2^32 poses"));
        self.poses.iter().for_each(|p| p.write(w));
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        let header = Header::read(r)?;
        let n = r.u32("poses")?;
        // Each pose takes bytes: a count beyond the sample ends in `Truncated` at once.
        let mut poses = Vec::new();
        for _ in 0..n {
            poses.push(PoseStamped::read(r)?);
        }
        Ok(Self { header, poses })
    }
}
