//! The parameter services of a node: their names, types, hashes and rmw_zenoh keys.

use crate::ros_graph::tokens::NODE_NAME;
use crate::transport::keys::{is_rihs01, Distro, HUMBLE_HASH};

/// `(service name leaf, type name, Jazzy RIHS01 hash)` of each [`Service`], in its order (the
/// hashes as rmw_zenoh announces Jazzy's rcl_interfaces services).
const SERVICE_FACTS: [(&str, &str, &str); 6] = [
    (
        "get_parameters",
        "GetParameters",
        "RIHS01_bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc",
    ),
    (
        "get_parameter_types",
        "GetParameterTypes",
        "RIHS01_da199c878688b3e530bdfe3ca8f74cb9fa0c303101e980a9e8f260e25e1c80ca",
    ),
    (
        "set_parameters",
        "SetParameters",
        "RIHS01_56eed9a67e169f9cb6c1f987bc88f868c14a8fc9f743a263bc734c154015d7e0",
    ),
    (
        "list_parameters",
        "ListParameters",
        "RIHS01_3e6062bfbb27bfb8730d4cef2558221f51a11646d78e7bb30a1e83afac3aad9d",
    ),
    (
        "describe_parameters",
        "DescribeParameters",
        "RIHS01_845b484d71eb0673dae682f2e3ba3c4851a65a3dcfb97bddd82c5b57e91e4cff",
    ),
    (
        "set_parameters_atomically",
        "SetParametersAtomically",
        "RIHS01_0e192ef259c07fc3c07a13191d27002222e65e00ccec653ca05e856f79285fcd",
    ),
];

const _: () = {
    let mut i = 0;
    while i < SERVICE_FACTS.len() {
        assert!(
            is_rihs01(SERVICE_FACTS[i].2),
            "a service hash is not RIHS01_<64 hex>"
        );
        i += 1;
    }
};

/// The parameter services of a node: rclcpp's six, all of which rclpy's parameter client (that
/// of `ros2 param`) waits for before it sends a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Service {
    /// `get_parameters`.
    GetParameters,
    /// `get_parameter_types`.
    GetParameterTypes,
    /// `set_parameters`.
    SetParameters,
    /// `list_parameters`.
    ListParameters,
    /// `describe_parameters`.
    DescribeParameters,
    /// `set_parameters_atomically`: all of the parameters or none.
    SetParametersAtomically,
}

impl Service {
    /// All six services.
    pub const ALL: [Service; 6] = [
        Service::GetParameters,
        Service::GetParameterTypes,
        Service::SetParameters,
        Service::ListParameters,
        Service::DescribeParameters,
        Service::SetParametersAtomically,
    ];

    /// `(service name leaf, type name, Jazzy RIHS01 hash)`.
    fn facts(self) -> (&'static str, &'static str, &'static str) {
        SERVICE_FACTS[self as usize]
    }

    /// The service name's last segment (`get_parameters`).
    pub fn leaf(self) -> &'static str {
        self.facts().0
    }

    /// The DDS type name (`rcl_interfaces::srv::dds_::GetParameters_`).
    pub fn dds_type(self) -> String {
        format!("rcl_interfaces::srv::dds_::{}_", self.facts().1)
    }

    /// The type hash segment of the service's key for `distro`.
    pub fn type_hash(self, distro: Distro) -> &'static str {
        match distro {
            Distro::Humble => HUMBLE_HASH,
            Distro::Jazzy => self.facts().2,
        }
    }

    /// `tb3_0/esc_node/get_parameters` for namespace `tb3_0`.
    pub fn name(self, ns: &str) -> String {
        let node = crate::transport::keys::topic_name(ns, NODE_NAME);
        format!("{node}/{}", self.leaf())
    }

    /// The rmw_zenoh key of the service of the node in namespace `ns`.
    pub fn key(self, domain_id: u32, distro: Distro, ns: &str) -> String {
        format!(
            "{domain_id}/{}/{}/{}",
            self.name(ns),
            self.dds_type(),
            self.type_hash(distro)
        )
    }
}
