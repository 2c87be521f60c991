"""Acceptance 3: an independent eclipse-zenoh peer plays the robot. It publishes a clock,
Odometry and a Float64 reading (serialised by rosbags), takes cmd_vel, decodes it with rosbags
and checks v and omega against the third-order law at the same t and J, for both bridge
flavours (rmw_zenoh: type-hash keys and a well-formed 33-byte attachment)."""

import math
import queue
import struct
import time

import pytest
import zenoh
from rosbags.typesys import Stores, get_typestore

from test_ros_params import SERVICES as PARAMETER_SERVICES
from zenoh_helpers import binary, free_port, net_flags, wait_for, zenoh_peer_config

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types
A, C, EPS, OMEGA = 0.01121, 10.0, 0.2992, 1.4


def law(t, j):
    """v = 2 w^(3/4) (3 c J sin 3wt + a cos wt), w = 2 pi / eps (filter off, no limits)."""
    w = 2 * math.pi / EPS
    return 2 * w**0.75 * (3 * C * j * math.sin(3 * w * t) + A * math.cos(w * t))


def key(flavour, topic, typename):
    if flavour == "ros2dds":
        return topic
    dds = typename.replace("/msg/", "::msg::dds_::") + "_"
    return f"0/{topic}/{dds}/{TS.hash_rihs01(typename)}"


def stamp(t):
    return T["builtin_interfaces/msg/Time"](sec=int(t), nanosec=int(round((t - int(t)) * 1e9)))


