"""Acceptance 4: the node fails safe. Odometry that stops → zero within timeout + one period;
10,000 malformed payloads → alive, counted, no non-zero command; a NaN pose → zero; SIGTERM →
the peer sees a zero command; a restarted virtual robot → control resumes."""

import math
import queue
import random
import signal
import struct
import threading
import time

import cbor2
import numpy as np
import pytest
import zenoh
from rosbags.typesys import Stores, get_typestore

from zenoh_helpers import binary, free_port, net_flags, wait_for, zenoh_peer_config

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types
TIMEOUT, PERIOD = 0.5, 0.02

NODE = """
[[robots]]
namespace = "tb3_0"
model = "burger"
measurement = "known"
rate_hz = 50.0
stale_timeout = 0.5
preset = "table2"
"""


def odometry(x, y, orientation=(0.0, 0.0, 0.0, 1.0), stamp=0.0):
    z = np.zeros(36)
    qx, qy, qz, qw = orientation
    sec, nanosec = int(stamp // 1), int(round((stamp % 1) * 1e9)) % 1_000_000_000
    v = lambda: T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
    return bytes(
        TS.serialize_cdr(
            T["nav_msgs/msg/Odometry"](
                header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec), frame_id="odom"),
                child_frame_id="base_footprint",
                pose=T["geometry_msgs/msg/PoseWithCovariance"](
                    pose=T["geometry_msgs/msg/Pose"](
                        position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                        orientation=T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw),
                    ),
                    covariance=z,
                ),
                twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=T["geometry_msgs/msg/Twist"](linear=v(), angular=v()), covariance=z),
            ),
            "nav_msgs/msg/Odometry",
        )
    )


class Robot:
    """The peer playing the robot: odom out, cmd_vel and telemetry in (with arrival times)."""

    def __init__(self, endpoint):
        self.session = zenoh.open(zenoh_peer_config(listen=[endpoint]))
        self.commands = queue.Queue()
        self.telemetry = []
        # Blocking, not dropping, under congestion: the flood test counts every sample.
        self.odom = self.session.declare_publisher("tb3_0/odom", congestion_control=zenoh.CongestionControl.BLOCK)
        self.subs = [
            self.session.declare_subscriber("tb3_0/cmd_vel", self._cmd),
            self.session.declare_subscriber("tb3_0/esc/telemetry", lambda s: self.telemetry.append(cbor2.loads(bytes(s.payload.to_bytes())))),
        ]

    def _cmd(self, sample):
        m = TS.deserialize_cdr(bytes(sample.payload.to_bytes()), "geometry_msgs/msg/Twist")
        self.commands.put((time.monotonic(), m.linear.x, m.angular.z))

    def drain(self):
        out = []
        while not self.commands.empty():
            out.append(self.commands.get())
        return out

    def stream(self, seconds, x=1.6, y=-1.4):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.odom.put(odometry(x, y))
            time.sleep(0.02)

    def close(self):
        self.session.close()


def start(tmp_path, processes, config=NODE):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    robot = Robot(endpoint)
    cfg = tmp_path / "node.toml"
    cfg.write_text(config)
    node = processes([binary("esc-node"), "--config", str(cfg), *net_flags(connect=[endpoint])])
    wait_for(lambda: not robot.commands.empty(), 20, "the first cmd_vel")
    return robot, node


