"""`esc simulate --mcap FILE.mcap`: the PyPI `mcap` reader with `mcap-ros2-support`, and rosbags,
read back every message on simulated time, equal to trajectory.csv: /odom the pose and the
applied speed, /cmd_vel the speed and the executed turn rate, /esc/j and /esc/j_measured, and
/esc/path the averaged path."""

import csv
import math
import subprocess
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

ROOT = Path(__file__).resolve().parents[2]
ESC = ROOT / "target" / "release" / "esc"
TOPICS = {"/odom": "nav_msgs/msg/Odometry", "/cmd_vel": "geometry_msgs/msg/Twist", "/esc/j": "std_msgs/msg/Float64",
          "/esc/j_measured": "std_msgs/msg/Float64", "/esc/path": "nav_msgs/msg/Path"}


def simulate(out, *args):
    if not ESC.is_file():
        subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "esc-cli"], cwd=ROOT, check=True)
    return subprocess.run([str(ESC), "simulate", "--out", str(out), *args], check=True, capture_output=True, text=True)


def test_the_mcap_file_is_the_trajectory(tmp_path):
    mcap_path = tmp_path / "run.mcap"
    done = simulate(tmp_path / "run", "--preset", "table2", "--set", "sim.t_end=3", "--mcap", str(mcap_path))
    assert f"wrote {mcap_path}" in done.stdout
    with open(tmp_path / "run" / "trajectory.csv", newline="") as f:
        rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()} == TOPICS
        by_topic = {t: [] for t in TOPICS}
        for _, channel, message, decoded in reader.iter_decoded_messages():
            by_topic[channel.topic].append((message.log_time, decoded))
    assert [len(by_topic[t]) for t in TOPICS] == [len(rows)] * 4 + [1]
    omega = 1.4  # table2's Ω, within Burger's turn-rate limit
    for row, (t_odom, odom), (t_cmd, cmd), (_, j), (_, jm) in zip(rows, *(by_topic[t] for t in list(TOPICS)[:4])):
        assert t_odom == t_cmd == round(row["time"] * 1e9)
        p = odom.pose.pose
        assert (p.position.x, p.position.y) == (row["x"], row["y"])
        yaw = 2 * math.atan2(p.orientation.z, p.orientation.w)
        assert math.isclose(math.remainder(yaw - row["theta"], 2 * math.pi), 0, abs_tol=1e-12)
        assert odom.twist.twist.linear.x == cmd.linear.x == row["v"]
        assert cmd.angular.z == omega
        assert (j.data, jm.data) == (row["J"], row["J_measured"])
    [(t_path, path)] = by_topic["/esc/path"]
    assert t_path == round(rows[-1]["time"] * 1e9)
    assert [(q.pose.position.x, q.pose.position.y) for q in path.poses] == [(r["x_avg"], r["y_avg"]) for r in rows]
    # rosbags, an independent reader and CDR decoder, reads the same file.
    with AnyReader([mcap_path]) as bag:
        odoms = [bag.deserialize(raw, c.msgtype) for c, _, raw in bag.messages() if c.topic == "/odom"]
    assert [o.pose.pose.position.x for o in odoms] == [r["x"] for r in rows]


def test_mcap_and_compare_are_refused_together(tmp_path):
    r = subprocess.run([str(ESC), "simulate", "--preset", "table1", "--compare", "--mcap", str(tmp_path / "x.mcap")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "--mcap" in r.stderr and "--compare" in r.stderr
