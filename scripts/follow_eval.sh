#!/usr/bin/env bash
# Does the sketch follow the performer? Issue 11's comparison, every shipped track x the first
# N London sketches (default 10), once per method: the following transfer (netsketch-animate's
# default), the paper's (--method paper), the following one unsmoothed (--smoothing 0) and with
# the paper's 2D head alignment (--head-pose similarity, "similarity");
# Blanz's displacement transfer is in every row (its identity distance; its correlations and
# amplitudes are 1 by construction: it is the performer's displacement).
#   scripts/follow_eval.sh [OUT] [N]      OUT default build/follow_eval
# Writes OUT/<method>/batch.csv (netsketch-animate's rows, and each job's files: measures.svg
# plots the performer's and the sketch's mouth opening and brow raise over the frames),
# OUT/summary.csv (per method and track: the worst and the mean over the sketches of every
# measure, the worst identity ratio ours / Blanz, folds, failed steps, lag) and OUT/summary.md
# (the same as the table docs/results.md section 6 shows). Exit status non-zero when a job
# failed. Environment: NETSKETCH_ANIMATE (default build/tools/netsketch-animate, built by
# scripts/test.sh or `cmake --build build --target netsketch-animate`), NETSKETCH_DATA (default
# the repository's data/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/follow_eval}
count=${2:-10}
[[ "$count" =~ ^[1-9][0-9]*$ ]] || { echo "follow_eval: N: expected a positive integer, got '$count'" >&2; exit 2; }
animate=${NETSKETCH_ANIMATE:-$root/build/tools/netsketch-animate}
data=${NETSKETCH_DATA:-$root/data}
[ -x "$animate" ] || { echo "follow_eval: $animate not found (build it: cmake --build build --target netsketch-animate, or set NETSKETCH_ANIMATE)" >&2; exit 1; }
mapfile -t ids < <(ls "$data/london/sketch" | sed -n 's/\.tem$//p' | head -n "$count")
[ "${#ids[@]}" -eq "$count" ] || { echo "follow_eval: $data/london/sketch has ${#ids[@]} sketches, $count asked" >&2; exit 1; }
args=()
for t in "$data"/tracks/*.lm68.txt; do args+=(--track "$t"); done
for id in "${ids[@]}"; do
  args+=(--sketch "$data/london/sketch/$id.tem" --landmarks "$data/london/neutral/$id.pts")
done
mkdir -p "$out"
status=0
for method in follow paper unsmoothed similarity; do
  extra=()
  case "$method" in
    paper) extra=(--method paper) ;;
    unsmoothed) extra=(--smoothing 0) ;;
    similarity) extra=(--head-pose similarity) ;;
  esac
  echo "follow_eval: $method: ${#args[@]} arguments, ${extra[*]:-defaults}"
  "$animate" --data "$data" "${args[@]}" "${extra[@]}" --frame-svgs none --out "$out/$method" \
    > "$out/$method.log" 2>&1 || { status=1; echo "follow_eval: $method: a job failed (see $out/$method.log)" >&2; }
done

# Per method and track: the least, the largest and the mean over the sketches of each measure.
awk -F, -v OFS=, '
  FNR == 1 { np = split(FILENAME, parts, "/"); method = parts[np - 1] }
  /^#/ { next }
  $1 == "track" { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  {
    n = split($col["track"], p, "/"); track = p[n]; sub(/\.lm68\.txt$/, "", track)
    key = method SUBSEP track
    if (!(key in jobs)) order[++keys] = key
    jobs[key]++
    if ($col["status"] != "ok") { bad[key]++; next }  # its measures are empty
    for (m = 1; m <= 6; ++m) {
      name = measure[m]
      v = $col[name]
      if (v == "") { undefined[key, name]++; continue }
      sum[key, name] += v; seen[key, name]++
      if (!((key, name) in lo) || v < lo[key, name]) lo[key, name] = v
      if (!((key, name) in hi) || v > hi[key, name]) hi[key, name] = v
    }
    if ($col["identity_blanz"] > 0) {  # 0 for a track whose rigid points never move
      ratio = $col["identity_ours"] / $col["identity_blanz"]
      if (ratio > worst_ratio[key]) worst_ratio[key] = ratio
    }
    sum_ours[key] += $col["identity_ours"]; sum_blanz[key] += $col["identity_blanz"]
    folds[key] += $col["folded_frames"]; failed[key] += $col["failed_steps"]
    if ($col["smoothing_lag"] > lag[key]) lag[key] = $col["smoothing_lag"]
  }
  BEGIN {
    split("mouth_correlation mouth_amplitude width_correlation width_amplitude brow_correlation brow_amplitude", measure, " ")
  }
  END {
    header = "method,track,sketches,failed_jobs"
    for (m = 1; m <= 6; ++m) header = header "," measure[m] "_min," measure[m] "_max," measure[m] "_mean"
    print header ",identity_ours_mean,identity_blanz_mean,identity_ratio_worst,folded_frames,failed_steps,smoothing_lag_max"
    for (k = 1; k <= keys; ++k) {
      key = order[k]; split(key, mk, SUBSEP)
      row = mk[1] "," mk[2] "," jobs[key] "," bad[key] + 0
      for (m = 1; m <= 6; ++m) {
        name = measure[m]
        if (seen[key, name]) row = row sprintf(",%.3f,%.3f,%.3f", lo[key, name], hi[key, name], sum[key, name] / seen[key, name])
        else row = row ",,,"
      }
      ok = jobs[key] - bad[key]
      if (ok > 0) row = row sprintf(",%.4f,%.4f,%.3f,%d,%d,%d", sum_ours[key] / ok, sum_blanz[key] / ok, worst_ratio[key], folds[key], failed[key], lag[key])
      else row = row ",,,,,"
      print row
    }
  }' "$out"/follow/batch.csv "$out"/paper/batch.csv "$out"/unsmoothed/batch.csv "$out"/similarity/batch.csv \
  > "$out/summary.csv"

# The markdown table: each cell the worst over the sketches (the mean in brackets); for the
# amplitudes the one farthest from 1.
awk -F, '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i
            print "| track | method | mouth opening r / amp | mouth width r / amp | brow height r / amp | identity, ours / Blanz (worst ratio) | folded frames, failed steps, failed jobs |"
            print "|---|---|---|---|---|---|---|"; next }
  function amp(name,   lo, hi) {
    lo = $col[name "_min"]; hi = $col[name "_max"]
    return (1 - lo > hi - 1 ? lo : hi) " (" $col[name "_mean"] ")"
  }
  function cell(m) { return $col[m "_correlation_min"] " (" $col[m "_correlation_mean"] ") / " amp(m "_amplitude") }
  { printf "| %s | %s | %s | %s | %s | %s / %s (%s) | %d, %d, %d |\n", $col["track"], $col["method"], cell("mouth"),
           cell("width"), cell("brow"), $col["identity_ours_mean"], $col["identity_blanz_mean"],
           $col["identity_ratio_worst"], $col["folded_frames"], $col["failed_steps"], $col["failed_jobs"] }
' "$out/summary.csv" > "$out/summary.md"
cat "$out/summary.md"
echo "follow_eval: $out/summary.csv, $out/summary.md; one job's plot: $out/follow/pexels_woman.lm68__${ids[0]}/measures.svg"
exit "$status"
