"""`esc-node --record FILE.mcap`: the PyPI `mcap` reader and `mcap-ros2-support` decoder (an
independent implementation) read back every message: the odometry the node took, each command
it sent (the same the robot received, the final zero included) and its telemetry."""

import json
import time

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from test_faults import NODE, Robot, odometry
from zenoh_helpers import binary, free_port, net_flags, wait_for


# The node sends its stop this many times (`RobotNode::stop`).
STOP_COPIES = 3


def test_the_recording_decodes_with_the_mcap_packages(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    robot = Robot(endpoint)
    cfg = tmp_path / "node.toml"
    cfg.write_text(NODE)
    mcap_path = tmp_path / "run.mcap"
    node = processes([binary("esc-node"), "--config", str(cfg), "--record", str(mcap_path),
                      *net_flags(connect=[endpoint])])
    wait_for(lambda: not robot.commands.empty(), 20, "the first cmd_vel")
    sent = 0
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        robot.odom.put(odometry(1.6, -1.4 + 0.001 * sent))
        sent += 1
        time.sleep(0.02)
    code, _, err = node.stop()
    assert code == 0, err
    time.sleep(0.3)
    received = [v for _, v, _ in robot.drain()]
    robot.close()

    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        assert topics == {"/tb3_0/odom": "nav_msgs/msg/Odometry", "/tb3_0/cmd_vel": "geometry_msgs/msg/Twist",
                          "/tb3_0/esc/telemetry": "esc/Telemetry"}, topics
        by_topic = {t: [] for t in topics}
        for schema, channel, message, decoded in reader.iter_decoded_messages(topics=["/tb3_0/odom", "/tb3_0/cmd_vel"]):
            by_topic[channel.topic].append(decoded)
    with open(mcap_path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(topics=["/tb3_0/esc/telemetry"]):
            by_topic[channel.topic].append(json.loads(message.data))
    odoms, commands, telemetry = (by_topic[t] for t in ("/tb3_0/odom", "/tb3_0/cmd_vel", "/tb3_0/esc/telemetry"))
    assert 30 <= len(odoms) <= sent
    ys = [o.pose.pose.position.y for o in odoms]
    assert ys == sorted(ys) and all(o.pose.pose.position.x == 1.6 for o in odoms)
    # The commands recorded are those the robot received, in order, ending with the stop. On
    # the wall clock commands go express and are dropped under congestion (a late one is worse
    # than a lost one), so the stop goes out STOP_COPIES times: a loaded machine lost one copy
    # once. Every other command must arrive, and at least one copy of the stop.
    recorded = [c.linear.x for c in commands]
    body, stops = recorded[:-STOP_COPIES], recorded[-STOP_COPIES:]
    assert stops == [0.0] * STOP_COPIES, recorded
    assert received[: len(body)] == body, (received, recorded)
    assert received[len(body):] in [[0.0] * k for k in range(1, STOP_COPIES + 1)], (received, recorded)
    assert len(recorded) >= 40 and recorded[-1] == 0.0 and any(v != 0.0 for v in recorded)
    assert telemetry and {"t", "J", "state", "v"} <= set(telemetry[-1])
    assert [t["v"] for t in telemetry] == recorded[: len(telemetry)]
