"""`visualisation = true`: J and J̃ as std_msgs/Float64, the dither-averaged path as
nav_msgs/Path and the known field's target as geometry_msgs/PointStamped, each decoded with
rosbags (an independent CDR implementation); off by default."""

import time

import cbor2

from test_faults import NODE, Robot, TS, odometry
from zenoh_helpers import binary, free_port, net_flags, wait_for


def run(tmp_path, processes, config, seconds):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    robot = Robot(endpoint)
    seen = {k: [] for k in ("j", "j_tilde", "path", "target")}
    telemetry = []
    subs = [robot.session.declare_subscriber(f"tb3_0/esc/{k}", lambda s, k=k: seen[k].append(bytes(s.payload.to_bytes())))
            for k in seen]
    subs.append(robot.session.declare_subscriber(
        "tb3_0/esc/telemetry", lambda s: telemetry.append(cbor2.loads(bytes(s.payload.to_bytes())))))
    cfg = tmp_path / "node.toml"
    cfg.write_text(config)
    processes([binary("esc-node"), "--config", str(cfg), *net_flags(connect=[endpoint])])
    wait_for(lambda: not robot.commands.empty(), 20, "the first cmd_vel")
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        robot.odom.put(odometry(1.6, -1.4))
        time.sleep(0.01)
    robot.close()
    return seen, telemetry


def test_j_path_and_target_decode_with_rosbags(tmp_path, processes):
    seen, telemetry = run(tmp_path, processes, NODE.replace('preset = "table2"', 'preset = "table2"\nvisualisation = true'), 2.5)
    js = [TS.deserialize_cdr(b, "std_msgs/msg/Float64").data for b in seen["j"]]
    tildes = [TS.deserialize_cdr(b, "std_msgs/msg/Float64").data for b in seen["j_tilde"]]
    assert len(js) > 50 and len(tildes) == len(js)
    expected = (1.6 - 1.0) ** 4 + (-1.4 + 2.0) ** 4  # table2's quartic at the robot
    assert {round(j, 12) for j in js if j == j} == {round(expected, 12)}
    assert set(t["J"] for t in telemetry if t["state"] == "running") == {js[-1]}
    target = TS.deserialize_cdr(seen["target"][-1], "geometry_msgs/msg/PointStamped")
    assert (target.point.x, target.point.y, target.header.frame_id) == (1.0, -2.0, "odom")
    paths = [TS.deserialize_cdr(b, "nav_msgs/msg/Path") for b in seen["path"]]
    assert len(paths) >= 2 and paths[-1].header.frame_id == "odom"
    points = paths[-1].poses
    # One point per dither period (0.2992 s at 50 Hz: 15 steps), each the mean of a still robot.
    assert 4 <= len(points) <= 9 and len(points) > len(paths[0].poses)
    assert all(abs(p.pose.position.x - 1.6) < 1e-12 and abs(p.pose.position.y + 1.4) < 1e-12 for p in points)
    stamps = [p.header.stamp.sec + p.header.stamp.nanosec * 1e-9 for p in points]
    assert stamps == sorted(stamps)


def test_off_by_default(tmp_path, processes):
    seen, telemetry = run(tmp_path, processes, NODE, 1.0)
    assert telemetry and all(v == [] for v in seen.values())
