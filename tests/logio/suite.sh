#!/usr/bin/env bash
# rig regress --suite rigs/regression: every case passes its criteria, each run twice
# byte-identically, in parallel; the JUnit XML parses and counts them (Python's XML parser as the
# independent reader); a case with a criterion it cannot meet fails with its file and line, and
# the exit status says so.
# Usage: suite.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$BIN/rig" regress --suite "$SRC/rigs/regression" --jobs 2 --junit "$WORK/junit.xml" \
  --out "$WORK/logs" | tee "$WORK/suite.out" || fail "the shipped regression suite failed"
n=$(ls "$SRC"/rigs/regression/*.toml | wc -l)
python3 - "$WORK/junit.xml" "$n" <<'PY' || fail "JUnit XML"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
suite = root.find("testsuite")
cases = suite.findall("testcase")
assert len(cases) == int(sys.argv[2]), (len(cases), sys.argv[2])
assert suite.get("failures") == "0" and suite.get("errors") == "0", suite.attrib
for c in cases:
    assert c.find("failure") is None, c.get("name")
    assert "deterministic: yes" in c.find("system-out").text, c.get("name")
print(f"JUnit: {len(cases)} test cases, no failure, each deterministic")
PY
[ "$(ls "$WORK"/logs/*.lcmlog | wc -l)" -eq "$n" ] || fail "one log per case expected"
mkdir -p "$WORK/bad"
cp "$SRC/rigs/regression/straight_stop_dry_100kmh.toml" "$WORK/bad/"
sed -i 's|^scenario = "../scenarios/|scenario = "'"$SRC"'/rigs/scenarios/|' "$WORK/bad/straight_stop_dry_100kmh.toml"
sed -i 's|^stopping_distance_m = { max = 86.9,|stopping_distance_m = { max = 30.0,|' "$WORK/bad/straight_stop_dry_100kmh.toml"
set +e
"$BIN/rig" regress --suite "$WORK/bad" --junit "$WORK/bad.xml" > "$WORK/bad.out"
rc=$?
set -e
cat "$WORK/bad.out"
[ "$rc" -eq 1 ] || fail "a failing case exited $rc"
python3 - "$WORK/bad.xml" <<'PY' || fail "the failure is not in the JUnit XML"
import sys, xml.etree.ElementTree as ET
c = ET.parse(sys.argv[1]).getroot().find("testsuite").find("testcase")
f = c.find("failure")
assert f is not None and "stopping_distance_m" in f.get("message") and ".toml:" in f.get("message"), f.attrib
print("JUnit failure:", f.get("message"))
PY
echo PASS