def odometry(x, y):
    m = T["nav_msgs/msg/Odometry"]
    ts = T
    return m(
        header=ts["std_msgs/msg/Header"](stamp=stamp(0), frame_id="odom"),
        child_frame_id="base_footprint",
        pose=ts["geometry_msgs/msg/PoseWithCovariance"](
            pose=ts["geometry_msgs/msg/Pose"](
                position=ts["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                orientation=ts["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
            ),
            covariance=__import__("numpy").zeros(36),
        ),
        twist=ts["geometry_msgs/msg/TwistWithCovariance"](
            twist=ts["geometry_msgs/msg/Twist"](
                linear=ts["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                angular=ts["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
            ),
            covariance=__import__("numpy").zeros(36),
        ),
    )


NODE_CONFIG = """
flavour = "{flavour}"
domain_id = 0
distro = "jazzy"
use_sim_time = true

[[robots]]
namespace = "tb3_0"
model = "unlimited"
cmd_vel_type = "{cmd_type}"
measurement = "float64"
measurement_topic = "light"
rate_hz = 100.0
preset = "table2"
[robots.scenario.filter]
enabled = false
"""


def check_graph(peer, cmd_typename):
    """The node's rmw_zenoh graph tokens: a node /tb3_0/esc_node with its cmd_vel and
    /parameter_events publishers, its odom and light subscriptions (rosbags' type hashes) and its
    five parameter services (rmw_zenoh's hashes), on the node's session id."""
    tokens = [str(r.ok.key_expr) for r in peer.liveliness().get("@ros2_lv/0/**") if r.ok is not None]
    (zid,) = [str(z) for z in peer.info.peers_zid()]
    parts = [t.split("/") for t in tokens]
    assert all(p[:3] == ["@ros2_lv", "0", zid] for p in parts), tokens
    nodes = [p for p in parts if p[5] == "NN"]
    assert len(nodes) == 1 and nodes[0][6:] == ["%", "%tb3_0", "esc_node"] and nodes[0][3] == nodes[0][4], tokens
    nid = nodes[0][3]
    qos = "::,10:,:,:,,"

    def entity(kind, topic, typename):
        dds = typename.replace("/msg/", "::msg::dds_::") + "_"
        return [kind, "%", "%tb3_0", "esc_node", topic, dds, TS.hash_rihs01(typename), qos]

    entities = sorted(p[5:] for p in parts if p[5] != "NN")
    assert entities == sorted(
        [
            entity("MP", "%tb3_0%cmd_vel", cmd_typename),
            entity("MS", "%tb3_0%odom", "nav_msgs/msg/Odometry"),
            entity("MS", "%tb3_0%light", "std_msgs/msg/Float64"),
            entity("MP", "%parameter_events", "rcl_interfaces/msg/ParameterEvent"),
        ]
        + [
            ["SS", "%", "%tb3_0", "esc_node", f"%tb3_0%esc_node%{leaf}", f"rcl_interfaces::srv::dds_::{type_name}_",
             f"RIHS01_{hash_}", "::,1000:,:,:,,"]
            for leaf, (type_name, hash_, _, _) in PARAMETER_SERVICES.items()
        ]
    ), tokens
    ids = [p[4] for p in parts if p[5] != "NN"]
    assert all(p[3] == nid for p in parts) and len(set(ids + [nid])) == 5 + len(PARAMETER_SERVICES), tokens


@pytest.mark.parametrize("flavour,cmd_type", [("ros2dds", "Twist"), ("rmw_zenoh", "TwistStamped")])
def test_commands_follow_the_law(tmp_path, processes, flavour, cmd_type):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    peer = zenoh.open(zenoh_peer_config(listen=[endpoint]))
    try:
        cmd_typename = f"geometry_msgs/msg/{cmd_type}"
        commands = queue.Queue()
        sub = peer.declare_subscriber(
            key(flavour, "tb3_0/cmd_vel", cmd_typename),
            lambda s: commands.put(
                (bytes(s.payload.to_bytes()), s.attachment.to_bytes() if s.attachment is not None else None)
            ),
        )
        clock = peer.declare_publisher(key(flavour, "clock", "rosgraph_msgs/msg/Clock"))
        odom = peer.declare_publisher(key(flavour, "tb3_0/odom", "nav_msgs/msg/Odometry"))
        light = peer.declare_publisher(key(flavour, "tb3_0/light", "std_msgs/msg/Float64"))
        attachment = [1]

        def put(pub, msg, typename):
            data = bytes(TS.serialize_cdr(msg, typename))
            if flavour == "rmw_zenoh":
                att = struct.pack("<qqB", attachment[0], time.time_ns(), 16) + bytes(range(16))
                attachment[0] += 1
                pub.put(data, attachment=att)
            else:
                pub.put(data)

        def tick(t):
            put(clock, T["rosgraph_msgs/msg/Clock"](clock=stamp(t)), "rosgraph_msgs/msg/Clock")

        cfg = tmp_path / "node.toml"
        cfg.write_text(NODE_CONFIG.format(flavour=flavour, cmd_type=cmd_type))
        node = processes([binary("esc-node"), "--config", str(cfg), *net_flags(connect=[endpoint])])
        # The node is up when it answers the first clock sample after its first input.
        deadline = time.monotonic() + 20
        while commands.empty():
            assert node.proc.poll() is None, node.stop()
            assert time.monotonic() < deadline, "no cmd_vel from esc-node"
            put(odom, odometry(1.6, -1.4), "nav_msgs/msg/Odometry")
            put(light, T["std_msgs/msg/Float64"](data=0.05), "std_msgs/msg/Float64")
            tick(0.0)
            time.sleep(0.1)
        time.sleep(0.2)
        while not commands.empty():
            commands.get()
        seqs = []
        before = time.time_ns()
        for k in range(1, 41):
            t = round(k * 0.01, 10)
            j = 0.05 + 0.01 * k
            put(odom, odometry(1.6, -1.4), "nav_msgs/msg/Odometry")
            put(light, T["std_msgs/msg/Float64"](data=j), "std_msgs/msg/Float64")
            tick(t)
            payload, att = commands.get(timeout=5)
            msg = TS.deserialize_cdr(payload, cmd_typename)
            tw = msg.twist if cmd_type == "TwistStamped" else msg
            assert tw.linear.x == pytest.approx(law(t, j), rel=1e-12, abs=1e-12), (k, t, j)
            assert tw.angular.z == OMEGA
            assert (tw.linear.y, tw.linear.z, tw.angular.x, tw.angular.y) == (0, 0, 0, 0)
            if cmd_type == "TwistStamped":
                assert msg.header.frame_id == "base_link"
                assert msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 == pytest.approx(t, abs=1e-9)
            if flavour == "rmw_zenoh":
                assert att is not None and len(att) == 33
                seq, ts_ns, gid_len = struct.unpack("<qqB", att[:17])
                assert gid_len == 0x10
                assert before - 5e9 < ts_ns < time.time_ns() + 1e9
                seqs.append(seq)
            else:
                assert att is None
            assert commands.empty()
        if seqs:
            assert seqs == list(range(seqs[0], seqs[0] + len(seqs))) and seqs[0] >= 1
        if flavour == "rmw_zenoh":
            check_graph(peer, cmd_typename)
            # rmw_zenoh drops a sample without its attachment: the node keeps the last reading.
            light.put(bytes(TS.serialize_cdr(T["std_msgs/msg/Float64"](data=0.9), "std_msgs/msg/Float64")))
            time.sleep(0.05)
            tick(0.41)
            payload, _ = commands.get(timeout=5)
            tw = TS.deserialize_cdr(payload, cmd_typename).twist
            assert tw.linear.x == pytest.approx(law(0.41, 0.05 + 0.01 * 40), rel=1e-12, abs=1e-12)
        sub.undeclare()
    finally:
        peer.close()
