"""Acceptance 1: for every message type, rosbags' bytes decode to the same values in our
codec, and our encoding of the same values is byte-identical to rosbags'."""

import json
import random
import subprocess

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from zenoh_helpers import binary

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types
SAMPLES = 40


def to_plain(msg):
    """A rosbags message as json-able values (numpy arrays as lists)."""
    if hasattr(msg, "__msgtype__"):
        return {k: to_plain(getattr(msg, k)) for k in msg.__dataclass_fields__ if k != "__msgtype__"}
    if isinstance(msg, np.ndarray):
        return [float(v) for v in msg]
    if isinstance(msg, (np.floating,)):
        return float(msg)
    if isinstance(msg, (np.integer,)):
        return int(msg)
    return msg


def rnd(r):
    return r.choice([0.0, -0.0, 1.0, r.uniform(-1e3, 1e3), r.uniform(-1e-6, 1e-6), 1e300, -5e-324])


def frame(r):
    return r.choice(["", "a", "map", "odom", "base_link", "base_footprint", "tb3_0/odom", "x" * r.randint(0, 40)])


def stamp(r):
    return T["builtin_interfaces/msg/Time"](sec=r.randint(-(2**31), 2**31 - 1), nanosec=r.randint(0, 999_999_999))


def header(r):
    return T["std_msgs/msg/Header"](stamp=stamp(r), frame_id=frame(r))


def vec3(r):
    return T["geometry_msgs/msg/Vector3"](x=rnd(r), y=rnd(r), z=rnd(r))


def twist(r):
    return T["geometry_msgs/msg/Twist"](linear=vec3(r), angular=vec3(r))


def pose(r):
    return T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=rnd(r), y=rnd(r), z=rnd(r)),
        orientation=T["geometry_msgs/msg/Quaternion"](x=rnd(r), y=rnd(r), z=rnd(r), w=rnd(r)),
    )


def cov(r):
    return np.array([rnd(r) for _ in range(36)], dtype=np.float64)


MAKERS = {
    "Twist": ("geometry_msgs/msg/Twist", twist),
    "TwistStamped": (
        "geometry_msgs/msg/TwistStamped",
        lambda r: T["geometry_msgs/msg/TwistStamped"](header=header(r), twist=twist(r)),
    ),
    "PoseStamped": (
        "geometry_msgs/msg/PoseStamped",
        lambda r: T["geometry_msgs/msg/PoseStamped"](header=header(r), pose=pose(r)),
    ),
    "Odometry": (
        "nav_msgs/msg/Odometry",
        lambda r: T["nav_msgs/msg/Odometry"](
            header=header(r),
            child_frame_id=frame(r),
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose(r), covariance=cov(r)),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist(r), covariance=cov(r)),
        ),
    ),
    "PoseWithCovarianceStamped": (
        "geometry_msgs/msg/PoseWithCovarianceStamped",
        lambda r: T["geometry_msgs/msg/PoseWithCovarianceStamped"](
            header=header(r),
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose(r), covariance=cov(r)),
        ),
    ),
    "Float32": (
        "std_msgs/msg/Float32",
        lambda r: T["std_msgs/msg/Float32"](
            data=float(np.float32(r.choice([0.0, -0.0, 1.0, r.uniform(-1, 1), r.uniform(-3e38, 3e38), 1e-45])))
        ),
    ),
    "Float64": ("std_msgs/msg/Float64", lambda r: T["std_msgs/msg/Float64"](data=rnd(r))),
    "Clock": ("rosgraph_msgs/msg/Clock", lambda r: T["rosgraph_msgs/msg/Clock"](clock=stamp(r))),
}


