# Shared by the scripts that run several jobs at once (calibrate, ablate, fuzz): at most J of
# them at a time, the oldest waited for first, and whether any failed.
#   pool_run J CMD...   runs CMD in the background, after waiting for the oldest while J run
#   pool_wait           waits for the rest; returns 1 when any job pool_run started failed
RAC_POOL_PIDS=()
RAC_POOL_FAILED=0

pool_run() {
  local limit=$1
  shift
  "$@" &
  RAC_POOL_PIDS+=($!)
  if ((${#RAC_POOL_PIDS[@]} >= limit)); then
    wait "${RAC_POOL_PIDS[0]}" || RAC_POOL_FAILED=1
    RAC_POOL_PIDS=("${RAC_POOL_PIDS[@]:1}")
  fi
}

pool_wait() {
  local p
  for p in "${RAC_POOL_PIDS[@]}"; do wait "$p" || RAC_POOL_FAILED=1; done
  RAC_POOL_PIDS=()
  return "$RAC_POOL_FAILED"
}
