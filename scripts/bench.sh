#!/usr/bin/env bash
# Builds the Google Benchmark programs (bench/) as users build them (GCC, Release: -O3, -Werror)
# in build-bench/, then runs each; docs/benchmarks.md quotes their figures with these commands.
#   scripts/bench.sh                   build, then run every benchmark program
#   scripts/bench.sh --build-only      build only (CI: the benchmarks compile, warnings as errors)
#   scripts/bench.sh ARGS...           run every program with Google Benchmark's ARGS, e.g.
#                                      --benchmark_filter=BM_Step --benchmark_min_time=0.3
# One program alone: build-bench/bench/bench_frame (bench_simplex_qp, bench_models,
# bench_deformation) with the same ARGS. Ninja and ccache as in scripts/test.sh. The real data is
# the repository's data/, or $NETSKETCH_DATA when set.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
# shellcheck source=lib/tree.sh
source "$root/scripts/lib/tree.sh"

build_only=0
run_args=()
for arg in "$@"; do
  case "$arg" in
    --build-only) build_only=1 ;;
    --benchmark_*) run_args+=("$arg") ;;
    *) echo "bench.sh: unknown option '$arg' (expected --build-only or Google Benchmark's --benchmark_...)" >&2
       exit 2 ;;
  esac
done
if ((build_only)) && ((${#run_args[@]})); then
  echo "bench.sh: --build-only runs nothing: drop ${run_args[*]} or --build-only" >&2
  exit 2
fi

build="$root/build-bench"
args=(-DCMAKE_BUILD_TYPE=Release -DNETSKETCH_BUILD_TESTS=OFF -DNETSKETCH_BUILD_EXAMPLES=OFF
      -DNETSKETCH_BUILD_BENCH=ON)
tree_common_args "$build" "$root"
start=$(date +%s)
cmake -S "$root" -B "$build" "${args[@]}" > /dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)"
echo "bench.sh: build took $(( $(date +%s) - start ))s"
((build_only)) && exit 0

for program in bench_simplex_qp bench_deformation bench_models bench_frame; do
  echo "bench.sh: $program ${run_args[*]}"
  "$build/bench/$program" "${run_args[@]}"
done
