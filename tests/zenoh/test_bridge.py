"""The real bridge (issue 11, part 1): esc-node against zenoh-bridge-ros2dds's own code
(`tests/bridge`, the registry crate zenoh-plugin-ros2dds as a static plugin, Cyclone DDS
through cyclors) and a TurtleBot3 on plain DDS (PyPI cyclonedds, `dds_robot.py`) with ROS 2
types and reliable QoS. Everything on loopback, one fixed DDS domain per test, for Humble's
24-byte and Jazzy's 16-byte GIDs. The DDS side decodes the commands with Cyclone DDS's own
CDR, independent of the node's."""

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
import tomllib

import cbor2
import pytest
import zenoh

from dds_robot import Clock_, Float64_, Odometry_, Pose_, PoseWithCovariance_, Point_, RosNode, Twist_
from dds_robot import Header_, stamp
from test_peer import OMEGA, law  # Table 2's law, filter off, no limits
from zenoh_helpers import BIN_DIR, ROOT, binary, free_port, wait_for, zenoh_peer_config

LOOPBACK_DDS = (
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name='lo'/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers><Peer address='127.0.0.1'/></Peers>"
    "</Discovery></Domain></CycloneDDS>"
)
DISTROS = [("humble", 24, 41), ("jazzy", 16, 42)]


def bridge_binary():
    path = BIN_DIR / "esc-test-ros2dds-bridge"
    if not path.exists():
        pytest.fail(f"{path} is missing: tests/run.sh builds it from tests/bridge")
    return str(path)


@pytest.fixture
def dds_env(monkeypatch):
    monkeypatch.setenv("CYCLONEDDS_URI", LOOPBACK_DDS)
    return os.environ.copy()


def start_bridge(processes, tmp_path, distro, domain, namespace=None):
    port = free_port()
    plugin = {"domain": domain}
    if namespace:
        plugin["namespace"] = namespace
    conf = {
        "mode": "router",
        "listen": {"endpoints": [f"tcp/127.0.0.1:{port}"]},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
        "plugins": {"ros2dds": plugin},
    }
    path = tmp_path / "bridge.json5"
    path.write_text(json.dumps(conf))
    env = dict(os.environ, ROS_DISTRO=distro, RUST_LOG="warn")
    bridge = processes([bridge_binary(), str(path)], env=env)
    endpoint = f"tcp/127.0.0.1:{port}"
    wait_for(lambda: _listening(port) or bridge.proc.poll() is not None, 30, "the bridge to listen")
    assert bridge.proc.poll() is None, bridge.stop()
    return bridge, endpoint


def _listening(port):
    import socket

    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def start_node(processes, tmp_path, endpoint, body):
    (tmp_path / "client.json5").write_text(
        json.dumps({"mode": "client", "connect": {"endpoints": [endpoint]}, "scouting": {"multicast": {"enabled": False}}})
    )
    (tmp_path / "node.toml").write_text(f'zenoh_config = "client.json5"\nflavour = "ros2dds"\n{body}')
    return processes([binary("esc-node"), "--config", str(tmp_path / "node.toml")])


LAW_NODE = """
use_sim_time = true

[[robots]]
namespace = "tb3_0"
model = "unlimited"
measurement = "float64"
measurement_topic = "light"
rate_hz = 100.0
preset = "table2"
[robots.scenario.filter]
enabled = false
"""


def odometry(t, x, y):
    return Odometry_(
        header=Header_(stamp=stamp(t), frame_id="odom"),
        child_frame_id="base_footprint",
        pose=PoseWithCovariance_(pose=Pose_(position=Point_(x=x, y=y))),
    )


