"""Interop of the `tipoff` binary (ROS 2 over RustDDS) with two independent implementations:

- Eclipse Cyclone DDS (PyPI `cyclonedds`), with IDL types built at run time from our .msg files:
  a writer publishes `WindSample` on `rt/tipoff/<pad>/wind`, a reader receives `LaunchAdvice` on
  `rt/tipoff/<pad>/advice` (XCDR1, reliable, transient-local, keep-last 1: no stricter than the
  node's writer), and the node is seen to react to each new wind sample.
- rosbags (PyPI `rosbags`): every .msg of the package parsed, and the advice payload exactly as it
  came off the wire decoded by rosbags too; both decodings must agree.

It starts `tipoff run` as its own process and stops it with SIGINT. DDS must stay on loopback:
the script refuses to run unless the only network interface is `lo` (run it through
`tests/ros2.sh`, which makes a private network namespace), and Cyclone is told to use `lo` only.

    python tests/python/cyclone_interop.py --tipoff target/debug/tipoff --config config/ros2.toml
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from msgdefs import MSG_DIR, PACKAGE, REPO, definitions, parse_msg

def cyclone_config(multicast: bool) -> str:
    """CYCLONEDDS_URI: loopback only; multicast discovery on it, or unicast to 127.0.0.1 peers."""
    return (
        '<CycloneDDS><Domain Id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces>'
        f"<AllowMulticast>{'true' if multicast else 'false'}</AllowMulticast></General>"
        '<Discovery><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
    )

RESULTS: list[tuple[str, bool, str]] = []


def check(name: str, ok: bool, detail: str = "") -> None:
    RESULTS.append((name, ok, detail))
    print(f"{'ok  ' if ok else 'FAIL'} {name}{': ' + detail if detail else ''}", flush=True)


def interfaces() -> list[str]:
    """The interfaces of this process's own network namespace."""
    lines = Path("/proc/self/net/dev").read_text().splitlines()[2:]
    return sorted(line.split(":")[0].strip() for line in lines)


def only_loopback() -> bool:
    return interfaces() == ["lo"]


