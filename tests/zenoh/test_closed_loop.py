"""Acceptance 2: esc-node and esc-robot-sim at 20x real time, Burger limits and 0.01
truncation, a sampled 200 Hz loop, Table 2's a, epsilon, Omega and e with a tuned c: a robot
that knows the quartic objective from its (motion-capture) pose ends within 0.05 m of (1, -2)
at 900 s, and a robot with a light sensor topic ends near the lamp. Both run at once in one
node and one simulator; the final poses are read from the simulator's odometry with rosbags.
In lockstep the zenoh loop is the core's sampled-data loop, so the quartic robot must also end
where `esc simulate` puts it at the same settings."""

import json
import math
import subprocess
import threading
import time

import zenoh
from rosbags.typesys import Stores, get_typestore

from zenoh_helpers import binary, free_port, net_flags, zenoh_peer_config

TS = get_typestore(Stores.ROS2_JAZZY)
# The tuned design (docs/node.md, "Tuning for the robot"): error-feedback quantisation (the node's
# default on a TurtleBot3) passes the J-term below the 0.01 m/s quantum, and 200 Hz with
# c = 55 converges fastest without losing the saturated far field: 0.044 m at 900 s in the
# core's sampled model, where Table 2's c = 10 ends 0.12 m out and c >= 72 stays ~0.8 m out.
C_TUNED = 55.0
RATE_HZ = 200.0
STEP = 1.0 / RATE_HZ
T_END = 900.0
TARGET = (1.0, -2.0)
LAMP = (0.8035, -2.202)

SIM = """
flavour = "ros2dds"
speedup = 20.0
step = {step}
t_end = {t_end}
lockstep_hz = {rate}

[[robots]]
namespace = "tb3_0"
model = "burger"
odom_rate_hz = {rate}
pose_topic = "mocap"
preset = "table2"

[[robots]]
namespace = "tb3_1"
model = "burger"
odom_rate_hz = {rate}
sensor = "float32"
sensor_topic = "light"
sensor_rate_hz = {rate}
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
rate_hz = {rate}
preset = "table2"
[robots.scenario.law]
c = {c}

[[robots]]
namespace = "tb3_1"
model = "burger"
measurement = "float32"
measurement_topic = "light"
rate_hz = {rate}
preset = "table4-light"
"""


def start_sim_and_node(processes, peer, tmp_path, endpoint, on_odom):
    """esc-robot-sim listening at `endpoint`, `peer` subscribed to both robots' odometry, then
    esc-node connected to it."""
    sim = processes([binary("esc-robot-sim"), "--config", str(tmp_path / "sim.toml"), *net_flags(listen=[endpoint])])
    time.sleep(0.5)
    subs = [peer.declare_subscriber(k, on_odom) for k in ("tb3_0/odom", "tb3_1/odom")]
    node = processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), *net_flags(connect=[endpoint])])
    return sim, node, subs


def wait_for_the_simulation(sim, node, t_end):
    """Until the simulator ends; the node must stay up. Liveness only: lockstep slows the run
    on a loaded machine rather than change it."""
    deadline = time.monotonic() + t_end / 20 * 10 + 60
    while sim.proc.poll() is None:
        assert time.monotonic() < deadline, "the simulation did not finish in time"
        assert node.proc.poll() is None, node.stop()
        time.sleep(0.5)


