//! rmw_zenoh's ROS graph: liveliness tokens under `@ros2_lv` that make a node and its topics
//! visible to `ros2 node list`, `ros2 topic list` and `ros2 topic info` (rmw_zenoh 0.1 for
//! Humble and 0.2 for Jazzy use the same layout):
//!
//! `@ros2_lv/<domain>/<zid>/<node id>/<entity id>/<NN|MP|MS>/<enclave>/<namespace>/<node>`
//! and, for a publisher or subscription, `/<topic>/<dds type>/<type hash>/<qos>`; every `/`
//! inside a name is `%`, an empty namespace or enclave is `/` (so `%`).

use crate::cdr::Message;
use crate::transport::keys::{Distro, MessageType};
use std::sync::atomic::{AtomicU32, Ordering};

/// The ROS node name each robot's controller appears under (in the robot's namespace).
pub const NODE_NAME: &str = "esc_node";

/// rmw_zenoh's encoding of the default QoS (reliable, volatile, keep last 10): every field
/// equal to rmw_zenoh's own default is left empty.
pub const DEFAULT_QOS: &str = "::,10:,:,:,,";

/// Entity ids are unique per session; rmw_zenoh numbers nodes and entities from one counter.
static NEXT_ID: AtomicU32 = AtomicU32::new(0);

fn next_id() -> u32 {
    NEXT_ID.fetch_add(1, Ordering::Relaxed)
}

fn mangle(name: &str) -> String {
    name.replace('/', "%")
}

/// `tb3_0` → `/tb3_0`, `` → `/`.
fn qualified(name: &str) -> String {
    format!("/{}", name.trim_matches('/'))
}

/// Whether an entity sends or takes samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Sends samples (token kind `MP`).
    Publisher,
    /// Takes samples (token kind `MS`).
    Subscription,
}

/// One ROS node in the graph, and the tokens of its topics.
#[derive(Debug, Clone)]
pub struct GraphNode {
    domain_id: u32,
    distro: Distro,
    zid: String,
    node_id: u32,
    namespace: String,
}

impl GraphNode {
    /// A node in `namespace` (no leading `/`) of the session with id `zid`.
    pub fn new(domain_id: u32, distro: Distro, zid: &str, namespace: &str) -> Self {
        Self {
            domain_id,
            distro,
            zid: zid.to_string(),
            node_id: next_id(),
            namespace: qualified(namespace),
        }
    }

    fn prefix(&self, entity_id: u32, kind: &str) -> String {
        format!(
            "@ros2_lv/{}/{}/{}/{entity_id}/{kind}/%/{}/{NODE_NAME}",
            self.domain_id,
            self.zid,
            self.node_id,
            mangle(&self.namespace)
        )
    }

    /// The node's own token.
    pub fn node_token(&self) -> String {
        self.prefix(self.node_id, "NN")
    }

    /// The token of a publisher or subscription of `M` on topic `name` (namespaced, no
    /// leading `/`), default QoS.
    pub fn topic_token<M: Message>(&self, role: Role, name: &str) -> String {
        self.token_of(MessageType::of::<M>(), role, name)
    }

    /// [`GraphNode::topic_token`] of a type known by its names.
    pub fn token_of(&self, message: MessageType, role: Role, name: &str) -> String {
        let kind = match role {
            Role::Publisher => "MP",
            Role::Subscription => "MS",
        };
        format!(
            "{}/{}/{}/{}/{DEFAULT_QOS}",
            self.prefix(next_id(), kind),
            mangle(&qualified(name)),
            message.dds_type,
            message.type_hash(self.distro)
        )
    }
}

impl GraphNode {
    /// The token of a service server on `name` (namespaced, no leading `/`) of DDS type
    /// `dds_type`, with the parameter services' QoS (keep last 1000).
    pub fn service_token(&self, name: &str, dds_type: &str, type_hash: &str) -> String {
        format!(
            "{}/{}/{dds_type}/{type_hash}/{SERVICE_QOS}",
            self.prefix(next_id(), "SS"),
            mangle(&qualified(name)),
        )
    }
}

/// rmw_zenoh's encoding of rclcpp's parameter-service QoS (reliable, volatile, keep last 1000).
pub const SERVICE_QOS: &str = "::,1000:,:,:,,";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cdr::{Odometry, Twist};

    #[test]
    fn tokens_follow_the_rmw_zenoh_layout() {
        let node = GraphNode::new(0, Distro::Jazzy, "aac3178e146ba6f1fc6e6a4085e77f21", "tb3_0");
        let nid = node.node_id;
        assert_eq!(
            node.node_token(),
            format!("@ros2_lv/0/aac3178e146ba6f1fc6e6a4085e77f21/{nid}/{nid}/NN/%/%tb3_0/esc_node")
        );
        let mp = node.topic_token::<Twist>(Role::Publisher, "tb3_0/cmd_vel");
        let fields: Vec<&str> = mp.split('/').collect();
        assert_eq!(fields.len(), 13, "{mp}");
        assert_eq!(fields[3], nid.to_string());
        assert_ne!(fields[4], nid.to_string());
        assert_eq!(
            fields[5..].join("/"),
            "MP/%/%tb3_0/esc_node/%tb3_0%cmd_vel/geometry_msgs::msg::dds_::Twist_/\
             RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a/::,10:,:,:,,"
        );
        // As rmw_zenoh 0.10.6 announced talker's get_parameters in the root namespace.
        let talker = GraphNode::new(87, Distro::Jazzy, "78cf7f7f723020cd89f943acf3eb2710", "");
        let ss = talker.service_token(
            "talker/get_parameters",
            "rcl_interfaces::srv::dds_::GetParameters_",
            "RIHS01_bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc",
        );
        let (_, tail) = ss.split_once("/SS/").expect("a service token");
        assert_eq!(
            tail.replacen("esc_node", "talker", 1),
            "%/%/talker/%talker%get_parameters/rcl_interfaces::srv::dds_::GetParameters_/\
             RIHS01_bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc/::,1000:,:,:,,"
        );
        let humble = GraphNode::new(3, Distro::Humble, "1f", "");
        let ms = humble.topic_token::<Odometry>(Role::Subscription, "odom");
        assert!(ms.starts_with("@ros2_lv/3/1f/"), "{ms}");
        assert!(
            ms.ends_with(
                "/MS/%/%/esc_node/%odom/nav_msgs::msg::dds_::Odometry_/TypeHashNotSupported/::,10:,:,:,,"
            ),
            "{ms}"
        );
    }
}