def idl_types():
    """Cyclone IDL structs for every tipoff_msgs message (and builtin_interfaces/Time)."""
    from cyclonedds.idl import make_idl_struct, types

    scalars = {
        "bool": bool, "byte": types.byte, "char": types.uint8, "float32": types.float32,
        "float64": types.float64, "int8": types.int8, "uint8": types.uint8, "int16": types.int16,
        "uint16": types.uint16, "int32": types.int32, "uint32": types.uint32, "int64": types.int64,
        "uint64": types.uint64, "string": str,
    }
    made: dict[str, type] = {}

    def dds_name(full: str) -> str:
        pkg, name = full.split("/")
        return f"{pkg}::msg::dds_::{name}_"

    def make(full: str, fields) -> type:
        if full in made:
            return made[full]
        annotations = {}
        for f in fields:
            if f.base in scalars:
                t = scalars[f.base]
            elif f.base.startswith("string<="):
                t = types.bounded_str[int(f.base[len("string<="):])]
            else:
                t = nested(f.base)
            if f.array is None:
                annotations[f.name] = t
            elif f.array == "":
                annotations[f.name] = types.sequence[t]
            elif f.array.startswith("<="):
                annotations[f.name] = types.sequence[t, int(f.array[2:])]
            else:
                annotations[f.name] = types.array[t, int(f.array)]
        cls = make_idl_struct(full.split("/")[1], dds_name(full), annotations)
        made[full] = cls
        return cls

    defs = {name.replace("/msg/", "/"): text for name, text in definitions().items()}

    def nested(base: str) -> type:
        if base == "builtin_interfaces/Time":
            return make(base, parse_msg("int32 sec\nuint32 nanosec\n", "builtin_interfaces"))
        return make(base, parse_msg(defs[base]))

    for full in defs:
        nested(full)
    return {k.split("/")[1]: v for k, v in made.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tipoff", required=True, help="path of the tipoff binary")
    ap.add_argument("--config", default=str(REPO / "config" / "ros2.toml"))
    ap.add_argument("--pad", default="pad1")
    ap.add_argument("--domain", type=int, default=42)
    ap.add_argument("--timeout", type=float, default=30.0, help="longest wait for any one step (s)")
    ap.add_argument("--unicast", action="store_true",
                    help="Cyclone without multicast (as on a host whose lo has none)")
    args = ap.parse_args()

    if not only_loopback():
        print("refusing to open DDS: network interfaces other than lo exist "
              f"({interfaces()}); run through tests/ros2.sh", file=sys.stderr)
        return 2
    os.environ["CYCLONEDDS_URI"] = cyclone_config(multicast=not args.unicast)

    # rosbags parses every .msg of the package.
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    parsed = {}
    for name, text in definitions().items():
        parsed.update(get_types_from_msg(text, name))
    store.register(parsed)
    n_msg = len(list(MSG_DIR.glob("*.msg")))
    check("rosbags parses every .msg", len(parsed) == n_msg, f"{len(parsed)} of {n_msg} types")

    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    T = idl_types()
    LaunchAdvice, WindSample, Time = T["LaunchAdvice"], T["WindSample"], T["Time"]

    raw_advice: list[bytes] = []
    original = LaunchAdvice.deserialize

    def recording(data, *a, **k):  # the reader hands every payload here: keep the wire bytes
        raw_advice.append(bytes(data))
        return original(data, *a, **k)

    LaunchAdvice.deserialize = recording

    env = dict(os.environ, ROS_DOMAIN_ID=str(args.domain), RUST_LOG=os.environ.get("RUST_LOG", "info,rustdds=warn"))
    node = subprocess.Popen([args.tipoff, "run", "--config", args.config, "--pad", args.pad], env=env)
    try:
        xcdr1 = Policy.DataRepresentation(use_cdrv0_representation=True)
        dp = DomainParticipant(args.domain)
        advice_topic = Topic(dp, f"rt/tipoff/{args.pad}/advice", LaunchAdvice)
        wind_topic = Topic(dp, f"rt/tipoff/{args.pad}/wind", WindSample)
        reader = DataReader(dp, advice_topic, qos=Qos(
            Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.TransientLocal,
            Policy.History.KeepLast(1), xcdr1))
        writer = DataWriter(dp, wind_topic, qos=Qos(
            Policy.Reliability.Reliable(duration(seconds=1)), Policy.Durability.Volatile,
            Policy.History.KeepLast(10), xcdr1))

        deadline = time.monotonic() + args.timeout
        while not writer.get_matched_subscriptions() and time.monotonic() < deadline:
            if node.poll() is not None:
                break
            time.sleep(0.1)
        matched = bool(writer.get_matched_subscriptions())
        check("cyclonedds writer matched the node's wind reader", matched)
        if not matched:
            return finish(node)

        def wait_advice(pred, within: float):
            end = time.monotonic() + within
            while time.monotonic() < end:
                for s in reader.take(N=10):
                    if isinstance(s, LaunchAdvice) and pred(s):
                        return s
                time.sleep(0.05)
            return None

        got = []
        for speed, frm in [(4.0, 300.0), (2.0, 320.0)]:
            w = WindSample(stamp=Time(sec=int(time.time()), nanosec=0), speed_mps=speed,
                           direction_from_deg=frm, gust_mps=[speed + 1.0], source="cyclonedds")
            a = None
            end = time.monotonic() + args.timeout
            while a is None and time.monotonic() < end:
                # The node reads wind best effort (sensor data): a sample sent before its reader
                # has matched our writer is not repaired, so send again until the advice comes.
                writer.write(w)
                # The node averages over its wind window: the n-th sample makes an advice of n.
                a = wait_advice(lambda s, n=len(got) + 1: s.wind_samples >= n
                                and s.seq > (got[-1].seq if got else 0), within=0.5)
            check(f"advice for wind {speed} m/s from {frm} deg received by cyclonedds", a is not None,
                  "" if a is None else
                  f"seq={a.seq} wind_from_deg={a.wind_from_deg:.1f} tilt_deg={a.tilt_deg:.2f} "
                  f"tilt_azimuth_deg={a.tilt_azimuth_deg:.1f} go={a.go} reasons={list(a.reasons)}")
            if a is None:
                return finish(node)
            got.append(a)
            heading = (a.wind_from_deg + 180.0) % 360.0
            check("launcher tilted toward the wind heading",
                  a.tilt_deg > 0.0 and abs(a.tilt_azimuth_deg - heading) < 1e-6,
                  f"azimuth {a.tilt_azimuth_deg:.3f} vs heading {heading:.3f}")
            check("advice names our pad", a.pad == args.pad, a.pad)
        check("the node reacted to the second sample (new seq)", got[1].seq > got[0].seq,
              f"{got[0].seq} -> {got[1].seq}")

        # rosbags decodes the very bytes cyclonedds received.
        payload = raw_advice[-1]
        check("payload is CDR_LE (XCDR1)", payload[:2] == b"\x00\x01", payload[:4].hex())
        rb = store.deserialize_cdr(payload, f"{PACKAGE}/msg/LaunchAdvice")
        cy = LaunchAdvice.deserialize(payload)
        fields = [f.name for f in parse_msg(definitions()[f"{PACKAGE}/msg/LaunchAdvice"])]
        diffs = []
        for f in fields:
            a, b = getattr(rb, f), getattr(cy, f)
            if f == "stamp":
                a, b = (a.sec, a.nanosec), (b.sec, b.nanosec)
            elif f == "reasons":
                a, b = list(a), list(b)
            elif isinstance(a, float) and math.isnan(a) and math.isnan(b):
                continue
            if a != b:
                diffs.append(f"{f}: rosbags {a!r} cyclonedds {b!r}")
        check("rosbags and cyclonedds decode the node's payload alike", not diffs,
              "; ".join(diffs) or f"{len(fields)} fields, tilt_deg={rb.tilt_deg:.3f}")
        del reader, writer, advice_topic, wind_topic, dp
    finally:
        code = stop(node)
    check("tipoff stopped cleanly on SIGINT", code == 0, f"exit code {code}")
    return summary()


def stop(node: subprocess.Popen) -> int:
    if node.poll() is None:
        node.send_signal(signal.SIGINT)
        try:
            return node.wait(timeout=15)
        except subprocess.TimeoutExpired:
            node.kill()
            return node.wait()
    return node.returncode


def finish(node: subprocess.Popen) -> int:
    stop(node)
    return summary()


def summary() -> int:
    passed = sum(ok for _, ok, _ in RESULTS)
    failed = len(RESULTS) - passed
    print(f"cyclone_interop: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
