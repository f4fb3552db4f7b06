#!/usr/bin/env python3
"""A real third-party client of the tipoff node: eclipse-zenoh from PyPI, no tipoff code.

Starts `tipoff run` as its own process on a free loopback port (multicast scouting off), then,
as an anemometer and a range officer's console would:
  1. publishes a JSON wind sample and checks the advice (tilt toward the wind heading);
  2. publishes a motor selection and checks the recomputed advice;
  3. publishes a bad wind sample and checks the named error on the status topic, and that a
     `get` on the advice key returns the last good advice unchanged;
  4. publishes a CDR wind sample encoded here by hand (ROS 2 layout) and checks it is used;
  5. sends SIGTERM and checks the node shuts down cleanly (exit code 0).
Every wait is bounded. Exit code 0 when every check passes.

Usage: zenoh_client.py --tipoff target/debug/tipoff [--config config/node.toml]
"""

import argparse
import json
import signal
import struct
import tempfile
import time

import zenoh

from tipoff_node import connect_config, free_port, next_json, show_log, start_node, stop_node, wait_for

SITE = "field"
PAD = "pypad"


def key(topic):
    return f"tipoff/{SITE}/{PAD}/{topic}"


class Cdr:
    """A little-endian CDR writer with the ROS 2 encapsulation header (CDR_LE = 00 01 00 00)."""

    def __init__(self):
        self.body = bytearray()

    def _align(self, n):
        while len(self.body) % n:
            self.body.append(0)

    def i32(self, v):
        self._align(4)
        self.body += struct.pack("<i", v)

    def u32(self, v):
        self._align(4)
        self.body += struct.pack("<I", v)

    def f64(self, v):
        self._align(8)
        self.body += struct.pack("<d", v)

    def string(self, s):
        data = s.encode() + b"\0"
        self.u32(len(data))
        self.body += data

    def bytes(self):
        return b"\x00\x01\x00\x00" + bytes(self.body)


def wind_cdr(speed, direction, gust, source):
    """tipoff_msgs/msg/WindSample in CDR: stamp, speed_mps, direction_from_deg,
    float64[<=1] gust_mps, string source."""
    w = Cdr()
    now = time.time()
    w.i32(int(now))
    w.u32(int((now % 1) * 1e9))
    w.f64(speed)
    w.f64(direction)
    w.u32(1)
    w.f64(gust)
    w.string(source)
    return w.bytes()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tipoff", required=True, help="path of the tipoff binary")
    ap.add_argument("--config", default="config/node.toml", help="node config file")
    args = ap.parse_args()

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    log = tempfile.TemporaryFile(mode="w+")
    node = start_node(args.tipoff, ["--config", args.config, "--listen", endpoint, "--pad", PAD], log)
    checks = []
    session = None
    try:
        session = zenoh.open(connect_config("peer", endpoint))

        advice = session.declare_subscriber(key("advice"))
        status = session.declare_subscriber(key("status"))
        wind = session.declare_publisher(key("wind"), encoding=zenoh.Encoding.APPLICATION_JSON)
        motor = session.declare_publisher(key("motor"), encoding=zenoh.Encoding.APPLICATION_JSON)
        wait_for("the node's wind subscriber", lambda: True if wind.matching_status else None)
        wait_for("the node's motor subscriber", lambda: True if motor.matching_status else None)
        # a heartbeat status shows the node's publishers see our subscribers
        next_json(status, "a heartbeat status")

        # 1. wind -> advice
        wind.put(json.dumps({"speed_mps": 4.0, "direction_from_deg": 315.0, "gust_mps": 6.0, "source": "python"}))
        a1 = next_json(advice, "advice for the first wind sample", lambda m: m["wind_samples"] >= 1)
        assert a1["pad"] == PAD and a1["site"] == SITE, a1
        assert a1["wind_speed_mps"] == 4.0 and a1["gust_mps"] == 6.0, a1
        assert abs(a1["wind_from_deg"] - 315.0) < 1e-9, a1["wind_from_deg"]
        assert abs(a1["tilt_azimuth_deg"] - 135.0) < 1e-9, a1["tilt_azimuth_deg"]
        assert a1["tilt_deg"] > 0.0, a1["tilt_deg"]
        assert isinstance(a1["go"], bool) and isinstance(a1["reasons"], list)
        checks.append(f"wind -> advice: tilt {a1['tilt_deg']:.2f} deg toward {a1['tilt_azimuth_deg']:.0f} deg")

        # 2. motor -> recomputed advice
        motor.put(json.dumps({"motor": "A8"}))
        a2 = next_json(advice, "advice for the new motor", lambda m: m["seq"] > a1["seq"] and m["motor"].startswith("A8"))
        assert a2["v_tip_mps"] != a1["v_tip_mps"], (a1["v_tip_mps"], a2["v_tip_mps"])
        checks.append(f"motor -> recompute: {a1['motor']} -> {a2['motor']}, tip-off {a2['v_tip_mps']:.2f} m/s")

        # 3. bad wind -> named error, advice unchanged
        wind.put(json.dumps({"speed_mps": -3.0, "direction_from_deg": 315.0}))
        st = next_json(status, "an error status", lambda m: m["bad_inputs"] >= 1)
        assert st["state"] == "error", st
        assert st["last_error"] == "wind: speed_mps must be finite and >= 0, got -3", st["last_error"]

        def get_advice():
            for reply in session.get(key("advice"), timeout=2.0):
                if reply.ok is not None:
                    return json.loads(reply.ok.payload.to_bytes())
            return None

        kept = wait_for("a reply to get advice", get_advice)
        assert kept["seq"] == a2["seq"] and kept["tilt_deg"] == a2["tilt_deg"], (kept["seq"], a2["seq"])
        checks.append(f"bad wind -> status error {st['last_error']!r}, advice #{kept['seq']} kept")

        # 4. a CDR sample encoded here, told by the encoding field
        session.put(key("wind"), wind_cdr(2.0, 315.0, 3.0, "python-cdr"), encoding=zenoh.Encoding.APPLICATION_CDR)
        a3 = next_json(advice, "advice after the CDR sample", lambda m: m["seq"] > a2["seq"])
        assert a3["wind_samples"] == 2, a3["wind_samples"]
        assert abs(a3["wind_speed_mps"] - 3.0) < 1e-9, a3["wind_speed_mps"]
        checks.append(f"CDR wind (ROS 2 layout) accepted: mean {a3['wind_speed_mps']:.1f} m/s over 2 samples")

        for s in (advice, status, wind, motor):
            s.undeclare()
        session.close()
        session = None

        # 5. SIGTERM -> clean shutdown
        node.send_signal(signal.SIGTERM)
        code = node.wait(timeout=20)
        log.seek(0)
        text = log.read()
        assert code == 0, f"exit code {code}\n{text}"
        assert "SIGTERM received" in text and "node stopped" in text, text
        checks.append("SIGTERM -> clean shutdown, exit code 0")
    except BaseException:
        show_log(log)
        raise
    finally:
        if session is not None:
            session.close()
        stop_node(node)
    for c in checks:
        print(f"ok: {c}")
    print(f"python eclipse-zenoh client: all {len(checks)} checks passed")


if __name__ == "__main__":
    main()
