//! Where ROS 2 topics live in zenoh, for the two ways a robot reaches zenoh.
//!
//! * zenoh-bridge-ros2dds: topic `/tb3_0/cmd_vel` is key `tb3_0/cmd_vel` (the leading `/`
//!   dropped), raw CDR payload, no attachment.
//! * rmw_zenoh: `<domain>/<topic>/<dds type>/<type hash>`, CDR payload, and a 33-byte
//!   attachment on every sample (sequence number, source timestamp, GID).

use crate::cdr::{
    Clock, Float32, Float64, Message, Odometry, Path, PointStamped, PoseStamped, PoseWithCovarianceStamped,
    Twist, TwistStamped,
};
use serde::{Deserialize, Serialize};

/// The ROS 2 distribution of an rmw_zenoh robot: Humble has no type hashes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Distro {
    /// ROS 2 Humble: keys carry [`HUMBLE_HASH`].
    Humble,
    /// ROS 2 Jazzy: keys carry RIHS01 type hashes.
    Jazzy,
}

/// How the robot's ROS 2 graph is reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Flavour {
    /// zenoh-bridge-ros2dds.
    Ros2dds,
    /// ROS 2's zenoh middleware.
    RmwZenoh {
        /// The ROS domain id, the first segment of every key.
        domain_id: u32,
        /// The robot's ROS 2 distribution.
        distro: Distro,
    },
}

/// RIHS01 type hashes (ROS 2 Iron and later), by ROS type name.
pub const TYPE_HASHES: &[(&str, &str)] = &[
    (
        Twist::ROS_TYPE,
        "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a",
    ),
    (
        TwistStamped::ROS_TYPE,
        "RIHS01_5f0fcd4f81d5d06ad9b4c4c63e3ea51b82d6ae4d0558f1d475229b1121db6f64",
    ),
    (
        Odometry::ROS_TYPE,
        "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0",
    ),
    (
        PoseStamped::ROS_TYPE,
        "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8",
    ),
    (
        Float32::ROS_TYPE,
        "RIHS01_7170d3d8f841f7be3172ce5f4f59f3a4d7f63b0447e8b33327601ad64d83d6e2",
    ),
    (
        Float64::ROS_TYPE,
        "RIHS01_705ba9c3d1a09df43737eb67095534de36fd426c0587779bda2bc51fe790182a",
    ),
    (
        Clock::ROS_TYPE,
        "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564",
    ),
    (
        PointStamped::ROS_TYPE,
        "RIHS01_4c0296af86e01e562e9e0405d138a01537247580076c58ea38d7923ac1045897",
    ),
    (
        PoseWithCovarianceStamped::ROS_TYPE,
        "RIHS01_26432f9803e43727d3c8f668d1fdb3c630f548af631e2f4e31382371bfea3b6e",
    ),
    (
        Path::ROS_TYPE,
        "RIHS01_1957a5bb3cee5da65c4e52e52b65a93df227efce4c20f8458b36e73066ca334b",
    ),
    (
        "rcl_interfaces/msg/ParameterEvent",
        "RIHS01_043e627780fcad87a22d225bc2a037361dba713fca6a6b9f4b869a5aa0393204",
    ),
];

/// Whether `hash` has RIHS01's form: `RIHS01_` and 64 lowercase hex digits.
pub const fn is_rihs01(hash: &str) -> bool {
    let b = hash.as_bytes();
    let prefix = b"RIHS01_";
    if b.len() != prefix.len() + 64 {
        return false;
    }
    let mut i = 0;
    while i < b.len() {
        let ok = if i < prefix.len() {
            b[i] == prefix[i]
        } else {
            b[i].is_ascii_digit() || (b[i] >= b'a' && b[i] <= b'f')
        };
        if !ok {
            return false;
        }
        i += 1;
    }
    true
}

// A mistyped hash fails the build, not a robot's discovery.
const _: () = {
    let mut i = 0;
    while i < TYPE_HASHES.len() {
        assert!(
            is_rihs01(TYPE_HASHES[i].1),
            "a TYPE_HASHES entry is not RIHS01_<64 hex>"
        );
        i += 1;
    }
};

/// What Humble's rmw_zenoh writes in place of a hash.
pub const HUMBLE_HASH: &str = "TypeHashNotSupported";

/// A message type by its names, for the places that only name it (keys, graph tokens,
/// recorded channels): the one dispatch from a configured type to its names and hash.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MessageType {
    /// The ROS name, `geometry_msgs/msg/Twist`.
    pub ros_type: &'static str,
    /// The DDS name, `geometry_msgs::msg::dds_::Twist_`.
    pub dds_type: &'static str,
}

