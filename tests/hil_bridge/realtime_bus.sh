#!/usr/bin/env bash
# sim + bridge + mock ECU in real time on vcan0, with Debian's can-utils and lcm-logger as the
# peers a test engineer would use. One drive (light braking from 100 km/h), four checks:
#  1. candump sees WHEEL_SPEEDS (0x1A0) and BRAKE_DEMAND (0x1A4) at the DBC's cycle (5 ms,
#     10 ms: median within 10 %, and at least 90 % of the frames the window should hold), with
#     checksums and consecutive counters (rig can decode);
#  2. cangen floods the bus (id 0x7FF, as fast as it can for 3 s): the bridge's bus statistics (HILRIG_CAN_STATS_VCAN0) show the load
#     and frame rate rise, and the ECU's pressures stay valid through it;
#  3. the ECU goes silent (SIGSTOP) for 1 s: the bridge reports ecu_timeout and publishes the
#     pressures invalid after the mapping's 50 ms timeout, the core falls back to base brakes,
#     and both take the ECU back when its frames return (SIGCONT);
#  4. with the ECU stopped, canplayer injects ABS_PRESSURES frames made by `rig can encode`:
#     the valid ones are decoded and published (50 bar front left), and a wrong checksum, a
#     repeated counter and a 7-byte frame are each rejected and counted.
# Timing margins are for a software-emulated VM; the measured figures are printed.
# Usage: realtime_bus.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
RIGF="$SRC/tests/hil_bridge/rigs/vcan_realtime.toml"
SCEN="$SRC/tests/hil_bridge/scenarios/light_brake_100kmh.toml"
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
WORK=$(mktemp -d)
PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]:-}"; do
    [ -n "$p" ] || continue
    kill -CONT "$p" 2>/dev/null || true
    kill "$p" 2>/dev/null || true
  done
  wait 2>/dev/null || true
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$WORK"/*.out; do echo "--- $f" >&2; tail -20 "$f" >&2; done
  exit 1
}
ms() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", (b - a) / 1000 }'; }  # us -> ms

lcm-logger --lcm-url="$URL" -f "$WORK/run.lcmlog" > "$WORK/logger.out" 2>&1 &
LOGGER=$!; PIDS+=("$LOGGER")
"$BIN/rig" ecu --rig "$RIGF" --seconds 300 > "$WORK/ecu.out" 2>&1 &
ECU=$!; PIDS+=("$ECU")
"$BIN/rig" bridge --rig "$RIGF" --stats-period 0.5 --seconds 300 > "$WORK/bridge.out" 2>&1 &
BRIDGE=$!; PIDS+=("$BRIDGE")
sleep 1
"$BIN/rig" sim --rig "$RIGF" --scenario "$SCEN" --mode realtime --duration 120 \
  > "$WORK/sim.out" 2>&1 &
SIM=$!; PIDS+=("$SIM")
sleep 2

# 1. The cycle on the wire.
timeout 3 candump -L vcan0,1A0:7FF,1A4:7FF > "$WORK/candump.log" || true
for spec in "1A0 5" "1A4 10"; do
  set -- $spec
  { grep " $1#" "$WORK/candump.log" || true; } | tr -d '()' \
    | awk '{ t = $1 * 1000; if (n++) print t - last; last = t }' | sort -n > "$WORK/periods_$1"
  span=$({ grep " $1#" "$WORK/candump.log" || true; } | tr -d '()' \
    | awk 'NR == 1 { a = $1 } { b = $1 } END { printf "%.1f", (b - a) * 1000 }')
  awk -v id="$1" -v cyc="$2" -v span="$span" '
    { d[++m] = $1 }
    END {
      if (m < 10) { print "candump " id ": only " m + 1 " frames"; exit 1 }
      med = d[int((m + 1) / 2)]; p90 = d[int(m * 0.9)]; expect = span / cyc
      printf "candump %s: %d frames in %.0f ms, median period %.2f ms (DBC %d ms), p90 %.2f ms\n",
        id, m + 1, span, med, cyc, p90
      if (med < 0.9 * cyc || med > 1.1 * cyc) { print "median off the cycle"; exit 1 }
      if (m < 0.9 * expect) { print "fewer frames than the cycle gives"; exit 1 }
    }' "$WORK/periods_$1" || fail "cycle of $1"
