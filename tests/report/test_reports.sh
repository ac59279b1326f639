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
# The saturated channel as the report's fault records give it: the injection, then one
# sensor_fault trip in insertion 2 with its flags in words, injected.
"$python" - "$out/campaign/report.json" <<'PY' || fail "the fault records do not say what happened"
import json, sys
r = json.load(open(sys.argv[1]))
sent = [f for f in r["faults"] if f["kind"] == "fault_injected" and f["cause"] == "saturate"]
trips = [f for f in r["faults"] if f["kind"] == "safety_trip"]
assert len(sent) == 1 and sent[0]["insertion"] == 2, sent
assert len(trips) == 1, trips
t = trips[0]
assert t["cause"] == "sensor_fault" and t["insertion"] == 2 and t["injected"] is True, t
assert "saturated" in t["flags"] and "sensor_fault_latched" in t["flags"], t
assert t["time_s"] >= sent[0]["time_s"] and "safe state" in t["detail"], t
print("fault record:", json.dumps(t))
PY
# The schema rejects what it must: a turnaround of 0 instead of null on the simulated clock;
# the faults as the event log's lines (schema 1).
"$python" - "$out/campaign/report.json" "$out" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[1]))
assert r["clock"] == "sim" and r["alter"]["turnaround_us"] is None, "sim turnaround is not null"
for name, edit in [("turnaround", lambda j: j["alter"].__setitem__("turnaround_us", 0.0)),
                   ("faults", lambda j: j.__setitem__("faults", [f["detail"] for f in j["faults"]]))]:
    j = json.loads(json.dumps(r))
    edit(j)
    os.makedirs(os.path.join(sys.argv[2], "bad-" + name), exist_ok=True)
    json.dump(j, open(os.path.join(sys.argv[2], "bad-" + name, "report.json"), "w"))
PY
for bad in turnaround faults; do
  if "$python" "$src/tests/report/check_reports.py" "$src/docs/report.schema.json" "$out/bad-$bad" >/dev/null; then
    fail "the schema accepted the broken $bad"
  fi
done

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
