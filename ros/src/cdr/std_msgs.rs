//! The stamp, header and scalar messages: builtin_interfaces/Time, std_msgs (Header,
//! Float32, Float64) and rosgraph_msgs/Clock.

use serde::{Deserialize, Serialize};

use super::error::CdrError;
use super::message::Message;
use super::reader::Reader;
use super::writer::Writer;

/// builtin_interfaces/Time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    /// `sec`: seconds since the epoch.
    pub sec: i32,
    /// `nanosec`: nanoseconds past `sec`.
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
    /// `stamp`: the time of the data.
    pub stamp: Time,
    /// `frame_id`: the coordinate frame of the data.
    pub frame_id: String,
}

impl Header {
    /// A header stamped `stamp` in the frame `frame_id`.
    pub fn new(stamp: Time, frame_id: &str) -> Self {
        Self {
            stamp,
            frame_id: frame_id.to_string(),
        }
    }

    pub(super) fn write(&self, w: &mut Writer) {
        self.stamp.write(w);
        w.string(&self.frame_id);
    }

    pub(super) fn read(r: &mut Reader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            stamp: Time::read(r)?,
            frame_id: r.string("header.frame_id")?,
        })
    }
}

/// std_msgs/Float32.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Float32 {
    /// `data`: the value.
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
    /// `data`: the value.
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

/// rosgraph_msgs/Clock.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Clock {
    /// `clock`: the current time.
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