def test_stale_odom_malformed_flood_and_nan(tmp_path, processes):
    robot, node = start(tmp_path, processes)
    try:
        robot.stream(1.5)
        moving = [c for c in robot.drain() if c[1] != 0.0]
        assert len(moving) > 20, "the law should drive the robot while odom flows"
        stopped_at = time.monotonic()
        time.sleep(TIMEOUT + 0.5)
        late = [c for c in robot.drain() if c[0] > stopped_at + TIMEOUT + PERIOD + 0.03]
        assert late and all(c[1] == 0.0 and c[2] == 0.0 for c in late)
        # 10,000 malformed samples while nothing valid arrives: counted, never a command.
        r = random.Random(4)
        good = odometry(1.6, -1.4)
        before = robot.telemetry[-1]["rejected"]
        for k in range(10_000):
            kind = k % 4
            if kind == 0:
                bad = bytes(r.getrandbits(8) for _ in range(r.randint(0, 40)))
                bad = b"\x00\x00" + bad  # big-endian header or too short
            elif kind == 1:
                bad = good[: r.randint(0, len(good) - 1)]
            elif kind == 2:
                bad = bytearray(good)
                bad[12:16] = (0xFFFFFF00 + r.getrandbits(8)).to_bytes(4, "little")  # frame_id length
            else:
                bad = b"\x00\x01\x00\x00" + bytes(r.getrandbits(8) for _ in range(r.randint(0, 700)))
            robot.odom.put(bytes(bad))
            if k % 500 == 0:
                time.sleep(0.005)
        time.sleep(1.0)
        assert node.proc.poll() is None, "esc-node died on malformed input"
        last = robot.telemetry[-1]
        assert last["rejected"] - before == 10_000, last
        assert last["state"] == "stale"
        assert all(c[1] == 0.0 and c[2] == 0.0 for c in robot.drain())
        # A NaN pose: zero from the next step on.
        robot.stream(0.5)
        robot.drain()
        robot.odom.put(odometry(float("nan"), -1.4))
        t_nan = time.monotonic()
        time.sleep(0.3)
        after = [c for c in robot.drain() if c[0] > t_nan + PERIOD + 0.03]
        assert after and all(c[1] == 0.0 and c[2] == 0.0 for c in after)
        assert robot.telemetry[-1]["state"] == "fault"
    finally:
        robot.close()


def rss_mb(pid):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise AssertionError("no VmRSS")


def test_invalid_orientation_trailing_bytes_and_oversized_samples(tmp_path, processes):
    """Every input checked: a quaternion with an infinite part, or one that is no rotation,
    is a fault (zero velocity); a valid odometry followed by trailing bytes, or a sample larger
    than any message the node reads, is rejected and counted; a flood of 900 kB samples (under
    zenoh's 1 MiB cap, which the node sets) and of 2 MiB ones (over it) leaves the node's memory
    within 20 MB of where it was."""
    robot, node = start(tmp_path, processes)
    try:
        for orientation in [(0.0, 0.0, math.inf, 1.0), (0.0, 0.0, 0.1, math.inf), (0.0, 0.0, 2.0, 0.0)]:
            robot.stream(0.5)
            assert any(c[1] != 0.0 for c in robot.drain()), "a valid pose drives the robot"
            for _ in range(10):
                robot.odom.put(odometry(1.6, -1.4, orientation))
                time.sleep(PERIOD)
            t_bad = time.monotonic()
            time.sleep(0.3)
            after = [c for c in robot.drain() if c[0] > t_bad + PERIOD + 0.03]
            assert after and all(c[1] == 0.0 and c[2] == 0.0 for c in after), orientation
            assert robot.telemetry[-1]["state"] == "fault", orientation
        # Stale first, so that only rejections change.
        time.sleep(TIMEOUT + 0.5)
        robot.drain()
        good = odometry(1.6, -1.4)
        before = robot.telemetry[-1]["rejected"]
        rss0 = rss_mb(node.proc.pid)
        for tail in (b"\x01", b"\x00" * 4, bytes(500_000)):
            robot.odom.put(good + tail)
        for _ in range(20):
            robot.odom.put(good + bytes(900_000))
        for _ in range(3):
            robot.odom.put(good + bytes(2 << 20))
        time.sleep(1.0)
        assert node.proc.poll() is None, "esc-node died on oversized input"
        last = robot.telemetry[-1]
        # The 2 MiB samples never reach the node; every other one is rejected by it.
        assert last["rejected"] - before == 23, last
        assert last["state"] == "stale"
        assert all(c[1] == 0.0 and c[2] == 0.0 for c in robot.drain())
        rss1 = rss_mb(node.proc.pid)
        print(f"esc-node RSS {rss0:.1f} MB before the floods, {rss1:.1f} MB after")
        assert rss1 - rss0 < 20, (rss0, rss1)
    finally:
        robot.close()


