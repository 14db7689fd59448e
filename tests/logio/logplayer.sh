#!/usr/bin/env bash
# A run recorded by `rig sim --record` plays in Debian's lcm-logplayer: lcm-logger, recording
# what the player publishes (udpm on loopback, in this test's own network namespace, ttl=0),
# gets every vehicle state and the metadata with the same payloads (count and FNV-1a digest).
source "$(dirname "$0")/../core/common.sh"
"$RIG" sim --scenario "$SCEN/split_mu_stop_100kmh.toml" --abs on --record "$WORK/run.lcmlog" \
  > "$WORK/sim.out" || { cat "$WORK/sim.out"; fail "rig sim --record"; }
grep "^log:" "$WORK/sim.out"
start_logger "$WORK/played.lcmlog"
lcm-logplayer --lcm-url="$URL" "$WORK/run.lcmlog" > "$WORK/player.out" 2>&1 \
  || { cat "$WORK/player.out"; fail "lcm-logplayer"; }
stop_logger
for ch in HILRIG_LOG_META HILRIG_VEHICLE_STATE HILRIG_ABS_STATE HILRIG_ECU_BRAKE; do
  a=$("$PROBE" log-digest "$WORK/run.lcmlog" "$ch")
  b=$("$PROBE" log-digest "$WORK/played.lcmlog" "$ch")
  echo "$ch: recorded $a, played $b"
  [ "$a" = "$b" ] || fail "$ch differs after lcm-logplayer"
  set -- $a
  [ "$2" -gt 0 ] || fail "$ch: nothing recorded"
done
echo PASS
