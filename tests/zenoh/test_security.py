"""Acceptance 5: security is zenoh configuration passed through untouched. With user/password
and with TLS (certificates made by openssl during the test), a session without the credentials
gets no cmd_vel and cannot inject odom; an access-control configuration that allows only the
robot's keys blocks a put on another key (`tb3_0/esc/enable`)."""

import json
import socket
import struct
import subprocess
import threading
import time

import cbor2
import pytest
import zenoh

from test_faults import SPOOF_NODE, odometry
from zenoh_helpers import ROOT, binary, free_port, wait_for, zenoh_peer_config

NODE = """
[[robots]]
namespace = "tb3_0"
measurement = "known"
rate_hz = 50.0
preset = "table2"
"""


def node_zenoh_config(path, listen, extra):
    conf = {
        "mode": "peer",
        "listen": {"endpoints": [listen]},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
    }
    conf.update(extra)
    path.write_text(json.dumps(conf))
    return path


class Peer:
    def __init__(self, connect, extra=None):
        self.commands, self.telemetry = [], []
        self.session = zenoh.open(zenoh_peer_config(connect=[connect], extra=extra))
        self.subs = [
            self.session.declare_subscriber("tb3_0/cmd_vel", lambda s: self.commands.append(bytes(s.payload.to_bytes()))),
            self.session.declare_subscriber(
                "tb3_0/esc/telemetry", lambda s: self.telemetry.append(cbor2.loads(bytes(s.payload.to_bytes())))
            ),
        ]
        self.odom = self.session.declare_publisher("tb3_0/odom")

    def feed(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.odom.put(odometry(1.6, -1.4))
            time.sleep(0.02)

    def close(self):
        self.session.close()


def start_node(tmp_path, processes, zenoh_extra, listen):
    (tmp_path / "node.toml").write_text(NODE)
    zconf = node_zenoh_config(tmp_path / "zenoh.json5", listen, zenoh_extra)
    return processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), "--zenoh-config", str(zconf)])


def check_intruder_is_shut_out(friend, intruder):
    """The intruder's odom never reaches the node; it hears no command; the friend does."""
    wait_for(lambda: friend.telemetry, 20, "telemetry at the trusted peer")
    time.sleep(0.3)
    received = friend.telemetry[-1]["received"]
    intruder.feed(1.0)
    assert friend.telemetry[-1]["received"] == received, "the intruder's odom reached the node"
    assert friend.telemetry[-1]["state"] == "stale"
    assert intruder.commands == [] and intruder.telemetry == []
    friend.feed(0.5)
    assert friend.telemetry[-1]["received"] > received and friend.telemetry[-1]["state"] == "running"
    assert len(friend.commands) > 20


def test_user_password(tmp_path, processes):
    port = free_port()
    creds = tmp_path / "credentials.txt"
    creds.write_text("esc:node-secret\nrobot:robot-secret\n")
    usrpwd = {"user": "esc", "password": "node-secret", "dictionary_file": str(creds)}
    start_node(tmp_path, processes, {"transport": {"auth": {"usrpwd": usrpwd}}}, f"tcp/127.0.0.1:{port}")
    time.sleep(1.0)
    endpoint = f"tcp/127.0.0.1:{port}"
    friend = Peer(endpoint, {"transport/auth/usrpwd/user": "robot", "transport/auth/usrpwd/password": "robot-secret"})
    wrong = Peer(endpoint, {"transport/auth/usrpwd/user": "robot", "transport/auth/usrpwd/password": "guess"})
    anonymous = Peer(endpoint)
    try:
        check_intruder_is_shut_out(friend, anonymous)
        assert wrong.commands == [] and wrong.telemetry == []
    finally:
        for p in (friend, wrong, anonymous):
            p.close()


def openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


