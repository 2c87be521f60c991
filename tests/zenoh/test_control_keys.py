"""The node's own keys: `<ns>/esc/params` answers and validates updates of the tunable gains
(and the commands follow the new gain), `<ns>/esc/alive` is a liveliness token, `--check`
and invalid configurations name the field before anything is published."""

import json
import math
import struct
import subprocess
import time

import cbor2
import zenoh

from test_faults import odometry
from zenoh_helpers import binary, free_port, net_flags, wait_for, zenoh_peer_config

NODE = """
use_sim_time = true
[[robots]]
namespace = "tb3_0"
model = "unlimited"
measurement = "known"
rate_hz = 100.0
preset = "table2"
[robots.scenario.filter]
enabled = false
"""


def clock(t):
    sec = int(t)
    return struct.pack("<4siI", b"\x00\x01\x00\x00", sec, int(round((t - sec) * 1e9)))


def law(t, j, c, a=0.01121, eps=0.2992):
    w = 2 * math.pi / eps
    return 2 * w**0.75 * (3 * c * j * math.sin(3 * w * t) + a * math.cos(w * t))


def test_params_and_liveliness(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    peer = zenoh.open(zenoh_peer_config(listen=[endpoint]))
    commands = []
    peer.declare_subscriber("tb3_0/cmd_vel", lambda s: commands.append(struct.unpack_from("<d", bytes(s.payload.to_bytes()), 4)[0]))
    (tmp_path / "node.toml").write_text(NODE)
    processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), *net_flags(connect=[endpoint])])
    try:
        wait_for(lambda: list(peer.liveliness().get("tb3_0/esc/alive", timeout=1.0)), 20, "the liveliness token")

        def get(selector):
            replies = list(peer.get(selector, timeout=5.0))
            assert len(replies) == 1
            r = replies[0]
            if r.ok is not None:
                return True, json.loads(r.ok.payload.to_string())
            return False, r.err.payload.to_string()

        ok, params = get("tb3_0/esc/params")
        assert ok and params["law.c"] == 10.0 and params["law.a"] == 0.01121 and params["law.order"] == "third"
        ok, reason = get("tb3_0/esc/params?law.epsilon=0.1")
        assert not ok and "law.epsilon" in reason and "not tunable" in reason
        ok, reason = get("tb3_0/esc/params?law.c=-3")
        assert not ok and "law.c" in reason and "-3" in reason
        ok, reason = get("tb3_0/esc/params?law.c=1e308")
        assert not ok and "law.c" in reason and "safe range [1, 100]" in reason, reason
        ok, reason = get("tb3_0/esc/params?law.a=1")
        assert not ok and "law.a" in reason and "safe range" in reason, reason
        ok, params = get("tb3_0/esc/params?law.c=25")
        assert ok and params["law.c"] == 25.0
        # The next command uses c = 25.
        peer.put("clock", clock(1.0))
        time.sleep(0.2)
        peer.put("tb3_0/odom", odometry(1.6, -1.4))
        time.sleep(0.1)
        commands.clear()
        peer.put("clock", clock(1.01))
        wait_for(lambda: commands, 5, "a command")
        j = 0.6**4 + 0.6**4
        assert math.isclose(commands[0], law(1.01, j, 25.0), rel_tol=1e-9)
    finally:
        peer.close()


def test_invalid_configuration_is_refused_with_the_field(tmp_path):
    bad = tmp_path / "bad.json5"
    bad.write_text('{ robots: [ { namespace: "tb3_0", stale_timeout: 0 } ] }')
    r = subprocess.run([binary("esc-node"), "--config", str(bad), "--check"], capture_output=True, text=True)
    assert r.returncode == 2 and "`robots[0].stale_timeout` = 0" in r.stderr
    bad.write_text('{ robots: [ { scenario: { law: { epsilon: -1 } } } ] }')
    r = subprocess.run([binary("esc-node"), "--config", str(bad)], capture_output=True, text=True, timeout=10)
    assert r.returncode == 2 and "law.epsilon" in r.stderr and "-1" in r.stderr
    r = subprocess.run([binary("esc-robot-sim"), "--speedup=-2"], capture_output=True, text=True, timeout=10)
    assert r.returncode == 2 and "`speedup` = -2" in r.stderr
