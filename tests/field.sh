#!/usr/bin/env bash
# The README's field network, run as the README tells it (issue 23): the commands of its "A
# field network" section are the fenced blocks marked `<!-- field-test: NAME -->`, taken from
# README.md here and run as written — the certificates, the router, two pad nodes, the
# anemometer, the dashboard — in a private network namespace where the launch control laptop's
# address 192.168.1.10 is on loopback. The anemometer reads a pseudo-terminal that a Python
# writer feeds with NMEA MWV sentences (the one substitution: the pty's path for /dev/ttyUSB0).
# Then, from the dashboard's /api/pads:
#   1. the anemometer's site wind reaches every pad, and both pads show GO with it;
#   2. the anemometer killed: every pad NO-GO "wind data stale" within the node's staleness
#      limit (config/node.toml's [wind] staleness_s) + 2 s; restarted: GO again;
#   3. the pad2 node killed: pad2 NO DATA within 2 s, pad1 still GO; restarted: pad2 GO again;
#   4. the router killed: every pad NO DATA within 2 s; restarted: every pad GO again.
# Prints the count of README commands executed and each fault's time to the page state. Every
# wait is bounded; a failed step fails the script. Needs root (or user namespaces) for
# `unshare -n`, iproute2, python3; builds nothing over the network (cargo --offline).
# If the README's field changes, this test runs the new commands: a block that is missing, or
# a command it cannot run, fails it.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"

if [ "${TIPOFF_FIELD_NETNS:-}" != 1 ]; then
  command -v unshare >/dev/null || { echo "tests/field.sh: unshare (util-linux) is missing" >&2; exit 1; }
  command -v ip >/dev/null || { echo "tests/field.sh: ip (iproute2) is missing" >&2; exit 1; }
  command -v python3 >/dev/null || { echo "tests/field.sh: python3 is missing" >&2; exit 1; }
  exec unshare --net -- env TIPOFF_FIELD_NETNS=1 bash "$0" "$@"
fi

ip link set lo up
# The README's router address, on loopback: every device of the field in this one namespace.
ip addr add 192.168.1.10/32 dev lo
interfaces="$(sed -n '3,$p' /proc/self/net/dev | cut -d: -f1 | tr -d ' ' | sort | tr '\n' ' ' | sed 's/ $//')"
[ "$interfaces" = lo ] || { echo "tests/field.sh: not isolated (interfaces: $interfaces)" >&2; exit 1; }
echo "== field: private network namespace, interfaces: $interfaces, 192.168.1.10 on lo"

# TIPOFF=BINARY runs that binary (no build).
if [ -z "${TIPOFF:-}" ]; then
  cargo build --offline --locked -p tipoff-node --bin tipoff
  target="${CARGO_TARGET_DIR:-target}"
  case "$target" in /*) ;; *) target="$repo/$target" ;; esac
  TIPOFF="$target/debug/tipoff"
fi
work="$(mktemp -d -t tipoff-field.XXXXXX)"
mkdir -p "$work/bin"
ln -s "$(realpath "$TIPOFF")" "$work/bin/tipoff"
export PATH="$work/bin:$PATH"
# The README's commands run from a folder holding the repo's config/ (as a laptop with a copy).
ln -s "$repo/config" "$work/config"
cd "$work"

# The marked blocks: one command each (continuation lines joined), /dev/ttyUSB0 -> the pty.
python3 - "$repo/README.md" "$work" <<'EOF'
import re, sys
readme, work = sys.argv[1], sys.argv[2]
lines = open(readme, encoding="utf-8").read().splitlines()
found = {}
i = 0
while i < len(lines):
    m = re.fullmatch(r"<!-- field-test: ([a-z0-9-]+) -->", lines[i].strip())
    if not m:
        i += 1
        continue
    name = m.group(1)
    i += 1
    if i >= len(lines) or not lines[i].startswith("```"):
        sys.exit(f"README.md: the field-test block {name} is not followed by a fenced block")
    i += 1
    body = []
    while i < len(lines) and not lines[i].startswith("```"):
        body.append(lines[i])
        i += 1
    text = "\n".join(body).replace("\\\n", " ")
    cmds = [c.strip() for c in text.splitlines() if c.strip() and not c.strip().startswith("#")]
    if len(cmds) != 1:
        sys.exit(f"README.md: the field-test block {name} holds {len(cmds)} commands, not one")
    if name in found:
        sys.exit(f"README.md: the field-test block {name} is given twice")
    found[name] = re.sub(r"\s+", " ", cmds[0]).replace("/dev/ttyUSB0", f"{work}/ttyUSB0")
need = ["certs", "router", "pad1", "pad2", "anemometer", "dashboard"]
missing = [n for n in need if n not in found]
if missing:
    sys.exit(f"README.md: no field-test block for {', '.join(missing)}")
for n, c in found.items():
    if not c.startswith("tipoff "):
        sys.exit(f"README.md: the field-test block {n} is not a tipoff command: {c}")
    with open(f"{work}/cmd-{n}", "w") as f:
        f.write(c + "\n")
    print(f"   {n}: {c}")
EOF

commands=0
declare -A pid
# Runs the README's command NAME in the background, its output in log-NAME.
start() {
  local name="$1"
  # shellcheck disable=SC2046
  eval "exec $(cat "cmd-$name")" >>"log-$name" 2>&1 &
  pid[$name]=$!
  commands=$((commands + 1))
}
stop() {
  local name="$1"
  kill -9 "${pid[$name]}" 2>/dev/null || true
  wait "${pid[$name]}" 2>/dev/null || true
}
cleanup() {
  local status=$?
  for n in "${!pid[@]}"; do kill -9 "${pid[$n]}" 2>/dev/null || true; done
  [ -n "${writer:-}" ] && kill "$writer" 2>/dev/null || true
  wait 2>/dev/null || true
  if [ "$status" -ne 0 ]; then
    for f in "$work"/log-*; do
      [ -f "$f" ] || continue
      echo "---- ${f##*/} (last 30 lines)"
      tail -n 30 "$f"
    done
  fi
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT

echo "== field: the README's certificates"
eval "$(cat cmd-certs)" >log-certs
commands=$((commands + 1))
ls certs

# The anemometer on a pseudo-terminal: NMEA MWV, 4 m/s from 250 deg (true), 4 times a second.
python3 - "$work/ttyUSB0" >log-nmea 2>&1 <<'EOF' &
import os, sys, time, tty, errno
link = sys.argv[1]
master, slave = os.openpty()
tty.setraw(slave)
os.set_blocking(master, False)
os.symlink(os.ttyname(slave), link)
def nmea(body):
    c = 0
    for ch in body.encode():
        c ^= ch
    return f"${body}*{c:02X}\r\n".encode()
line = nmea("WIMWV,250.0,T,4.0,M,A")
while True:
    try:
        os.write(master, line)
    except OSError as e:
        if e.errno not in (errno.EAGAIN, errno.EIO):
            raise
    time.sleep(0.25)
EOF
writer=$!

echo "== field: router, pad nodes, anemometer, dashboard (README commands)"
start router
start pad1
start pad2
start anemometer
start dashboard

# One check of /api/pads: python3 -c, prints what it saw; exit 0 when `want` holds.
probe() {
  python3 - "$@" <<'EOF'
import json, sys, urllib.request
want = sys.argv[1]
try:
    pads = {p["pad"]: p for p in json.load(urllib.request.urlopen("http://192.168.1.10:8080/api/pads", timeout=1))}
except Exception as e:
    print(f"no /api/pads: {e}")
    sys.exit(1)
def site_go(p):
    return p is not None and p["state"] == "go" and p["wind_origin"] == "site" \
        and p["wind_source"] == "anemometer-1" and abs(p["wind_speed_mps"] - 4.0) < 0.04 \
        and abs(p["wind_from_deg"] - 250.0) < 0.5
def stale(p):
    return p is not None and p["state"] == "no-go" and any("stale" in r for r in p["reasons"])
def no_data(p):
    return p is not None and p["state"] == "no-data"
p1, p2 = pads.get("pad1"), pads.get("pad2")
if want == "seq":
    print(p2["seq"] if p2 and p2["seq"] is not None else 0)
    sys.exit(0)
# After pad2's node restarts: its advice is the new node's (a node counts seq from 1), not
# the killed one's still held by the dashboard.
restarted = len(sys.argv) > 2 and p2 is not None and (p2["seq"] or 0) < int(sys.argv[2])
ok = {
    "both-go": site_go(p1) and site_go(p2),
    "both-go-pad2-new": site_go(p1) and site_go(p2) and restarted,
    "both-stale": stale(p1) and stale(p2),
    "pad2-lost": no_data(p2) and site_go(p1),
    "both-lost": no_data(p1) and no_data(p2),
}[want]
print("; ".join(f"{n} {p['state']} wind {p['wind_speed_mps']} from {p['wind_from_deg']} "
                f"({p['wind_origin']} {p['wind_source']}) {p['reasons'][:2]}"
                for n, p in sorted(pads.items())) or "no pads")
sys.exit(0 if ok else 1)
EOF
}

# Waits until `probe want [arg]` holds, at most `bound` s; prints the time it took.
took=0
wait_for() {
  local want="$1" bound="$2" what="$3" arg="${4:-}" t0 now seen=""
  t0=$(date +%s.%N)
  while :; do
    if seen="$(probe "$want" $arg)"; then
      now=$(date +%s.%N)
      took=$(python3 -c "print(f'{$now - $t0:.2f}')")
      echo "   $what: $took s ($seen)"
      return 0
    fi
    now=$(date +%s.%N)
    if python3 -c "import sys; sys.exit(0 if $now - $t0 > $bound else 1)"; then
      echo "tests/field.sh: $what: not within $bound s; last seen: $seen" >&2
      return 1
    fi
    sleep 0.1
  done
}

staleness=$(python3 -c "import tomllib; print(tomllib.load(open('config/node.toml','rb'))['wind']['staleness_s'])")

echo "== field: the anemometer's wind at every pad, GO"
wait_for both-go 60 "both pads GO with the anemometer's site wind"

echo "== field: faults"
stop anemometer
stale_bound=$(python3 -c "print($staleness + 2)")
wait_for both-stale "$stale_bound" "anemometer killed -> every pad NO-GO 'wind data stale' (limit ${staleness} s + 2 s)"
t_anem=$took
start anemometer
wait_for both-go 20 "anemometer restarted -> every pad GO"

seq_before=$(probe seq)
stop pad2
wait_for pad2-lost 2 "pad2 node killed -> pad2 NO DATA, pad1 GO"
t_pad=$took
start pad2
wait_for both-go-pad2-new 30 "pad2 node restarted -> pad2 GO (the new node's advice, seq below $seq_before)" "$seq_before"

stop router
wait_for both-lost 2 "router killed -> every pad NO DATA"
t_router=$took
start router
wait_for both-go 30 "router restarted -> every pad GO"

echo "== field: $commands README commands executed ($(ls cmd-* | wc -l) distinct); pads GO with the anemometer's wind; anemometer killed -> stale NO-GO in $t_anem s, pad node killed -> NO DATA in $t_pad s, router killed -> NO DATA in $t_router s"
