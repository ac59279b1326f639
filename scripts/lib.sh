# Shared by the scripts: configure and build one build folder.
# rac_build DIR [cmake args...]
rac_build() {
  local dir=$1
  shift
  cmake -S "$RAC_ROOT" -B "$RAC_ROOT/$dir" -DCMAKE_BUILD_TYPE=Release "$@" >"$RAC_ROOT/$dir.configure.log" 2>&1 ||
    { cat "$RAC_ROOT/$dir.configure.log"; return 1; }
  cmake --build "$RAC_ROOT/$dir" -j"$(nproc)"
}
