#!/usr/bin/env bash
# test_install.sh BUILD_DIR SOURCE_DIR: builds the Debian package of BUILD_DIR with CPack,
# checks its file list and conffiles, unpacks it with dpkg -x into a scratch root and runs the
# installed rac (--version, doctor, a one-insertion simulated campaign) from a working
# directory outside the trees; nothing it prints or writes may name the source or build tree.
# Then a DESTDIR install into the prefix /opt/rac finds its own etc/rac, and a CMake project
# links rac::rac_nnc and rac::rac_io_val from the unpacked package. Every failure says what.
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
scratch=$(mktemp -d /tmp/rac-install-test.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

step "cpack -G DEB"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/pkg" >"$scratch/cpack.log" 2>&1 ||
  { cat "$scratch/cpack.log"; fail "cpack failed"; }
deb=$(ls "$scratch"/pkg/rac_*.deb 2>/dev/null | head -1)
[[ -f $deb ]] || { cat "$scratch/cpack.log"; fail "no rac_*.deb in $scratch/pkg"; }
echo "package: $(basename "$deb")"

step "file list"
dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's|^\./|/|' >"$scratch/files"
for f in /usr/bin/rac /usr/bin/rac-console /usr/bin/cellsim /usr/bin/rac-nnc /usr/bin/jr3sim \
  /usr/bin/valsim /usr/bin/rac-latency /etc/rac/rac.toml /etc/rac/campaigns/circular-chamfered.toml \
  /etc/rac/kb/pkb_chamfered.csv /etc/rac/profiles/rac.toml /etc/rac/cell/cell.toml \
  /usr/lib/systemd/system/rac.service /usr/lib/sysusers.d/rac.conf \
  /usr/lib/udev/rules.d/99-rac-serial.rules /etc/security/limits.d/99-rac-limits.conf \
  /usr/share/doc/rac/README.md /usr/lib/cmake/rac/racConfig.cmake \
  /usr/include/rac/nnc/fuzzy_artmap.hpp /usr/include/rac/io/val/frame_codec.hpp; do
  grep -qx "$f" "$scratch/files" || fail "the package lacks $f"
done
if grep -q '/etc/rac/deploy' "$scratch/files"; then fail "deploy files installed as configuration"; fi
dpkg-deb -e "$deb" "$scratch/control"
grep -qx /etc/rac/rac.toml "$scratch/control/conffiles" || fail "/etc/rac/rac.toml is not a conffile"
grep -q '^Depends:.*libspdlog' "$scratch/control/control" || fail "no shared-library Depends"
grep -q 'systemd-sysusers' "$scratch/control/postinst" || fail "postinst creates no rac user"
if grep -v '^ *#' "$scratch/control/postinst" | grep -q 'systemctl.*\(enable\|start\)'; then
  fail "postinst enables or starts the service"
fi

step "dpkg -x, run from $scratch/work"
dpkg -x "$deb" "$scratch/root"
grep -q '^u rac ' "$scratch/root/usr/lib/sysusers.d/rac.conf" || fail "sysusers.d has no rac user"
mkdir -p "$scratch/work"
cd "$scratch/work"
rac="$scratch/root/usr/bin/rac"
"$rac" --version | tee "$scratch/version"
grep -Eq '^rac [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]+' "$scratch/version" ||
  fail "rac --version: $(cat "$scratch/version")"
"$rac" doctor >"$scratch/doctor" || fail "rac doctor exited $?"
grep -q '^preempt_rt:' "$scratch/doctor" || fail "rac doctor printed no preempt_rt line"
"$rac" campaign circular-chamfered --insertions 1 --out "$scratch/out" >"$scratch/campaign" \
  2>"$scratch/campaign.err" || { cat "$scratch/campaign" "$scratch/campaign.err"; fail "campaign"; }
cat "$scratch/campaign"
[[ -f $scratch/out/report.json ]] || fail "no report.json"
python3 "$src/tests/report/check_reports.py" "$src/docs/report.schema.json" "$scratch/out/report.json" ||
  fail "the installed campaign's report.json does not check against docs/report.schema.json"
[[ -f $scratch/out/traces/insertion-001.csv ]] || fail "no trace"
for tree in "$src" "$build"; do
  if grep -rqF "$tree" "$scratch/campaign" "$scratch/campaign.err" "$scratch/doctor" "$scratch/out"; then
    grep -rnF "$tree" "$scratch/campaign" "$scratch/campaign.err" "$scratch/doctor" "$scratch/out" | head -5
    fail "the installed campaign refers to $tree"
  fi
done

step "DESTDIR install into /opt/rac"
DESTDIR="$scratch/destdir" cmake --install "$build" --prefix /opt/rac >"$scratch/install.log" ||
  { cat "$scratch/install.log"; fail "cmake --install"; }
opt="$scratch/destdir/opt/rac"
[[ -f $opt/etc/rac/rac.toml ]] || fail "no $opt/etc/rac/rac.toml"
# Each tool looks for its configuration next to itself: the error names the installed path.
set +e
"$opt/bin/rac" campaign no-such-campaign >"$scratch/nosuch" 2>&1
code=$?
set -e
[[ $code -eq 2 ]] || fail "rac campaign no-such-campaign exited $code, not 2"
grep -qF "$opt/etc/rac/campaigns/no-such-campaign.toml" "$scratch/nosuch" ||
  fail "rac did not look in $opt/etc/rac: $(cat "$scratch/nosuch")"
"$opt/bin/cellsim" probe --parts circular-chamfered --pose 0,0,5,0,0,0 >"$scratch/probe" ||
  fail "installed cellsim found no configuration"

step "find_package(rac) from the unpacked package"
cmake -S "$src/tests/install/consumer" -B "$scratch/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/root/usr" >"$scratch/consumer.log" 2>&1 ||
  { cat "$scratch/consumer.log"; fail "consumer configure"; }
cmake --build "$scratch/consumer" >>"$scratch/consumer.log" 2>&1 ||
  { cat "$scratch/consumer.log"; fail "consumer build"; }
"$scratch/consumer/rac_consumer" || fail "consumer run"
echo "PASS"
