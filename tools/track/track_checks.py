"""What tools/track's test scripts share: the command line, the videos (from ../shared: the
repository carries none, so a missing one ends the script with SKIPPED), the check lines and the
final verdict.
"""
import os, sys

failures = []


def arguments(*names):
    """EXE, DATA, VIDEO_DATA, OUT from the command line, the videos `names` (stems in
    VIDEO_DATA/video) as paths, and OUT created. Exits with SKIPPED when a video is not there."""
    exe, data, video_data, out = sys.argv[1:5]
    videos = {name: os.path.join(video_data, f"video/{name}.mp4") for name in names}
    for path in videos.values():
        if not os.path.exists(path):
            print(f"SKIPPED: the video {path} is not here (the repository carries no videos)")
            sys.exit(0)
    os.makedirs(out, exist_ok=True)
    return exe, data, videos, out


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def verdict(script):
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print(f"{script}: all checks passed")
