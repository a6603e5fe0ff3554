#!/usr/bin/env bash
# Builds netsketch and runs every test (unit, no-malloc, examples, packaging consumers).
#   scripts/test.sh              optimised build in build/ (asserts stay on in the tests)
#   scripts/test.sh --sanitize   the same under AddressSanitizer + UndefinedBehaviorSanitizer,
#                                in build-sanitize/
# The real data is read from the repository's data/, or from $NETSKETCH_DATA when set.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"

mode=${1:-}
jobs=$(nproc 2>/dev/null || echo 2)
if [ "$mode" = "--sanitize" ]; then
  build="$root/build-sanitize"
  flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
        -DNETSKETCH_BUILD_BENCH=OFF
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build="$root/build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs"