done
"$BIN/rig" can decode --rig "$RIGF" "$WORK/candump.log" > "$WORK/decoded.txt" \
  || fail "rig can decode"
grep -c "checksum=ok" "$WORK/decoded.txt" > /dev/null || fail "no decoded frame"
! grep -q "checksum=BAD" "$WORK/decoded.txt" || fail "a frame on the wire has a bad checksum"
awk '$2 == "WHEEL_SPEEDS" { c = $NF; sub("counter=", "", c);
       if (n++ && c != (last + 1) % 16) bad++; last = c }
     END { printf "WHEEL_SPEEDS counters: %d frames, %d out of sequence\n", n, bad; exit bad > 0 }' \
  "$WORK/decoded.txt" || fail "counter sequence on the wire"
sleep 0.5

# 2. Flood.
timeout 3 cangen vcan0 -g 0 -I 7FF -L 8 -D i > /dev/null 2>&1 || true
sleep 1

# 3. Silent ECU.
date +%s%6N > "$WORK/stop_at"
kill -STOP "$ECU"
sleep 1
kill -CONT "$ECU"
date +%s%6N > "$WORK/cont_at"
sleep 1.5

# 4. Injection with the ECU stopped (its pressures time out first).
kill -STOP "$ECU"
sleep 0.3
enc() { "$BIN/rig" can encode --rig "$RIGF" ABS_PRESSURES WheelCylPressure_FL=50 \
          WheelCylPressure_FR=40 WheelCylPressure_RL=20 WheelCylPressure_RR=20 --counter "$1"; }
