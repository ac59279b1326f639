#!/usr/bin/env bash
# test_calibrate.sh SOURCE BUILD WORK: scripts/calibrate as a user runs it (see CMakeLists.txt).
set -euo pipefail
src=$1 build=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# report FILE [INSERTION ALIGN TOTAL]...: a campaign report that is the thesis's Table 9.2, with
# the given insertions' alignment and total motions replaced.
report() {
  python3 - "$@" <<'PY'
import json, sys
thesis = [("ON", 3, 8, 58), ("ON", 2, 8, 58), ("ON", 0, 4, 54), ("ON", 1, 4, 54),
          ("ON", 1, 6, 56), ("ON", 2, 6, 56), ("ON", 1, 6, 58), ("ON", 1, 6, 56),
          ("ON", 1, 6, 56), ("ON", 1, 14, 64), ("ON", 0, 13, 63), ("ON", 0, 16, 66),
          ("ON", 0, 14, 64), ("ON", 0, 13, 63), ("OFF", 0, 25, 85), ("OFF", 0, 24, 84)]
ins = [{"offset": [-0.8, -0.4, 0] if k < 9 else [-2.5, -2.5, 0], "learning": l, "new_patterns": n,
        "alignment_motions": a, "total_motions": t, "result": "ok", "learnt_motions": []}
       for k, (l, n, a, t) in enumerate(thesis)]
args = sys.argv[2:]
for i in range(0, len(args), 3):
    k = int(args[i]) - 1
    ins[k]["alignment_motions"], ins[k]["total_motions"] = int(args[i + 1]), int(args[i + 2])
json.dump({"profile": "original", "insertions": ins}, open(sys.argv[1], "w"))
PY
}

# The thesis's own table passes every tolerance.
report "$work/thesis.json"
"$src/scripts/calibrate" --table "$work/thesis.json" >"$work/thesis.txt" || fail "the thesis's table does not pass"
grep -q "^PASS: every tolerance of issue #13 holds" "$work/thesis.txt" || fail "no PASS line"

# Insertion 3 at 7 alignment motions (thesis 4: +75 %) and 54 total: one named miss, exit 1.
report "$work/miss.json" 3 7 54
if "$src/scripts/calibrate" --table "$work/miss.json" >"$work/miss.txt"; then fail "a miss passed"; fi
grep -q "^FAIL: 1 miss(es):" "$work/miss.txt" || fail "not one miss: $(grep FAIL "$work/miss.txt")"
grep -q "insertion 3 alignment 7 vs 4" "$work/miss.txt" || fail "the miss is not named"

# The PKB-only pair as quick as the learnt one: the group mean and the ON/OFF ratio are missed.
report "$work/quick.json" 15 13 63 16 12 62
if "$src/scripts/calibrate" --table "$work/quick.json" >"$work/quick.txt"; then fail "quick OFF passed"; fi
grep -q "group (-2.5,-2.5) OFF mean alignment 12.5 vs 24.5" "$work/quick.txt" || fail "group mean not named"
grep -q "ON/OFF ratio 1.12" "$work/quick.txt" || fail "ratio not named: $(grep ratio "$work/quick.txt")"

# Several reports: one line per report, then each tolerance across them, then the verdict.
if "$src/scripts/calibrate" --table "$work/thesis.json" "$work/miss.json" "$work/quick.json" \
    >"$work/seeds.txt"; then fail "three reports with two failing passed"; fi
cat "$work/seeds.txt"
grep -Eq "^ON/OFF alignment ratio +0.57 +0.57 \[0.57-1.12\] +2/3$" "$work/seeds.txt" ||
  fail "no ratio line across the reports"
grep -Eq "^insertions: alignment within 50% +16 +16 \[15-16\] +2/3$" "$work/seeds.txt" ||
  fail "no per-insertion line across the reports"
grep -q "seeds passing: 1/3" "$work/seeds.txt" || fail "no verdict across the reports"

# Bad input: a report that is not the campaign's, and a bad --seeds value.
python3 -c 'import json; json.dump({"insertions": []}, open("'"$work"'/short.json", "w"))'
if "$src/scripts/calibrate" --table "$work/short.json" >"$work/short.txt"; then fail "an empty report passed"; fi
grep -q "0 insertions, the thesis has 16" "$work/short.txt" || fail "no clear error for an empty report"
set +e
"$src/scripts/calibrate" --seeds two 2>"$work/seeds.err"; rc=$?
set -e
[[ $rc == 2 ]] || fail "--seeds two gave exit $rc, not 2"
grep -q "\-\-seeds must be a whole number >= 1, got 'two'" "$work/seeds.err" || fail "no clear --seeds error"

# One real campaign on the simulated cell: the table is printed (the verdict is the cell's).
set +e
"$src/scripts/calibrate" --build "$build" --out "$work/real" >"$work/real.txt"; rc=$?
set -e
[[ $rc == 0 || $rc == 1 ]] || fail "the real campaign could not run (exit $rc): $(tail -3 "$work/real.txt")"
grep -q "^circular chamfered, profile original: ours beside the thesis's Table 9.2" "$work/real.txt" ||
  fail "no table from the real campaign"
[[ $(grep -Ec '^ +[0-9]+ +\(' "$work/real.txt") == 16 ]] || fail "the real table has not 16 insertions"
echo "calibrate: ok"
