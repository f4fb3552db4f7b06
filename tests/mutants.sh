#!/usr/bin/env bash
# Mutation testing (cargo-mutants) of the safety-critical code, scoped so that each mutant
# rebuilds one pure crate only (no zenoh):
#   1. the estimator: the verdict (`advice::verdict`), the critical wind (B4,
#      `estimates::critical_wind_speed`) and the tip-off velocity (C1,
#      `estimates::tip_off_velocity`), against estimator/tests/verdict.rs;
#   2. the safety oracle (`tipoff-safety`): its checks (check.rs), its wind window and pad
#      (wind.rs), its recovery-field geometry (field.rs), the combination of its physics
#      (`pad_physics`) and its alpha_crit search, against safety/tests/oracle.rs;
#   3. the advisor's wind window (`tipoff_estimator::wind_window`: gust in `peak` and WMO 3-s
#      mode, mean wind, staleness, pruning), against its unit tests.
# Excluded: the five equivalent mutants, `>` → `>=` in `WindOracle::clock` (it stores a clock
# reading equal to the one kept) and the strict signs of the winding number's cross products
# (field.rs:72, 74: a point collinear with an edge inside its span is on that edge, decided
# before the winding number), and in the wind window the two `>` → `>=` of a newest receive
# time (`Slot::add`, `RunningMean::push`: at equality both keep the same instant);
# docs/validation.md says why nothing can tell them apart.
# The oracle's model arithmetic (Barrowman sums, RK4 step, Simpson rule, the moment) is left
# out: it is held to the estimator's figures within 1e-6 by
# `agrees_with_the_estimator_on_every_bundled_motor` (see docs/validation.md, "Mutation testing").
# Needs cargo-mutants (`cargo install --locked cargo-mutants`). Prints the counts of each run and
# exits non-zero when a mutant survives. Outcomes in
# $CARGO_TARGET_DIR/mutants/{estimator,safety,wind_window}. Extra arguments go to every run (e.g.
# `--list` to see the mutants without running them).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo-mutants >/dev/null || {
  echo "tests/mutants.sh: cargo-mutants is missing: cargo install --locked cargo-mutants" >&2
  exit 1
}
out="${CARGO_TARGET_DIR:-target}/mutants"
mkdir -p "$out"
status=0
cargo mutants --in-place --no-shuffle -p tipoff-estimator --test-package tipoff-estimator \
  -f estimator/src/advice.rs -f estimator/src/estimates.rs \
  --re 'in verdict|replace verdict|critical_wind_speed|tip_off_velocity' \
  --timeout 300 --build-timeout 900 --cargo-test-arg=--test=verdict \
  -o "$out/estimator" "$@" || status=$?
cargo mutants --in-place --no-shuffle -p tipoff-safety --test-package tipoff-safety \
  -f safety/src/check.rs -f safety/src/wind.rs -f safety/src/physics.rs -f safety/src/field.rs \
  --re 'check.rs|wind.rs|field.rs|pad_physics|alpha_crit_rad' \
  --exclude-re 'replace > with >= in WindOracle::clock|field.rs:72:52|field.rs:74:59' \
  --timeout 300 --build-timeout 900 --cargo-test-arg=--lib --cargo-test-arg=--test=oracle \
  -o "$out/safety" "$@" || status=$?
cargo mutants --in-place --no-shuffle -p tipoff-estimator --test-package tipoff-estimator \
  -f estimator/src/wind_window.rs \
  --exclude-re 'replace > with >= in (Slot<T>::add|RunningMean<T>::push)' \
  --timeout 300 --build-timeout 900 --cargo-test-arg=--lib --cargo-test-arg=wind_window:: \
  -o "$out/wind_window" "$@" || status=$?
for run in estimator safety wind_window; do
  dir="$out/$run/mutants.out"
  [ -d "$dir" ] || continue
  printf '%s:' "$run"
  for outcome in caught missed timeout unviable; do
    printf ' %s %s' "$outcome" "$(wc -l < "$dir/$outcome.txt" 2>/dev/null || echo 0)"
  done
  echo
  if [ -s "$dir/missed.txt" ]; then
    echo "survivors of the $run run:"
    cat "$dir/missed.txt"
  fi
done
exit "$status"
