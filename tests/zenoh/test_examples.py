"""The example configurations under examples/zenoh validate, and print the keys the docs name."""

import subprocess

from zenoh_helpers import ROOT, binary

EXAMPLES = ROOT / "examples" / "zenoh"


def check(name):
    r = subprocess.run(
        [binary("esc-node"), "--config", str(EXAMPLES / name), "--check"], capture_output=True, text=True, timeout=30
    )
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_humble_bridge_example():
    out = check("burger-humble-ros2dds.toml")
    assert "cmd_vel    cmd_vel\n" in out and "pose       mocap/pose" in out


def test_jazzy_rmw_zenoh_example():
    out = check("burger-jazzy-rmw-zenoh.toml")
    assert (
        "0/cmd_vel/geometry_msgs::msg::dds_::TwistStamped_/"
        "RIHS01_5f0fcd4f81d5d06ad9b4c4c63e3ea51b82d6ae4d0558f1d475229b1121db6f64" in out
    )
    assert "0/light/std_msgs::msg::dds_::Float32_/" in out


def test_simulation_examples(tmp_path):
    out = check("node-two-robots-sim.toml")
    assert "tb3_0/cmd_vel" in out and "tb3_1/light" in out
    # Alone, the lockstep simulator holds t = 0 for a node: let it give up at once.
    sim = tmp_path / "sim.toml"
    sim.write_text("lockstep_start_timeout = 0.1\n" + (EXAMPLES / "sim-two-robots.toml").read_text())
    r = subprocess.run(
        [binary("esc-robot-sim"), "--config", str(sim), "--t-end", "0.05",
         "--mode", "peer", "--no-multicast-scouting", "--listen", "tcp/127.0.0.1:0"],
        capture_output=True, text=True, timeout=30,
    )
    assert r.returncode == 0 and "t = 0.06 s" in r.stderr, r.stderr
