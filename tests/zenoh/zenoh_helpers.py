"""Shared helpers of the zenoh tests: the release binaries, free loopback ports, zenoh
peer configurations with explicit endpoints and multicast scouting off."""

import os
import pathlib
import socket
import subprocess
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
_TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
BIN_DIR = pathlib.Path(os.environ.get("ESC_BIN_DIR", _TARGET / "release"))


def binary(name):
    path = BIN_DIR / name
    if not path.exists():
        pytest.fail(f"{path} is missing: build it with `cargo test --release --workspace` (or tests/run.sh)")
    return str(path)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def zenoh_peer_config(listen=(), connect=(), extra=None):
    """A zenoh.Config for a test peer: loopback endpoints only, no scouting."""
    import json

    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps("peer"))
    conf.insert_json5("listen/endpoints", json.dumps(list(listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(connect)))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/enabled", "false")
    for key, value in (extra or {}).items():
        conf.insert_json5(key, json.dumps(value))
    return conf


def net_flags(listen=(), connect=()):
    flags = ["--mode", "peer", "--no-multicast-scouting"]
    for e in listen:
        flags += ["--listen", e]
    for e in connect:
        flags += ["--connect", e]
    return flags


class Process:
    """A binary run for a test; stopped (SIGTERM, then SIGKILL) when the test ends."""

    def __init__(self, args, **kw):
        self.args = args
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)

    def stop(self, timeout=10):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        out, err = self.proc.communicate()
        return self.proc.returncode, out, err


@pytest.fixture
def processes():
    started = []

    def start(args, **kw):
        p = Process(args, **kw)
        started.append(p)
        return p

    yield start
    for p in started:
        p.stop()


def wait_for(predicate, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.02)
    pytest.fail(f"timed out after {timeout} s waiting for {what}")