@pytest.fixture(scope="module")
def codec():
    proc = subprocess.Popen([binary("esc-cdr")], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def ask(line):
        proc.stdin.write(line + "\n")
        proc.stdin.flush()
        return proc.stdout.readline().strip()

    yield ask
    proc.stdin.close()
    proc.wait(10)


def same(a, b):
    """Equal values, floats compared bit for bit (NaN-free; -0.0 is not 0.0)."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return np.float64(a).tobytes() == np.float64(b).tobytes()
    return a == b


@pytest.mark.parametrize("name", sorted(MAKERS))
def test_rosbags_bytes_decode_and_our_bytes_match(codec, name):
    typename, make = MAKERS[name]
    r = random.Random(name)
    for _ in range(SAMPLES):
        msg = make(r)
        theirs = bytes(TS.serialize_cdr(msg, typename))
        decoded = codec(f"decode {name} {theirs.hex()}")
        assert not decoded.startswith("error"), decoded
        ours_plain = json.loads(decoded)
        if name == "Float32":  # json prints the shortest f32 text: compare as f32
            assert np.float32(ours_plain["data"]).tobytes() == np.float32(msg.data).tobytes()
        else:
            assert same(ours_plain, to_plain(msg)), (decoded, to_plain(msg))
        ours = codec(f"encode {name} {json.dumps(to_plain(msg))}")
        assert ours == theirs.hex(), f"{name}: ours {ours} != rosbags {theirs.hex()}"
        # And rosbags reads our bytes back to the same message.
        back = TS.deserialize_cdr(bytes.fromhex(ours), typename)
        assert same(to_plain(back), to_plain(msg))


def test_sizes_of_the_turtlebot_messages():
    sizes = {
        "Twist": 52,
        "Float64": 12,
        "Float32": 8,
    }
    r = random.Random(0)
    for name, size in sizes.items():
        typename, make = MAKERS[name]
        assert len(TS.serialize_cdr(make(r), typename)) == size
    h = lambda f: T["std_msgs/msg/Header"](stamp=stamp(r), frame_id=f)
    ts = T["geometry_msgs/msg/TwistStamped"](header=h("base_link"), twist=twist(r))
    assert len(TS.serialize_cdr(ts, "geometry_msgs/msg/TwistStamped")) == 76


def test_big_endian_and_truncated_samples_are_errors(codec):
    r = random.Random(1)
    for name, (typename, make) in MAKERS.items():
        msg = make(r)
        big = bytes(TS.serialize_cdr(msg, typename, little_endian=False))
        assert codec(f"decode {name} {big.hex()}").startswith("error: encapsulation 0x0000 is big-endian")
        good = bytes(TS.serialize_cdr(msg, typename))
        for cut in (0, 3, 4, len(good) - 1):
            assert codec(f"decode {name} {good[:cut].hex()}").startswith("error"), (name, cut)


def test_type_hashes_match_rosbags(tmp_path):
    """The RIHS01 hashes in zenoh-node/src/transport/keys.rs, via `esc-node --check` with the rmw_zenoh flavour."""
    import re

    out = subprocess.run(
        [binary("esc-node"), "--flavour", "rmw_zenoh", "--check"], capture_output=True, text=True, check=True
    ).stdout
    config = tmp_path / "node.toml"
    config.write_text(
        'flavour = "rmw_zenoh"\n[[robots]]\nnamespace = "tb3_0"\nvisualisation = true\n'
        '[[robots]]\nnamespace = "tb3_1"\nmodel = "burger"\nmeasurement = "float32"\npreset = "burger-lamp"\n'
    )
    out += subprocess.run(
        [binary("esc-node"), "--config", str(config), "--check"], capture_output=True, text=True, check=True
    ).stdout
    found = dict(re.findall(r"/([a-z_]+::msg::dds_::\w+_)/(RIHS01_[0-9a-f]{64})", out))
    expected = {
        "nav_msgs::msg::dds_::Path_",
        "geometry_msgs::msg::dds_::PointStamped_",
        "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_",
    }
    assert expected <= set(found), out
    for dds, digest in found.items():
        pkg, _, _, name = dds.split("::")
        assert TS.hash_rihs01(f"{pkg}/msg/{name[:-1]}") == digest


def test_bad_hex_is_an_error_line_not_a_crash(codec):
    """Non-ASCII (a 2-byte character at an odd byte position), non-hex and odd-length input
    each answer an error, and the codec keeps answering."""
    assert codec("decode Twist aéa") == "error: byte 1 is not a hex digit"
    assert codec("decode Twist ééé") == "error: byte 0 is not a hex digit"
    assert codec("decode Twist zz") == "error: byte 0 is not a hex digit"
    assert codec("decode Twist 000") == "error: odd hex length 3"
    assert codec("decode Float64 00010000" + "00" * 8) == '{"data":0.0}'