impl MessageType {
    /// The names of `M`.
    pub const fn of<M: Message>() -> Self {
        Self {
            ros_type: M::ROS_TYPE,
            dds_type: M::DDS_TYPE,
        }
    }

    /// The type hash segment of its key for `distro`.
    pub fn type_hash(self, distro: Distro) -> &'static str {
        match distro {
            Distro::Humble => HUMBLE_HASH,
            Distro::Jazzy => TYPE_HASHES
                .iter()
                .find(|(name, _)| *name == self.ros_type)
                .map(|(_, hash)| *hash)
                .expect("every message type has a hash"),
        }
    }

    /// The zenoh key of topic `name` (already namespaced, no leading `/`) carrying it.
    pub fn topic_key(self, flavour: Flavour, name: &str) -> String {
        match flavour {
            Flavour::Ros2dds => name.to_string(),
            Flavour::RmwZenoh { domain_id, distro } => {
                format!("{domain_id}/{name}/{}/{}", self.dds_type, self.type_hash(distro))
            }
        }
    }
}

/// The type hash segment of `M`'s key for `distro`.
pub fn type_hash<M: Message>(distro: Distro) -> &'static str {
    MessageType::of::<M>().type_hash(distro)
}

/// `/tb3_0` + `cmd_vel` → `tb3_0/cmd_vel`; an absolute topic (`/clock`) ignores the namespace.
pub fn topic_name(namespace: &str, topic: &str) -> String {
    let ns = namespace.trim_matches('/');
    if topic.starts_with('/') || ns.is_empty() {
        topic.trim_matches('/').to_string()
    } else {
        format!("{ns}/{}", topic.trim_matches('/'))
    }
}

/// The zenoh key of topic `name` (already namespaced, no leading `/`) carrying `M`.
pub fn topic_key<M: Message>(flavour: Flavour, name: &str) -> String {
    MessageType::of::<M>().topic_key(flavour, name)
}

/// `<ns>/esc/<leaf>`: the node's own keys (plain zenoh, not ROS topics).
pub fn esc_key(namespace: &str, leaf: &str) -> String {
    topic_name(namespace, &format!("esc/{leaf}"))
}

/// rmw_zenoh's per-sample attachment: `i64` sequence number (from 1), `i64` source timestamp
/// in ns since the UNIX epoch, the GID length byte 0x10 and the 16 GID bytes, little-endian.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Attachment {
    /// The publisher's sample number, from 1.
    pub sequence_number: i64,
    /// When the sample was sent, ns since the UNIX epoch.
    pub source_timestamp_ns: i64,
    /// The publisher's GID.
    pub gid: [u8; 16],
}

/// The length of an encoded [`Attachment`], bytes.
pub const ATTACHMENT_LEN: usize = 33;

/// Why bytes are not an rmw_zenoh attachment.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AttachmentError {
    /// Not [`ATTACHMENT_LEN`] bytes long (the length is given).
    #[error("attachment has {0} bytes, expected 33")]
    Length(usize),
    /// The GID length byte (given) is not 16.
    #[error("attachment GID length byte is {0:#04x}, expected 0x10")]
    GidLength(u8),
}

impl Attachment {
    /// The attachment's 33 bytes.
    pub fn to_bytes(&self) -> [u8; ATTACHMENT_LEN] {
        let mut b = [0u8; ATTACHMENT_LEN];
        b[..8].copy_from_slice(&self.sequence_number.to_le_bytes());
        b[8..16].copy_from_slice(&self.source_timestamp_ns.to_le_bytes());
        b[16] = 16;
        b[17..].copy_from_slice(&self.gid);
        b
    }

    /// Decodes the 33 bytes of an attachment.
    pub fn from_bytes(b: &[u8]) -> Result<Self, AttachmentError> {
        if b.len() != ATTACHMENT_LEN {
            return Err(AttachmentError::Length(b.len()));
        }
        if b[16] != 16 {
            return Err(AttachmentError::GidLength(b[16]));
        }
        let i64_at = |i: usize| i64::from_le_bytes(b[i..i + 8].try_into().expect("8 bytes"));
        let mut gid = [0u8; 16];
        gid.copy_from_slice(&b[17..]);
        Ok(Self {
            sequence_number: i64_at(0),
            source_timestamp_ns: i64_at(8),
            gid,
        })
    }
}

