"""A TurtleBot3 Burger on plain DDS (PyPI cyclonedds), as the real robot's turtlebot3_node
appears to zenoh-bridge-ros2dds: ROS 2 topic names (`rt/cmd_vel`, `rt/odom`, `rt/light`),
ROS 2 types (`geometry_msgs::msg::dds_::Twist_`, `nav_msgs::msg::dds_::Odometry_`,
`std_msgs::msg::dds_::Float64_`), reliable QoS, and a `ros_discovery_info` sample that lists
its endpoints under one ROS node, with Humble's 24-byte or Iron and later's 16-byte GIDs.

Run as a process: `python dds_robot.py CONFIG.json`. It integrates the unicycle at 500 Hz from
the last command (clamped to the Burger's 0.22 m/s and 2.84 rad/s), publishes odometry and
(optionally) the light field at `odom_rate_hz`, each stamped with the wall time the pose was
taken, and prints one JSON line per command received: `{"t": wall time, "v": .., "w": ..}`, and
every 0.1 s its pose and the median and 99th percentile of the ages its odometry samples had
when written (`age_median`, `age_p99`).
Optional keys: `pose_age` [min, max] s (each sample shows the state that much older),
`mocap_topic` (a geometry_msgs/PoseStamped of the same pose), `light` (the field's parameters:
xd, yd, ambient, peak, width, and optionally `profile` "flat-top" or "gaussian", `noise` σ of
the Gaussian noise on every reading, `jump` [dx, dy] by which SIGUSR2 moves the light).
SIGUSR1 stops the odometry (a failed driver) while the process stays up."""

import collections
import json
import math
import os
import random
import signal
import sys
import threading
import time
from dataclasses import dataclass, field

from cyclonedds.core import Qos, Policy
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, int32, sequence, uint8, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

V_MAX = 0.22
OMEGA_MAX = 2.84


@dataclass
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time_ = field(default_factory=Time_)
    frame_id: str = ""


