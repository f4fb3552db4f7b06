"""A field of pads behind one router, fed by one anemometer (issue 13's bench; not in CI).

Starts a Zenoh router (the first pad's node, `tipoff run --mode router`), the other pads' nodes
as its clients (`tipoff run --mode client`) — or, with --one-node, a single node serving every
pad (`tipoff run --mode router --pads pad01,...`) — and `tipoff anemometer --nmea PTY` reading the
slave side of a pseudo-terminal pair this script writes NMEA MWV sentences to at --rate-hz.
Every sentence carries its own speed; the nodes' wind window is 0.1 s, so each advice's mean
wind is the newest sentence's speed and tells which sentence it answers. An eclipse-zenoh
client subscribed to tipoff/<site>/*/advice takes the time each pad's first advice for each
sentence arrives: latency = that time - the time the sentence was written to the pty (one
clock, this process's monotonic clock). Prints p50/p90/p99/max over every (sentence, pad), the
pairs lost, and the CPU share and RSS of the nodes and the anemometer from /proc.

Usage (from the repository root, with .venv from tests/python/requirements.txt):

    cargo build -p tipoff-node --bin tipoff            # or --release, then --tipoff target/release/tipoff
    .venv/bin/python bench/anemometer_field.py --tipoff target/debug/tipoff [--pads 24]
        [--rate-hz 4] [--duration-s 60] [--one-node] [--markdown]

Loopback only, multicast scouting off. Figures in docs/performance.md.
"""

import argparse
import json
import os
import re
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import zenoh

SITE = "field"
SPEED0, STEP, DISTINCT = 1.0, 0.002, 1000


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def sentence(k):
    body = f"WIMWV,270.0,R,{SPEED0 + STEP * (k % DISTINCT):.3f},M,A"
    cs = 0
    for c in body.encode():
        cs ^= c
    return f"${body}*{cs:02X}\r\n".encode()


