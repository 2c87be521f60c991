//! XCDR1 little-endian (the ROS 2 wire format) for the seven messages the node speaks.
//!
//! A sample is the 4-byte encapsulation header `00 01 00 00` and the body; primitives are
//! aligned to their size counting from the byte after the header; a string is a `u32` length
//! that includes the NUL, the bytes and the NUL; fixed arrays have no length prefix.

/// Why bytes are not a message of the expected type.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    #[error("{len} bytes: shorter than the 4-byte encapsulation header")]
    NoHeader { len: usize },
    #[error("encapsulation {0:#04x}{1:02x} is big-endian CDR, which is not supported")]
    BigEndian(u8, u8),
    #[error("encapsulation {0:#04x}{1:02x} is not little-endian CDR (0x0001)")]
    UnknownEncapsulation(u8, u8),
    #[error("`{field}` needs {needed} bytes at offset {offset}, the sample has {len}")]
    Truncated {
        field: &'static str,
        offset: usize,
        needed: usize,
        len: usize,
    },
    #[error("`{field}` has string length {length}: must be at least 1 (the NUL)")]
    EmptyStringLength { field: &'static str, length: u32 },
    #[error("`{field}` is not NUL-terminated")]
    MissingNul { field: &'static str },
    #[error("`{field}` is not UTF-8")]
    NotUtf8 { field: &'static str },
    #[error("{extra} bytes after the end of the message (at most 3 zero bytes of padding may follow)")]
    TrailingBytes { extra: usize },
    #[error("{len} bytes: larger than any message the node reads ({MAX_SAMPLE_BYTES} bytes at most)")]
    TooLarge { len: usize },
}

/// The largest sample the node decodes. Its largest message, an Odometry, is 732 bytes with
/// empty frame names; this leaves the two names about 1.6 kB each.
pub const MAX_SAMPLE_BYTES: usize = 4096;

use serde::{Deserialize, Serialize};

const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Appends aligned primitives after the encapsulation header.
#[derive(Debug)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    pub fn with_capacity(body: usize) -> Self {
        let mut buf = Vec::with_capacity(body + 4);
        buf.extend_from_slice(&HEADER);
        Self { buf }
    }

    fn align(&mut self, n: usize) {
        while !(self.buf.len() - 4).is_multiple_of(n) {
            self.buf.push(0);
        }
    }

    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn f32(&mut self, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    pub fn bool(&mut self, v: bool) {
        self.buf.push(u8::from(v));
    }

    pub fn i64(&mut self, v: i64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub fn u64(&mut self, v: u64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A sequence: its length, then each element.
    pub fn sequence<T>(&mut self, items: &[T], mut each: impl FnMut(&mut Self, &T)) {
        self.u32(items.len() as u32);
        for item in items {
            each(self, item);
        }
    }

    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

/// Reads aligned primitives after the encapsulation header; every read is bounds-checked.
#[derive(Debug)]
pub struct Reader<'a> {
    body: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// Checks the encapsulation header (little-endian CDR; the option bytes are ignored).
    pub fn new(sample: &'a [u8]) -> Result<Self, CdrError> {
        match sample {
            [0x00, 0x01, _, _, ..] => Ok(Self {
                body: &sample[4..],
                pos: 0,
            }),
            [a @ 0x00, b @ 0x00, _, _, ..] => Err(CdrError::BigEndian(*a, *b)),
            [a, b, _, _, ..] => Err(CdrError::UnknownEncapsulation(*a, *b)),
            _ => Err(CdrError::NoHeader { len: sample.len() }),
        }
    }

    fn take(&mut self, field: &'static str, align: usize, n: usize) -> Result<&'a [u8], CdrError> {
        let start = self.pos.div_ceil(align) * align;
        let end = start.checked_add(n).filter(|&e| e <= self.body.len());
        match end {
            Some(end) => {
                self.pos = end;
                Ok(&self.body[start..end])
            }
            None => Err(CdrError::Truncated {
                field,
                offset: start + 4,
                needed: n,
                len: self.body.len() + 4,
            }),
        }
    }

    pub fn u32(&mut self, field: &'static str) -> Result<u32, CdrError> {
        let b = self.take(field, 4, 4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    pub fn i32(&mut self, field: &'static str) -> Result<i32, CdrError> {
        Ok(self.u32(field)? as i32)
    }

    pub fn f32(&mut self, field: &'static str) -> Result<f32, CdrError> {
        Ok(f32::from_bits(self.u32(field)?))
    }

    pub fn f64(&mut self, field: &'static str) -> Result<f64, CdrError> {
        let b = self.take(field, 8, 8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    pub fn u8(&mut self, field: &'static str) -> Result<u8, CdrError> {
        Ok(self.take(field, 1, 1)?[0])
    }

    pub fn bool(&mut self, field: &'static str) -> Result<bool, CdrError> {
        Ok(self.u8(field)? != 0)
    }

    pub fn i64(&mut self, field: &'static str) -> Result<i64, CdrError> {
        Ok(self.u64(field)? as i64)
    }

    pub fn u64(&mut self, field: &'static str) -> Result<u64, CdrError> {
        let b = self.take(field, 8, 8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }

    /// A sequence: its length (at most what the rest of the sample could hold), then each
    /// element.
    pub fn sequence<T>(
        &mut self,
        field: &'static str,
        mut each: impl FnMut(&mut Self) -> Result<T, CdrError>,
    ) -> Result<Vec<T>, CdrError> {
        let n = self.u32(field)? as usize;
        if n > self.body.len() - self.pos {
            return Err(CdrError::Truncated {
                field,
                offset: self.pos + 4,
                needed: n,
                len: self.body.len() + 4,
            });
        }
        (0..n).map(|_| each(self)).collect()
    }

    /// Succeeds when nothing but up to 3 zero bytes (the padding to a 4-byte boundary) is left.
    pub fn finish(self) -> Result<(), CdrError> {
        let rest = &self.body[self.pos.min(self.body.len())..];
        if rest.len() <= 3 && rest.iter().all(|&b| b == 0) {
            Ok(())
        } else {
            Err(CdrError::TrailingBytes { extra: rest.len() })
        }
    }

    pub fn string(&mut self, field: &'static str) -> Result<String, CdrError> {
        let length = self.u32(field)?;
        if length == 0 {
            return Err(CdrError::EmptyStringLength { field, length });
        }
        let bytes = self.take(field, 1, length as usize)?;
        let (nul, text) = bytes.split_last().expect("length ≥ 1");
        if *nul != 0 {
            return Err(CdrError::MissingNul { field });
        }
        String::from_utf8(text.to_vec()).map_err(|_| CdrError::NotUtf8 { field })
    }
}

/// A ROS 2 message type with its CDR encoding.
pub trait Message: Sized {
    /// The ROS name, `geometry_msgs/msg/Twist`.
    const ROS_TYPE: &'static str;
    /// The DDS name rmw_zenoh puts in key expressions, `geometry_msgs::msg::dds_::Twist_`.
    const DDS_TYPE: &'static str;
    /// The body size of a typical sample, for the buffer.
    const SIZE_HINT: usize;

    fn write(&self, w: &mut Writer);
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError>;

    fn to_cdr(&self) -> Vec<u8> {
        let mut w = Writer::with_capacity(Self::SIZE_HINT);
        self.write(&mut w);
        w.finish()
    }

    /// Decodes a whole sample: at most [`MAX_SAMPLE_BYTES`], nothing after the message.
    fn from_cdr(sample: &[u8]) -> Result<Self, CdrError> {
        if sample.len() > MAX_SAMPLE_BYTES {
            return Err(CdrError::TooLarge { len: sample.len() });
        }
        let mut reader = Reader::new(sample)?;
        let message = Self::read(&mut reader)?;
        reader.finish()?;
        Ok(message)
    }
}

/// builtin_interfaces/Time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// Seconds as f64.
    pub fn seconds(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }

    /// The time nearest `t` seconds (0 for non-finite or negative `t`, saturating far ahead).
    pub fn from_seconds(t: f64) -> Self {
        if !t.is_finite() || t <= 0.0 {
            return Self::default();
        }
        let ns = (t * 1e9).round().min(i32::MAX as f64 * 1e9) as u64;
        Self {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }

    fn write(&self, w: &mut Writer) {
        w.i32(self.sec);
        w.u32(self.nanosec);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            sec: r.i32("stamp.sec")?,
            nanosec: r.u32("stamp.nanosec")?,
        })
    }
}

/// std_msgs/Header.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

impl Header {
    pub fn new(stamp: Time, frame_id: &str) -> Self {
        Self {
            stamp,
            frame_id: frame_id.to_string(),
        }
    }

    fn write(&self, w: &mut Writer) {
        self.stamp.write(w);
        w.string(&self.frame_id);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            stamp: Time::read(r)?,
            frame_id: r.string("header.frame_id")?,
        })
    }
}

/// geometry_msgs/Vector3 (and Point: the same layout).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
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
    pub x: f64,
    pub y: f64,
    pub z: f64,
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
    pub position: Vector3,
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

    fn write(&self, w: &mut Writer) {
        self.position.write(w);
        let q = &self.orientation;
        for v in [q.x, q.y, q.z, q.w] {
            w.f64(v);
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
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
    pub linear: Vector3,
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
    pub header: Header,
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
    pub header: Header,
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
    fn write(&self, w: &mut Writer) {
        self.0.iter().for_each(|&v| w.f64(v));
    }

    fn read(r: &mut Reader<'_>, field: &'static str) -> Result<Self, CdrError> {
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
    pub pose: Pose,
    pub covariance: Covariance,
}

/// geometry_msgs/TwistWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    pub twist: Twist,
    pub covariance: Covariance,
}

/// nav_msgs/Odometry.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    pub header: Header,
    pub child_frame_id: String,
    pub pose: PoseWithCovariance,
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

/// std_msgs/Float32.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Float32 {
    pub data: f32,
}

impl Message for Float32 {
    const ROS_TYPE: &'static str = "std_msgs/msg/Float32";
    const DDS_TYPE: &'static str = "std_msgs::msg::dds_::Float32_";
    const SIZE_HINT: usize = 4;

    fn write(&self, w: &mut Writer) {
        w.f32(self.data);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self { data: r.f32("data")? })
    }
}

/// std_msgs/Float64.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64 {
    pub data: f64,
}

impl Message for Float64 {
    const ROS_TYPE: &'static str = "std_msgs/msg/Float64";
    const DDS_TYPE: &'static str = "std_msgs::msg::dds_::Float64_";
    const SIZE_HINT: usize = 8;

    fn write(&self, w: &mut Writer) {
        w.f64(self.data);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self { data: r.f64("data")? })
    }
}

/// geometry_msgs/PointStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PointStamped {
    pub header: Header,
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

/// nav_msgs/Path.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    pub header: Header,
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

/// rosgraph_msgs/Clock.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Clock {
    pub clock: Time,
}

impl Message for Clock {
    const ROS_TYPE: &'static str = "rosgraph_msgs/msg/Clock";
    const DDS_TYPE: &'static str = "rosgraph_msgs::msg::dds_::Clock_";
    const SIZE_HINT: usize = 8;

    fn write(&self, w: &mut Writer) {
        self.clock.write(w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            clock: Time::read(r)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn odometry_bytes() -> Vec<u8> {
        Odometry {
            header: Header::new(Time { sec: 1, nanosec: 2 }, "odom"),
            child_frame_id: "base_footprint".into(),
            ..Odometry::default()
        }
        .to_cdr()
    }

    #[test]
    fn trailing_bytes_beyond_the_padding_are_rejected() {
        let good = odometry_bytes();
        assert!(Odometry::from_cdr(&good).is_ok());
        for pad in 1..=3 {
            let padded = [good.clone(), vec![0; pad]].concat();
            assert!(Odometry::from_cdr(&padded).is_ok(), "{pad} zero bytes of padding");
        }
        for tail in [vec![1], vec![0; 4], vec![0; 1 << 20]] {
            let n = tail.len();
            let long = [good.clone(), tail].concat();
            let e = Odometry::from_cdr(&long).unwrap_err();
            let expected = if long.len() > MAX_SAMPLE_BYTES {
                CdrError::TooLarge { len: long.len() }
            } else {
                CdrError::TrailingBytes { extra: n }
            };
            assert_eq!(e, expected);
        }
        // A TwistStamped read as a Twist (the bridge does not check types): 76 bytes, refused.
        let stamped = TwistStamped::default().to_cdr();
        assert!(Twist::from_cdr(&stamped).is_err());
    }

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
    fn sizes_match_the_ros_layouts() {
        let stamp = Time { sec: 1, nanosec: 2 };
        assert_eq!(Twist::planar(0.1, 1.4).to_cdr().len(), 52);
        assert_eq!(Float64 { data: 1.0 }.to_cdr().len(), 12);
        assert_eq!(Float32 { data: 1.0 }.to_cdr().len(), 8);
        assert_eq!(Clock { clock: stamp }.to_cdr().len(), 12);
        let ts = TwistStamped {
            header: Header::new(stamp, "base_link"),
            twist: Twist::planar(0.1, 1.4),
        };
        assert_eq!(ts.to_cdr().len(), 76);
        let ps = PoseStamped {
            header: Header::new(stamp, "map"),
            pose: Pose::default(),
        };
        assert_eq!(ps.to_cdr().len(), 76);
        let odom = Odometry {
            header: Header::new(stamp, "odom"),
            child_frame_id: "base_footprint".into(),
            ..Odometry::default()
        };
        let bytes = odom.to_cdr();
        assert_eq!(bytes.len(), 724);
        assert_eq!(Odometry::from_cdr(&bytes).unwrap(), odom);
        assert_eq!(TwistStamped::from_cdr(&ts.to_cdr()).unwrap(), ts);
    }

    #[test]
    fn malformed_samples_are_typed_errors() {
        assert_eq!(Twist::from_cdr(&[0, 1]), Err(CdrError::NoHeader { len: 2 }));
        assert_eq!(Twist::from_cdr(&[0, 0, 0, 0]), Err(CdrError::BigEndian(0, 0)));
        assert!(matches!(
            Twist::from_cdr(&[0, 1, 0, 0, 1, 2]),
            Err(CdrError::Truncated { field: "linear", .. })
        ));
        let mut bad = TwistStamped::default().to_cdr();
        bad[12] = 0xff; // the frame_id length
        assert!(matches!(
            TwistStamped::from_cdr(&bad),
            Err(CdrError::Truncated {
                field: "header.frame_id",
                ..
            })
        ));
        let mut zero = TwistStamped::default().to_cdr();
        zero[12] = 0;
        assert!(matches!(
            TwistStamped::from_cdr(&zero),
            Err(CdrError::EmptyStringLength { .. })
        ));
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
