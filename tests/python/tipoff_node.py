"""What the Python zenoh interop clients share: a `tipoff run` node started as its own process on
a free loopback port and stopped with SIGTERM, a zenoh config that reaches it with multicast
scouting off, and bounded waits. No tipoff code: the node is driven through its command line.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import time

import zenoh

WAIT_S = 30.0


def free_port():
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, poll, timeout=WAIT_S):
    """Calls poll() until it returns something other than None, at most `timeout` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = poll()
        if value is not None:
            return value
        time.sleep(0.01)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def next_json(sub, what, pred=lambda m: True, timeout=WAIT_S):
    """The next JSON message on `sub` (its encoding must say JSON) for which pred(msg) holds."""

    def poll():
        sample = sub.try_recv()
        if sample is None:
            return None
        enc = str(sample.encoding)
        assert enc.startswith("application/json"), f"{what}: encoding {enc}"
        msg = json.loads(sample.payload.to_bytes())
        return msg if pred(msg) else None

    return wait_for(what, poll, timeout)


def start_node(tipoff, args, log, cwd=None):
    """`tipoff run ARGS` with its stdout and stderr in `log` (RUST_LOG info unless set)."""
    return subprocess.Popen(
        [tipoff, "run", *args],
        cwd=cwd,
        stdout=log,
        stderr=subprocess.STDOUT,
        env={**os.environ, "RUST_LOG": os.environ.get("RUST_LOG", "info")},
    )


def stop_node(node, timeout=20):
    """SIGTERM, then a kill if the node has not ended within `timeout` s; returns its exit code."""
    if node.poll() is None:
        node.send_signal(signal.SIGTERM)
        try:
            node.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            node.kill()
            node.wait()
    return node.returncode


def show_log(log, name="tipoff"):
    """Copies a node's log file to stderr (on a failure)."""
    log.seek(0)
    sys.stderr.write(f"---- {name} log ----\n" + log.read() + "--------------------\n")


def connect_config(mode, endpoint):
    """A zenoh config that connects to `endpoint` only: listens nowhere, multicast scouting off."""
    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(mode))
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("listen/endpoints", "[]")
    conf.insert_json5("scouting/multicast/enabled", "false")
    return conf
