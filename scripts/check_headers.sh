#!/usr/bin/env bash
# Every public header compiles alone: each one as the only include of a translation unit, with
# g++ and clang++ (clang++-14 unless NETSKETCH_CLANG says otherwise), -std=c++17 -Wall -Wextra
# -Wpedantic -Wshadow -Wconversion -Werror, syntax only. A header that leans on an include it does
# not make, or warns, fails here with the compiler's message. Not part of scripts/test.sh: about
# 140 compiles (a few CPU minutes on 2 cores); run it after changing a header's includes.
#   scripts/check_headers.sh [HEADER...]     (default: every header under include/, netsketch.h too)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
clang=${NETSKETCH_CLANG:-clang++-14}
command -v g++ > /dev/null || { echo "check_headers: g++ not found (scripts/install-deps.sh)" >&2; exit 2; }
command -v "$clang" > /dev/null || { echo "check_headers: $clang not found (NETSKETCH_CLANG chooses another)" >&2; exit 2; }
eigen=/usr/include/eigen3
[ -d "$eigen" ] || { echo "check_headers: Eigen not found at $eigen (scripts/install-deps.sh)" >&2; exit 2; }

if [ $# -gt 0 ]; then
  headers=("$@")
else
  mapfile -t headers < <(cd "$root/include" && find . -name '*.hpp' -o -name '*.h' | sed 's|^\./||' | sort)
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One job per header and compiler: prints "ok" or the compiler's first lines.
check_one() {
  local compiler=$1 header=$2 unit
  unit="$work/$(echo "$compiler-$header" | tr '/+' '__').cpp"
  printf '#include <%s>\n' "$header" > "$unit"
  if "$compiler" -std=c++17 -fsyntax-only -Wall -Wextra -Wpedantic -Wshadow -Wconversion \
       -Wno-sign-conversion -Werror -I "$root/include" -isystem "$eigen" "$unit" > "$unit.log" 2>&1; then
    echo "ok   $compiler $header"
  else
    echo "FAIL $compiler $header"
    head -n 8 "$unit.log" | sed 's/^/     /'
  fi
}
export -f check_one
export root eigen work
jobs=$(nproc 2>/dev/null || echo 2)
for h in "${headers[@]}"; do
  printf '%s\n%s\n' "g++ $h" "$clang $h"
done | xargs -P "$jobs" -L 1 bash -c 'check_one "$0" "$1"' | tee "$work/report.txt"
failed=$(grep -c '^FAIL' "$work/report.txt" || true)
total=$(grep -c '^\(ok\|FAIL\)' "$work/report.txt" || true)
echo "check_headers: $((total - failed)) of $total compiles passed"
[ "$failed" -eq 0 ]