@pytest.mark.parametrize("distro,gid_size,domain", DISTROS)
def test_commands_over_the_bridge_follow_the_law(tmp_path, processes, dds_env, distro, gid_size, domain):
    """A lockstep robot on DDS: it publishes /clock, odometry and J, and each cmd_vel the node
    sends through the bridge is the third-order law at that t and J."""
    _, endpoint = start_bridge(processes, tmp_path, distro, domain)
    ros = RosNode(domain, gid_size, "turtlebot3_node")
    cmd = ros.reader("tb3_0/cmd_vel", Twist_)
    clock, odom, light = ros.writer("clock", Clock_), ros.writer("tb3_0/odom", Odometry_), ros.writer("tb3_0/light", Float64_)
    ros.announce()
    node = start_node(processes, tmp_path, endpoint, LAW_NODE)
    deadline = time.monotonic() + 30
    while not cmd.take(N=100):
        assert node.proc.poll() is None, node.stop()
        assert time.monotonic() < deadline, "no cmd_vel through the bridge"
        odom.write(odometry(0.0, 1.6, -1.4))
        light.write(Float64_(data=0.05))
        clock.write(Clock_(clock=stamp(0.0)))
        ros.announce()
        time.sleep(0.1)
    time.sleep(0.3)
    cmd.take(N=1000)
    for k in range(1, 41):
        t = round(k * 0.01, 10)
        j = 0.05 + 0.01 * k
        odom.write(odometry(t, 1.6, -1.4))
        light.write(Float64_(data=j))
        time.sleep(0.02)
        clock.write(Clock_(clock=stamp(t)))
        got = take_one(cmd, 5)
        assert got.linear.x == pytest.approx(law(t, j), rel=1e-12, abs=1e-12), (k, t, j)
        assert got.angular.z == OMEGA
        assert (got.linear.y, got.linear.z, got.angular.x, got.angular.y) == (0, 0, 0, 0)
    code, _, err = node.stop()
    assert code == 0, err


