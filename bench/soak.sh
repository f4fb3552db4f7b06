#!/usr/bin/env bash
# Soak test (not in CI): the node as its own process at 100 Hz of gusty wind for an hour (or the
# duration given), recording to MCAP; prints the node's RSS at the start, every minute and at the
# end (from /proc, and the heap and RSS the node reports in its status), and the record's message
# counts. Loopback only, multicast scouting off.
#
# Usage: bench/soak.sh [DURATION_S=3600] [TIPOFF=target/release/tipoff, else target/debug/tipoff]
set -euo pipefail
cd "$(dirname "$0")/.."
DURATION_S=${1:-3600}
TIPOFF=${2:-}
if [ -z "$TIPOFF" ]; then
  TIPOFF=target/release/tipoff
  [ -x "$TIPOFF" ] || TIPOFF=target/debug/tipoff
fi
PY=${PYTHON:-.venv/bin/python}
[ -x "$TIPOFF" ] || { echo "no tipoff binary at $TIPOFF: cargo build --release first" >&2; exit 2; }
WORK=$(mktemp -d)
trap 'kill "$NODE" "$PUB" 2>/dev/null || true; rm -rf "$WORK"' EXIT
PORT=$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
EP="tcp/127.0.0.1:$PORT"

rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status"; }

"$TIPOFF" run --config config/node.toml --listen "$EP" --record-dir "$WORK/records" \
  >"$WORK/node.log" 2>&1 &
NODE=$!
sleep 2

# The anemometer: 100 Hz, speed and gust drifting, direction veering, via eclipse-zenoh.
"$PY" - "$EP" "$DURATION_S" 2>"$WORK/pub.err" <<'PYEOF' &
import json, math, sys, time
import zenoh
ep, duration = sys.argv[1], float(sys.argv[2])
conf = zenoh.Config()
conf.insert_json5("mode", '"peer"')
conf.insert_json5("connect/endpoints", json.dumps([ep]))
conf.insert_json5("listen/endpoints", "[]")
conf.insert_json5("scouting/multicast/enabled", "false")
status = {}
def on_status(sample):
    status.update(json.loads(sample.payload.to_string()))
with zenoh.open(conf) as s:
    s.declare_subscriber("tipoff/field/pad1/status", on_status)
    pub = s.declare_publisher("tipoff/field/pad1/wind", encoding=zenoh.Encoding.APPLICATION_JSON)
    t0 = time.monotonic(); n = 0; next_report = 10.0
    while (t := time.monotonic() - t0) < duration:
        if t >= next_report and status:
            # The node's own figures: the heap it holds (its counting allocator) and its RSS.
            print(f"t={t:.0f}s status heap_kb={status['heap_live_bytes'] // 1024} "
                  f"rss_kb={status['rss_bytes'] // 1024} wind_received={status['wind_received']}",
                  flush=True)
            next_report += 60.0
        speed = 3.0 + 1.5 * math.sin(t / 7.0)
        sample = {"speed_mps": round(speed, 3), "direction_from_deg": round((270 + 20 * math.sin(t / 31.0)) % 360, 2),
                  "gust_mps": round(speed + 1.0 + abs(math.sin(t / 3.0)), 3), "source": "soak"}
        pub.put(json.dumps(sample)); n += 1
        time.sleep(max(0.0, t0 + n / 100.0 - time.monotonic()))
    print(f"published {n} samples in {time.monotonic() - t0:.1f} s")
PYEOF
PUB=$!

sleep 10
START_KB=$(rss_kb "$NODE")
echo "soak: ${DURATION_S} s at 100 Hz, node pid $NODE, $TIPOFF"
echo "t=10s rss_kb=$START_KB (start)"
T=10
while kill -0 "$PUB" 2>/dev/null; do
  sleep 60; T=$((T + 60))
  kill -0 "$NODE" 2>/dev/null || { echo "node died"; tail -20 "$WORK/node.log"; exit 1; }
  echo "t=${T}s rss_kb=$(rss_kb "$NODE")"
done
END_KB=$(rss_kb "$NODE")
echo "end rss_kb=$END_KB start rss_kb=$START_KB growth_kb=$((END_KB - START_KB))"
cat "$WORK/pub.err"
kill -TERM "$NODE"; wait "$NODE" || true
grep -o 'record finished.*' "$WORK/node.log" || true
ls -l "$WORK"/records/*.mcap
"$PY" tests/python/mcap_check.py "$WORK"/records/*.mcap | cut -c1-400