def core_prediction(tmp_path):
    """The core's sampled simulation of the quartic robot at the node's settings: the preset
    `table2-burger` is Table 2 with Burger truncation, 200 Hz, c = 55 and error feedback."""
    out = tmp_path / "core"
    cmd = [binary("esc"), "simulate", "--preset", "table2-burger", "--set", f"sim.t_end={T_END}", "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["final_time"] == T_END
    return summary["final_x"], summary["final_y"]


def test_both_robots_reach_their_targets(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    (tmp_path / "sim.toml").write_text(SIM.format(t_end=T_END, step=STEP, rate=RATE_HZ))
    (tmp_path / "node.toml").write_text(NODE.format(c=C_TUNED, rate=RATE_HZ))
    expected = core_prediction(tmp_path)
    last = {}
    lock = threading.Lock()

    def odom(sample):
        # Keep the bytes only: decoding 8,000 samples a second here would slow the run.
        with lock:
            last[str(sample.key_expr)] = bytes(sample.payload.to_bytes())

    def final(key):
        m = TS.deserialize_cdr(last[key], "nav_msgs/msg/Odometry")
        p = m.pose.pose.position
        return m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, p.x, p.y

    peer = zenoh.open(zenoh_peer_config(connect=[endpoint]))
    try:
        sim, node, subs = start_sim_and_node(processes, peer, tmp_path, endpoint, odom)
        started = time.monotonic()
        wait_for_the_simulation(sim, node, T_END)
        wall = time.monotonic() - started
        code, _, err = sim.stop()
        assert code == 0, err
        with lock:
            t0, x0, y0 = final("tb3_0/odom")
            t1, x1, y1 = final("tb3_1/odom")
        print(
            f"{T_END:.0f} s in {wall:.1f} s of wall time; quartic: t = {t0:.3f}, ({x0:.6f}, {y0:.6f}), "
            f"core ({expected[0]:.6f}, {expected[1]:.6f}); light: t = {t1:.3f}, ({x1:.4f}, {y1:.4f})"
        )
        assert abs(t0 - T_END) < 1e-6 and abs(t1 - T_END) < 1e-6, (t0, t1)
        assert math.dist((x0, y0), TARGET) < 0.05, (x0, y0, err)
        # Lockstep: the commands acted from the steps they answer, as in the core's model
        # (a step lost or one period of delay moves the end by centimetres).
        assert math.dist((x0, y0), expected) < 1e-3, (x0, y0, expected)
        # The light robot circles the lamp at about 0.13 m (Table 4's design, flat-top field).
        assert math.dist((x1, y1), LAMP) < 0.3, (x1, y1, err)
        for s in subs:
            s.undeclare()
    finally:
        peer.close()


BOUNDED_T_END = 60.0
BOUNDED_SIM = """
flavour = "ros2dds"
speedup = 20.0
step = 0.02
t_end = {t_end}
lockstep_hz = 50.0

[[robots]]
namespace = "tb3_0"
model = "burger"
odom_rate_hz = 50.0
sensor = "float32"
sensor_topic = "light"
sensor_rate_hz = 50.0
preset = "burger-light-flat"

[[robots]]
namespace = "tb3_1"
model = "burger"
odom_rate_hz = 50.0
sensor = "float32"
sensor_topic = "light"
sensor_rate_hz = 50.0
preset = "burger-light-gaussian"
"""

BOUNDED_NODE = """
flavour = "ros2dds"
use_sim_time = true

[[robots]]
namespace = "tb3_0"
model = "burger"
measurement = "float32"
measurement_topic = "light"
rate_hz = 50.0
preset = "burger-light-flat"

[[robots]]
namespace = "tb3_1"
model = "burger"
measurement = "float32"
measurement_topic = "light"
rate_hz = 50.0
preset = "burger-light-gaussian"
"""


def test_the_bounded_law_drives_both_lights_through_the_node(tmp_path, processes):
    """The presets of "Beyond the paper" (law.order = bounded) in esc-node against esc-robot-sim:
    from 0.85 m, each robot within 0.05 m of the lamp at 60 s (the core reaches it in 16.7 s and
    11.3 s with 5-25 ms of pose age)."""
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    (tmp_path / "sim.toml").write_text(BOUNDED_SIM.format(t_end=BOUNDED_T_END))
    (tmp_path / "node.toml").write_text(BOUNDED_NODE)
    last = {}
    lock = threading.Lock()

    def odom(sample):
        with lock:
            last[str(sample.key_expr)] = bytes(sample.payload.to_bytes())

    peer = zenoh.open(zenoh_peer_config(connect=[endpoint]))
    try:
        sim, node, subs = start_sim_and_node(processes, peer, tmp_path, endpoint, odom)
        wait_for_the_simulation(sim, node, BOUNDED_T_END)
        code, _, err = sim.stop()
        assert code == 0, err
        with lock:
            ends = {k: TS.deserialize_cdr(v, "nav_msgs/msg/Odometry") for k, v in last.items()}
        for key in ("tb3_0/odom", "tb3_1/odom"):
            m = ends[key]
            t = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
            p = m.pose.pose.position
            print(f"{key}: t = {t:.3f}, ({p.x:.4f}, {p.y:.4f}), {math.dist((p.x, p.y), LAMP):.4f} m from the lamp")
            assert abs(t - BOUNDED_T_END) < 1e-6, t
            assert math.dist((p.x, p.y), LAMP) < 0.05, (key, p.x, p.y, err)
        for s in subs:
            s.undeclare()
    finally:
        peer.close()


def test_the_defaults_reach_the_light(processes):
    """esc-node and esc-robot-sim with no configuration at all (only the network flags): the
    bounded law of `burger-light-gaussian` at 50 Hz, in real time and not in lockstep. The
    core puts that design within 0.05 m of the light at 11.4 s from 0.85 m; the robot the
    simulator drives must be within 0.05 m of it at 30 s."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    sim = processes([binary("esc-robot-sim"), "--t-end", "30", *net_flags(listen=[endpoint])])
    time.sleep(0.5)
    node = processes([binary("esc-node"), *net_flags(connect=[endpoint])])
    try:
        sim.proc.wait(timeout=90)
    finally:
        assert node.proc.poll() is None, node.stop()
    code, _, err = sim.stop()
    assert code == 0, err
    final = [line for line in err.splitlines() if ", pose (" in line][-1]
    x, y = (float(v) for v in final.split(", pose (")[1].split(")")[0].split(","))
    assert math.dist((x, y), LAMP) < 0.05, final
