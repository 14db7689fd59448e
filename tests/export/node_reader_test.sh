#!/usr/bin/env bash
# export_mcap_node_reader: a log written like `rig sim --record` writes one, exported by
# rig-export, then read by Foxglove's MCAP library (npm @mcap/core) in check_mcap.mjs; and the
# same log cut off inside its last event, which must export up to the event before and say so.
# Needs the network once, for `npm install` into $NPM_PREFIX (skipped when already there).
# Environment (tests/export/CMakeLists.txt): NODE NPM NPM_PREFIX RIG_EXPORT MAKE_TEST_LOG
# CHECK_MCAP WORK_DIR RIG HILRIG_SRC.
set -euo pipefail

for tool in "$NODE" "$NPM"; do
  if [[ ! -x "$tool" ]]; then
    echo "export_mcap_node_reader: '$tool' not found: install Debian's nodejs and npm" \
      "(debian-packages.txt)" >&2
    exit 1
  fi
done

if [[ ! -f "$NPM_PREFIX/node_modules/@mcap/core/package.json" ]]; then
  echo "== npm install @mcap/core into $NPM_PREFIX"
  mkdir -p "$NPM_PREFIX"
  "$NPM" install --no-audit --no-fund --prefix "$NPM_PREFIX" @mcap/core
fi
echo "== @mcap/core $("$NODE" -p "require('$NPM_PREFIX/node_modules/@mcap/core/package.json').version")," \
  "node $("$NODE" --version)"

rm -rf "$WORK_DIR"
mkdir -p "$WORK_DIR"
cd "$WORK_DIR"

echo "== the log"
read -r -a expected < <("$MAKE_TEST_LOG" run.lcmlog)
echo "expected: ${expected[*]}"

# Small chunks, so that the reader goes through several chunks and their message indexes.
echo "== rig-export --mcap run.lcmlog -o run.mcap --chunk-size 32768"
"$RIG_EXPORT" --mcap run.lcmlog -o run.mcap --chunk-size 32768 | tee export.txt
grep -q "^log:      complete" export.txt
grep -q "^skipped:  OTHER_PROJECT: 5 messages" export.txt

echo "== check_mcap.mjs run.mcap"
"$NODE" "$CHECK_MCAP" --modules "$NPM_PREFIX" run.mcap "${expected[@]}"

echo "== the same log cut off inside its last event (a vehicle state)"
cp run.lcmlog cut.lcmlog
truncate -s -100 cut.lcmlog
"$RIG_EXPORT" --mcap cut.lcmlog | tee cut.txt
grep -q "^log:      TRUNCATED: read up to the last whole event" cut.txt
cut_expected=()
for e in "${expected[@]}"; do
  if [[ "$e" == HILRIG_VEHICLE_STATE=* ]]; then e="HILRIG_VEHICLE_STATE=$((${e#*=} - 1))"; fi
  cut_expected+=("$e")
done
"$NODE" "$CHECK_MCAP" --modules "$NPM_PREFIX" cut.mcap "${cut_expected[@]}"

# A real run, when this build has `rig sim --record`: recorded, exported through the rig front
# end (`rig export` runs rig-export beside it), and read back; the reader must count what
# rig-export reported per channel, and a vehicle state per simulated frame.
if [[ -x "$RIG" ]] && "$RIG" sim --help | grep -q -- "--record"; then
  echo "== rig sim --record, then rig export"
  "$RIG" sim --scenario "$HILRIG_SRC/rigs/scenarios/straight_stop_dry_100kmh.toml" --mode fast \
    --abs on --record sim.lcmlog --summary sim.json > sim.txt
  "$RIG" export --mcap sim.lcmlog | tee sim_export.txt
  grep -q "^log:      complete" sim_export.txt
  grep -q "^events:   [0-9]* read, [0-9]* exported, 0 skipped" sim_export.txt
  frames=$(sed -n 's/.*"frames": *\([0-9]*\).*/\1/p' sim.json)
  [[ -n "$frames" ]] || { echo "no frames in sim.json" >&2; exit 1; }
  grep -Eq "^  HILRIG_VEHICLE_STATE +hilrig.vehicle_state_t +$frames +0$" sim_export.txt
  read -r -a reported < <(awk '/^  HILRIG_/ { printf "%s=%s ", $1, $3 } END { print "" }' sim_export.txt)
  "$NODE" "$CHECK_MCAP" --modules "$NPM_PREFIX" sim.mcap "${reported[@]}"
else
  echo "== rig sim --record: not in this build ($RIG); the recorded-run check is left out"
fi

echo "== rig-export errors"
set +e
"$RIG_EXPORT" --mcap missing.lcmlog 2> err.txt
rc=$?
set -e
[[ $rc -eq 1 ]] || { echo "missing log: exit $rc, expected 1" >&2; exit 1; }
grep -q "missing.lcmlog: cannot open: No such file or directory" err.txt
echo "OK"
