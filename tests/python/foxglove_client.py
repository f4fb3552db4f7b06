#!/usr/bin/env python3
"""An independent Foxglove WebSocket client (PyPI `websockets`, no Foxglove or tipoff code)
against `tipoff dashboard --foxglove`.

Starts `tipoff run` and `tipoff dashboard --foxglove 127.0.0.1:PORT`, publishes wind over Zenoh
(eclipse-zenoh), then speaks the Foxglove WebSocket protocol (subprotocol `foxglove.sdk.v1`):
  1. the server advertises /tipoff/<pad>/{advice,status,preview,wind} and the site's wind
     /tipoff/wind, JSON with JSON schemas;
  2. it subscribes to the advice and decodes the binary messageData frames (opcode 1,
     subscription id, receive time, payload);
  3. every advice decoded validates against the advertised schema (types, required fields),
     and its tilt leans downwind;
  4. the Foxglove layout in launch-scripts/ names only advertised topics and schema fields.
Every wait is bounded. Exit code 0 when every check passes.

Usage: foxglove_client.py --tipoff target/debug/tipoff [--config config/node.toml]
                          [--layout launch-scripts/tipoff.foxglove.json]
"""

import argparse
import asyncio
import base64
import json
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

import websockets
import zenoh

SITE = "field"
PAD = "fxpad"
WAIT_S = 30.0


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


TYPES = {
    "object": dict,
    "array": list,
    "string": str,
    "boolean": bool,
    "null": type(None),
}


def validate(value, schema, path="$"):
    """A small JSON-schema check: type (incl. lists of types), properties, required, items."""
    types = schema.get("type")
    if types is not None:
        types = types if isinstance(types, list) else [types]
        ok = False
        for t in types:
            if t == "number":
                ok |= isinstance(value, (int, float)) and not isinstance(value, bool)
            elif t == "integer":
                ok |= isinstance(value, int) and not isinstance(value, bool)
            else:
                ok |= isinstance(value, TYPES[t])
        assert ok, f"{path}: {value!r} is not of type {types}"
    if isinstance(value, dict):
        for name in schema.get("required", []):
            assert name in value, f"{path}: required field {name} missing"
        props = schema.get("properties", {})
        for k, v in value.items():
            assert k in props, f"{path}: field {k} not in the schema"
            validate(v, props[k], f"{path}.{k}")
    if isinstance(value, list) and "items" in schema:
        for i, v in enumerate(value):
            validate(v, schema["items"], f"{path}[{i}]")


def schema_of(channel):
    text = channel["schema"]
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return json.loads(base64.b64decode(text))


