#!/usr/bin/env bash
# Every public header compiles alone: each one as the only include of a translation unit, with
# g++ and clang++ (clang++-14 unless NETSKETCH_CLANG says otherwise), -std=c++17 -Wall -Wextra
# -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror, syntax only; the C interface
# (netsketch.h) also as C99 with gcc, and a header with an `extern template` list for
# netsketch::compiled also with NETSKETCH_COMPILED_LEVELS defined. A header that leans on an include it does not make, or
# warns, fails here with the compiler's message, and the exit status is 1. Not part of
# scripts/test.sh: 165 compiles, about 95 s on 2 cores; run it after changing a header's includes.
#   scripts/check_headers.sh [HEADER...]     HEADERs relative to include/ (netsketch/core/shape.hpp);
#                                            default: every header there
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
for h in "${headers[@]}"; do
  [ -f "$root/include/$h" ] || { echo "check_headers: include/$h: no such header (give paths relative to include/)" >&2; exit 2; }
done
[ "${#headers[@]}" -gt 0 ] || { echo "check_headers: no header found under $root/include" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One job per header and compiler ("gcc-c99" compiles a C header as C99, COMPILER-levels with
# NETSKETCH_COMPILED_LEVELS): prints "ok", or FAIL and the compiler's first lines, in one write
# so that parallel jobs' reports do not interleave.
check_one() {
  local compiler=$1 header=$2 unit report defines=()
  unit="$work/$(echo "$compiler-$header" | tr '/+' '__')"
  case "$compiler" in
    *-levels) compiler=${compiler%-levels}; defines=(-DNETSKETCH_COMPILED_LEVELS) ;;
  esac
  if [ "$compiler" = gcc-c99 ]; then
    printf '#include <%s>\n' "$header" > "$unit.c"
    set -- gcc -std=c99 -fsyntax-only -Wall -Wextra -Wpedantic -Werror -I "$root/include" "$unit.c"
  else
    printf '#include <%s>\n' "$header" > "$unit.cpp"
    set -- "$compiler" -std=c++17 -fsyntax-only -Wall -Wextra -Wpedantic -Wshadow -Wconversion \
      -Wno-sign-conversion -Werror "${defines[@]}" -I "$root/include" -isystem "$eigen" "$unit.cpp"
  fi
  if "$@" > "$unit.log" 2>&1; then
    report="ok   $compiler ${defines[*]} $header"
  else
    report="FAIL $compiler ${defines[*]} $header"$'\n'"$(head -n 8 "$unit.log" | sed 's/^/     /')"
  fi
  printf '%s\n' "$report"
}
export -f check_one
export root eigen work
jobs=$(nproc 2>/dev/null || echo 2)
for h in "${headers[@]}"; do
  printf '%s\n%s\n' "g++ $h" "$clang $h"
  case "$h" in *.h) printf '%s\n' "gcc-c99 $h" ;; esac
  if grep -q NETSKETCH_COMPILED_LEVELS "$root/include/$h"; then
    printf '%s\n%s\n' "g++-levels $h" "$clang-levels $h"
  fi
done | xargs -P "$jobs" -L 1 bash -c 'check_one "$0" "$1"' | tee "$work/report.txt"
failed=$(grep -c '^FAIL' "$work/report.txt" || true)
total=$(grep -c '^\(ok\|FAIL\)' "$work/report.txt" || true)
echo "check_headers: $((total - failed)) of $total compiles passed"
[ "$failed" -eq 0 ]
