#!/usr/bin/env bash
# The recorder and the report agree: `rig sim --mode fast --record` logs of a split-mu stop
# with ABS on and off, read by `rig report` (through rig's git-style dispatch to rig-report),
# give the figures of rig sim's own summary of the same runs.
#   rig_sim_record.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=${1:?usage: rig_sim_record.sh BIN_DIR SOURCE_DIR}
src=${2:?usage: rig_sim_record.sh BIN_DIR SOURCE_DIR}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for abs in on off; do
  "$bin/rig" sim --scenario "$src/rigs/scenarios/split_mu_stop_100kmh.toml" --mode fast \
    --abs "$abs" --record "$work/$abs.lcm" --summary "$work/$abs.json" >/dev/null
done
"$bin/rig" report "$work/on.lcm" "$work/off.lcm" -o "$work/report.html" --json "$work/kpis.json" \
  >/dev/null

python3 - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
logs = json.load(open(f"{work}/kpis.json"))["logs"]
errors = []
def near(what, a, b, tol):
    if a is None or b is None or not math.isfinite(a) or abs(a - b) > tol:
        errors.append(f"{what}: report {a}, rig sim {b} (tolerance {tol})")
for name, log in zip(("on", "off"), logs):
    s = json.load(open(f"{work}/{name}.json"))
    if log["abs"] != name:
        errors.append(f"{name}: the report says ABS {log['abs']}")
    if log["scenario"] != s["scenario"]:
        errors.append(f"{name}: scenario {log['scenario']} vs {s['scenario']}")
    near(f"{name} brake onset speed", log["brake_onset_speed_mps"], s["brake_onset_speed_mps"], 1e-9)
    # rig sim stops at 0.05 m/s, the report at 0.1 m/s: under a millimetre apart.
    near(f"{name} stopping distance", log["stopping_distance_m"], s["stopping_distance_m"], 0.01)
    near(f"{name} MFDD", log["mfdd_mps2"], s["mfdd_mps2"], 1e-9)
    near(f"{name} locked above 15 km/h", log["locked_above_15kmh_s"], s["locked_above_15kmh_s"], 1e-6)
    for w in ("fl", "fr", "rl", "rr"):
        near(f"{name} {w} peak slip", log["wheels"][w]["peak_slip"], s["max_slip"][w], 1e-12)
        if log["wheels"][w]["abs_cycles"] != s["ecu"]["abs_cycles"][w]:
            errors.append(f"{name} {w}: {log['wheels'][w]['abs_cycles']} ABS cycles, rig sim "
                          f"{s['ecu']['abs_cycles'][w]}")
        if s["ecu"]["abs_active_s"][w] > 0:
            near(f"{name} {w} ABS cycles per second", log["wheels"][w]["abs_cycles_per_s"],
                 s["ecu"]["abs_cycles_per_s"][w], 1e-6)
if errors:
    print("\n".join("FAIL: " + e for e in errors), file=sys.stderr)
    sys.exit(1)
print("rig report agrees with rig sim's summaries (ABS on and off)")
PY
