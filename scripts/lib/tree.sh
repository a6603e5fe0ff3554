# Sourced by scripts/test.sh and scripts/bench.sh: what every build tree they configure gets.
# tree_common_args BUILD ROOT: appends to the caller's array `args` Ninja (for a new build
# directory, when installed: it schedules the two cores better than Make and keeps .ninja_log)
# and ccache (when installed, unless NETSKETCH_CCACHE=0).
tree_common_args() {
  local build=$1 root=$2
  # A build directory keeps the generator it was made with.
  if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja > /dev/null; then
    args+=(-G Ninja)
  fi
  if [ "${NETSKETCH_CCACHE:-1}" != 0 ] && command -v ccache > /dev/null; then
    args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    # Paths relative to the clone, so another clone hits the same cache; the test executables'
    # precompiled headers are cacheable only with these sloppiness settings.
    export CCACHE_BASEDIR="$root"
    export CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
  fi
}
