#!/usr/bin/env bash
# test_reports.sh BIN_DIR SOURCE_DIR OUT_DIR PYTHON (see CMakeLists.txt).
set -euo pipefail
bin=$1 src=$2 out=$3 python=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
"$bin/rac" campaign circular-chamfered --insertions 2 --inject saturate@insertion=2,step=2:fz \
  --out "$out/campaign" --plots "$out/campaign/plots" >"$out/table" 2>"$out/log" ||
  { cat "$out/table" "$out/log"; fail "rac campaign exited $?"; }
cat "$out/table"
# Logs on stderr, the table on stdout.
if grep -Eq '^\[[0-9-]+ [0-9:.]+\] \[' "$out/table"; then fail "spdlog lines on stdout"; fi
grep -q '^campaign circular-chamfered' "$out/table" || fail "no table on stdout"
grep -Eq '^ *2 .* sensor_fault' "$out/table" || fail "insertion 2 did not fail on the saturated channel"

"$python" "$src/tests/report/check_reports.py" "$src/docs/report.schema.json" "$out/campaign" ||
  fail "report or traces do not check"
# The schema rejects what it must: a turnaround of 0 instead of null on the simulated clock.
"$python" - "$out/campaign/report.json" "$out/bad.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["clock"] == "sim" and r["alter"]["turnaround_us"] is None, "sim turnaround is not null"
r["alter"]["turnaround_us"] = 0.0
json.dump(r, open(sys.argv[2], "w"))
PY
mkdir -p "$out/bad" && mv "$out/bad.json" "$out/bad/report.json"
if "$python" "$src/tests/report/check_reports.py" "$src/docs/report.schema.json" "$out/bad" >/dev/null; then
  fail "the schema accepted a turnaround of 0.0"
fi

# The plots: relative paths only, the failure marked, re-plotted from the saved report in SI.
for gp in "$out"/campaign/plots/*.gp; do
  if grep -q "'/" "$gp"; then fail "$gp names an absolute path"; fi
done
grep -q 'FAILED: sensor_fault' "$out/campaign/plots/insertion-002.gp" || fail "failure not in the title"
grep -q 'force limit' "$out/campaign/plots/insertion-002.gp" || fail "no force-limit line"
"$bin/rac" plot "$out/campaign/report.json" --out "$out/replot" --units si >"$out/replot.txt" ||
  fail "rac plot exited $?"
cat "$out/replot.txt"
[[ -s $out/replot/insertion-002.png && -s $out/replot/campaign.png ]] || fail "rac plot wrote no PNGs"
grep -q "'|F| \[N\]'" "$out/replot/insertion-002.gp" || fail "--units si did not label N"
"$bin/rac" campaign circular-chamfered --insertions 1 --units si --out "$out/si" >"$out/si.txt" 2>/dev/null ||
  fail "rac campaign --units si"
grep -q 'forces in N' "$out/si.txt" || fail "--units si table does not say N"
echo "PASS (failed insertion's plot: $out/replot/insertion-002.png)"