def make_certificates(d, names=("node", "robot")):
    openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca-key.pem", "-out", "ca.pem",
            "-days", "2", "-subj", "/CN=esc test CA", cwd=d)
    for name in names:
        openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}-key.pem", "-out", f"{name}.csr",
                "-subj", f"/CN={name}", cwd=d)
        (d / f"{name}.ext").write_text("subjectAltName=DNS:localhost,IP:127.0.0.1\n")
        openssl("x509", "-req", "-in", f"{name}.csr", "-CA", "ca.pem", "-CAkey", "ca-key.pem", "-CAcreateserial",
                "-out", f"{name}.pem", "-days", "2", "-extfile", f"{name}.ext", cwd=d)


def node_mutual_tls(d):
    """The node's zenoh settings for a mutual-TLS listener with the certificates in `d`."""
    tls = {
        "root_ca_certificate": str(d / "ca.pem"),
        "listen_private_key": str(d / "node-key.pem"),
        "listen_certificate": str(d / "node.pem"),
        "enable_mtls": True,
    }
    return {"transport": {"link": {"tls": tls}}}


def test_mutual_tls(tmp_path, processes):
    d = tmp_path / "certs"
    d.mkdir()
    make_certificates(d)
    port = free_port()
    start_node(tmp_path, processes, node_mutual_tls(d), f"tls/localhost:{port}")
    time.sleep(1.0)
    endpoint = f"tls/localhost:{port}"
    friend = Peer(
        endpoint,
        {
            "transport/link/tls/root_ca_certificate": str(d / "ca.pem"),
            "transport/link/tls/enable_mtls": True,
            "transport/link/tls/connect_private_key": str(d / "robot-key.pem"),
            "transport/link/tls/connect_certificate": str(d / "robot.pem"),
        },
    )
    # Trusts the node's CA but has no client certificate; and one on plain TCP.
    no_cert = Peer(endpoint, {"transport/link/tls/root_ca_certificate": str(d / "ca.pem")})
    plain = Peer(f"tcp/127.0.0.1:{port}")
    try:
        check_intruder_is_shut_out(friend, no_cert)
        assert plain.commands == [] and plain.telemetry == []
    finally:
        for p in (friend, no_cert, plain):
            p.close()


def test_access_control_blocks_other_keys(tmp_path, processes):
    port = free_port()
    acl = {
        "access_control": {
            "enabled": True,
            "default_permission": "deny",
            "rules": [
                {
                    "id": "robot",
                    "messages": ["put", "declare_subscriber"],
                    "flows": ["ingress", "egress"],
                    "permission": "allow",
                    "key_exprs": ["tb3_0/odom", "tb3_0/cmd_vel", "tb3_0/esc/telemetry"],
                }
            ],
            "subjects": [{"id": "anyone"}],
            "policies": [{"rules": ["robot"], "subjects": ["anyone"]}],
        }
    }
    start_node(tmp_path, processes, acl, f"tcp/127.0.0.1:{port}")
    time.sleep(1.0)
    peer = Peer(f"tcp/127.0.0.1:{port}")
    try:
        wait_for(lambda: peer.telemetry, 20, "telemetry through the ACL")
        peer.feed(0.5)
        assert peer.telemetry[-1]["state"] == "running" and peer.telemetry[-1]["enabled"]
        # Not one of the robot's keys: the node never sees it and stays enabled.
        for _ in range(5):
            peer.session.put("tb3_0/esc/enable", "false")
        peer.feed(0.5)
        assert peer.telemetry[-1]["enabled"] and peer.telemetry[-1]["state"] == "running"
        assert any(TSv != 0.0 for TSv in [decode_v(c) for c in peer.commands[-10:]])
    finally:
        peer.close()


def decode_v(payload):
    import struct

    return struct.unpack_from("<d", payload, 4)[0]


def test_enable_works_without_access_control(tmp_path, processes):
    """The control for the test above: the same put disables the node when nothing blocks it."""
    port = free_port()
    start_node(tmp_path, processes, {}, f"tcp/127.0.0.1:{port}")
    time.sleep(1.0)
    peer = Peer(f"tcp/127.0.0.1:{port}")
    try:
        wait_for(lambda: peer.telemetry, 20, "telemetry")
        peer.feed(0.3)
        peer.session.put("tb3_0/esc/enable", "false")
        peer.feed(0.3)
        assert not peer.telemetry[-1]["enabled"] and peer.telemetry[-1]["state"] == "disabled"
    finally:
        peer.close()


