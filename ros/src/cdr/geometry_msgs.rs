//! geometry_msgs: vectors, rotations, poses, twists and their stamped and covariance forms.

use serde::{Deserialize, Serialize};

use super::error::CdrError;
use super::message::Message;
use super::reader::Reader;
use super::std_msgs::Header;
use super::writer::Writer;

/// geometry_msgs/Vector3 (and Point: the same layout).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// `x` component.
    pub x: f64,
    /// `y` component.
    pub y: f64,
    /// `z` component.
    pub z: f64,
}

impl Vector3 {
    fn write(&self, w: &mut Writer) {
        w.f64(self.x);
        w.f64(self.y);
        w.f64(self.z);
    }

    fn read(r: &mut Reader<'_>, field: &'static str) -> Result<Self, CdrError> {
        Ok(Self {
            x: r.f64(field)?,
            y: r.f64(field)?,
            z: r.f64(field)?,
        })
    }
}

/// geometry_msgs/Quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// `x` of the vector part.
    pub x: f64,
    /// `y` of the vector part.
    pub y: f64,
    /// `z` of the vector part.
    pub z: f64,
    /// `w`, the scalar part.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Self::from_yaw(0.0)
    }
}

impl Quaternion {
    /// The rotation by `yaw` about z.
    pub fn from_yaw(yaw: f64) -> Self {
        let (s, c) = (0.5 * yaw).sin_cos();
        Self {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }

    /// Every component finite and the norm within 1 % of 1: a rotation.
    pub fn is_rotation(&self) -> bool {
        let parts = [self.x, self.y, self.z, self.w];
        let norm = parts.iter().map(|v| v * v).sum::<f64>().sqrt();
        parts.iter().all(|v| v.is_finite()) && (norm - 1.0).abs() <= 0.01
    }

    /// The heading about z.
    pub fn yaw(&self) -> f64 {
        (2.0 * (self.w * self.z + self.x * self.y)).atan2(1.0 - 2.0 * (self.y * self.y + self.z * self.z))
    }
}

/// geometry_msgs/Pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// `position`, m.
    pub position: Vector3,
    /// `orientation`, a unit quaternion.
    pub orientation: Quaternion,
}

impl Pose {
    /// The planar pose (x, y, heading), or NaN in every part unless all seven numbers are
    /// finite and the orientation is a rotation.
    pub fn planar(&self) -> (f64, f64, f64) {
        let p = &self.position;
        if [p.x, p.y, p.z].iter().all(|v| v.is_finite()) && self.orientation.is_rotation() {
            (p.x, p.y, self.orientation.yaw())
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        }
    }

    pub(super) fn write(&self, w: &mut Writer) {
        self.position.write(w);
        let q = &self.orientation;
        for v in [q.x, q.y, q.z, q.w] {
            w.f64(v);
        }
    }

    pub(super) fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        let position = Vector3::read(r, "pose.position")?;
        let f = "pose.orientation";
        let orientation = Quaternion {
            x: r.f64(f)?,
            y: r.f64(f)?,
            z: r.f64(f)?,
            w: r.f64(f)?,
        };
        Ok(Self {
            position,
            orientation,
        })
    }
}

/// geometry_msgs/Twist.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// `linear` velocity, m/s.
    pub linear: Vector3,
    /// `angular` velocity, rad/s.
    pub angular: Vector3,
}

impl Twist {
    /// Forward speed v and turn rate Ω, the rest zero.
    pub fn planar(v: f64, omega: f64) -> Self {
        Self {
            linear: Vector3 { x: v, y: 0.0, z: 0.0 },
            angular: Vector3 {
                x: 0.0,
                y: 0.0,
                z: omega,
            },
        }
    }
}

impl Message for Twist {
    const ROS_TYPE: &'static str = "geometry_msgs/msg/Twist";
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::Twist_";
    const SIZE_HINT: usize = 48;

    fn write(&self, w: &mut Writer) {
        self.linear.write(w);
        self.angular.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            linear: Vector3::read(r, "linear")?,
            angular: Vector3::read(r, "angular")?,
        })
    }
}

/// geometry_msgs/TwistStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistStamped {
    /// `header`: stamp and frame of the twist.
    pub header: Header,
    /// `twist`, in the header's frame.
    pub twist: Twist,
}

impl Message for TwistStamped {
    const ROS_TYPE: &'static str = "geometry_msgs/msg/TwistStamped";
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::TwistStamped_";
    const SIZE_HINT: usize = 72;

