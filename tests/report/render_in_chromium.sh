#!/usr/bin/env bash
# The report as a browser sees it: logs of real runs (split-mu ABS on and off, and the ISO
# 3888-1 lane change) -> rig-report -> headless Chromium (Debian's `chromium`). The rendered DOM
# must hold every plot's <svg> and the key-figure table with the values of --json; a screenshot
# must come out. CI runs as root, hence --no-sandbox; every Chromium run has a timeout.
#   render_in_chromium.sh BIN_DIR SOURCE_DIR
# HILRIG_REPORT_KEEP=DIR keeps the report, the DOM and the screenshot there.
set -euo pipefail

bin=${1:?usage: render_in_chromium.sh BIN_DIR SOURCE_DIR}
src=${2:?usage: render_in_chromium.sh BIN_DIR SOURCE_DIR}
fail() { echo "FAIL: $*" >&2; exit 1; }

chromium=$(command -v chromium || true)
[[ -n $chromium ]] || fail "chromium not found (Debian package chromium, listed in debian-packages.txt)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

write_log() {  # scenario ecu out
  "$bin/report_write_test_log" --scenario "$src/rigs/scenarios/$1" --ecu "$2" \
    --source-dir "$src" --out "$work/$3" >/dev/null
}
write_log split_mu_stop_100kmh.toml on split_on.lcm
write_log split_mu_stop_100kmh.toml off split_off.lcm
write_log double_lane_change_iso3888.toml none dlc.lcm

# The command's exit codes.
"$bin/rig-report" --help | grep -q "usage: rig report" || fail "--help"
set +e
"$bin/rig-report" >/dev/null 2>&1; [[ $? -eq 2 ]] || fail "no LOG: expected exit 2"
echo "not a log" >"$work/notes.txt"
msg=$("$bin/rig-report" "$work/notes.txt" -o "$work/x.html" 2>&1); rc=$?
set -e
[[ $rc -eq 1 ]] || fail "a text file: expected exit 1 (got $rc)"
[[ $msg == *"$work/notes.txt: not an LCM log"* ]] || fail "the error does not name the file: $msg"

out=$("$bin/rig-report" "$work/split_on.lcm" "$work/split_off.lcm" "$work/dlc.lcm" \
  -o "$work/report.html" --json "$work/kpis.json" --csv "$work/csv")
plots=$(sed -n 's/.*: 3 log(s), \([0-9]*\) plots$/\1/p' <<<"$out")
[[ -n $plots ]] || fail "no plot count in: $out"
file_svgs=$(grep -o '<svg' "$work/report.html" | wc -l)
[[ $file_svgs -eq $plots ]] || fail "$file_svgs <svg> in the file, $plots plots"
! grep -q 'http' "$work/report.html" || fail "the report names a URL"
! grep -qi '<script' "$work/report.html" || fail "the report has a script"
for f in split_on split_off dlc; do [[ -s $work/csv/$f.csv ]] || fail "no CSV for $f"; done

# Well-formed enough: every element of the file closed in order, every <svg> an XML document.
python3 - "$work/report.html" <<'PY'
import re, sys, xml.etree.ElementTree as ET
from html.parser import HTMLParser
text = open(sys.argv[1], encoding="utf-8").read()
VOID = {"meta", "br", "hr", "img", "input", "link", "wbr"}
class Balance(HTMLParser):
    def __init__(self):
        super().__init__()
        self.stack, self.errors = [], []
    def handle_starttag(self, tag, attrs):
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))
    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1][0] != tag:
            top = self.stack[-1] if self.stack else "nothing"
            self.errors.append(f"</{tag}> at {self.getpos()} closes {top}")
        else:
            self.stack.pop()
b = Balance()
b.feed(text)
errors = b.errors + [f"<{t}> at {pos} not closed" for t, pos in b.stack]
for i, svg in enumerate(re.findall(r"<svg.*?</svg>", text, re.S)):
    try:
        ET.fromstring(svg)
    except ET.ParseError as e:
        errors.append(f"svg {i + 1}: not well-formed XML: {e}")