def tls_identity(d, name):
    """A peer's TLS settings: it trusts the CA and shows the certificate with CN=`name`."""
    return {
        "transport/link/tls/root_ca_certificate": str(d / "ca.pem"),
        "transport/link/tls/enable_mtls": True,
        "transport/link/tls/connect_private_key": str(d / f"{name}-key.pem"),
        "transport/link/tls/connect_certificate": str(d / f"{name}.pem"),
    }


def check_each_identity_does_its_part_only(robot, operator, intruder):
    """The robot drives and cannot tune or disable; the operator sees telemetry and the token,
    tunes and disables, and cannot drive; the intruder can do nothing."""

    def params(peer, selector="tb3_0/esc/params"):
        return [r for r in peer.session.get(selector, timeout=2.0) if r.ok is not None]

    wait_for(lambda: operator.telemetry, 20, "telemetry at the operator")
    robot.feed(0.6)
    t = operator.telemetry[-1]
    assert t["state"] == "running" and t["enabled"], t
    assert any(decode_v(c) != 0.0 for c in robot.commands[-10:]), "the robot is not driven"
    # The operator: the liveliness token and params answer; the robot and the intruder: no.
    assert list(operator.session.liveliness().get("tb3_0/esc/alive", timeout=2.0))
    assert len(params(operator)) == 1 and params(robot) == [] and params(intruder) == []
    assert list(intruder.session.liveliness().get("tb3_0/esc/alive", timeout=1.0)) == []
    # Nobody but the robot reaches the node with a pose; nobody but it hears commands.
    received = operator.telemetry[-1]["received"]
    intruder.feed(0.5)
    operator.feed(0.5)
    assert operator.telemetry[-1]["received"] == received
    assert intruder.commands == [] and intruder.telemetry == [] and operator.commands == []
    assert robot.telemetry == []
    # Only the operator tunes and disables.
    assert params(robot, "tb3_0/esc/params?law.c=25") == []
    assert params(intruder, "tb3_0/esc/params?law.c=25") == []
    for peer in (robot, intruder):
        peer.session.put("tb3_0/esc/enable", "false")
    robot.feed(0.4)
    assert operator.telemetry[-1]["enabled"] and operator.telemetry[-1]["state"] == "running"
    [reply] = params(operator, "tb3_0/esc/params?law.c=25")
    assert json.loads(reply.ok.payload.to_string())["law.c"] == 25.0
    operator.session.put("tb3_0/esc/enable", "false")
    robot.feed(0.4)
    assert not operator.telemetry[-1]["enabled"] and operator.telemetry[-1]["state"] == "disabled"
    assert all(decode_v(c) == 0.0 for c in robot.commands[-5:])


def test_the_least_privilege_example_lets_each_identity_do_its_part_only(tmp_path, processes):
    """examples/zenoh/least-privilege-ros2dds.json5, loaded as shipped (only its listen port
    changed, the node started in a folder with its certs/): the robot drives and cannot tune or
    disable; the operator sees telemetry and the token, tunes and disables, and cannot drive; a
    peer with a valid certificate of the same CA but another name can do nothing."""
    import json5

    example = json5.loads((ROOT / "examples" / "zenoh" / "least-privilege-ros2dds.json5").read_text())
    shipped_acl = json.dumps(example["access_control"], sort_keys=True)
    d = tmp_path / "certs"
    d.mkdir()
    make_certificates(d, ("node", "robot", "operator", "intruder"))
    port = free_port()
    example["listen"]["endpoints"] = [f"tls/localhost:{port}"]
    assert json.dumps(example["access_control"], sort_keys=True) == shipped_acl
    (tmp_path / "zenoh.json5").write_text(json.dumps(example))
    (tmp_path / "node.toml").write_text(NODE)
    processes([binary("esc-node"), "--config", "node.toml", "--zenoh-config", "zenoh.json5"], cwd=tmp_path)
    time.sleep(1.0)
    endpoint = f"tls/localhost:{port}"
    robot, operator, intruder = (Peer(endpoint, tls_identity(d, n)) for n in ("robot", "operator", "intruder"))

    try:
        check_each_identity_does_its_part_only(robot, operator, intruder)
    finally:
        for p in (robot, operator, intruder):
            p.close()


