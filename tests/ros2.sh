#!/usr/bin/env bash
# Every test that opens DDS, inside a private network namespace that has only loopback, so that
# DDS discovery (multicast) and data never leave the machine:
#   1. the in-process ROS 2 tests (tests/tests/integration/ros2_node.rs), which skip themselves
#      unless TIPOFF_ROS2_NETNS=1 and lo is the only interface;
#   2. the launch file's command line, run for a moment;
#   3. interop with Cyclone DDS and rosbags (tests/python/cyclone_interop.py) against the tipoff
#      binary as its own process;
#   4. 1 and 3 again with multicast off on lo, as on a real host (unicast discovery only).
# Needs root (or user namespaces) for `unshare -n`, and iproute2 for `ip`. Builds nothing over
# the network: run `cargo build --workspace --all-targets` and make .venv first (.ci/run does).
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
ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
interfaces="$(sed -n '3,$p' /proc/self/net/dev | cut -d: -f1 | tr -d ' ' | sort | tr '\n' ' ' | sed 's/ $//')"
if [ "$interfaces" != lo ]; then
  echo "tests/ros2.sh: not isolated (interfaces: $interfaces)" >&2
  exit 1
fi
echo "== ros2: private network namespace, interfaces: $interfaces"

echo "== ros2: in-process ROS 2 tests"
cargo test --offline --locked -p tipoff-tests --test integration ros2_node

tipoff="${CARGO_TARGET_DIR:-target}/debug/tipoff"
cargo build --offline --locked -p tipoff-node --bin tipoff

echo "== ros2: the launch file's command line"
.venv/bin/python tests/python/launch_check.py --tipoff "$tipoff"

echo "== ros2: interop with Cyclone DDS and rosbags"
.venv/bin/python tests/python/cyclone_interop.py --tipoff "$tipoff" --config config/ros2.toml

# A real host's lo has no multicast: discovery must then work by unicast alone (RustDDS's
# same-host loopback peers, Cyclone's 127.0.0.1 peer list). Run the DDS tests again that way.
ip route del 224.0.0.0/4 dev lo 2>/dev/null || true
ip link set lo multicast off
echo "== ros2: again with multicast off on lo (unicast discovery only)"
cargo test --offline --locked -p tipoff-tests --test integration ros2_node
.venv/bin/python tests/python/cyclone_interop.py --tipoff "$tipoff" --config config/ros2.toml --unicast
