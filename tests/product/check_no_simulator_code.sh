#!/bin/bash
# check_no_simulator_code.sh NINJA BUILD_DIR SIMULATOR_SOURCES_FILE PRODUCT_TARGET...
# Fails, naming each one, when building the product targets would compile a simulator source.
set -euo pipefail
ninja=$1 build=$2 simulator_sources=$3
shift 3
commands=$("$ninja" -C "$build" -t commands "$@")
compiles=$(grep -c -- ' -c ' <<<"$commands" || true)
simulators=$(grep -c . "$simulator_sources" || true)
if [ "$compiles" -eq 0 ] || [ "$simulators" -eq 0 ]; then
  echo "nothing to check ($compiles compile commands, $simulators simulator sources): the check would pass on nothing"
  exit 1
fi
status=0
while read -r source; do
  if grep -qF -- "-c $source" <<<"$commands"; then
    echo "a product build compiles simulator source $source"
    status=1
  fi
done <"$simulator_sources"
echo "$compiles compile commands of the product ($*) checked against $simulators simulator sources"
exit $status