class ManInTheMiddle:
    """A TCP relay on `port` to `upstream_port` that records both directions and rewrites
    `find` into `replace` on the way to the node (an attacker on the path)."""

    def __init__(self, port, upstream_port, find=b"", replace=b""):
        self.upstream_port, self.find, self.replace = upstream_port, find, replace
        self.seen, self.rewrites = bytearray(), 0
        self.lock = threading.Lock()
        self.server = socket.create_server(("127.0.0.1", port))
        threading.Thread(target=self.accept, daemon=True).start()

    def accept(self):
        while True:
            try:
                client, _ = self.server.accept()
            except OSError:
                return
            node = socket.create_connection(("127.0.0.1", self.upstream_port))
            threading.Thread(target=self.pump, args=(client, node, True), daemon=True).start()
            threading.Thread(target=self.pump, args=(node, client, False), daemon=True).start()

    def pump(self, source, sink, to_node):
        try:
            while data := source.recv(65536):
                with self.lock:
                    self.seen += data
                    if to_node and self.find and self.find in data:
                        self.rewrites += data.count(self.find)
                        data = data.replace(self.find, self.replace)
                sink.sendall(data)
        except OSError:
            pass
        finally:
            for s in (source, sink):
                s.close()

    def close(self):
        self.server.close()


# What a listener on the path would read in the clear: key expressions, telemetry field names.
MARKERS = [b"tb3_0/odom", b"tb3_0/cmd_vel", b"tb3_0/esc/telemetry", b"pose_age_median"]


@pytest.mark.parametrize("link", ["tcp-usrpwd", "tls"])
def test_a_man_in_the_middle_reads_and_rewrites_tcp_but_not_tls(tmp_path, processes, link):
    """On the path between the robot and the node: over TCP with user/password (authentication
    only) the relay reads every key and field name and rewrites the odometry's x = 1.6 into 2.5,
    which the node then follows; over mutual TLS it sees none of them and finds nothing to
    rewrite."""
    port, relay_port = free_port(), free_port()
    if link == "tls":
        d = tmp_path / "certs"
        d.mkdir()
        make_certificates(d)
        start_node(tmp_path, processes, node_mutual_tls(d), f"tls/localhost:{port}")
        endpoint, extra = f"tls/localhost:{relay_port}", tls_identity(d, "robot")
    else:
        creds = tmp_path / "credentials.txt"
        creds.write_text("esc:node-secret\nrobot:robot-secret\n")
        usrpwd = {"user": "esc", "password": "node-secret", "dictionary_file": str(creds)}
        start_node(tmp_path, processes, {"transport": {"auth": {"usrpwd": usrpwd}}}, f"tcp/127.0.0.1:{port}")
        endpoint = f"tcp/127.0.0.1:{relay_port}"
        extra = {"transport/auth/usrpwd/user": "robot", "transport/auth/usrpwd/password": "robot-secret"}
    relay = ManInTheMiddle(relay_port, port, find=struct.pack("<d", 1.6), replace=struct.pack("<d", 2.5))
    time.sleep(1.0)
    robot = Peer(endpoint, extra)
    try:
        wait_for(lambda: robot.telemetry, 20, "telemetry through the relay")
        robot.feed(1.0)
        last = robot.telemetry[-1]
        with relay.lock:
            seen = bytes(relay.seen)
        assert len(seen) > 10_000, "the traffic went through the relay"
        readable = [m.decode() for m in MARKERS if m in seen]
        if link == "tls":
            assert readable == [] and relay.rewrites == 0 and last["x"] == 1.6, (readable, last)
        else:
            assert readable == [m.decode() for m in MARKERS]
            assert relay.rewrites > 0 and last["x"] == 2.5, last
    finally:
        robot.close()
        relay.close()


