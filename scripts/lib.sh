# Shared by the scripts: configure and build one build folder.
# Ninja and ccache are used when present (scripts/setup installs both): a rebuild of an
# unchanged tree, or a fresh clone in the same directory, then costs seconds. (CMake's unity
# files #include the sources by absolute path, so a clone in another directory misses the
# cache; RAC_UNITY=OFF shares it between clones at the price of the slower cold build.)
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$RAC_ROOT}  # relative paths on the command line
  # What ccache needs to cache compiles that use a precompiled header (ccache(1), "PRECOMPILED
  # HEADERS"; cmake/RacPrecompiledHeaders.cmake): the .gch is newer than the compile that uses it.
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
  RAC_LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
else
  RAC_LAUNCHER=()
fi
if command -v ninja >/dev/null 2>&1; then RAC_GENERATOR=(-G Ninja); else RAC_GENERATOR=(); fi
# Unity builds: each target's sources compiled eight to a translation unit, so Eigen, toml++,
# CLI11 and GoogleTest are parsed once per eight files, not once per file (a clean Release
# build on the 2-core machine: 692 s without, 471 s with). RAC_UNITY=OFF builds file by file
# (what clang-tidy and an include-what-you-use check want; add RAC_PCH=OFF to leave out the
# precompiled headers too, so that each file compiles with only what it includes).
RAC_UNITY_ARGS=(-DCMAKE_UNITY_BUILD="${RAC_UNITY:-ON}" -DCMAKE_UNITY_BUILD_BATCH_SIZE=8
                -DRAC_PCH="${RAC_PCH:-ON}")

# configured_otherwise CACHE: the CMakeCache.txt names another generator than ours, or another
# C++ compiler than CXX (CMake keeps the first compiler it found).
configured_otherwise() {
  local cache=$1
  if ((${#RAC_GENERATOR[@]})) && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$cache"; then
    return 0
  fi
  ! grep -qx "CMAKE_CXX_COMPILER:[A-Z]*=$(command -v "${CXX:-c++}")" "$cache"
}

# rac_configure DIR [cmake args...]: configures DIR (log in DIR.configure.log). A folder
# configured earlier with another generator or compiler is configured anew.
rac_configure() {
  local dir=$1 cache
  shift
  cache="$RAC_ROOT/$dir/CMakeCache.txt"
  if [[ -f $cache ]] && configured_otherwise "$cache"; then rm -rf "${RAC_ROOT:?}/$dir"; fi
  cmake -S "$RAC_ROOT" -B "$RAC_ROOT/$dir" "${RAC_GENERATOR[@]}" "${RAC_LAUNCHER[@]}" \
    "${RAC_UNITY_ARGS[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >"$RAC_ROOT/$dir.configure.log" 2>&1 ||
    { cat "$RAC_ROOT/$dir.configure.log"; return 1; }
}

# rac_build DIR [cmake args...] [-- targets...]: configures and builds DIR (all targets, or
# only the ones after --).
rac_build() {
  local dir=$1 args=() targets=()
  shift
  while (($#)); do
    if [[ $1 == -- ]]; then shift; targets=("$@"); break; fi
    args+=("$1"); shift
  done
  rac_configure "$dir" "${args[@]}"
  if ((${#targets[@]})); then
    cmake --build "$RAC_ROOT/$dir" -j"$(nproc)" --target "${targets[@]}"
  else
    cmake --build "$RAC_ROOT/$dir" -j"$(nproc)"
  fi
}
