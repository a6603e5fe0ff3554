#!/usr/bin/env bash
# Regenerates the tables and figures of docs/results.md with netsketch-eval (a Release build in
# build/, as scripts/test.sh makes, or $NETSKETCH_BUILD). Takes a few minutes on 2 cores.
#   scripts/results.sh [DATA_DIR]     (default data/, or $NETSKETCH_DATA)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"  # the result files record the data paths as given: relative ones read better
data=${1:-${NETSKETCH_DATA:-data}}
eval_tool="${NETSKETCH_BUILD:-$root/build}/tools/netsketch-eval"
[ -x "$eval_tool" ] || { echo "results: build first (scripts/test.sh): no $eval_tool" >&2; exit 1; }
[ -d "$data/london" ] || { echo "results: no london/ in $data (pass the data directory)" >&2; exit 1; }
out="$root/docs/results"
fig="$root/docs/figures"
mkdir -p "$out" "$fig"
london="$data/london"
ict="$data/ict/ict_lm68.txt,identities=40,seed=1"
models=net,mm,asm,input

run() { echo "+ netsketch-eval $*" >&2; "$eval_tool" "$@" | grep -v ' targets$'; }

# London smiles, every target left out of its database; automatic K and lambda.
for deformation in offset tps parabola; do
  run noise --database "$london" --models $models --deformation $deformation \
      --out "$out/noise_london_$deformation.csv" --plot "$fig/noise_london_$deformation.svg"
done
# The same with the head motion between the two London photos removed (--align stable).
for deformation in offset tps; do
  run noise --database "$london" --align stable --models $models --deformation $deformation \
      --out "$out/noise_london_stable_$deformation.csv" --plot "$fig/noise_london_stable_$deformation.svg"
done
# The paper's parameters, for comparison.
run noise --database "$london" --models $models --k 10 --lambda 1 \
    --out "$out/noise_london_paper_k10_l1.csv" --plot "$fig/noise_london_paper_k10_l1.svg"
# ICT-generated faces, the six basic expressions.
for e in happiness sadness surprise fear anger disgust; do
  run noise --database "$ict" --expression $e --models $models --trials 3 \
      --out "$out/noise_ict_$e.csv" --plot "$fig/noise_ict_$e.svg"
done
# Special case 2 (Fig. 9) and the personal detail (6.1.2).
run synthesis --database "$london" --ks 1,10,40 --out "$out/synthesis_london.csv" \
    --figure "$fig/synthesis_london.svg"
run synthesis --database "$ict" --expression surprise --ks 1,10 --out "$out/synthesis_ict_surprise.csv" \
    --figure "$fig/synthesis_ict_surprise.svg"
run synthesis --database "$london" --align stable --ks 1,10,40 --out "$out/synthesis_london_stable.csv" \
    --figure "$fig/synthesis_london_stable.svg"
run detail --database "$london" --align stable --out "$out/detail_london_stable.csv" \
    --figure "$fig/detail_london_stable.svg"
run detail --database "$london" --out "$out/detail_london.csv" --figure "$fig/detail_london.svg"
# The animation experiments (section 6.2): brow SDR against source noise (Table 2, Fig. 12) and
# rank-1 identification (Table 1), on London + ICT and on the real London people alone.
run sdr --database "$london" --database "$ict" --out "$out/sdr.csv" --plot "$fig/sdr.svg"
run recognition --database "$london" --database "$ict" --out "$out/recognition.csv"
run recognition --database "$london" --out "$out/recognition_london.csv"
run sdr --database "$london" --out "$out/sdr_london.csv" --plot "$fig/sdr_london.svg" \
    --figure "$fig/transfer_sketches.svg" --sketches "$london/sketch"
# The paper's transfer on the demo's track (section 4): its contact sheet and two of its frames.
# --method paper: the section's subject (the default, the following transfer, is section 6's).
animate_tool="${NETSKETCH_BUILD:-$root/build}/tools/netsketch-animate"
demo=$(mktemp -d)
echo "+ netsketch-animate (the demo) into $demo" >&2
"$animate_tool" --track "$data/tracks/pexels_woman.lm68.txt" --sketch "$london/sketch/001.tem" \
    --landmarks "$london/neutral/001.pts" --data "$data" --method paper --out "$demo" | grep -v '^prepared'
cp "$demo/contact_sheet.svg" "$fig/animate_contact_sheet.svg"
cp "$demo/frames/frame_00285.svg" "$fig/animate_frame_00285.svg"
cp "$demo/frames/frame_00459.svg" "$fig/animate_frame_00459.svg"
"$animate_tool" --track "$data/tracks/pexels_woman.lm68.txt" --sketch "$london/sketch/001.tem" \
    --landmarks "$london/neutral/001.pts" --data "$data" --method paper --out "$demo/eta0" --sketch-smoothing 0 \
    | grep 'sketch warp'
cp "$demo/eta0/frames/frame_00285.svg" "$fig/animate_frame_00285_eta0.svg"
rm -r "$demo"
echo "results: wrote $out/*.csv and $fig/*.svg" >&2