async def client(port, publish_wind, layout):
    checks = []
    url = f"ws://127.0.0.1:{port}"
    async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"], max_size=2**24) as ws:
        assert ws.subprotocol == "foxglove.sdk.v1", ws.subprotocol
        channels = {}
        deadline = time.monotonic() + WAIT_S
        wanted = {f"/tipoff/{PAD}/{t}" for t in ("advice", "status", "preview", "wind")}
        wanted.add("/tipoff/wind")
        while not wanted <= set(channels):
            if time.monotonic() > deadline:
                raise AssertionError(f"advertised only {sorted(channels)}")
            publish_wind()
            try:
                frame = await asyncio.wait_for(ws.recv(), 1.0)
            except asyncio.TimeoutError:
                continue
            if isinstance(frame, str):
                msg = json.loads(frame)
                if msg.get("op") == "advertise":
                    for c in msg["channels"]:
                        channels[c["topic"]] = c
        for topic in sorted(wanted):
            c = channels[topic]
            assert c["encoding"] == "json", c
            assert c["schemaEncoding"] == "jsonschema", c
            assert c["schemaName"].startswith("tipoff_msgs/msg/"), c
            schema_of(c)
        checks.append(f"advertised {sorted(wanted)} (json, jsonschema)")

        advice_ch = channels[f"/tipoff/{PAD}/advice"]
        schema = schema_of(advice_ch)
        assert schema["title"] == "tipoff_msgs/msg/LaunchAdvice", schema.get("title")
        await ws.send(json.dumps({"op": "subscribe",
                                  "subscriptions": [{"id": 7, "channelId": advice_ch["id"]}]}))
        decoded = []
        deadline = time.monotonic() + WAIT_S
        while len(decoded) < 3:
            if time.monotonic() > deadline:
                raise AssertionError(f"only {len(decoded)} advice messages")
            publish_wind()
            try:
                frame = await asyncio.wait_for(ws.recv(), 1.0)
            except asyncio.TimeoutError:
                continue
            if isinstance(frame, bytes) and frame[0] == 0x01:
                sub_id, _log_time = struct.unpack_from("<IQ", frame, 1)
                assert sub_id == 7, sub_id
                advice = json.loads(frame[13:])
                validate(advice, schema)
                decoded.append(advice)
        a = decoded[-1]
        assert a["pad"] == PAD and a["site"] == SITE, a
        assert abs(a["tilt_azimuth_deg"] - 180.0) < 1e-6, "wind from 0 -> lean toward 180"
        checks.append(f"{len(decoded)} advice messages decoded and valid against the advertised "
                      f"schema (tilt {a['tilt_deg']:.2f} deg toward {a['tilt_azimuth_deg']:.0f})")

        if layout:
            fields = {t: schema_of(c) for t, c in channels.items()}
            paths = []

            def collect(v):
                if isinstance(v, dict):
                    for k, x in v.items():
                        if k in ("path", "topicPath", "value") and isinstance(x, str) and x.startswith("/"):
                            paths.append(x)
                        collect(x)
                elif isinstance(v, list):
                    for x in v:
                        collect(x)

            collect(json.load(open(layout))["configById"])
            assert paths, "the layout names no topic"
            for p in paths:
                p = p.replace("/pad1/", f"/{PAD}/")
                m = re.match(r"^(/tipoff/[A-Za-z0-9_]+/[a-z]+)(?:\.([A-Za-z0-9_]+))?", p)
                assert m and m.group(1) in fields, f"layout path {p}: topic not advertised"
                if m.group(2):
                    assert m.group(2) in fields[m.group(1)]["properties"], f"layout path {p}"
            checks.append(f"the layout's {len(paths)} paths name advertised topics and fields")
    return checks


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tipoff", required=True)
    ap.add_argument("--config", default="config/node.toml")
    ap.add_argument("--layout", default="launch-scripts/tipoff.foxglove.json")
    args = ap.parse_args()
    node_port, wind_port, http_port, fox_port = (free_port() for _ in range(4))
    env = {**os.environ, "RUST_LOG": os.environ.get("RUST_LOG", "info")}
    logs = {n: tempfile.TemporaryFile(mode="w+") for n in ("node", "dashboard")}
    procs = {
        "node": subprocess.Popen(
            [args.tipoff, "run", "--config", args.config, "--pad", PAD,
             "--listen", f"tcp/127.0.0.1:{node_port}"],
            stdout=logs["node"], stderr=subprocess.STDOUT, env=env)
    }
    session = None
    try:
        conf = zenoh.Config()
        conf.insert_json5("mode", '"peer"')
        conf.insert_json5("listen/endpoints", json.dumps([f"tcp/127.0.0.1:{wind_port}"]))
        conf.insert_json5("connect/endpoints", json.dumps([f"tcp/127.0.0.1:{node_port}"]))
        conf.insert_json5("scouting/multicast/enabled", "false")
        session = zenoh.open(conf)
        procs["dashboard"] = subprocess.Popen(
            [args.tipoff, "dashboard", "--site", SITE, "--http", f"127.0.0.1:{http_port}",
             "--foxglove", f"127.0.0.1:{fox_port}",
             "--connect", f"tcp/127.0.0.1:{node_port}", "--connect", f"tcp/127.0.0.1:{wind_port}"],
            stdout=logs["dashboard"], stderr=subprocess.STDOUT, env=env)
        pub = session.declare_publisher(f"tipoff/{SITE}/{PAD}/wind",
                                        encoding=zenoh.Encoding.APPLICATION_JSON)
        site_pub = session.declare_publisher(f"tipoff/{SITE}/wind",
                                             encoding=zenoh.Encoding.APPLICATION_JSON)
        last = [0.0]

        def publish_wind():
            if time.monotonic() - last[0] > 0.2:
                last[0] = time.monotonic()
                pub.put(json.dumps({"speed_mps": 2.0, "direction_from_deg": 0.0, "gust_mps": 2.5,
                                    "source": "foxglove-test"}))
                site_pub.put(json.dumps({"speed_mps": 1.5, "direction_from_deg": 10.0,
                                         "source": "foxglove-test-site"}))

        deadline = time.monotonic() + WAIT_S
        while True:
            try:
                socket.create_connection(("127.0.0.1", fox_port), timeout=0.5).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "the Foxglove port never opened"
                time.sleep(0.05)
        layout = args.layout if args.layout and os.path.exists(args.layout) else None
        checks = asyncio.run(asyncio.wait_for(client(fox_port, publish_wind, layout), 4 * WAIT_S))
    except Exception:
        for name, log in logs.items():
            log.seek(0)
            sys.stderr.write(f"--- {name} log ---\n{log.read()[-4000:]}\n")
        raise
    finally:
        for p in procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
        if session:
            session.close()
    rc = procs["dashboard"].returncode
    assert rc == 0, f"the dashboard exited with {rc} on SIGTERM"
    checks.append("the dashboard stops cleanly on SIGTERM")
    for c in checks:
        print("ok:", c)
    print(f"foxglove_client: {len(checks)} checks passed")


if __name__ == "__main__":
    main()
