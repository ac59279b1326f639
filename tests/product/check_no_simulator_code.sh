#!/bin/bash
# check_no_simulator_code.sh NINJA BUILD_DIR SIMULATOR_SOURCES_FILE PRODUCT_TARGET...
# Fails, naming each one, when building the product targets would compile a simulator source.
# In a unity build a compile command names CMake's Unity/unity_N_<lang>.<ext> file, which
# #includes the target's sources: those includes are what it compiles.
set -euo pipefail
ninja=$1 build=$2 simulator_sources=$3
shift 3
commands=$("$ninja" -C "$build" -t commands "$@")
compiled=$(grep -o -- ' -c [^ ]*' <<<"$commands" | sed 's/^ -c //' || true)
expanded=$(while read -r file; do
  [ -n "$file" ] || continue
  case $file in
    */Unity/unity_*) sed -n 's/^#include "\(.*\)"$/\1/p' "$file" ;;
    *) echo "$file" ;;
  esac
done <<<"$compiled")
compiles=$(grep -c . <<<"$expanded" || true)
simulators=$(grep -c . "$simulator_sources" || true)
if [ "$compiles" -eq 0 ] || [ "$simulators" -eq 0 ]; then
  echo "nothing to check ($compiles compiled sources, $simulators simulator sources): the check would pass on nothing"
  exit 1
fi
status=0
while read -r source; do
  if grep -qxF -- "$source" <<<"$expanded"; then
    echo "a product build compiles simulator source $source"
    status=1
  fi
done <"$simulator_sources"
echo "$compiles compiled sources of the product ($*) checked against $simulators simulator sources"
exit $status