@dataclass
class Vector3_(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Twist_(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3_ = field(default_factory=Vector3_)
    angular: Vector3_ = field(default_factory=Vector3_)


@dataclass
class Point_(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Quaternion_(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
class Pose_(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point_ = field(default_factory=Point_)
    orientation: Quaternion_ = field(default_factory=Quaternion_)


@dataclass
class PoseWithCovariance_(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose_ = field(default_factory=Pose_)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class TwistWithCovariance_(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist_ = field(default_factory=Twist_)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Odometry_(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header_ = field(default_factory=Header_)
    child_frame_id: str = ""
    pose: PoseWithCovariance_ = field(default_factory=PoseWithCovariance_)
    twist: TwistWithCovariance_ = field(default_factory=TwistWithCovariance_)


@dataclass
class PoseStamped_(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header_ = field(default_factory=Header_)
    pose: Pose_ = field(default_factory=Pose_)


@dataclass
class Clock_(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time_ = field(default_factory=Time_)


@dataclass
class Float64_(IdlStruct, typename="std_msgs::msg::dds_::Float64_"):
    data: float64 = 0.0


def gid_types(size):
    """rmw_dds_common's ParticipantEntitiesInfo with `size`-byte GIDs (Humble 24, Iron+ 16)."""

    @dataclass
    class Gid_(IdlStruct, typename="rmw_dds_common::msg::dds_::Gid_"):
        data: array[uint8, size] = field(default_factory=lambda: [0] * size)

    @dataclass
    class NodeEntitiesInfo_(IdlStruct, typename="rmw_dds_common::msg::dds_::NodeEntitiesInfo_"):
        node_namespace: str = ""
        node_name: str = ""
        reader_gid_seq: sequence[Gid_] = field(default_factory=list)
        writer_gid_seq: sequence[Gid_] = field(default_factory=list)

    @dataclass
    class ParticipantEntitiesInfo_(IdlStruct, typename="rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"):
        gid: Gid_ = field(default_factory=Gid_)
        node_entities_info_seq: sequence[NodeEntitiesInfo_] = field(default_factory=list)

    def gid(entity):
        raw = list(entity.guid.bytes)
        return Gid_(data=raw + [0] * (size - len(raw)))

    def info(participant, node_name, readers, writers):
        node = NodeEntitiesInfo_(
            node_namespace="/",
            node_name=node_name,
            reader_gid_seq=[gid(r) for r in readers],
            writer_gid_seq=[gid(w) for w in writers],
        )
        return ParticipantEntitiesInfo_(gid=gid(participant), node_entities_info_seq=[node])

    return ParticipantEntitiesInfo_, info


RELIABLE = Qos(Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)), Policy.History.KeepLast(10))
DISCOVERY = Qos(
    Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)),
    Policy.Durability.TransientLocal,
    Policy.History.KeepLast(1),
)


class RosNode:
    """One DDS participant holding one ROS node: its endpoints, announced on
    `ros_discovery_info` as rmw_cyclonedds_cpp does."""

    def __init__(self, domain_id, gid_size, node_name):
        self.participant = DomainParticipant(domain_id)
        self.node_name = node_name
        info_type, self._info = gid_types(gid_size)
        topic = Topic(self.participant, "ros_discovery_info", info_type)
        self._discovery = DataWriter(self.participant, topic, qos=DISCOVERY)
        self.readers, self.writers = [], []

    def reader(self, name, kind, listener=None):
        r = DataReader(self.participant, Topic(self.participant, f"rt/{name}", kind), qos=RELIABLE, listener=listener)
        self.readers.append(r)
        return r

    def writer(self, name, kind):
        w = DataWriter(self.participant, Topic(self.participant, f"rt/{name}", kind), qos=RELIABLE)
        self.writers.append(w)
        return w

    def announce(self):
        self._discovery.write(self._info(self.participant, self.node_name, self.readers, self.writers))


def stamp(t):
    sec = math.floor(t)
    return Time_(sec=sec, nanosec=min(int((t - sec) * 1e9), 999_999_999))


def light(x, y, field_cfg):
    """The light field of the burger-light presets (an independent copy of the core's
    formula): J = ambient − peak·exp(−q²) (flat-top, the default) or ambient − peak·exp(−q)
    (gaussian), q = r²/2w²."""
    q = ((x - field_cfg["xd"]) ** 2 + (y - field_cfg["yd"]) ** 2) / (2 * field_cfg["width"] ** 2)
    exponent = q if field_cfg.get("profile") == "gaussian" else q * q
    return field_cfg["ambient"] - field_cfg["peak"] * math.exp(-exponent)


class Robot:
    """The robot's state at 500 Hz; each odometry sample (and light reading, and motion-capture
    pose) shows the state `pose_age` = U(min, max) seconds before it is sent, stamped with that
    earlier time, as a driver behind a loaded link would."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.node = RosNode(cfg["domain_id"], cfg["gid_size"], "turtlebot3_node")
        self.x, self.y, self.theta = cfg["x0"], cfg["y0"], cfg["theta0"]
        self.v = self.w = 0.0
        self.lock = threading.Lock()
        self.odom_on = True
        self.history = collections.deque(maxlen=200)
        self.rng = random.Random(cfg.get("seed", 1))
        self.noise_rng = random.Random(cfg.get("seed", 1) + 1)
        # The age each odometry sample had when it was written (its stamp's age then).
        self.ages = collections.deque(maxlen=500)
        self.age_range = cfg.get("pose_age", [0.0, 0.0])
        self.node.reader("cmd_vel", Twist_)
        self.odom = self.node.writer("odom", Odometry_)
        self.light = self.node.writer("light", Float64_) if cfg.get("light") else None
        self.mocap = self.node.writer(cfg["mocap_topic"], PoseStamped_) if cfg.get("mocap_topic") else None
        self.node.announce()

    def take_commands(self):
        for cmd in self.node.readers[0].take(N=100):
            with self.lock:
                self.v = max(-V_MAX, min(V_MAX, cmd.linear.x))
                self.w = max(-OMEGA_MAX, min(OMEGA_MAX, cmd.angular.z))
            print(json.dumps({"t": time.time(), "v": cmd.linear.x, "w": cmd.angular.z}), flush=True)

    def integrate(self, dt):
        with self.lock:
            v, w = self.v, self.w
        self.x += v * math.cos(self.theta) * dt
        self.y += v * math.sin(self.theta) * dt
        self.theta += w * dt

    def aged_state(self, now):
        """The newest recorded state at least U(min, max) old."""
        wanted = now - self.rng.uniform(*self.age_range)
        for t, x, y, theta in reversed(self.history):
            if t <= wanted:
                return t, x, y, theta
        return self.history[0]

    def publish(self, now):
        t, x, y, theta = self.aged_state(now)
        self.ages.append(now - t)
        pose = Pose_(position=Point_(x=x, y=y), orientation=Quaternion_(z=math.sin(theta / 2), w=math.cos(theta / 2)))
        header = Header_(stamp=stamp(t), frame_id="odom")
        self.odom.write(Odometry_(header=header, child_frame_id="base_footprint", pose=PoseWithCovariance_(pose=pose)))
        if self.mocap is not None:
            self.mocap.write(PoseStamped_(header=Header_(stamp=stamp(t), frame_id="map"), pose=pose))
        if self.light is not None:
            noise = self.noise_rng.gauss(0.0, self.cfg["light"].get("noise", 0.0))
            self.light.write(Float64_(data=light(x, y, self.cfg["light"]) + noise))

    def jump_light(self):
        """Moves the light by its `jump` (SIGUSR2): the source moved under a resting robot."""
        dx, dy = self.cfg["light"]["jump"]
        self.cfg["light"] = dict(self.cfg["light"], xd=self.cfg["light"]["xd"] + dx, yd=self.cfg["light"]["yd"] + dy)

    def run(self):
        dt = 0.002
        every = max(1, round(1.0 / (self.cfg["odom_rate_hz"] * dt)))
        next_t = time.monotonic()
        k = 0
        while True:
            self.take_commands()
            self.integrate(dt)
            now = time.time()
            self.history.append((now, self.x, self.y, self.theta))
            if self.odom_on and k % every == 0:
                self.publish(now)
            if k % 50 == 0:
                if k % 500 == 0:
                    self.node.announce()
                ages = sorted(self.ages)
                median = ages[len(ages) // 2] if ages else None
                p99 = ages[min(len(ages) - 1, int(0.99 * len(ages)))] if ages else None
                status = {"t": now, "pose": [self.x, self.y, self.theta], "age_median": median, "age_p99": p99}
                print(json.dumps(status), flush=True)
            k += 1
            next_t += dt
            time.sleep(max(0.0, next_t - time.monotonic()))


def main():
    cfg = json.loads(open(sys.argv[1]).read())
    robot = Robot(cfg)
    signal.signal(signal.SIGUSR1, lambda *_: setattr(robot, "odom_on", False))
    signal.signal(signal.SIGUSR2, lambda *_: robot.jump_light())
    signal.signal(signal.SIGTERM, lambda *_: os._exit(0))
    print(json.dumps({"ready": True}), flush=True)
    robot.run()


if __name__ == "__main__":
    main()