/// Whether a sample with this attachment is one `flavour` delivers: rmw_zenoh drops a sample
/// without a well-formed attachment; zenoh-bridge-ros2dds sends none and ignores any.
pub fn admits(flavour: Flavour, attachment: Option<&[u8]>) -> bool {
    match flavour {
        Flavour::Ros2dds => true,
        Flavour::RmwZenoh { .. } => attachment.is_some_and(|a| Attachment::from_bytes(a).is_ok()),
    }
}

/// The wall clock in ns since the UNIX epoch, as rmw_zenoh stamps attachments.
pub fn unix_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as i64)
}

/// Numbers a publisher's samples for rmw_zenoh.
#[derive(Debug, Clone)]
pub struct AttachmentSequence {
    next: i64,
    gid: [u8; 16],
}

impl AttachmentSequence {
    /// The sequence of the publisher `gid`, starting at 1.
    pub fn new(gid: [u8; 16]) -> Self {
        Self { next: 1, gid }
    }

    /// The attachment of the next sample, stamped with the wall clock.
    pub fn next_attachment(&mut self) -> Attachment {
        let a = Attachment {
            sequence_number: self.next,
            source_timestamp_ns: unix_ns(),
            gid: self.gid,
        };
        self.next += 1;
        a
    }
}

/// A GID for a publisher: the zenoh session id's 16 bytes, mixed with the key so that two
/// publishers of one session differ.
pub fn publisher_gid(session_id: &[u8], key: &str) -> [u8; 16] {
    let mut gid = [0u8; 16];
    for (i, b) in session_id.iter().take(16).enumerate() {
        gid[i] = *b;
    }
    // FNV-1a of the key over the last 8 bytes.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in key.bytes() {
        h = (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
    }
    for (g, k) in gid[8..].iter_mut().zip(h.to_le_bytes()) {
        *g ^= k;
    }
    gid
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_of_both_flavours() {
        let name = topic_name("/tb3_0", "cmd_vel");
        assert_eq!(name, "tb3_0/cmd_vel");
        assert_eq!(topic_name("", "/cmd_vel"), "cmd_vel");
        assert_eq!(topic_name("tb3_0", "/clock"), "clock");
        assert_eq!(topic_key::<Twist>(Flavour::Ros2dds, "cmd_vel"), "cmd_vel");
        let jazzy = Flavour::RmwZenoh {
            domain_id: 0,
            distro: Distro::Jazzy,
        };
        assert_eq!(
            topic_key::<Twist>(jazzy, "cmd_vel"),
            "0/cmd_vel/geometry_msgs::msg::dds_::Twist_/\
             RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a"
        );
        let humble = Flavour::RmwZenoh {
            domain_id: 7,
            distro: Distro::Humble,
        };
        assert_eq!(
            topic_key::<Odometry>(humble, "tb3_0/odom"),
            "7/tb3_0/odom/nav_msgs::msg::dds_::Odometry_/TypeHashNotSupported"
        );
        assert_eq!(esc_key("tb3_0", "alive"), "tb3_0/esc/alive");
        assert_eq!(esc_key("", "alive"), "esc/alive");
    }

    #[test]
    fn rihs01_form_is_checked() {
        let good = TYPE_HASHES[0].1;
        assert!(is_rihs01(good));
        assert!(!is_rihs01(&good.to_uppercase()));
        assert!(!is_rihs01(&good[..good.len() - 1]));
        assert!(!is_rihs01(&good.replacen("RIHS01", "RIHS02", 1)));
        assert!(!is_rihs01(HUMBLE_HASH));
    }

    #[test]
    fn attachment_layout() {
        let mut seq = AttachmentSequence::new([7; 16]);
        let a = seq.next_attachment();
        let b = a.to_bytes();
        assert_eq!(b.len(), 33);
        assert_eq!(&b[..8], &1i64.to_le_bytes());
        assert_eq!(b[16], 0x10);
        assert_eq!(Attachment::from_bytes(&b), Ok(a));
        assert_eq!(seq.next_attachment().sequence_number, 2);
        assert_eq!(Attachment::from_bytes(&b[..32]), Err(AttachmentError::Length(32)));
        let rmw = Flavour::RmwZenoh {
            domain_id: 0,
            distro: Distro::Jazzy,
        };
        assert!(admits(rmw, Some(&b)) && !admits(rmw, None) && !admits(rmw, Some(&b[..32])));
        let mut bad = b;
        bad[16] = 8;
        assert!(!admits(rmw, Some(&bad)));
        assert!(admits(Flavour::Ros2dds, None) && admits(Flavour::Ros2dds, Some(&b)));
    }
}
