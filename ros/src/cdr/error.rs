//! Why a sample does not decode, and the largest sample the node decodes.

/// Why bytes are not a message of the expected type.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    /// The sample is shorter than the encapsulation header.
    #[error("{len} bytes: shorter than the 4-byte encapsulation header")]
    NoHeader {
        /// Length of the sample, bytes.
        len: usize,
    },
    /// The encapsulation (the two given bytes) is big-endian CDR.
    #[error("encapsulation {0:#04x}{1:02x} is big-endian CDR, which is not supported")]
    BigEndian(u8, u8),
    /// The encapsulation (the two given bytes) is not CDR.
    #[error("encapsulation {0:#04x}{1:02x} is not little-endian CDR (0x0001)")]
    UnknownEncapsulation(u8, u8),
    /// The sample ends inside a field.
    #[error("`{field}` needs {needed} bytes at offset {offset}, the sample has {len}")]
    Truncated {
        /// The field being read.
        field: &'static str,
        /// Where the field starts, bytes from the start of the sample.
        offset: usize,
        /// Bytes the field needs.
        needed: usize,
        /// Length of the sample, bytes.
        len: usize,
    },
    /// A string length of 0, which leaves no room for the NUL.
    #[error("`{field}` has string length {length}: must be at least 1 (the NUL)")]
    EmptyStringLength {
        /// The string field.
        field: &'static str,
        /// The length read.
        length: u32,
    },
    /// A string whose last byte is not NUL.
    #[error("`{field}` is not NUL-terminated")]
    MissingNul {
        /// The string field.
        field: &'static str,
    },
    /// A string that is not UTF-8.
    #[error("`{field}` is not UTF-8")]
    NotUtf8 {
        /// The string field.
        field: &'static str,
    },
    /// Bytes other than the padding after the message.
    #[error("{extra} bytes after the end of the message (at most 3 zero bytes of padding may follow)")]
    TrailingBytes {
        /// Bytes left after the message.
        extra: usize,
    },
    /// The sample is longer than [`MAX_SAMPLE_BYTES`].
    #[error("{len} bytes: larger than any message the node reads ({MAX_SAMPLE_BYTES} bytes at most)")]
    TooLarge {
        /// Length of the sample, bytes.
        len: usize,
    },
}

/// The largest sample the node decodes. Its largest message, an Odometry, is 732 bytes with
/// empty frame names; this leaves the two names about 1.6 kB each.
pub const MAX_SAMPLE_BYTES: usize = 4096;
