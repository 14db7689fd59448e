#!/usr/bin/env bash
# The README's first command's job, `rig demo`: two recorded split-mu stops (ABS on, ABS off),
# their summaries, the report comparing them; the summary says where the files are; ABS on stops
# shorter with no wheel locked above 15 km/h; the report renders in headless Chromium with its
# plots and both runs; the logs export to MCAP.
# (That lcm-logplayer plays a recorded run is logio_logplayer_plays_a_recorded_run.)
# Usage: demo.sh BIN_DIR
set -euo pipefail
BIN=$1
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$(dirname "$0")/../.."   # the source tree, as the README's command runs there
"$BIN/rig" demo -o "$WORK/demo" | tee "$WORK/demo.out" || fail "rig demo"
for f in split_mu_abs_on.lcmlog split_mu_abs_off.lcmlog split_mu_abs_on.json \
         split_mu_abs_off.json report.html report.json; do
  [ -s "$WORK/demo/$f" ] || fail "missing $f"
  grep -q "$f" "$WORK/demo.out" || fail "the summary does not say where $f is"
done
read -r on off < <(sed -n 's/^stopping distance: ABS on \([0-9.]*\) m, ABS off \([0-9.]*\) m$/\1 \2/p' "$WORK/demo.out")
locked=$(sed -n 's/^wheel locked above 15 km\/h: ABS on \([0-9.]*\) s.*/\1/p' "$WORK/demo.out")
echo "ABS on ${on} m (locked ${locked} s), ABS off ${off} m"
awk -v a="$on" -v b="$off" -v l="$locked" 'BEGIN { exit !(a < b && l == 0) }' \
  || fail "ABS on must stop shorter, no wheel locked above 15 km/h"
dom=$(timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom \
  "file://$WORK/demo/report.html" 2>/dev/null) || fail "chromium"
svgs=$(grep -o "<svg" <<<"$dom" | wc -l)
echo "rendered: $svgs SVG plots"
[ "$svgs" -ge 10 ] || fail "the rendered report has $svgs plots"
grep -q "ABS on" <<<"$dom" && grep -q "ABS off" <<<"$dom" || fail "the report lacks a run"
"$BIN/rig" export --mcap "$WORK/demo/split_mu_abs_on.lcmlog" -o "$WORK/on.mcap" > "$WORK/export.out" \
  || { cat "$WORK/export.out"; fail "rig export"; }
[ -s "$WORK/on.mcap" ] || fail "no MCAP"
echo PASS
