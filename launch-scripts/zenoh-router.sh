#!/usr/bin/env bash
# Starts the launch field's Zenoh router, which the pads' nodes (peers or clients), the
# anemometers and the dashboards connect to: `tipoff run --mode router`, a router only (no pad,
# no advisor) unless `--pad NAME` makes it that pad's node as well.
#
#   launch-scripts/zenoh-router.sh                       # listens on tcp/127.0.0.1:7447
#   TIPOFF_ROUTER_LISTEN=tcp/192.168.1.10:7447 launch-scripts/zenoh-router.sh --pad pad1
#
# Environment: TIPOFF (the binary, default: tipoff on PATH, else target/release or target/debug),
# TIPOFF_CONFIG (default config/node.toml), TIPOFF_ROUTER_LISTEN (the endpoint to listen on;
# loopback unless told: give the field network's address to serve other machines), TIPOFF_CERTS
# (a folder of `tipoff certs`: mutual TLS with its ca.pem, router.pem, router.key and the
# certificate-name ACL config/zenoh/field-acl.json5; the default endpoint becomes tls/).
# Extra arguments go to `tipoff run` (e.g. --pad pad1, --site field, --duration-s 60).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"

tipoff="${TIPOFF:-}"
if [ -z "$tipoff" ]; then
  if command -v tipoff >/dev/null 2>&1; then
    tipoff=tipoff
  elif [ -x "$repo/target/release/tipoff" ]; then
    tipoff="$repo/target/release/tipoff"
  elif [ -x "$repo/target/debug/tipoff" ]; then
    tipoff="$repo/target/debug/tipoff"
  else
    echo "zenoh-router.sh: no tipoff binary (set TIPOFF, or cargo build --release)" >&2
    exit 1
  fi
fi
config="${TIPOFF_CONFIG:-$repo/config/node.toml}"
tls=()
if [ -n "${TIPOFF_CERTS:-}" ]; then
  listen="${TIPOFF_ROUTER_LISTEN:-tls/127.0.0.1:7447}"
  tls=(--zenoh-config "$repo/config/zenoh/field-acl.json5"
       --tls-ca "$TIPOFF_CERTS/ca.pem" --tls-cert "$TIPOFF_CERTS/router.pem"
       --tls-key "$TIPOFF_CERTS/router.key")
else
  listen="${TIPOFF_ROUTER_LISTEN:-tcp/127.0.0.1:7447}"
fi

echo "tipoff router: $tipoff run --config $config --mode router --listen $listen ${tls[*]} $*" >&2
exec "$tipoff" run --config "$config" --mode router --listen "$listen" "${tls[@]}" "$@"
