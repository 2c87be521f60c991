"""Issue 22 through the node: esc-node with `burger-lamp` (law.rest = auto) against
esc-robot-sim's lamp (integer counts, σ = 10 counts on every 50 Hz sample, a 25 ms sensor
lag). The robot comes to rest — the simulator receives zero velocity, not dither — within
30 % of the core's time to rest; telemetry says `resting` and carries the source estimate,
and `<ns>/esc/source` (geometry_msgs/PoseWithCovarianceStamped, decoded by rosbags) holds the
lamp inside its 99 % radius. Then the lamp jumps 0.5 m: the node restarts by itself, reaches
it and rests again."""

import json
import math
import subprocess
import threading
import time

import cbor2
import zenoh
from rosbags.typesys import Stores, get_typestore

from zenoh_helpers import binary, free_port, net_flags, zenoh_peer_config

TS = get_typestore(Stores.ROS2_JAZZY)
LAMP = (0.8035, -2.202)
JUMP_AT, JUMP = 120.0, 0.5
T_END = 220.0
MOVED = (LAMP[0] + JUMP, LAMP[1])

SIM = f"""
flavour = "ros2dds"
speedup = 20.0
step = 0.02
t_end = {T_END}
lockstep_hz = 50.0

[[robots]]
namespace = "tb3_0"
model = "burger"
odom_rate_hz = 50.0
sensor = "float32"
sensor_topic = "light"
sensor_rate_hz = 50.0
preset = "burger-lamp"
[robots.scenario.objective]
motion = "step"
motion_start = {JUMP_AT}
motion_dx = {JUMP}
"""

NODE = """
flavour = "ros2dds"
use_sim_time = true

[[robots]]
namespace = "tb3_0"
model = "burger"
measurement = "float32"
measurement_topic = "light"
rate_hz = 50.0
preset = "burger-lamp"
"""


def core_time_to_rest(tmp_path):
    out = tmp_path / "core"
    cmd = [binary("esc"), "simulate", "--preset", "burger-lamp", "--set", "sim.t_end=110", "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())["time_to_rest"]


def test_the_node_rests_at_the_lamp_reports_it_and_follows_its_jump(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    (tmp_path / "sim.toml").write_text(SIM)
    (tmp_path / "node.toml").write_text(NODE)
    expected = core_time_to_rest(tmp_path)
    telemetry, sources, odom = [], [], {}
    lock = threading.Lock()

    def on_telemetry(sample):
        with lock:
            telemetry.append(cbor2.loads(bytes(sample.payload.to_bytes())))

    def on_source(sample):
        with lock:
            sources.append(bytes(sample.payload.to_bytes()))

    def on_odom(sample):
        with lock:
            odom["last"] = bytes(sample.payload.to_bytes())

    # Peers do not route between their links: the node listens at one endpoint, the simulator
    # at another and connects to the node, and this peer connects to both.
    sim_endpoint = f"tcp/127.0.0.1:{free_port()}"
    node = processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), *net_flags(listen=[endpoint])])
    time.sleep(0.5)
    peer = zenoh.open(zenoh_peer_config(connect=[endpoint, sim_endpoint]))
    try:
        subs = [
            peer.declare_subscriber("tb3_0/esc/telemetry", on_telemetry),
            peer.declare_subscriber("tb3_0/esc/source", on_source),
            peer.declare_subscriber("tb3_0/odom", on_odom),
        ]
        time.sleep(0.5)
        sim_flags = net_flags(listen=[sim_endpoint], connect=[endpoint])
        sim = processes([binary("esc-robot-sim"), "--config", str(tmp_path / "sim.toml"), *sim_flags])
        deadline = time.monotonic() + T_END / 20 * 10 + 60
        while sim.proc.poll() is None:
            assert time.monotonic() < deadline, "the simulation did not finish in time"
            assert node.proc.poll() is None, node.stop()
            time.sleep(0.5)
        code, _, err = sim.stop()
        assert code == 0, err
        with lock:
            records = list(telemetry)
            messages = list(sources)
            last_odom = odom["last"]
        for s in subs:
            s.undeclare()
    finally:
        peer.close()

    first = [r for r in records if r["t"] < JUMP_AT]
    resting = [r for r in first if r["rest"] == "resting"]
    assert resting, "never at rest before the jump"
    rested_at = resting[0]["t"]
    print(f"at rest from {rested_at:.2f} s through the node, {expected} s in the core")
    assert abs(rested_at - expected) <= 0.3 * expected, (rested_at, expected)
    # At rest the robot receives zero velocity.
    assert all(r["v"] == 0.0 and r["omega"] == 0.0 for r in resting)
    at = resting[-1]
    assert math.dist((at["x"], at["y"]), LAMP) < 0.05, at
    assert math.dist((at["source_x"], at["source_y"]), LAMP) <= at["source_radius"], at

    # The estimate as a ROS message, where the telemetry put it.
    assert messages, "no <ns>/esc/source message"
    m = TS.deserialize_cdr(messages[-1], "geometry_msgs/msg/PoseWithCovarianceStamped")
    assert m.header.frame_id == "odom"
    radius = math.sqrt(9.21 * m.pose.covariance[0])
    p = m.pose.pose.position
    assert math.dist((p.x, p.y), MOVED) <= radius < 0.1, (p.x, p.y, radius)

    # The jump: the node leaves rest by itself, then rests again by the moved lamp.
    after = [r for r in records if r["t"] >= JUMP_AT]
    left = next(r["t"] for r in after if r["rest"] != "resting")
    back = next(r["t"] for r in after if r["t"] > left and r["rest"] == "resting")
    print(f"left rest {left - JUMP_AT:.2f} s after the jump, at rest again {back - JUMP_AT:.1f} s after it")
    assert left - JUMP_AT < 5.0 and back - JUMP_AT < 90.0, (left, back)
    o = TS.deserialize_cdr(last_odom, "nav_msgs/msg/Odometry").pose.pose.position
    assert math.dist((o.x, o.y), MOVED) < 0.05, (o.x, o.y)
