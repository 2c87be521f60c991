//! The [`Message`] trait: a ROS 2 type, its names, and whole-sample encode and decode.

use super::error::{CdrError, MAX_SAMPLE_BYTES};
use super::reader::Reader;
use super::writer::Writer;

/// A ROS 2 message type with its CDR encoding.
pub trait Message: Sized {
    /// The ROS name, `geometry_msgs/msg/Twist`.
    const ROS_TYPE: &'static str;
    /// The DDS name rmw_zenoh puts in key expressions, `geometry_msgs::msg::dds_::Twist_`.
    const DDS_TYPE: &'static str;
    /// The body size of a typical sample, for the buffer.
    const SIZE_HINT: usize;

    /// Appends the message body.
    fn write(&self, w: &mut Writer);
    /// Reads the message body.
    fn read(r: &mut Reader<'_>) -> Result<Self, CdrError>;

    /// Encodes a whole sample: the encapsulation header and the body.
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
