#!/usr/bin/env bash
# Every test that opens DDS, inside a private network namespace that has only loopback, so that
# DDS discovery (multicast) and data never leave the machine:
#   1. the in-process ROS 2 tests (tests/tests/integration/ros2_node.rs), which run their body
#      when TIPOFF_ROS2_NETNS=1 and lo is the only interface (run plainly, each makes a
#      namespace of its own);
#   2. the launch file's command line, run for a moment;
#   3. interop with Cyclone DDS and rosbags (tests/python/cyclone_interop.py) against the tipoff
#      binary as its own process;
#   4. 1 and 3 again with multicast off on lo, as on a real host (unicast discovery only).
# Needs root (or user namespaces) for `unshare -n`, and iproute2 for `ip`. Builds nothing over
# the network (cargo --offline): fetch the crates and make .venv first (.ci/run does). Every
# step that a pass claims must work: a failed setup or a skipped test fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${TIPOFF_ROS2_NETNS:-}" != 1 ]; then
  command -v unshare >/dev/null || { echo "tests/ros2.sh: unshare (util-linux) is missing" >&2; exit 1; }
  command -v ip >/dev/null || { echo "tests/ros2.sh: ip (iproute2) is missing" >&2; exit 1; }
  exec unshare --net -- env TIPOFF_ROS2_NETNS=1 bash "$0" "$@"
fi

# Inside the namespace: loopback up, with multicast so DDS discovery works as on a real network.
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
interfaces="$(sed -n '3,$p' /proc/self/net/dev | cut -d: -f1 | tr -d ' ' | sort | tr '\n' ' ' | sed 's/ $//')"
if [ "$interfaces" != lo ]; then
  echo "tests/ros2.sh: not isolated (interfaces: $interfaces)" >&2
  exit 1
fi
echo "== ros2: private network namespace, interfaces: $interfaces"

# The in-process ROS 2 tests, and a check that they all ran (a filter matching fewer tests, or
# tests that skipped themselves, must not read as a pass).
dds_tests() {
  local log
  log="$(mktemp)"
  cargo test --offline --locked -p tipoff-tests --test integration ros2_node 2>&1 | tee "$log"
  local passed
  passed="$(sed -n 's/^test result: ok\. \([0-9]*\) passed.*/\1/p' "$log" | head -n 1)"
  rm -f "$log"
  if [ "${passed:-0}" -lt "$ros2_tests" ]; then
    echo "tests/ros2.sh: ${passed:-0} ROS 2 tests passed, expected $ros2_tests" >&2
    exit 1
  fi
}
ros2_tests="$(grep -cE '^(async )?fn ros2_' tests/tests/integration/ros2_node.rs)"

echo "== ros2: in-process ROS 2 tests"
dds_tests

tipoff="${CARGO_TARGET_DIR:-target}/debug/tipoff"
cargo build --offline --locked -p tipoff-node --bin tipoff

echo "== ros2: the launch file's command line"
.venv/bin/python tests/python/launch_check.py --tipoff "$tipoff"

echo "== ros2: interop with Cyclone DDS and rosbags"
.venv/bin/python tests/python/cyclone_interop.py --tipoff "$tipoff" --config config/ros2.toml

# A real host's lo has no multicast: discovery must then work by unicast alone (RustDDS's
# same-host loopback peers, Cyclone's 127.0.0.1 peer list). Run the DDS tests again that way.
ip route del 224.0.0.0/4 dev lo
ip link set lo multicast off
echo "== ros2: again with multicast off on lo (unicast discovery only)"
dds_tests
.venv/bin/python tests/python/cyclone_interop.py --tipoff "$tipoff" --config config/ros2.toml --unicast
