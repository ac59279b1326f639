#!/usr/bin/env bash
# test_ablate.sh SOURCE BUILD WORK: scripts/ablate end to end (see CMakeLists.txt).
set -euo pipefail
src=$1 build=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# An unknown rule is refused by name, exit 2, before anything runs.
if "$src/scripts/ablate" --build "$build" --out "$work/unknown" --only no_such_rule circular-chamfered \
    2>"$work/unknown.err"; then fail "an unknown rule was accepted"; fi
grep -q "unknown rule 'no_such_rule'" "$work/unknown.err" || fail "no clear error: $(cat "$work/unknown.err")"
[[ ! -d $work/unknown/whole ]] || fail "a campaign ran for a refused rule"

# A profile whose rule is already off: the edit changes nothing, and that is an error, not an
# ablation that quietly measures the whole profile twice.
cp -r "$src/config" "$work/config-off"
sed -i 's/^twist_after_lift = true/twist_after_lift = false/' "$work/config-off/profiles/rac.toml"
if "$src/scripts/ablate" --build "$build" --out "$work/noop" --config-dir "$work/config-off" \
    --only twist_after_lift circular-chamfered 2>"$work/noop.err"; then
  fail "an edit that changed nothing was accepted"
fi
grep -q "rule twist_after_lift: the edit .* changed nothing" "$work/noop.err" ||
  fail "no clear error: $(cat "$work/noop.err")"

# One short run: the table has the whole profile and the rule off, each with 1 insertion's figures.
"$src/scripts/ablate" --build "$build" --out "$work/run" --only exploration --insertions 1 \
  --jobs 2 circular-chamfered >"$work/run.txt"
cat "$work/run.txt"
grep -Eq '^whole +[01]/1 ' "$work/run.txt" || fail "no line for the whole profile"
grep -Eq '^exploration +[01]/1 .*no spiral search' "$work/run.txt" || fail "no line for the rule off"
grep -q '^enabled = false' <(sed -n '/^\[exploration\]/,$p' "$work/run/exploration/config/profiles/rac.toml") ||
  fail "the variant's profile does not have exploration off"
grep -q '^enabled = true' <(sed -n '/^\[exploration\]/,$p' "$work/run/whole/config/profiles/rac.toml") ||
  fail "the whole profile was edited"
echo "ablate: ok"