def test_stamps_outside_the_window_are_refused_and_the_pose_age_is_reported(tmp_path, processes):
    """With `stamp_max_age = 0.5`: poses stamped now drive the robot and their age (UNIX time −
    stamp) is in the telemetry; a replayed pose 5 s old, one stamped 5 s ahead and the extreme
    stamps ±2^31 s are refused and counted, and the robot stops as on stale odometry."""
    robot, node = start(tmp_path, processes, NODE + "stamp_max_age = 0.5\n")
    try:
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            robot.odom.put(odometry(1.6, -1.4, stamp=time.time() - 0.011))
            time.sleep(PERIOD)
        assert any(c[1] != 0.0 for c in robot.drain())
        t = robot.telemetry[-1]
        assert 0.009 < t["pose_age_median"] < 0.1 and t["pose_age_p99"] >= t["pose_age_median"], t
        before = robot.telemetry[-1]
        stamps = [time.time() - 5.0, time.time() + 5.0, 2.0**31 - 1, -(2.0**31)]
        end = time.monotonic() + TIMEOUT + 0.5
        k = 0
        while time.monotonic() < end:
            robot.odom.put(odometry(1.6, -1.4, stamp=stamps[k % 4]))
            k += 1
            time.sleep(PERIOD)
        time.sleep(0.2)
        last = robot.telemetry[-1]
        assert last["stamp_rejected"] - before["stamp_rejected"] == k, (k, last)
        assert last["rejected"] - before["rejected"] == k
        assert last["state"] == "stale"
        late = [c for c in robot.drain() if c[0] > end - 0.4]
        assert late and all(c[1] == 0.0 and c[2] == 0.0 for c in late)
    finally:
        robot.close()


def test_sigterm_sends_zero(tmp_path, processes):
    robot, node = start(tmp_path, processes)
    try:
        feeder = threading.Thread(target=robot.stream, args=(2.0,))
        feeder.start()
        time.sleep(1.0)
        assert any(c[1] != 0.0 for c in robot.drain())
        node.proc.send_signal(signal.SIGTERM)
        code, _, err = node.stop(timeout=10)
        feeder.join()
        time.sleep(0.2)
        seen = robot.drain()
        assert code == 0, err
        assert seen and seen[-1][1] == 0.0 and seen[-1][2] == 0.0
    finally:
        robot.close()


SIM = """
flavour = "ros2dds"
speedup = 5.0
[[robots]]
namespace = "tb3_0"
odom_rate_hz = 20.0
preset = "table2"
"""


def test_robot_sim_restart_resumes_control(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    (tmp_path / "sim.toml").write_text(SIM)
    (tmp_path / "node.toml").write_text(NODE.replace("[[robots]]", "use_sim_time = true\n\n[[robots]]"))
    watcher = zenoh.open(zenoh_peer_config(connect=[endpoint]))
    states, commands = [], []

    def command(sample):
        m = TS.deserialize_cdr(bytes(sample.payload.to_bytes()), "geometry_msgs/msg/Twist")
        commands.append((time.monotonic(), m.linear.x, m.angular.z))

    subs = [
        watcher.declare_subscriber("tb3_0/esc/telemetry", lambda s: states.append(cbor2.loads(bytes(s.payload.to_bytes())))),
        watcher.declare_subscriber("tb3_0/cmd_vel", command),
    ]
    node = processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), *net_flags(listen=[endpoint])])
    try:
        for attempt in range(2):
            sim = processes([binary("esc-robot-sim"), "--config", str(tmp_path / "sim.toml"), *net_flags(connect=[endpoint])])
            mark = len(states)
            wait_for(lambda: any(s["state"] == "running" and s["v"] != 0.0 for s in states[mark:]), 20, f"control (run {attempt})")
            sim.proc.kill()
            killed = time.monotonic()
            sim.stop()
            # The clock has stopped with the simulator: zero velocity within the timeout.
            wait_for(lambda: any(c[0] > killed and c[1:] == (0.0, 0.0) for c in commands), 5, "zero after the clock stopped")
            first_zero = next(c[0] for c in commands if c[0] > killed and c[1:] == (0.0, 0.0))
            assert first_zero - killed < TIMEOUT + 0.2, first_zero - killed
            assert commands[-1][1:] == (0.0, 0.0)
        assert node.proc.poll() is None
    finally:
        for sub in subs:
            sub.undeclare()
        watcher.close()


