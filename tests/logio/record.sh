#!/usr/bin/env bash
# `rig record` beside a 5 s realtime run: the log begins with HILRIG_LOG_META naming the rig and
# scenario files, then one vehicle state per frame with none dropped (lcm_probe log-check);
# a second recorder killed with SIGKILL halfway leaves a log that reads up to its last whole
# event and holds the states up to within the sync interval (0.2 s) of the kill.
source "$(dirname "$0")/../core/common.sh"
"$RIG" record --rig "$RIGS/base.toml" --scenario "$SCEN/skid_pad_40m.toml" -o "$WORK/rec.lcmlog" \
  > "$WORK/rec.out" 2>&1 &
REC=$!; BG+=("$REC")
"$RIG" record --rig "$RIGS/base.toml" --sync-interval 0.2 -o "$WORK/killed.lcmlog" \
  > "$WORK/killed.out" 2>&1 &
KILLED=$!; BG+=("$KILLED")
sleep 1
"$RIG" sim --rig "$RIGS/base.toml" --scenario "$SCEN/skid_pad_40m.toml" --mode realtime \
  --duration 5 > "$WORK/sim.out" &
SIM=$!; BG+=("$SIM")
sleep 2.5
kill -KILL "$KILLED"; wait "$KILLED" 2>/dev/null || true
killed_at=$(date +%s%6N)
wait "$SIM" || { cat "$WORK/sim.out"; fail "sim"; }
sleep 0.5
kill -TERM "$REC"
wait "$REC" || { cat "$WORK/rec.out"; fail "rig record reported drops or failed"; }
cat "$WORK/rec.out"
"$PROBE" log-check "$WORK/rec.lcmlog" | tee "$WORK/check.out" || fail "log check"
grep -q "vehicle states 5000, frames 0..4999, gaps 0" "$WORK/check.out" \
  || fail "not one state per frame"
"$HILRIG_BIN/bus_log" "$WORK/rec.lcmlog" > /dev/null || fail "the log does not decode"
"$HILRIG_BIN/log_meta_dump" "$WORK/rec.lcmlog" > "$WORK/meta.txt" || fail "no metadata first"
cat "$WORK/meta.txt"
grep -q "^first channel HILRIG_LOG_META" "$WORK/meta.txt" || fail "metadata is not the first event"
grep -q "^file rig .*base.toml" "$WORK/meta.txt" || fail "the rig file is not in the metadata"
grep -q "^file scenario .*skid_pad_40m.toml" "$WORK/meta.txt" || fail "no scenario file"
grep -q "^type hilrig.vehicle_state_t " "$WORK/meta.txt" || fail "no vehicle_state_t type"
# The killed recorder: whole events only, and the last state within the sync interval (plus
# the scheduling margin of a loaded machine) of the kill.
"$HILRIG_BIN/log_meta_dump" "$WORK/killed.lcmlog" > "$WORK/killed_meta.txt" || fail "killed log unreadable"
last=$(grep "^last state utime" "$WORK/killed_meta.txt" | awk '{print $4}')
[ -n "$last" ] || fail "the killed log holds no state"
lost_ms=$(( (killed_at - last) / 1000 ))
echo "killed recorder: last state on disk ${lost_ms} ms before the kill (sync interval 200 ms); $(grep '^trailing' "$WORK/killed_meta.txt")"
[ "$lost_ms" -le 700 ] || fail "lost more than the sync interval allows"
# rig sim --record in real time records the run's own LCM traffic, metadata first.
"$RIG" sim --rig "$RIGS/base.toml" --scenario "$SCEN/skid_pad_40m.toml" --mode realtime \
  --duration 2 --record "$WORK/sim_rec.lcmlog" > "$WORK/sim_rec.out" \
  || { cat "$WORK/sim_rec.out"; fail "rig sim --mode realtime --record"; }
grep "rig record:" "$WORK/sim_rec.out"
"$PROBE" log-check "$WORK/sim_rec.lcmlog" | tee "$WORK/sim_check.out" || fail "log check"
grep -q "vehicle states 2000, frames 0..1999, gaps 0" "$WORK/sim_check.out" \
  || fail "rig sim --record: not one state per frame"
"$HILRIG_BIN/log_meta_dump" "$WORK/sim_rec.lcmlog" | grep -q "^first channel HILRIG_LOG_META" \
  || fail "rig sim --record: metadata is not first"
echo PASS