f0=$(enc 0); f1=$(enc 1); f2=$(enc 2); f3=$(enc 3); f4=$(enc 4)
badsum="${f4%?}$(printf '%X' $(( (0x${f4: -1} + 1) % 16 )))"   # last CRC nibble changed
short="220#$(echo "${f4#*#}" | cut -c1-14)"  # 7 bytes
{
  t=100.000000
  for f in "$f0" "$f1" "$f2" "$f3" "$badsum" "$f3" "$short" "$f4"; do
    echo "($t) vcan0 $f"
    t=$(awk -v t="$t" 'BEGIN { printf "%.6f", t + 0.005 }')
  done
} > "$WORK/inject.log"
cat "$WORK/inject.log"
date +%s%6N > "$WORK/inject_at"
canplayer -I "$WORK/inject.log" || fail "canplayer"
sleep 1
kill -CONT "$ECU"

kill -TERM "$SIM" 2>/dev/null || true
wait "$SIM" || true
sleep 0.5
kill -TERM "$BRIDGE" "$ECU" 2>/dev/null || true
wait "$BRIDGE" || true
wait "$ECU" || true
sleep 0.3
kill -INT "$LOGGER"; wait "$LOGGER" || true
cat "$WORK/sim.out" "$WORK/bridge.out" "$WORK/ecu.out"
"$BIN/bus_log" "$WORK/run.lcmlog" > "$WORK/log.txt" || fail "bus_log"
echo "log: $(wc -l < "$WORK/log.txt") lines; events:"
grep "^EVENT" "$WORK/log.txt" | grep -v can_bus_state | head -40
echo "marks: stop $(cat "$WORK/stop_at") cont $(cat "$WORK/cont_at") inject $(cat "$WORK/inject_at")"

# 2. Flood: the flood's span from its own frames in the log (RAW 7FF), then the stats windows
# (0.5 s each, stamped at their end) wholly inside it against those before it.
awk '
  NR == FNR { if ($1 == "RAW" && $3 == "7FF") { if (!fa) fa = $2; fb = $2 } next }
  $1 == "STATS" && $2 < fa - 100000 && $2 > fa - 2500000 { base_load += $3; base_fps += $4; nb++ }
  $1 == "STATS" && $2 - 500000 > fa && $2 <= fb { fl_load += $3; fl_fps += $4; nf++ }
  $1 == "ECU" && $2 > fa && $2 <= fb { ecu++; if ($3 == 0 || $3 == 1) ok++ }
  END {
    if (!fa) { print "flood: no cangen frame reached the bridge"; exit 1 }
    if (!nb || !nf) { print "flood: no stats windows (before " nb ", during " nf ")"; exit 1 }
    printf "flood: %.1f s of cangen frames; load %.1f %% -> %.1f %%, %.0f -> %.0f frames/s; ECU messages during it %d, valid %d\n",
      (fb - fa) / 1e6, base_load / nb, fl_load / nf, base_fps / nb, fl_fps / nf, ecu, ok
    if (fl_fps / nf < 1.5 * base_fps / nb || fl_load / nf < 1.5 * base_load / nb) exit 1
    if (ecu < 10 || ok < 0.8 * ecu) exit 1
  }' "$WORK/log.txt" "$WORK/log.txt" || fail "bus statistics under the cangen flood"

# 3. Silent ECU: last pressure frame before the stop, the bridge's report, the core's fallback,
# the first frame after SIGCONT, the core taking it back.
# The gap is found in the log itself (the first pause of more than 0.5 s in the ECU's pressure
# frames after the stop mark): the marks of `date` lag in the loaded VM.
awk -v stop="$(cat "$WORK/stop_at")" '
  NR == FNR { if ($1 == "RAW" && $3 == "220" && $2 > stop - 500000 && !back_rx) {
                if (prev && $2 - prev > 500000) { last_rx = prev; back_rx = $2 }
                prev = $2
              }
              next }
  $1 == "EVENT" && $4 == "ecu_timeout" && last_rx && $2 > last_rx && !timeout_ev { timeout_ev = $2 }
  $1 == "ECU" && last_rx && $2 > last_rx && $4 == "0000" && !off { off = $2 }
  $1 == "STATE" && last_rx && $2 > last_rx && $5 == 0 && !fallback { fallback = $2 }
  $1 == "STATE" && back_rx && $2 > back_rx && $5 == 1 && !recovered { recovered = $2 }
  $1 == "EVENT" && $4 == "ecu_fresh" && $3 == "hil_bridge" && back_rx && $2 >= back_rx && !fresh_ev { fresh_ev = $2 }
  $1 == "EVENT" && $3 == "sim_core" && $4 == "ecu_stale" && last_rx && $2 > last_rx && (!back_rx || $2 < back_rx) { core_stale++ }
  END {
    if (!last_rx || !timeout_ev || !off || !fallback || !back_rx || !recovered || !fresh_ev) {
      print "silent ECU: missing", last_rx, timeout_ev, off, fallback, back_rx, recovered, fresh_ev
      exit 1
    }
    printf "silent ECU: %.0f ms without pressure frames; after the last one: bridge ecu_timeout %.1f ms, pressures invalid on LCM %.1f ms, core on base brakes %.1f ms (timeout 50 ms); core ecu_stale events %d\n",
      (back_rx - last_rx) / 1000, (timeout_ev - last_rx) / 1000, (off - last_rx) / 1000,
      (fallback - last_rx) / 1000, core_stale
    printf "silent ECU: after the first frame back: core uses the ECU again %.1f ms, bridge ecu_fresh %.1f ms\n",
      (recovered - back_rx) / 1000, (fresh_ev - back_rx) / 1000
    if (timeout_ev - last_rx < 45000 || timeout_ev - last_rx > 150000) exit 1
    if (fallback - last_rx > 250000) exit 1
    if (recovered - back_rx > 250000 || fresh_ev - back_rx > 250000) exit 1
    if (core_stale != 1) { print "the core should say ecu_stale once per silence"; exit 1 }
  }' "$WORK/log.txt" "$WORK/log.txt" || fail "silent ECU fallback and recovery"

# 4. Injection: the decoded pressures, and the rejections by kind.
awk -v at="$(cat "$WORK/inject_at")" '
  $1 == "STATS" && $2 < at { b_rx = $7; b_len = $9; b_sum = $10; b_cnt = $11 }
  $1 == "STATS" && $2 > at + 300000 && !seen { seen = 1; a_rx = $7; a_len = $9; a_sum = $10; a_cnt = $11 }
  $1 == "ECU" && $2 > at && $6 == "50.00" && $7 == "40.00" && substr($4, 1, 1) == "1" { got++ }
  END {
    printf "injection: accepted %d frames (5 valid sent), %d ECU messages with the injected 50/40 bar; rejected length %d, checksum %d, counter %d\n",
      a_rx - b_rx, got, a_len - b_len, a_sum - b_sum, a_cnt - b_cnt
    if (!seen || a_rx - b_rx != 5 || got < 1) exit 1
    if (a_len - b_len != 1 || a_sum - b_sum != 1 || a_cnt - b_cnt != 1) exit 1
  }' "$WORK/log.txt" || fail "injected frames"
echo "PASS"