    fn write(&self, w: &mut Writer) {
        self.header.write(w);
        self.twist.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            twist: Twist::read(r)?,
        })
    }
}

/// geometry_msgs/PoseStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseStamped {
    /// `header`: stamp and frame of the pose.
    pub header: Header,
    /// `pose`, in the header's frame.
    pub pose: Pose,
}

impl Message for PoseStamped {
    const ROS_TYPE: &'static str = "geometry_msgs/msg/PoseStamped";
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::PoseStamped_";
    const SIZE_HINT: usize = 72;

    fn write(&self, w: &mut Writer) {
        self.header.write(w);
        self.pose.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            pose: Pose::read(r)?,
        })
    }
}

/// A 6×6 row-major covariance (serde: a list of 36 numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Self([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        let n = v.len();
        v.try_into()
            .map(Covariance)
            .map_err(|_| serde::de::Error::invalid_length(n, &"36 numbers"))
    }
}

impl Covariance {
    pub(super) fn write(&self, w: &mut Writer) {
        self.0.iter().for_each(|&v| w.f64(v));
    }

    pub(super) fn read(r: &mut Reader<'_>, field: &'static str) -> Result<Self, CdrError> {
        let mut c = [0.0; 36];
        for v in &mut c {
            *v = r.f64(field)?;
        }
        Ok(Self(c))
    }
}

/// geometry_msgs/PoseWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// `pose`: the estimate.
    pub pose: Pose,
    /// `covariance` of (x, y, z, roll, pitch, yaw).
    pub covariance: Covariance,
}

/// geometry_msgs/TwistWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// `twist`: the estimate.
    pub twist: Twist,
    /// `covariance` of the linear and angular velocities (x, y, z, then about x, y, z).
    pub covariance: Covariance,
}

/// geometry_msgs/PoseWithCovarianceStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovarianceStamped {
    /// `header`: stamp and frame of the pose.
    pub header: Header,
    /// `pose` and its covariance, in the header's frame.
    pub pose: PoseWithCovariance,
}

impl Message for PoseWithCovarianceStamped {
    const ROS_TYPE: &'static str = "geometry_msgs/msg/PoseWithCovarianceStamped";
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_";
    const SIZE_HINT: usize = 360;

    fn write(&self, w: &mut Writer) {
        self.header.write(w);
        self.pose.pose.write(w);
        self.pose.covariance.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            pose: PoseWithCovariance {
                pose: Pose::read(r)?,
                covariance: Covariance::read(r, "pose.covariance")?,
            },
        })
    }
}

/// geometry_msgs/PointStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PointStamped {
    /// `header`: stamp and frame of the point.
    pub header: Header,
    /// `point`, m.
    pub point: Vector3,
}

impl Message for PointStamped {
    const ROS_TYPE: &'static str = "geometry_msgs/msg/PointStamped";
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::PointStamped_";
    const SIZE_HINT: usize = 48;

    fn write(&self, w: &mut Writer) {
        self.header.write(w);
        self.point.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            point: Vector3::read(r, "point")?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::std_msgs::Time;
    use super::*;

    #[test]
    fn a_pose_is_planar_only_with_finite_parts_and_a_rotation() {
        let pose = |q: Quaternion| Pose {
            position: Vector3 {
                x: 1.0,
                y: 2.0,
                z: 0.0,
            },
            orientation: q,
        };
        let (x, y, theta) = pose(Quaternion::from_yaw(0.7)).planar();
        assert_eq!((x, y), (1.0, 2.0));
        assert!((theta - 0.7).abs() < 1e-12);
        let q = |x, y, z, w| Quaternion { x, y, z, w };
        for bad in [
            q(0.0, 0.0, f64::INFINITY, 1.0),
            q(0.0, 0.0, 0.1, f64::INFINITY),
            q(0.0, 0.0, f64::NAN, 1.0),
            q(0.0, 0.0, 2.0, 0.0),
            q(0.0, 0.0, 0.0, 0.0),
        ] {
            assert!(pose(bad).planar().0.is_nan(), "{bad:?}");
        }
        let mut high = pose(Quaternion::default());
        high.position.z = f64::INFINITY;
        assert!(high.planar().2.is_nan());
    }

    #[test]
    fn yaw_round_trips() {
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            assert!((Quaternion::from_yaw(yaw).yaw() - yaw).abs() < 1e-12);
        }
        assert_eq!(
            Time::from_seconds(1.5),
            Time {
                sec: 1,
                nanosec: 500_000_000
            }
        );
        assert_eq!(Time::from_seconds(f64::NAN), Time::default());
    }
}
