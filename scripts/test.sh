#!/usr/bin/env bash
# Builds netsketch and runs every test. Each test executable is compiled once, where it checks
# the most (docs/ci.md has what each part costs):
#   build/           GCC, Release (-O3; tests at -O2 with asserts on): the tools and examples
#                    as users build them, the no-allocation test, the tools' and examples'
#                    tests on the real data, the packaging consumers
#   build-sanitize/  clang++-14 under AddressSanitizer + UndefinedBehaviorSanitizer (-O1 -g1): the
#                    doctest suite (every header, thousands of random problems, the real files)
# Options:
#   scripts/test.sh --sanitize-all   everything (tools, examples, the no-allocation test too)
#                                    under the sanitizers, in build-sanitize-all/ only
#   scripts/test.sh --long           also the tests labelled "long" (the 10^6-frame memory test,
#                                    about a minute here)
# The benchmarks are not tests: scripts/bench.sh builds and runs them (CI builds them too).
# The real data is read from the repository's data/, or from $NETSKETCH_DATA when set.
# Each step's time is printed and kept in <tree>/step-times.txt; the slowest translation units
# (from Ninja's log) and tests (from CTest's) follow, so a change can see its own cost. Ninja is
# used for a new build directory when installed, and ccache when installed (NETSKETCH_CCACHE=0
# turns it off). NETSKETCH_SANITIZE_CXX chooses the sanitizers' compiler (default clang++-14,
# which compiles these files under the sanitizers in about 3/4 of GCC's time, and is a second
# compiler on the code).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
# shellcheck source=lib/tree.sh
source "$root/scripts/lib/tree.sh"

sanitize_all=0
long=0
for arg in "$@"; do
  case "$arg" in
    --sanitize-all) sanitize_all=1 ;;
    --long) long=1 ;;
    *) echo "test.sh: unknown option '$arg' (expected --sanitize-all, --long or nothing)" >&2; exit 2 ;;
  esac
done
# Tests labelled "long" run only when asked.
ctest_select=(-LE long)
if ((long)); then ctest_select=(); fi
jobs=$(nproc 2>/dev/null || echo 2)
sanitize_cxx=${NETSKETCH_SANITIZE_CXX:-clang++-14}
sanitizers="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"

# configure_tree DIR KIND: configures DIR as KIND (release, suite-sanitized, all-sanitized).
configure_tree() {
  local build=$1 kind=$2 args=()
  case "$kind" in
    release)
      # The benchmarks are not tests: scripts/bench.sh builds (and runs) them in build-bench/.
      args+=(-DCMAKE_BUILD_TYPE=Release -DNETSKETCH_TEST_SUITE=OFF -DNETSKETCH_BUILD_BENCH=OFF) ;;
    suite-sanitized|all-sanitized)
      # -O1 -g1: about half the compile time of -O2 -g on these template-heavy files; reports
      # still name file and line. The benchmarks are timed, not checked: not built here.
      args+=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1"
             -DCMAKE_CXX_FLAGS="$sanitizers" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers"
             -DNETSKETCH_BUILD_BENCH=OFF)
      if [ "$kind" = suite-sanitized ]; then
        args+=(-DNETSKETCH_TEST_SUITE=ON -DNETSKETCH_TEST_SUITE_ONLY=ON -DNETSKETCH_BUILD_EXAMPLES=OFF
               -DNETSKETCH_BUILD_C_API=OFF)
      fi
      # A build directory keeps the compiler it was made with.
      if [ ! -f "$build/CMakeCache.txt" ]; then
        command -v "$sanitize_cxx" > /dev/null || {
          echo "test.sh: the sanitizers' compiler '$sanitize_cxx' not found (scripts/install-deps.sh" \
               "installs clang++-14; NETSKETCH_SANITIZE_CXX chooses another)" >&2
          exit 2
        }
        args+=(-DCMAKE_CXX_COMPILER="$sanitize_cxx")
      fi ;;
  esac
  # Asked for explicitly: a missing doctest is then a configure error, not a tree without tests.
  args+=(-DNETSKETCH_BUILD_TESTS=ON)
  tree_common_args "$build" "$root"
  mkdir -p "$build"
  cmake -S "$root" -B "$build" "${args[@]}"
}

# step TREE NAME COMMAND...: runs it, prints and records (in TREE/step-times.txt) its time.
step() {
  local tree=$1 name=$2 start rc=0
  shift 2
  start=$(date +%s)
  "$@" || rc=$?
  local took=$(( $(date +%s) - start ))
  printf '%s %ds\n' "$name" "$took" >> "$tree/step-times.txt"
  echo "test.sh: $(basename "$tree"): $name took ${took}s (exit $rc)"
  return "$rc"
}

# report TREE: its steps, its slowest build steps and slowest tests.
report() {
  local tree=$1
  echo "test.sh: $(basename "$tree"): steps: $(tr '\n' ' ' < "$tree/step-times.txt")"
  if [ -f "$tree/.ninja_log" ]; then
    echo "test.sh: $(basename "$tree"): slowest build steps (wall seconds, with $jobs jobs; .ninja_log):"
    # The log keeps every build's entries: the last one per output is this build's.
    awk -F'\t' 'NR > 1 { took[$4] = ($2 - $1) / 1000 } END { for (o in took) printf "%8.1f  %s\n", took[o], o }' \
      "$tree/.ninja_log" | sort -rn | head -n 12
  fi
  local cost="$tree/Testing/Temporary/CTestCostData.txt"
  if [ -f "$cost" ]; then
    echo "test.sh: $(basename "$tree"): slowest tests (seconds, last run; CTestCostData.txt):"
    # Lines are "NAME RUNS SECONDS"; doctest's test names contain spaces.
    awk '/^---/ { exit } NF >= 3 { t = $NF; $NF = ""; $(NF - 1) = ""; printf "%8.1f  %s\n", t, $0 }' \
      "$cost" | sort -rn | head -n 12
  fi
}

if ((sanitize_all)); then
  trees=("$root/build-sanitize-all:all-sanitized")
else
  trees=("$root/build:release" "$root/build-sanitize:suite-sanitized")
fi
for t in "${trees[@]}"; do
  mkdir -p "${t%:*}"
  : > "${t%:*}/step-times.txt"
done
# Build every tree before any test runs: a compile error anywhere stops the run early. One tree
# at a time: building them side by side (4 compiles on 2 cores) was slower (docs/ci.md).
for t in "${trees[@]}"; do
  tree=${t%:*} kind=${t##*:}
  step "$tree" configure configure_tree "$tree" "$kind"
  step "$tree" build cmake --build "$tree" -j "$jobs"
done
rc=0
for t in "${trees[@]}"; do
  tree=${t%:*} kind=${t##*:}
  if [ "$kind" != release ]; then
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  fi
  (cd "$tree" && step "$tree" test ctest --output-on-failure --no-tests=error -j "$jobs" "${ctest_select[@]}") || rc=1
done
for t in "${trees[@]}"; do report "${t%:*}"; done
exit "$rc"
