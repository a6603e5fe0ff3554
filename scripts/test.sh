#!/usr/bin/env bash
# Builds netsketch and runs every test (unit, no-malloc, examples, tools, packaging consumers).
#   scripts/test.sh              optimised build in build/ (asserts stay on in the tests)
#   scripts/test.sh --sanitize   the same under AddressSanitizer + UndefinedBehaviorSanitizer,
#                                in build-sanitize/ (-O1 -g1: line tables for the reports)
# The real data is read from the repository's data/, or from $NETSKETCH_DATA when set.
# Each step's time is printed and kept in <build>/step-times.txt; the slowest translation units
# (from Ninja's log) and tests (from CTest's) follow, so a change can see its own cost
# (docs/ci.md has the breakdown). Ninja is used for a new build directory when installed, and
# ccache when installed (NETSKETCH_CCACHE=0 turns it off).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"

mode=${1:-}
case "$mode" in
  ""|--sanitize) ;;
  *) echo "test.sh: unknown option '$mode' (expected --sanitize or nothing)" >&2; exit 2 ;;
esac
jobs=$(nproc 2>/dev/null || echo 2)
configure=()
if [ "$mode" = "--sanitize" ]; then
  build="$root/build-sanitize"
  flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
  # -O1 -g1: about half the compile time of -O2 -g on these template-heavy files, reports still
  # name file and line. The benchmarks are not built here (they are timed, not checked).
  configure+=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1"
              -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"
              -DNETSKETCH_BUILD_BENCH=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build="$root/build"
  configure+=(-DCMAKE_BUILD_TYPE=Release)
fi
# A build directory keeps the generator it was made with.
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja > /dev/null; then
  configure+=(-G Ninja)
fi
if [ "${NETSKETCH_CCACHE:-1}" != 0 ] && command -v ccache > /dev/null; then
  configure+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths relative to the clone, so another clone hits the same cache; the test executables'
  # precompiled headers are cacheable only with these sloppiness settings.
  export CCACHE_BASEDIR="$root"
  export CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
fi

mkdir -p "$build"
times="$build/step-times.txt"
: > "$times"
# step NAME COMMAND...: runs it, prints and records how long it took.
step() {
  local name=$1 start rc=0
  shift
  start=$(date +%s)
  "$@" || rc=$?
  local took=$(( $(date +%s) - start ))
  printf '%s %ds\n' "$name" "$took" >> "$times"
  echo "test.sh: $name took ${took}s (exit $rc)"
  return "$rc"
}

step configure cmake -S "$root" -B "$build" "${configure[@]}"
step build cmake --build "$build" -j "$jobs"
cd "$build"
set +e
step test ctest --output-on-failure -j "$jobs"
rc=$?
set -e

echo "test.sh: steps: $(tr '\n' ' ' < "$times")"
if [ -f "$build/.ninja_log" ]; then
  echo "test.sh: slowest build steps (wall seconds, with $jobs jobs; .ninja_log):"
  awk -F'\t' 'NR > 1 { printf "%8.1f  %s\n", ($2 - $1) / 1000, $4 }' "$build/.ninja_log" |
    sort -rn | head -n 12
fi
cost="$build/Testing/Temporary/CTestCostData.txt"
if [ -f "$cost" ]; then
  echo "test.sh: slowest tests (seconds, last run; CTestCostData.txt):"
  awk '/^---/ { exit } NF == 3 { printf "%8.1f  %s\n", $3, $1 }' "$cost" | sort -rn | head -n 12
fi
exit "$rc"
