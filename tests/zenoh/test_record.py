"""`esc-node --record FILE.mcap`: the PyPI `mcap` reader and `mcap-ros2-support` decoder (an
independent implementation) read back every message: the odometry the node took, each command
it sent (the same the robot received, the final zero included) and its telemetry."""

import json
import time

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from test_faults import NODE, Robot, odometry
from zenoh_helpers import binary, free_port, net_flags, wait_for


def in_order_within(sub, seq):
    """Whether `sub` is `seq` with some of its items left out, the rest in order."""
    rest = iter(seq)
    return all(any(x == y for y in rest) for x in sub)


def test_in_order_within_needs_the_order_and_every_item():
    assert in_order_within([0.0, 0.2, 0.0], [0.0, 0.1, 0.2, 0.0, 0.0])
    assert not in_order_within([0.2, 0.1], [0.1, 0.2])
    assert not in_order_within([0.3], [0.1, 0.2])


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
    # The commands recorded are those sent; the robot received them in order, ending with the
    # stop. On the wall clock a command goes express and is dropped under congestion (a late
    # one is worse than a lost one) and the stop goes out three times: a loaded machine lost
    # one of its copies once, so the robot's may lack a few.
    recorded = [c.linear.x for c in commands]
    assert in_order_within(received, recorded) and len(recorded) - len(received) <= 3, (received, recorded)
    assert received[-1] == 0.0
    assert len(recorded) >= 40 and recorded[-1] == 0.0 and any(v != 0.0 for v in recorded)
    assert telemetry and {"t", "J", "state", "v"} <= set(telemetry[-1])
    assert [t["v"] for t in telemetry] == recorded[: len(telemetry)]
