"""Acceptance 2: esc-node and esc-robot-sim at 20x real time, Burger limits and 0.01
truncation, a sampled 100 Hz loop, Table 2's a, epsilon, Omega and e with a tuned c: a robot
that knows the quartic objective from its (motion-capture) pose ends near (1, -2), and a robot
with a light sensor topic ends near the lamp. Both run at once in one node and one simulator;
the final poses are read from the simulator's odometry with rosbags."""

import math
import threading
import time

import zenoh
from rosbags.typesys import Stores, get_typestore

from zenoh_helpers import binary, free_port, net_flags, zenoh_peer_config

TS = get_typestore(Stores.ROS2_JAZZY)
# The tuned gain: c = 20 ends ~0.15 m from (1, -2) at 900 s (the core's sampled simulation
# at the same settings: 0.149 m); Table 2's c = 10 stalls ~0.19 m out, c >= 22 wanders away
# under saturation. No c reaches 0.05 m within 900 s under Burger limits (see README.md, "The zenoh node").
C_TUNED = 20.0
# The simulator steps in lockstep with the 100 Hz node (lockstep_hz), so no lead is needed.
LEAD = 0.0
STEP = 0.01
START_DISTANCE = math.hypot(1.6 - 1.0, -1.4 + 2.0)
T_END = 900.0

SIM = """
flavour = "ros2dds"
speedup = 20.0
step = {step}
t_end = {t_end}
lockstep_hz = 100.0

[[robots]]
namespace = "tb3_0"
model = "burger"
odom_rate_hz = 100.0
pose_topic = "mocap"
preset = "table2"

[[robots]]
namespace = "tb3_1"
model = "burger"
odom_rate_hz = 100.0
sensor = "float32"
sensor_topic = "light"
sensor_rate_hz = 100.0
preset = "table4-light"
"""

NODE = """
flavour = "ros2dds"
use_sim_time = true

[[robots]]
namespace = "tb3_0"
model = "burger"
pose_source = "pose"
pose_topic = "mocap"
measurement = "known"
rate_hz = 100.0
loop_delay = {lead}
preset = "table2"
[robots.scenario.law]
c = {c}

[[robots]]
namespace = "tb3_1"
model = "burger"
measurement = "float32"
measurement_topic = "light"
rate_hz = 100.0
preset = "table4-light"
"""


def test_both_robots_reach_their_targets(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    (tmp_path / "sim.toml").write_text(SIM.format(t_end=T_END, step=STEP))
    (tmp_path / "node.toml").write_text(NODE.format(c=C_TUNED, lead=LEAD))
    last = {}
    lock = threading.Lock()

    def odom(sample):
        m = TS.deserialize_cdr(bytes(sample.payload.to_bytes()), "nav_msgs/msg/Odometry")
        p = m.pose.pose.position
        t = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
        with lock:
            last[str(sample.key_expr)] = (t, p.x, p.y)

    peer = zenoh.open(zenoh_peer_config(connect=[endpoint]))
    try:
        sim = processes([binary("esc-robot-sim"), "--config", str(tmp_path / "sim.toml"), *net_flags(listen=[endpoint])])
        time.sleep(0.5)
        subs = [peer.declare_subscriber(k, odom) for k in ("tb3_0/odom", "tb3_1/odom")]
        node = processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), *net_flags(connect=[endpoint])])
        code, _, err = None, "", ""
        deadline = time.monotonic() + T_END / 20 * 3 + 30
        while sim.proc.poll() is None:
            assert time.monotonic() < deadline, "the simulation did not finish in time"
            assert node.proc.poll() is None, node.stop()
            time.sleep(0.5)
        code, _, err = sim.stop()
        assert code == 0, err
        with lock:
            t0, x0, y0 = last["tb3_0/odom"]
            t1, x1, y1 = last["tb3_1/odom"]
        print(f"quartic: t = {t0:.2f}, ({x0:.4f}, {y0:.4f}); light: t = {t1:.2f}, ({x1:.4f}, {y1:.4f})")
        assert t0 > T_END - 1 and t1 > T_END - 1
        # From 0.85 m to within 0.2 m: a run that wanders ends far out.
        assert math.hypot(x0 - 1.0, y0 + 2.0) < 0.2, (x0, y0, err)
        # The light robot circles the lamp at about 0.15 m (Table 4's design, flat-top field).
        assert math.hypot(x1 - 0.8035, y1 + 2.202) < 0.3, (x1, y1, err)
        for s in subs:
            s.undeclare()
    finally:
        peer.close()
