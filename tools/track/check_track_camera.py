#!/usr/bin/env python3
"""netsketch-track's camera path without a camera (ctest tool_track_camera): --camera-replay
plays a shipped video as a camera delivers it, so everything --camera does after opening its
device runs here: frames in real time at the video's rate, the tracker taking the newest and
missing the rest, frames numbered by the time they were read, and a track written when SIGINT
ends the run (a camera has no end of its own). What stays untested is V4L2's device itself.

- pyfeat_man (72 frames at 30 fps) to its end: at least its length in wall time, frames missed
  (the tracker runs at ~10 frames/s) and the frames read plus those missed the video's 72, one
  line per frame read, numbers increasing, and each line's landmarks the shipped track's at a
  frame at most 4 before its number (a frame's number is its read time x the frame rate, so at
  least its index; the margin is for a loaded machine's late wake-ups).
- pexels_woman interrupted by SIGINT 2 s after its tracking started: exit 0 and a track written,
  ending where the run was stopped (its last number about 2 s x the video's 23.976 fps), where
  the same video given as VIDEO writes none (exit 130).
- Refusals naming the option.
Usage: check_track_camera.py EXE DATA VIDEO_DATA OUT
"""
import os, re, signal, subprocess, sys, time

sys.dont_write_bytecode = True  # importing track_checks must leave no __pycache__ in the sources
from track_checks import arguments, check, verdict

EXE, DATA, videos, OUT = arguments("pyfeat_man", "pexels_woman")


def read_track(path):
    if not os.path.exists(path):
        return []
    return [[float(v) for v in l.split()] for l in open(path) if l.strip() and not l.startswith("#")]


def shipped(name):
    return {int(f[0]): f[1:] for f in read_track(os.path.join(DATA, f"tracks/{name}.lm68.txt"))}


def from_shipped(track, reference):
    """Lines whose landmarks are not the reference's at a frame in [number - 2, number]."""
    return [int(f[0]) for f in track
            if not any(reference.get(int(f[0]) - back) == f[1:] for back in range(5))]


# To its end: the video's 72 frames at 30 fps take 2.4 s, whatever the tracker's speed.
out = os.path.join(OUT, "pyfeat_man_camera.lm68.txt")
if os.path.exists(out):
    os.remove(out)
start = time.monotonic()
r = subprocess.run([EXE, "--camera-replay", videos["pyfeat_man"], "--out", out], capture_output=True, text=True,
                   timeout=300)
wall = time.monotonic() - start
print(r.stderr.strip()[-300:])
track = read_track(out)
numbers = [int(f[0]) for f in track]
summary = re.search(r"read (\d+) frames, tracked (\d+), a face in (\d+) .*; (\d+) of the video's frames missed",
                    r.stderr)
read, tracked, faces, missed = (int(v) for v in summary.groups()) if summary else (0, 0, 0, 0)
check(r.returncode == 0 and summary is not None, f"to the video's end: exit 0 and a summary (got {r.returncode})")
check(2.3 <= wall and missed > 0 and read + missed == 72 and tracked == read and len(track) == faces >= 5,
      f"in real time: {wall:.1f} s for 72 frames at 30 fps; {read} frames read and tracked, {missed} missed, "
      f"{len(track)} lines for {faces} faces")
check(numbers == sorted(set(numbers)) and numbers and numbers[-1] <= 76,
      f"frame numbers increase, within the video: {numbers[:6]} ... {numbers[-3:]}")
check(from_shipped(track, shipped("pyfeat_man")) == [],
      f"every line holds the shipped landmarks of a frame at most 4 before its number "
      f"(not so: {from_shipped(track, shipped('pyfeat_man'))[:5]})")

# SIGINT ends a camera's run with its track written; a VIDEO's run with none.
for camera in (True, False):
    out = os.path.join(OUT, f"pexels_woman_{'camera' if camera else 'video'}.lm68.txt")
    if os.path.exists(out):
        os.remove(out)
    source = ["--camera-replay", videos["pexels_woman"]] if camera else [videos["pexels_woman"]]
    p = subprocess.Popen([EXE, *source, "--out", out], stderr=subprocess.PIPE, text=True)
    # The first line comes when the predictor is loaded, just before the first frame is read.
    header = p.stderr.readline()
    time.sleep(2)
    p.send_signal(signal.SIGINT)
    err = header + p.communicate(timeout=60)[1]
    fps = float(re.search(r", ([0-9.]+) fps", header).group(1)) if ", " in header else 0
    track = read_track(out)
    if camera:
        last = int(track[-1][0]) if track else -1
        check(p.returncode == 0 and len(track) >= 5 and 1.3 * fps <= last <= 2.8 * fps and
              from_shipped(track, shipped("pexels_woman")) == [],
              f"--camera-replay stopped by SIGINT 2 s into its frames: exit 0 (got {p.returncode}), {len(track)} "
              f"lines of the shipped landmarks written, the last numbered {last} (2 s x {fps} fps = {2 * fps:.0f})")
    else:
        check(p.returncode == 130 and not os.path.exists(out) and not os.path.exists(out + ".partial"),
              f"the same VIDEO stopped by SIGINT: exit 130 (got {p.returncode}) and no track: {err.strip()[-100:]}")

for args, words, what in (
        (["--camera-replay", os.path.join(OUT, "none.mp4"), "--out", os.path.join(OUT, "x.txt")],
         ["--camera-replay: cannot open the video", "no such file"], "a replayed video that is not there"),
        ([videos["pyfeat_man"], "--camera-replay", videos["pyfeat_man"], "--out", os.path.join(OUT, "x.txt")],
         ["give one of them"], "a VIDEO and --camera-replay"),
        (["--camera", "0", "--camera-replay", videos["pyfeat_man"], "--out", os.path.join(OUT, "x.txt")],
         ["give one of them"], "--camera and --camera-replay"),
        (["--camera-replay", videos["pyfeat_man"], "--osf", "127.0.0.1:9", "--pace", "none"],
         ["--pace: only for a VIDEO sent with --osf"], "--pace with a replayed camera"),
        (["--camera-replay", "", "--out", os.path.join(OUT, "x.txt")], ["--camera-replay: expected a video file"],
         "an empty --camera-replay")):
    r = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120)
    check(r.returncode == 1 and all(w in r.stderr for w in words), f"{what} is refused: {r.stderr.strip()[:140]}")
verdict("check_track_camera")