# The rmw_zenoh node of the spoofing tests, commanding a plain Twist.
RMW_NODE = SPOOF_NODE.replace('cmd_vel_type = "TwistStamped"', 'cmd_vel_type = "Twist"').replace(
    'second_source = "{policy}"\n', "")


class RmwPeer:
    """A client of the rmw_zenoh router with the certificate CN=`name`: it publishes odometry on
    the domain-0 key with rmw_zenoh's attachment and hears cmd_vel and telemetry."""

    def __init__(self, endpoint, d, name):
        from test_faults import rmw_key

        self.commands, self.telemetry, self.seq = [], [], 0
        extra = {"mode": "client", **tls_identity(d, name)}
        self.session = zenoh.open(zenoh_peer_config(connect=[endpoint], extra=extra))
        self.subs = [
            self.session.declare_subscriber(
                rmw_key("tb3_0/cmd_vel", "geometry_msgs/msg/Twist"), lambda s: self.commands.append(bytes(s.payload.to_bytes()))
            ),
            self.session.declare_subscriber(
                "tb3_0/esc/telemetry", lambda s: self.telemetry.append(cbor2.loads(bytes(s.payload.to_bytes())))
            ),
        ]
        self.odom = self.session.declare_publisher(rmw_key("tb3_0/odom", "nav_msgs/msg/Odometry"))
        self.gid = bytes([len(name)] * 16)

    def feed(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.seq += 1
            attachment = struct.pack("<qqB", self.seq, time.time_ns(), 16) + self.gid
            self.odom.put(odometry(1.6, -1.4), attachment=attachment)
            time.sleep(0.02)

    def close(self):
        self.session.close()


def test_the_rmw_zenoh_least_privilege_router_lets_each_identity_do_its_part_only(tmp_path, processes):
    """examples/zenoh/least-privilege-rmw-zenoh-{router,node}.json5 as shipped (only the ports
    and the certificates' folder changed): a zenoh router with the router file (as rmw_zenohd
    would load it), esc-node with the node file. The robot drives and cannot tune or disable;
    the operator sees telemetry and the token, tunes and disables, and cannot drive; a client
    with a valid certificate of the same CA but another name can do nothing."""
    import json5

    router_conf = json5.loads((ROOT / "examples" / "zenoh" / "least-privilege-rmw-zenoh-router.json5").read_text())
    node_conf = json5.loads((ROOT / "examples" / "zenoh" / "least-privilege-rmw-zenoh-node.json5").read_text())
    shipped_acl = json.dumps(router_conf["access_control"], sort_keys=True)
    d = tmp_path / "certs"
    d.mkdir()
    make_certificates(d, ("router", "node", "robot", "operator", "intruder"))
    port = free_port()
    router_conf["listen"]["endpoints"] = [f"tls/localhost:{port}"]
    tls = router_conf["transport"]["link"]["tls"]
    for key in ("root_ca_certificate", "listen_private_key", "listen_certificate"):
        tls[key] = str(tmp_path / tls[key])
    assert json.dumps(router_conf["access_control"], sort_keys=True) == shipped_acl
    router = zenoh.open(zenoh.Config.from_json5(json.dumps(router_conf)))
    node_conf["connect"]["endpoints"] = [f"tls/localhost:{port}"]
    (tmp_path / "zenoh.json5").write_text(json.dumps(node_conf))
    (tmp_path / "node.toml").write_text(RMW_NODE)
    processes([binary("esc-node"), "--config", "node.toml", "--zenoh-config", "zenoh.json5"], cwd=tmp_path)
    endpoint = f"tls/localhost:{port}"
    robot, operator, intruder = (RmwPeer(endpoint, d, n) for n in ("robot", "operator", "intruder"))

    try:
        check_each_identity_does_its_part_only(robot, operator, intruder)
    finally:
        for p in (robot, operator, intruder):
            p.close()
        router.close()
