#!/usr/bin/env bash
# UN R13-H Annex 6 adhesion utilisation (MODELS.md §7): rig regress --r13h records the runs the
# regulation needs (ABS on from 55 km/h; one axle braked, ABS off, from 50 km/h, the pressure
# stepped up) and computes epsilon; rig report, given only those logs, computes it again on its
# own (from the logged states) and must agree; epsilon passes at >= 0.75.
# Usage: r13h.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$BIN/rig" regress --r13h "$WORK/r13h" --vehicle "$SRC/rigs/vehicles/sedan.toml" \
  --road "$SRC/rigs/roads/flat_snow.toml" | tee "$WORK/r13h.out" || fail "rig regress --r13h"
"$BIN/rig" report "$WORK"/r13h/*.lcmlog -o "$WORK/report.html" --json "$WORK/report.json" \
  > "$WORK/report.out" || { cat "$WORK/report.out"; fail "rig report"; }
python3 - "$WORK/r13h/r13h.json" "$WORK/report.json" <<'PY' || fail "epsilon"
import json, sys
regress = json.load(open(sys.argv[1]))
report = json.load(open(sys.argv[2]))["adhesion_utilisation"]
assert len(report) == 1 and report[0]["computable"], report
e_report, e_regress = report[0]["epsilon"], regress["epsilon"]
print(f"epsilon: rig regress {e_regress:.4f}, rig report {e_report:.4f}")
assert abs(e_report - e_regress) < 2e-3, "the two computations disagree"
assert e_regress >= 0.75, "below UN R13-H's 0.75"
PY
grep -q "epsilon" "$WORK/report.html" || fail "the report does not show epsilon"
echo PASS
