#!/usr/bin/env bash
# The main job, on real data. Until the animation pipeline lands, this runs the best end-to-end
# example there is: a London target's real smile, corrupted by tracker-like noise, reconstructed
# by NET from other people's smiles (examples/denoise_expression.cpp).
#   scripts/demo.sh                         data from ../shared/data, figures in out/demo/
#   scripts/demo.sh --data DIR --target 005 any option of denoise_expression (--help lists them)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
build="$root/build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target denoise_expression
out="$root/out/demo"
"$build/examples/denoise_expression" --out "$out" "$@"
echo
echo "demo: open $out/denoise_*.svg in a browser: target neutral, real smile, noisy input, NET."
