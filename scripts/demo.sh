#!/usr/bin/env bash
# The main job on real data: a London sketch (the lab's line drawing of face 001, with its dlib
# feature points) animated by the Pexels performance track, through the three levels of the
# hierarchy (tools/animate). The database is the London smiles plus 40 ICT-generated identities
# showing the six basic expressions.
#   scripts/demo.sh                          data from data/ (the repository's copy), output in out/demo/
#   scripts/demo.sh --data DIR               another data directory (london/, ict/, tracks/)
#   scripts/demo.sh --sketch S.svg --landmarks S.pts --track T.txt   any netsketch-animate option
#   scripts/demo.sh --track A.txt --track B.txt   a batch: one job per track x sketch, on all cores,
#                                                 in out/demo/<track stem>__<sketch stem>/
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
build="$root/build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target netsketch-animate

data="${NETSKETCH_DATA:-$root/data}"
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  if [ "${args[$i]}" = "--data" ] && ((i + 1 < ${#args[@]})); then data="${args[$((i + 1))]}"; fi
done
for f in london/sketch/001.tem london/neutral/001.pts tracks/pexels_woman.lm68.txt ict/ict_lm68.txt; do
  [ -e "$data/$f" ] || { echo "demo: real data missing: $data/$f (pass --data DIR or set NETSKETCH_DATA; see docs/data.md)" >&2; exit 1; }
done
has() { local o; for o in "${args[@]}"; do [ "$o" = "$1" ] && return 0; done; return 1; }
count() { local o n=0; for o in "${args[@]}"; do [ "$o" = "$1" ] && n=$((n + 1)); done; echo $n; }
defaults=()
has --track || defaults+=(--track "$data/tracks/pexels_woman.lm68.txt")
has --sketch || defaults+=(--sketch "$data/london/sketch/001.tem")
has --landmarks || defaults+=(--landmarks "$data/london/neutral/001.pts")
has --out || defaults+=(--out "$root/out/demo")
has --data || defaults+=(--data "$data")
"$build/tools/netsketch-animate" "${defaults[@]}" "$@"
out="$root/out/demo"
has --out && out="(your --out directory)"
if (($(count --track) > 1 || $(count --sketch) > 1)); then
  echo
  echo "demo: a batch, one directory per job; every job's measures are in $out/batch.csv"
  out="$out/<track stem>__<sketch stem>"
fi
echo
echo "demo: open $out/animation.html in a browser (it plays the frames), or look at"
echo "      $out/contact_sheet.svg (key frames) and $out/frames/frame_NNNNN.svg."