def take_one(reader, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        got = reader.take(N=10)
        if got:
            assert len(got) == 1, got
            return got[0]
        time.sleep(0.002)
    pytest.fail("no cmd_vel through the bridge")


class RobotProcess:
    """dds_robot.py as a process: its command log and pose reports, read on a thread."""

    def __init__(self, processes, tmp_path, cfg):
        path = tmp_path / f"robot-{time.monotonic_ns()}.json"
        path.write_text(json.dumps(cfg))
        script = ROOT / "tests" / "zenoh" / "dds_robot.py"
        self.process = processes([sys.executable, str(script), str(path)])
        self.commands, self.poses, self.lock = [], [], threading.Lock()
        self.age_median = self.age_p99 = None
        threading.Thread(target=self._read, daemon=True).start()
        wait_for(lambda: self.poses, 20, "the DDS robot")

    def _read(self):
        for line in self.process.proc.stdout:
            msg = json.loads(line)
            with self.lock:
                if "pose" in msg:
                    self.poses.append((msg["t"], *msg["pose"]))
                    self.age_median = msg.get("age_median")
                    self.age_p99 = msg.get("age_p99")
                elif "v" in msg:
                    self.commands.append((msg["t"], msg["v"], msg["w"]))

    def last_command(self):
        with self.lock:
            return self.commands[-1] if self.commands else None

    def signal(self, sig):
        self.process.proc.send_signal(sig)


LIGHT_NODE = """
[[robots]]
namespace = "tb3_0"
model = "burger"
cmd_vel_type = "Twist"
pose_source = "odom"
measurement = "float64"
measurement_topic = "light"
rate_hz = 50.0
stale_timeout = 0.5
preset = "burger-light-flat"
"""
POSE_AGE = [0.005, 0.025]
# The most the bridge's path (DDS, the bridge, zenoh on loopback) may add to a pose's median
# age, s.
TRANSPORT = 0.010
# The most it may add to the 99th percentile: the scheduler's tail on a loaded 2-core machine
# (CI has measured 10.4 ms above the written tail), far below the node's stale timeout of 0.5 s.
TRANSPORT_TAIL = 0.050


def humble_example():
    """examples/zenoh/burger-humble-ros2dds.toml as shipped, behind a bridge with namespace
    /tb3_0: the node's namespace is the bridge's, its zenoh file is the test's client file."""
    text = (ROOT / "examples" / "zenoh" / "burger-humble-ros2dds.toml").read_text()
    for old, new in [('zenoh_config = "client-to-bridge.json5"\n', ""), ('flavour = "ros2dds"\n', ""), ('namespace = ""', 'namespace = "tb3_0"')]:
        assert old in text, old
        text = text.replace(old, new)
    return text


def preset(name):
    """The preset's scenario as `esc scenario` prints it: the robot starts where the core's
    model does, and its light is the preset's field."""
    out = subprocess.run([binary("esc"), "scenario", name], check=True, capture_output=True, text=True).stdout
    return tomllib.loads(out)


def bridge_case(distro):
    if distro == "humble":
        # The Humble example: motion capture, J known from the pose (the quartic around (1, -2)).
        return dict(
            node=humble_example,
            robot={"x0": 1.6, "y0": -1.4, "mocap_topic": "mocap/pose"},
            target=(1.0, -2.0),
            core=["--preset", "burger-light-flat", "--set", "objective.kind=quartic", "--set", "objective.xd=1",
                  "--set", "objective.yd=-2", "--set", "robot.x0=1.6", "--set", "robot.y0=-1.4"],
        )
    # The light sensor on a Float64 topic (preset burger-light-flat as it is).
    flat = preset("burger-light-flat")
    o, r = flat["objective"], flat["robot"]
    return dict(
        node=lambda: LIGHT_NODE,
        robot={"x0": r["x0"], "y0": r["y0"], "light": {k: o[k] for k in ("xd", "yd", "ambient", "peak", "width")}},
        target=(o["xd"], o["yd"]),
        core=["--preset", "burger-light-flat"],
    )


def core_time_to(tmp_path, args, target, radius):
    """The first output time the core's sampled model (the same design, pose age and limits)
    puts the robot within `radius` of the target."""
    out = tmp_path / "core"
    subprocess.run([binary("esc"), "simulate", *args, "--set", "sim.t_end=90", "--out", str(out)], check=True, capture_output=True)
    rows = (out / "trajectory.csv").read_text().splitlines()
    names = rows[0].split(",")
    for row in rows[1:]:
        r = dict(zip(names, map(float, row.split(","))))
        if math.dist((r["x"], r["y"]), target) < radius:
            return r["time"]
    return None


def telemetry_listener(endpoint):
    session = zenoh.open(zenoh_peer_config(connect=[endpoint], extra={"mode": "client"}))
    last = {}
    sub = session.declare_subscriber("tb3_0/esc/telemetry", lambda s: last.update(cbor2.loads(s.payload.to_bytes())))
    return session, sub, last


@pytest.mark.parametrize("distro,gid_size,domain", DISTROS)
def test_a_burger_behind_the_bridge_reaches_the_source(tmp_path, processes, dds_env, distro, gid_size, domain):
    """A design of the examples in real time through the bridge (namespace /tb3_0) with 5–25 ms
    of pose age: the robot reaches the source about when the core's model says, the node
    reports the pose age, and stale odometry, SIGTERM and a killed robot each leave the robot
    commanded to zero."""
    case = bridge_case(distro)
    robot_cfg = {"domain_id": domain, "gid_size": gid_size, "theta0": 0.0, "odom_rate_hz": 50, "pose_age": POSE_AGE, **case["robot"]}
    expected = core_time_to(tmp_path, case["core"], case["target"], 0.05)
    _, endpoint = start_bridge(processes, tmp_path, distro, domain, namespace="/tb3_0")
    robot = RobotProcess(processes, tmp_path, robot_cfg)
    session, sub, telemetry = telemetry_listener(endpoint)
    try:
        node = start_node(processes, tmp_path, endpoint, case["node"]())
        wait_for(lambda: robot.commands, 30, "commands at the DDS robot")
        t0 = robot.commands[0][0]
        reached = None
        while reached is None and time.time() - t0 < 90:
            assert node.proc.poll() is None, node.stop()
            t, x, y, _ = robot.poses[-1]
            if math.dist((x, y), case["target"]) < 0.05:
                reached = t - t0
            time.sleep(0.05)
        print(f"{distro}: within 0.05 m after {reached} s (core: {expected} s); telemetry {telemetry}")
        assert reached is not None, (robot.poses[-1], telemetry)
        assert abs(reached - expected) < 0.3 * expected, (reached, expected)
        # The node's median age at arrival is the age the robot gave its samples when it wrote
        # them (U(5, 25) ms and the 2 ms of its state history) plus the transport through DDS,
        # the bridge and zenoh on loopback, which a loaded 2-core machine stretches by a few ms.
        # The two medians are over different windows of the same draws: 2 ms apart at most.
        written = robot.age_median
        assert written is not None and 0.010 < written < 0.020, written
        assert written - 0.002 <= telemetry["pose_age_median"] < written + TRANSPORT, (written, telemetry)
        # A pose cannot arrive younger than it was written, so the node's tail is at least the
        # robot's (whose own 500 Hz loop in Python stretches it past 25 ms); above it only by the
        # transport's tail.
        written_tail = robot.age_p99
        assert written_tail is not None and 0.9 * POSE_AGE[1] < written_tail, written_tail
        assert written_tail - 0.002 <= telemetry["pose_age_p99"] < written_tail + TRANSPORT_TAIL, (written_tail, telemetry)
        for t, v, w in robot.commands:
            assert abs(v) <= 0.22 + 1e-12 and abs(w) <= 2.84 + 1e-12 and round(v * 100) == pytest.approx(v * 100)
        check_fail_safe(processes, tmp_path, endpoint, robot, node, case["node"](), robot_cfg)
    finally:
        sub.undeclare()
        session.close()


def zero_within(robot, seconds, what):
    wait_for(lambda: robot.last_command() is not None and robot.last_command()[1:] == (0.0, 0.0), seconds, what)


def check_fail_safe(processes, tmp_path, endpoint, robot, node, node_body, robot_cfg):
    # Stale odometry: the driver stops publishing, the process stays up.
    robot.signal(signal.SIGUSR1)
    stopped = time.time()
    zero_within(robot, 2.0, "zero velocity on stale odometry")
    t_zero = next(t for t, v, w in robot.commands if t > stopped and (v, w) == (0.0, 0.0))
    print(f"zero velocity {t_zero - stopped:.3f} s after the last odometry")
    assert t_zero - stopped < 1.0
    # SIGTERM: the node's last command is zero. A fresh robot so that the node commands again.
    robot.process.proc.kill()
    robot2 = RobotProcess(processes, tmp_path, robot_cfg)
    wait_for(lambda: robot2.commands and robot2.last_command()[1] != 0.0, 20, "commands to a fresh robot")
    code, _, err = node.stop()
    assert code == 0, err
    zero_within(robot2, 2.0, "zero velocity after SIGTERM")
    # A killed robot: the node, restarted, commands zero once odometry goes stale; a second DDS
    # node on the robot's side (a monitor) receives it.
    node = start_node(processes, tmp_path, endpoint, node_body)
    wait_for(lambda: robot2.last_command()[1] != 0.0, 30, "commands after the restart")
    monitor = RosNode(robot_cfg["domain_id"], robot_cfg["gid_size"], "cmd_vel_monitor")
    seen = monitor.reader("cmd_vel", Twist_)
    monitor.announce()
    wait_for(lambda: seen.take(N=100), 20, "cmd_vel at the monitor")
    robot2.process.proc.kill()
    last = []

    def zero_seen():
        last.extend(seen.take(N=1000))
        return last and (last[-1].linear.x, last[-1].angular.z) == (0.0, 0.0)

    wait_for(zero_seen, 3.0, "zero velocity after the robot was killed")
    assert node.proc.poll() is None, node.stop()


MEASURED_NODE = """
[[robots]]
namespace = "tb3_0"
model = "burger"
pose_source = "odom"
measurement = "known"
rate_hz = 50.0
preset = "table2"
delay_compensation = "measured"
[robots.scenario.objective]
xd = 1.0
yd = -2.0
"""


def test_the_node_compensates_the_pose_age_it_measures(tmp_path, processes, dds_env):
    """Third-order design, `delay_compensation = "measured"`: τc becomes the pose's age when a
    step uses it plus half a control period. The robot ages its odometry by U(5, 25) ms; at
    use a 50 Hz pose has waited 0 to 20 ms more for the 50 Hz step (the phase between the
    robot's clock and the node's, fixed within a run); the hold adds 10 ms."""
    distro, gid_size, domain = DISTROS[0]
    _, endpoint = start_bridge(processes, tmp_path, distro, domain, namespace="/tb3_0")
    cfg = {"domain_id": domain, "gid_size": gid_size, "x0": 1.6, "y0": -1.4, "theta0": 0.0, "odom_rate_hz": 50, "pose_age": POSE_AGE}
    robot = RobotProcess(processes, tmp_path, cfg)
    session, sub, telemetry = telemetry_listener(endpoint)
    try:
        node = start_node(processes, tmp_path, endpoint, MEASURED_NODE)
        wait_for(lambda: robot.commands, 30, "commands at the DDS robot")
        time.sleep(8.0)
        snapshot = dict(telemetry)
        code, _, err = node.stop()
        assert code == 0, err
    finally:
        sub.undeclare()
        session.close()
    tau_c, age = snapshot["delay_compensation"], snapshot["pose_age_median"]
    print(f"pose age median {age * 1e3:.1f} ms, tau_c {tau_c * 1e3:.1f} ms")
    assert 0.014 < age < 0.020, snapshot
    assert age + 0.010 - 0.002 < tau_c < age + 0.010 + 0.020 + 0.002, snapshot
    assert "delay compensation τc = " in err and "median pose age at use" in err, err


REST_NODE = """
[[robots]]
namespace = "tb3_0"
model = "burger"
pose_source = "odom"
measurement = "float64"
measurement_topic = "light"
rate_hz = 50.0
preset = "burger-light-gaussian"
[robots.scenario.law]
rest = "auto"
"""
# σ of the light's noise on every 50 Hz reading (counts of a 2000-count peak): the rest test
# needs noise, and the core rests 20.9–22.0 s into this design at σ = 1 over 20 seeds.
REST_NOISE = 1.0
REST_JUMP = 0.5


def core_rest(tmp_path):
    """The core's time to rest for the node's design, pose age and noise."""
    out = tmp_path / "core-rest"
    sets = ["law.rest=auto", f"measurement.noise_variance={REST_NOISE ** 2}", "measurement.noise_sample_time=0", "sim.t_end=120"]
    cmd = [binary("esc"), "simulate", "--preset", "burger-light-gaussian", *[a for k in sets for a in ("--set", k)], "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())["time_to_rest"]


def rest_history(endpoint):
    """A telemetry listener that keeps (wall time, rest phase) of every record."""
    session = zenoh.open(zenoh_peer_config(connect=[endpoint], extra={"mode": "client"}))
    history, lock = [], threading.Lock()

    def on_record(sample):
        record = cbor2.loads(sample.payload.to_bytes())
        with lock:
            history.append((time.time(), record["rest"]))

    sub = session.declare_subscriber("tb3_0/esc/telemetry", on_record)
    return session, sub, history, lock


def wait_for_rest(robot, history, lock, since, timeout):
    """The wall time from which telemetry says resting and the DDS robot has received only zero
    velocity for 2 s (not a stream of dither), after `since`."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        with lock:
            rested = next((t for t, phase in history if t > since and phase == "resting"), None)
        if rested is not None and time.time() > rested + 2.0:
            with robot.lock:
                after = [(v, w) for t, v, w in robot.commands if t > rested + 0.1]
            if after and all(c == (0.0, 0.0) for c in after):
                return rested
        time.sleep(0.1)
    return None


@pytest.mark.parametrize("distro,gid_size,domain", DISTROS)
def test_a_burger_behind_the_bridge_comes_to_rest_and_follows_the_light(tmp_path, processes, dds_env, distro, gid_size, domain):
    """Rest mode through the real bridge: a Burger with a noisy light (σ = 1 count on every
    50 Hz reading) and 5–25 ms of pose age comes to rest, the DDS robot then receiving zero
    velocity only, within 30 % of the core's time to rest; the light then jumps 0.5 m, and the
    node leaves rest by itself, reaches the moved light and rests again."""
    gaussian = preset("burger-light-gaussian")
    o, r = gaussian["objective"], gaussian["robot"]
    field_cfg = {k: o[k] for k in ("xd", "yd", "ambient", "peak", "width")}
    light_cfg = dict(field_cfg, profile="gaussian", noise=REST_NOISE, jump=[REST_JUMP, 0.0])
    robot_cfg = {"domain_id": domain, "gid_size": gid_size, "x0": r["x0"], "y0": r["y0"], "theta0": 0.0,
                 "odom_rate_hz": 50, "pose_age": POSE_AGE, "light": light_cfg}
    expected = core_rest(tmp_path)
    _, endpoint = start_bridge(processes, tmp_path, distro, domain, namespace="/tb3_0")
    robot = RobotProcess(processes, tmp_path, robot_cfg)
    session, sub, history, lock = rest_history(endpoint)
    try:
        node = start_node(processes, tmp_path, endpoint, REST_NODE)
        wait_for(lambda: robot.commands, 30, "commands at the DDS robot")
        t0 = robot.commands[0][0]
        rested = wait_for_rest(robot, history, lock, t0, 90)
        assert rested is not None, (robot.poses[-1], history[-5:])
        print(f"{distro}: at rest {rested - t0:.1f} s after the first command (core: {expected} s)")
        assert abs((rested - t0) - expected) <= 0.3 * expected, (rested - t0, expected)
        _, x, y, _ = robot.poses[-1]
        assert math.dist((x, y), (o["xd"], o["yd"])) < 0.03, (x, y)

        robot.signal(signal.SIGUSR2)
        jumped = time.time()
        moved = (o["xd"] + REST_JUMP, o["yd"])
        wait_for(lambda: any(t > jumped and phase != "resting" for t, phase in list(history)), 10, "the node leaving rest")
        again = wait_for_rest(robot, history, lock, jumped + 1.0, 120)
        assert again is not None, (robot.poses[-1], history[-5:])
        _, x, y, _ = robot.poses[-1]
        print(f"{distro}: at rest again {again - jumped:.1f} s after the jump, {math.dist((x, y), moved):.4f} m from the light")
        assert math.dist((x, y), moved) < 0.05, (x, y)
        assert node.proc.poll() is None, node.stop()
    finally:
        sub.undeclare()
        session.close()