if errors:
    print("\n".join("FAIL: " + e for e in errors[:20]), file=sys.stderr)
    sys.exit(1)
PY

run_chromium() {
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage \
    --no-first-run --user-data-dir="$work/profile" "$@" 2>"$work/chromium.err"
}
run_chromium --dump-dom "file://$work/report.html" >"$work/dom.html" ||
  { cat "$work/chromium.err" >&2; fail "chromium --dump-dom failed"; }
run_chromium --window-size=1400,4000 --screenshot="$work/report.png" "file://$work/report.html" \
  >/dev/null || { cat "$work/chromium.err" >&2; fail "chromium --screenshot failed"; }

python3 - "$work/dom.html" "$work/kpis.json" "$plots" "$work/report.png" <<'EOF'
import json, sys
from html.parser import HTMLParser

dom_path, json_path, plots, png = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]

class Dom(HTMLParser):
    """Counts rendered elements and collects the text of the key-figure table."""
    def __init__(self):
        super().__init__()
        self.count = {}
        self.in_kpi = 0
        self.kpi_text = []
    def handle_starttag(self, tag, attrs):
        self.count[tag] = self.count.get(tag, 0) + 1
        if tag == "table" and ("id", "kpi-table") in attrs:
            self.in_kpi = 1
        elif self.in_kpi and tag == "table":
            self.in_kpi += 1
    def handle_endtag(self, tag):
        if self.in_kpi and tag == "table":
            self.in_kpi -= 1
    def handle_data(self, data):
        if self.in_kpi:
            self.kpi_text.append(data)

dom = Dom()
dom.feed(open(dom_path, encoding="utf-8").read())
errors = []
if dom.count.get("svg", 0) != plots:
    errors.append(f"{dom.count.get('svg', 0)} <svg> in the rendered DOM, {plots} plots")
if dom.count.get("polyline", 0) < plots - 1:
    errors.append(f"only {dom.count.get('polyline', 0)} polylines rendered")
if dom.count.get("circle", 0) < 20:
    errors.append("the lane change's cones are not in the DOM")
kpi = " ".join(dom.kpi_text)
if not kpi:
    errors.append("no key-figure table in the DOM")
logs = json.load(open(json_path))["logs"]
for log in logs:
    for key, dec in (("stopping_distance_m", 2), ("mfdd_mps2", 2), ("locked_above_15kmh_s", 3)):
        v = log[key]
        if v is None:
            continue
        text = f"{v:.{dec}f}"
        if text not in kpi:
            errors.append(f"{log['label']}: {key} {text} not in the rendered table")
    if log["wheels"]["fl"]["abs_cycles"] is not None:
        c = str(log["wheels"]["fl"]["abs_cycles"])
        if c not in kpi:
            errors.append(f"{log['label']}: ABS cycles {c} not in the rendered table")
    if log["label"] not in kpi:
        errors.append(f"label {log['label']} not in the rendered table")
with open(png, "rb") as f:
    head = f.read(8)
    size = len(head) + len(f.read())
if head != b"\x89PNG\r\n\x1a\n" or size < 20000:
    errors.append(f"screenshot {png}: not a PNG of a rendered page ({size} bytes)")
if errors:
    print("\n".join("FAIL: " + e for e in errors), file=sys.stderr)
    sys.exit(1)
print(f"rendered: {dom.count['svg']} svg, {dom.count.get('polyline', 0)} polylines, "
      f"{len(logs)} logs' figures in the table, screenshot {size} bytes")
EOF

if [[ -n ${HILRIG_REPORT_KEEP:-} ]]; then
  mkdir -p "$HILRIG_REPORT_KEEP"
  cp "$work/report.html" "$work/dom.html" "$work/report.png" "$work/kpis.json" "$HILRIG_REPORT_KEEP/"
fi
echo "report_renders_in_chromium: ok ($plots plots)"