SPOOF_NODE = """
flavour = "rmw_zenoh"
domain_id = 0
distro = "jazzy"

[[robots]]
namespace = "tb3_0"
model = "burger"
cmd_vel_type = "TwistStamped"
measurement = "known"
rate_hz = 50.0
preset = "table2"
second_source = "{policy}"
"""


def rmw_key(topic, typename):
    dds = typename.replace("/msg/", "::msg::dds_::") + "_"
    return f"0/{topic}/{dds}/{TS.hash_rihs01(typename)}"


def rmw_robot_peer():
    """A listening rmw_zenoh peer that hears tb3_0's commands (linear.x) and telemetry:
    (endpoint, session, command queue, telemetry list)."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    session = zenoh.open(zenoh_peer_config(listen=[endpoint]))
    commands, telemetry = queue.Queue(), []
    session.declare_subscriber(
        rmw_key("tb3_0/cmd_vel", "geometry_msgs/msg/TwistStamped"),
        lambda s: commands.put(TS.deserialize_cdr(bytes(s.payload.to_bytes()), "geometry_msgs/msg/TwistStamped").twist.linear.x),
    )
    session.declare_subscriber("tb3_0/esc/telemetry", lambda s: telemetry.append(cbor2.loads(bytes(s.payload.to_bytes()))))
    return endpoint, session, commands, telemetry


@pytest.mark.parametrize("policy", ["fault", "warn"])
def test_a_second_odometry_publisher_is_named_and_stops_the_robot(tmp_path, processes, policy):
    """rmw_zenoh samples carry their publisher's GID. A second publisher on the pose (a spoofer
    with a pose at the target): one log line naming both GIDs, the telemetry flag, and with
    `fault` zero velocity from then on although the real robot keeps publishing; with `warn`
    the loop goes on."""
    endpoint, session, commands, telemetry = rmw_robot_peer()
    odom = session.declare_publisher(rmw_key("tb3_0/odom", "nav_msgs/msg/Odometry"))
    real_gid, spoof_gid = bytes(range(16)), bytes([0xEE] * 16)
    seq = {real_gid: 1, spoof_gid: 1}

    def put(x, y, gid):
        att = struct.pack("<qqB", seq[gid], time.time_ns(), 16) + gid
        seq[gid] += 1
        odom.put(odometry(x, y), attachment=att)

    cfg = tmp_path / "node.toml"
    cfg.write_text(SPOOF_NODE.format(policy=policy))
    node = processes([binary("esc-node"), "--config", str(cfg), *net_flags(connect=[endpoint])])
    try:
        deadline = time.monotonic() + 20
        while commands.empty():
            assert time.monotonic() < deadline and node.proc.poll() is None, "no command"
            put(1.6, -1.4, real_gid)
            time.sleep(0.02)
        for _ in range(25):
            put(1.6, -1.4, real_gid)
            time.sleep(0.02)
        assert telemetry[-1]["state"] == "running" and telemetry[-1]["second_source"] is None
        for k in range(50):
            put(1.0, -2.0, spoof_gid) if k % 2 else put(1.6, -1.4, real_gid)
            time.sleep(0.02)
        while not commands.empty():
            commands.get()
        for _ in range(10):
            put(1.6, -1.4, real_gid)
            time.sleep(0.02)
        after = []
        while not commands.empty():
            after.append(commands.get())
        assert telemetry[-1]["second_source"] == "pose"
        if policy == "fault":
            assert telemetry[-1]["state"] == "fault" and after and all(v == 0.0 for v in after), after
        else:
            assert telemetry[-1]["state"] == "running" and any(v != 0.0 for v in after)
    finally:
        session.close()
    _, _, err = node.stop()
    lines = [line for line in err.splitlines() if "second publisher" in line]
    assert len(lines) == 1 and spoof_gid.hex() in lines[0] and real_gid.hex() in lines[0], err


def test_a_second_clock_publisher_is_named_and_stops_the_robot(tmp_path, processes):
    """With `use_sim_time` a second publisher on the clock (a far-future time) is a second
    source like a spoofed pose: one log line naming both GIDs, the telemetry flag `clock`, and
    zero velocity from then on although the real clock and robot keep publishing."""
    endpoint, session, commands, telemetry = rmw_robot_peer()
    odom = session.declare_publisher(rmw_key("tb3_0/odom", "nav_msgs/msg/Odometry"))
    clock = session.declare_publisher(rmw_key("clock", "rosgraph_msgs/msg/Clock"))
    robot_gid, clock_gid, spoof_gid = bytes(range(16)), bytes([0x11] * 16), bytes([0xEE] * 16)
    seq = {robot_gid: 1, clock_gid: 1, spoof_gid: 1}
    Clock = TS.types["rosgraph_msgs/msg/Clock"]
    Time = TS.types["builtin_interfaces/msg/Time"]

    def attachment(gid):
        seq[gid] += 1
        return struct.pack("<qqB", seq[gid], time.time_ns(), 16) + gid

    def tick(t, gid=clock_gid):
        sec = int(t)
        message = Clock(clock=Time(sec=sec, nanosec=int(round((t - sec) * 1e9))))
        clock.put(bytes(TS.serialize_cdr(message, "rosgraph_msgs/msg/Clock")), attachment=attachment(gid))

    t = 0.0

    def step():
        nonlocal t
        t += 0.02
        odom.put(odometry(1.6, -1.4), attachment=attachment(robot_gid))
        tick(t)
        time.sleep(0.02)

    cfg = tmp_path / "node.toml"
    cfg.write_text(SPOOF_NODE.format(policy="fault").replace("[[robots]]", "use_sim_time = true\n\n[[robots]]"))
    node = processes([binary("esc-node"), "--config", str(cfg), *net_flags(connect=[endpoint])])
    try:
        deadline = time.monotonic() + 20
        while commands.empty() or all(v == 0.0 for v in list(commands.queue)):
            assert time.monotonic() < deadline and node.proc.poll() is None, "no command"
            step()
        for _ in range(25):
            step()
        assert telemetry[-1]["state"] == "running" and telemetry[-1]["second_source"] is None
        tick(2.0**31 - 1, spoof_gid)
        for _ in range(5):
            step()
        while not commands.empty():
            commands.get()
        for _ in range(20):
            step()
        after = []
        while not commands.empty():
            after.append(commands.get())
        assert telemetry[-1]["second_source"] == "clock", telemetry[-1]
        assert telemetry[-1]["state"] == "fault" and after and all(v == 0.0 for v in after), after
    finally:
        session.close()
    _, _, err = node.stop()
    lines = [line for line in err.splitlines() if "second publisher" in line]
    assert len(lines) == 1 and "clock input" in lines[0], err
    assert spoof_gid.hex() in lines[0] and clock_gid.hex() in lines[0], err


def test_an_unreachable_endpoint_is_named_and_retried_until_it_answers(tmp_path, processes):
    """A client node started before its router: it stays up, logs the endpoint and retries with
    back-off; once something listens there, it connects and drives the robot."""
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    cfg = tmp_path / "node.toml"
    cfg.write_text(NODE)
    node = processes([binary("esc-node"), "--config", str(cfg), "--mode", "client", "--connect", endpoint,
                      "--no-multicast-scouting"])
    time.sleep(2.5)
    assert node.proc.poll() is None, node.stop()
    robot = Robot(endpoint)
    try:
        deadline = time.monotonic() + 30
        while robot.commands.empty():
            assert time.monotonic() < deadline, "the node never connected"
            assert node.proc.poll() is None, node.stop()
            robot.odom.put(odometry(1.6, -1.4))
            time.sleep(0.02)
    finally:
        robot.close()
    _, _, err = node.stop()
    retries = [line for line in err.splitlines() if "cannot open the zenoh session to" in line]
    assert retries and all(endpoint in line for line in retries), err
    assert "retrying in 1 s" in retries[0] and "robot(s) running" in err, err
