#!/usr/bin/env bash
# rig sim --record is deterministic (two recordings of the same run are byte-identical), rig
# regress reproduces a recorded split-mu stop exactly, and with the mock ECU's slip threshold
# changed (a "new ECU build") it fails and names the first difference.
# Usage: regress.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
SCEN="$SRC/rigs/scenarios/split_mu_stop_100kmh.toml"
# The same command (the log's metadata holds it) in two directories.
for k in 1 2; do
  mkdir -p "$WORK/$k"
  (cd "$WORK/$k" && "$BIN/rig" sim --scenario "$SCEN" --abs on --record run.lcmlog > sim.out) \
    || { cat "$WORK/$k/sim.out"; fail "rig sim --record"; }
done
cmp "$WORK/1/run.lcmlog" "$WORK/2/run.lcmlog" || fail "two recordings of the same run differ"
cp "$WORK/1/run.lcmlog" "$WORK/run1.lcmlog"
echo "deterministic: two recordings are byte-identical ($(stat -c %s "$WORK/run1.lcmlog") bytes)"
"$BIN/rig" regress "$WORK/run1.lcmlog" | tee "$WORK/same.out" || fail "regress of an unchanged run"
grep -q "^REPRODUCED" "$WORK/same.out" || fail "not reproduced"
grep -q "largest differences: position 0 m, caliper pressure 0 bar" "$WORK/same.out" \
  || fail "an unchanged run differs at all"
set +e
"$BIN/rig" regress "$WORK/run1.lcmlog" --abs-param lambda1=0.3 > "$WORK/changed.out"
rc=$?
set -e
cat "$WORK/changed.out"
[ "$rc" -eq 1 ] || fail "a changed ECU threshold exited $rc, expected 1"
grep -q "FIRST DIFFERENCE at frame [0-9]* (t = [0-9.]* s): caliper_pressure_bar" "$WORK/changed.out" \
  || fail "no first difference named"
# A log that is not a recording of rig sim is refused clearly.
printf 'not a log' > "$WORK/bad.lcmlog"
set +e
"$BIN/rig" regress "$WORK/bad.lcmlog" > "$WORK/bad.out" 2>&1
rc=$?
set -e
cat "$WORK/bad.out"
[ "$rc" -eq 3 ] && grep -q "bad.lcmlog" "$WORK/bad.out" || fail "a bad log: exit $rc"
echo PASS
