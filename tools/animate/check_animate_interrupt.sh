#!/usr/bin/env bash
# ctest: SIGINT and SIGTERM during a rerun into a used --out. A complete first run (pyfeat_man,
# 72 frames), then a long rerun (4000 frames generated from the same track) into the same
# directory, stopped by a signal once its frame 100 is written. The stopped run must exit 130
# (SIGINT) or 143 (SIGTERM) saying it was interrupted, and leave nothing that looks complete:
# no DONE, no landmarks.csv, animation.html or contact_sheet.svg (neither the first run's nor its
# own), and no .partial file.
# Usage: check_animate_interrupt.sh EXE DATA OUT
set -u
exe=$1 data=$2 out=$3
set -m  # background jobs keep SIGINT (a script's background jobs would ignore it otherwise)
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out" || fail "cannot create $out"
track=$out/long.lm68.txt
awk -v n=4000 '{ rest[NR - 1] = substr($0, index($0, " ")) } END { for (i = 0; i < n; i++) print i rest[i % NR] }' \
  "$data/tracks/pyfeat_man.lm68.txt" > "$track" || fail "cannot write $track"
common=(--sketch "$data/london/sketch/001.tem" --landmarks "$data/london/neutral/001.pts" --data "$data"
        --levels 1 --out "$out/run")

for signal in INT TERM; do
  "$exe" --track "$data/tracks/pyfeat_man.lm68.txt" "${common[@]}" > "$out/first.log" 2>&1 ||
    fail "the first run failed: $(cat "$out/first.log")"
  [ -f "$out/run/DONE" ] && [ -f "$out/run/landmarks.csv" ] || fail "the first run left no DONE or landmarks.csv"

  "$exe" --track "$track" "${common[@]}" > "$out/stopped.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do  # up to 60 s for the database and the frame choice
    [ -f "$out/run/frames/frame_00100.svg" ] && break
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  [ -f "$out/run/frames/frame_00100.svg" ] || fail "SIG$signal: the rerun never wrote frame 100: $(cat "$out/stopped.log")"
  kill -s "$signal" "$pid"
  wait "$pid"
  rc=$?
  expected=$([ $signal = INT ] && echo 130 || echo 143)
  echo "SIG$signal: exit $rc; $(tr '\r' '\n' < "$out/stopped.log" | tail -n 1)"
  [ "$rc" = "$expected" ] || fail "SIG$signal: exit $rc, expected $expected"
  grep -q "interrupted by SIG$signal" "$out/stopped.log" || fail "SIG$signal: the run did not say it was interrupted"
  for f in DONE landmarks.csv animation.html contact_sheet.svg; do
    [ -e "$out/run/$f" ] && fail "SIG$signal: $f exists after the interrupted rerun"
  done
  partial=$(find "$out/run" -name '*.partial')
  [ -z "$partial" ] || fail "SIG$signal: partial files left: $partial"
done
rm -rf "$out"
echo "SIGINT and SIGTERM: 130 and 143, nothing complete-looking left"
