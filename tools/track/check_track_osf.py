#!/usr/bin/env python3
"""netsketch-track live (ctest tool_track_osf): the first 20 frames of a shipped video tracked and
sent with --osf to a receiver here, on loopback. Each packet is decoded from OpenSeeFace's
layout (facetracker.py's, written out below, not netsketch's decoder) and its points put back in
iBUG 68 order by this script's own numbering: every frame with a face must arrive, in order,
with exactly the shipped track's landmarks (dlib's points are integers); --out written beside
it must equal the track too. Then the refusals: a camera that is not there, a VIDEO and
--camera, a non-loopback --osf, neither --out nor --osf.
Usage: check_track_osf.py EXE DATA VIDEO_DATA OUT
"""
import os, re, socket, struct, subprocess, sys, time

sys.dont_write_bytecode = True  # importing track_checks must leave no __pycache__ in the sources
from track_checks import arguments, check, verdict

EXE, DATA, videos, OUT = arguments("pyfeat_man")
video = videos["pyfeat_man"]


# OpenSeeFace's point j for iBUG 68 point i (no 60 and 64): its mouth in its own order.
def osf_index(i):
    if i < 48: return i
    if i == 48: return 58
    if i <= 53: return 48 + (i - 49)
    if i == 54: return 62
    if i <= 59: return 53 + (i - 55)
    if i <= 63: return 59 + (i - 61)
    return 63 + (i - 65)


def decode(packet):
    """One 1785-byte face: f64 time, i32 id, f32 w, h, eye r, eye l, u8 success, f32 error,
    f32 quaternion[4], euler[3], translation[3], confidence[68], 68 x (x, y), ..."""
    assert len(packet) == 1785, len(packet)
    time_, face_id, width, height, eye_r, eye_l = struct.unpack_from("<di4f", packet, 0)
    success = packet[28]
    confidence = struct.unpack_from("<68f", packet, 8 + 4 + 16 + 1 + 4 + 40)
    points = struct.unpack_from("<136f", packet, 8 + 4 + 16 + 1 + 4 + 40 + 272)
    return dict(time=time_, id=face_id, size=(width, height), eyes=(eye_r, eye_l), success=success,
                confidence=confidence, points=points)


receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
receiver.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
receiver.bind(("127.0.0.1", 0))
port = receiver.getsockname()[1]
track_out = os.path.join(OUT, "pyfeat_man_osf.lm68.txt")
r = subprocess.run([EXE, video, "--osf", f"127.0.0.1:{port}", "--out", track_out, "--max-frames", "20", "--pace", "none"],
                   capture_output=True, text=True, timeout=600)
print(r.stderr.strip()[-300:])
check(r.returncode == 0, f"netsketch-track --osf exits 0 (got {r.returncode})")
receiver.settimeout(1)
packets = []
try:
    while True:
        packets.append(receiver.recv(65536))
except socket.timeout:
    pass
shipped = [[float(v) for v in l.split()] for l in open(os.path.join(DATA, "tracks/pyfeat_man.lm68.txt"))
           if l.strip() and not l.startswith("#")]
shipped = [f for f in shipped if f[0] < 20]
check(len(packets) == len(shipped), f"{len(packets)} packets for the {len(shipped)} frames with a face")
fps = float(re.search(r", ([0-9.]+) fps", r.stderr).group(1))  # the video's, as the tool read it (6 digits)
size = tuple(float(v) for v in re.search(r": ([0-9]+)x([0-9]+), ", r.stderr).groups())
same = True
for p, f in zip(packets, shipped):
    d = decode(p)
    same &= d["success"] == 1 and d["id"] == 0 and abs(d["time"] * fps - f[0]) < 0.01  # the frame's time
    same &= d["size"] == size and d["eyes"] == (1.0, 1.0) and all(c == 1.0 for c in d["confidence"])
    for i in range(68):
        if i in (60, 64):
            continue
        j = osf_index(i)
        same &= d["points"][2 * j] == f[1 + 2 * i] and d["points"][2 * j + 1] == f[2 + 2 * i]
check(same, "every packet holds its frame's shipped landmarks exactly, in OpenSeeFace's order: success 1, "
           "the frame's time, the video's size, eyes and confidence 1")

# Paced (the default): 60 frames (2 s of video) sent as they come due, the frames the tracker has
# no time for skipped; the last packet arrives close to its due time instead of seconds late.
receiver.close()
receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # a fresh port: nothing of the first run
receiver.bind(("127.0.0.1", 0))
port = receiver.getsockname()[1]
start = time.monotonic()
r = subprocess.Popen([EXE, video, "--osf", f"127.0.0.1:{port}", "--max-frames", "60"], stderr=subprocess.PIPE,
                     text=True)
arrivals = []
receiver.settimeout(15)
try:
    while True:
        data = receiver.recv(65536)  # first: the arrival time is after the wait
        arrivals.append((time.monotonic() - start, decode(data)["time"]))
        receiver.settimeout(2)
except socket.timeout:
    pass
err = r.communicate(timeout=60)[1]
lag = [a - t for a, t in arrivals]
check(r.returncode == 0 and len(arrivals) >= 5 and "frames skipped to keep the video's pace" in err and
      lag[-1] - lag[0] < 1.0,
      f"paced: {len(arrivals)} packets, the lag behind the video from {lag[0]:.2f} to {lag[-1]:.2f} s "
      f"(unpaced it grows by the tracker's deficit, about 3 s here); {err.strip()[-120:]}")

written = [[float(v) for v in l.split()] for l in open(track_out) if l.strip() and not l.startswith("#")] \
    if os.path.exists(track_out) else []
check(written == shipped, "--out beside --osf writes the same track")

for args, words, what in (
        (["--camera", "42", "--osf", "127.0.0.1:9"], ["--camera 42", "/dev/video42"], "a camera that is not there"),
        ([video, "--camera", "0", "--out", os.path.join(OUT, "x.txt")], ["give one of them"], "a VIDEO and --camera"),
        ([video, "--osf", "host.invalid:11573"], ["--osf: expected 127.0.0.1:PORT", "loopback only"], "a non-loopback --osf"),
        ([video], ["--out FILE or --osf 127.0.0.1:PORT: required (or both)"], "neither --out nor --osf"),
        ([video, "--out", os.path.join(OUT, "x.txt"), "--pace", "none"], ["--pace: only for a VIDEO sent with --osf"],
         "--pace without --osf")):
    r = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120)
    check(r.returncode == 1 and all(w in r.stderr for w in words), f"{what} is refused: {r.stderr.strip()[:140]}")
verdict("check_track_osf")