def proc_cpu_s(pid):
    """utime + stime of a process (s)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def proc_rss_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        m = re.search(r"VmRSS:\s+(\d+) kB", f.read())
    return int(m.group(1)) / 1024 if m else float("nan")


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q / 100 * (len(xs) - 1))))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tipoff", default="target/debug/tipoff")
    ap.add_argument("--pads", type=int, default=24)
    ap.add_argument("--rate-hz", type=float, default=4.0)
    ap.add_argument("--duration-s", type=float, default=60.0)
    ap.add_argument("--one-node", action="store_true",
                    help="one node process serving every pad (--pads) instead of one per pad")
    ap.add_argument("--field-radius-m", type=float, default=None,
                    help="give every pad a circular recovery field of this radius: each recompute "
                         "then flies the landing in line, and previews (with their landing "
                         "ellipse) run at --preview-rate-hz")
    ap.add_argument("--preview-rate-hz", type=float, default=0.2)
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    repo = Path(__file__).resolve().parent.parent
    tipoff = str(Path(args.tipoff).resolve())
    work = Path(tempfile.mkdtemp(prefix="tipoff-field-"))
    port = free_port()
    ep = f"tcp/127.0.0.1:{port}"
    cfg = work / "node.toml"
    cfg.write_text(
        f'site = "{SITE}"\n'
        f'rocket = "{repo / "config/rockets/report-validation.toml"}"\n'
        "[wind]\nspan_s = 0.1\nstaleness_s = 5.0\n"
        + ("[preview]\nenabled = false\n" if args.field_radius_m is None else
           f"[preview]\nenabled = true\nmax_rate_hz = {args.preview_rate_hz}\n"
           f"[field]\nradius_m = {args.field_radius_m}\n")
        + "[zenoh]\nscouting = false\n"
    )
    pads = [f"pad{i + 1:02d}" for i in range(args.pads)]
    procs = []
    logs = []

    def spawn(name, argv):
        log = open(work / f"{name}.log", "wb")
        logs.append(log)
        p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=log, stdin=subprocess.DEVNULL)
        procs.append((name, p))
        return p

    master, slave = os.openpty()
    slave_path = os.ttyname(slave)
    try:
        if args.one_node:
            spawn("node", [tipoff, "run", "--config", str(cfg), "--pads", ",".join(pads),
                           "--mode", "router", "--listen", ep])
            time.sleep(1.0)
        else:
            spawn(pads[0], [tipoff, "run", "--config", str(cfg), "--pad", pads[0],
                            "--mode", "router", "--listen", ep])
            time.sleep(1.0)
            for pad in pads[1:]:
                spawn(pad, [tipoff, "run", "--config", str(cfg), "--pad", pad,
                            "--mode", "client", "--connect", ep])
        spawn("anemometer", [tipoff, "anemometer", "--nmea", slave_path, "--source", "mast",
                             "--site", SITE, "--mode", "client", "--connect", ep])

        conf = zenoh.Config()
        conf.insert_json5("mode", '"client"')
        conf.insert_json5("connect/endpoints", json.dumps([ep]))
        conf.insert_json5("scouting/multicast/enabled", "false")
        session = zenoh.open(conf)
        lock = threading.Lock()
        arrivals = []  # (receive time, payload): decoded after the run
        heard = set()
        measuring = threading.Event()

        def on_advice(sample):
            # The time first, and nothing but a copy while measuring: the callbacks run one at a
            # time, so decoding here would queue the next pad's arrival behind this one's JSON.
            now = time.monotonic()
            payload = bytes(sample.payload.to_bytes())
            if measuring.is_set():
                arrivals.append((now, payload))
                return
            try:
                a = json.loads(payload)
            except ValueError:
                return
            with lock:
                heard.add(a["pad"])

        sub = session.declare_subscriber(f"tipoff/{SITE}/*/advice", on_advice)

        period = 1.0 / args.rate_hz
        written = {}  # k -> write time (k mod DISTINCT, last write)
        k = 0
        # Warm up: until every pad has advised (discovery, the anemometer opening the pty).
        deadline = time.monotonic() + 60
        while True:
            os.write(master, sentence(k))
            k += 1
            time.sleep(period)
            with lock:
                if len(heard) == len(pads):
                    break
            if time.monotonic() > deadline:
                sys.exit(f"only {len(heard)} of {len(pads)} pads advised within 60 s; logs in {work}")
        time.sleep(1.0)
        pids = {name: p.pid for name, p in procs}
        cpu0 = {n: proc_cpu_s(pid) for n, pid in pids.items()}
        t0 = time.monotonic()
        measuring.set()
        start_k = k
        n = int(args.duration_s * args.rate_hz)
        next_t = time.monotonic()
        for i in range(n):
            kk = start_k + i
            written[kk % DISTINCT] = time.monotonic()
            os.write(master, sentence(kk))
            next_t += period
            time.sleep(max(0.0, next_t - time.monotonic()))
        time.sleep(1.0)
        elapsed = time.monotonic() - t0
        cpu1 = {n_: proc_cpu_s(pid) for n_, pid in pids.items()}
        rss = {n_: proc_rss_mib(pid) for n_, pid in pids.items()}
        measuring.clear()
        sub.undeclare()
        session.close()
    finally:
        for _, p in procs:
            p.terminate()
        for _, p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        for log in logs:
            log.close()
        os.close(master)
        os.close(slave)

    first = {}  # (k, pad) -> the first advice's receive time
    for t, payload in arrivals:
        try:
            a = json.loads(payload)
        except ValueError:
            continue
        kk = round((a["wind_speed_mps"] - SPEED0) / STEP)
        first.setdefault((kk, a["pad"]), t)
    lat_ms = []
    for (kk, pad), t in first.items():
        w = written.get(kk % DISTINCT)
        if w is not None and t >= w:
            lat_ms.append((t - w) * 1000.0)
    expected = n * len(pads)
    lost = expected - len(lat_ms)
    node_names = ["node"] if args.one_node else pads
    node_cpu = [100 * (cpu1[p] - cpu0[p]) / elapsed for p in node_names]
    anem_cpu = 100 * (cpu1["anemometer"] - cpu0["anemometer"]) / elapsed
    node_rss = [rss[p] for p in node_names]
    load = os.getloadavg()[0]
    r = {
        "pads": len(pads),
        "node_processes": len(node_names),
        "field_radius_m": args.field_radius_m,
        "rate_hz": args.rate_hz,
        "sentences": n,
        "received": len(lat_ms),
        "lost": lost,
        "p50_ms": statistics.median(lat_ms) if lat_ms else float("nan"),
        "p90_ms": pct(lat_ms, 90) if lat_ms else float("nan"),
        "p99_ms": pct(lat_ms, 99) if lat_ms else float("nan"),
        "max_ms": max(lat_ms) if lat_ms else float("nan"),
        "node_cpu_pct_mean": statistics.mean(node_cpu),
        "node_cpu_pct_max": max(node_cpu),
        "nodes_cpu_pct_total": sum(node_cpu),
        "anemometer_cpu_pct": anem_cpu,
        "node_rss_mib_max": max(node_rss),
        "nodes_rss_mib_total": sum(node_rss),
        "anemometer_rss_mib": rss["anemometer"],
        "load_1min": load,
    }
    if args.markdown:
        print("| pads | node processes | rate | pairs | lost | p50 | p90 | p99 | max | node CPU (mean / max) | "
              "all nodes CPU | node RSS (max) | all nodes RSS | anemometer CPU / RSS | load |")
        print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        print(f"| {r['pads']} | {r['node_processes']} | {r['rate_hz']:g} Hz | {expected} | {lost} | {r['p50_ms']:.2f} ms | "
              f"{r['p90_ms']:.2f} ms | {r['p99_ms']:.2f} ms | {r['max_ms']:.1f} ms | "
              f"{r['node_cpu_pct_mean']:.2f} % / {r['node_cpu_pct_max']:.2f} % | "
              f"{r['nodes_cpu_pct_total']:.1f} % | {r['node_rss_mib_max']:.1f} MiB | "
              f"{r['nodes_rss_mib_total']:.0f} MiB | {r['anemometer_cpu_pct']:.2f} % / "
              f"{r['anemometer_rss_mib']:.1f} MiB | {load:.1f} |")
    else:
        print(json.dumps(r, indent=2))


if __name__ == "__main__":
    main()
