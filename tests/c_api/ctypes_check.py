#!/usr/bin/env python3
"""The C interface from Python's ctypes, against netsketch-animate on the same inputs.

Builds a rig through libnetsketch_c.so, steps a shipped track through a performer (smoothing on,
as netsketch-animate's default, each frame at its number / 25 s) and compares every frame's
animated feature points with the landmarks.csv netsketch-animate writes for the same track,
sketch, database, K, lambda and neutral frame. They must agree to float rounding (the library
computes in double; the C interface hands floats in and out). With --bake, the same again on
the rig netsketch-bake writes from the same inputs, loaded by netsketch_rig_load and from its
bytes by netsketch_rig_load_memory. Exits 1 on any
difference, naming the frame and the point.

  ctypes_check.py --library LIB --animate EXE --data DIR --out DIR [--bake EXE]
"""
import argparse
import ctypes as C
import csv
import math
import subprocess
import sys

LANDMARKS = 68
FPS = 25.0
# Coordinates are up to about 1000 px; a float's rounding there is 6e-5 px. 1e-3 px is far
# below anything drawn and catches any difference of method, settings or frame.
TOLERANCE = 1e-3


class RigSources(C.Structure):
    _fields_ = [("database", C.POINTER(C.c_char_p)), ("database_count", C.c_size_t),
                ("sketch", C.c_char_p), ("landmarks", C.c_char_p), ("k", C.c_int), ("lambda_", C.c_double)]


class PerformerSettings(C.Structure):
    _fields_ = [("smoothing", C.c_int), ("hold_seconds", C.c_double), ("ease_seconds", C.c_double),
                ("resume_seconds", C.c_double)]


def load(path):
    lib = C.CDLL(path)
    lib.netsketch_c_api_version.restype = C.c_int
    lib.netsketch_version.restype = C.c_char_p
    lib.netsketch_status_string.restype = C.c_char_p
    lib.netsketch_status_string.argtypes = [C.c_int]
    lib.netsketch_rig_sources_default.restype = RigSources
    lib.netsketch_performer_settings_default.restype = PerformerSettings
    lib.netsketch_rig_build.argtypes = [C.POINTER(RigSources), C.POINTER(C.c_void_p), C.c_char_p, C.c_size_t]
    lib.netsketch_rig_load.argtypes = [C.c_char_p, C.POINTER(C.c_void_p), C.c_char_p, C.c_size_t]
    lib.netsketch_rig_load_memory.argtypes = [C.c_char_p, C.c_size_t, C.POINTER(C.c_void_p), C.c_char_p, C.c_size_t]
    lib.netsketch_rig_release.argtypes = [C.c_void_p]
    for f in ("netsketch_rig_landmark_count", "netsketch_rig_sketch_point_count", "netsketch_rig_stroke_count"):
        getattr(lib, f).argtypes = [C.c_void_p]
        getattr(lib, f).restype = C.c_size_t
    floats = C.POINTER(C.c_float)
    lib.netsketch_performer_create.argtypes = [C.c_void_p, floats, C.c_size_t, C.POINTER(PerformerSettings),
                                               C.POINTER(C.c_void_p), C.c_char_p, C.c_size_t]
    lib.netsketch_performer_release.argtypes = [C.c_void_p]
    lib.netsketch_performer_step.argtypes = [C.c_void_p, floats, C.c_size_t, C.c_double, floats, C.c_size_t,
                                             floats, C.c_size_t]
    return lib


def read_track(path):
    """(frame number, [x0, y0, ..., x67, y67]) per line."""
    frames = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            values = line.split()
            if len(values) != 1 + 2 * LANDMARKS:
                sys.exit(f"ctypes_check: {path}:{number}: expected 137 values, got {len(values)}")
            frames.append((int(values[0]), [float(v) for v in values[1:]]))
    return frames


def read_landmarks_csv(path):
    rows = {}
    with open(path) as f:
        reader = csv.reader(line for line in f if not line.startswith("#"))
        header = next(reader)
        if header[:3] != ["frame", "x0", "y0"] or len(header) != 1 + 2 * LANDMARKS:
            sys.exit(f"ctypes_check: {path}: unexpected header {header[:4]}...")
        for row in reader:
            rows[int(row[0])] = [float(v) for v in row[1:]]
    return rows


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--library", required=True)
    p.add_argument("--animate", required=True)
    p.add_argument("--data", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--track", default="pyfeat_man")
    p.add_argument("--bake", help="netsketch-bake: also check a rig it writes, loaded by netsketch_rig_load")
    a = p.parse_args()

    track = f"{a.data}/tracks/{a.track}.lm68.txt"
    sketch = f"{a.data}/london/sketch/001.tem"
    pts = f"{a.data}/london/neutral/001.pts"
    sources = [f"{a.data}/london", f"{a.data}/ict/ict_lm68.txt,identities=40,seed=1"]
    frames = read_track(track)
    neutral_number, neutral = frames[0]

    # netsketch-animate's own run: the reference.
    command = [a.animate, "--track", track, "--sketch", sketch, "--landmarks", pts, "--out", a.out,
               "--k", "10", "--lambda", "0.1", "--neutral-frame", str(neutral_number), "--frame-svgs", "none"]
    for s in sources:
        command += ["--database", s]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"ctypes_check: netsketch-animate failed ({run.returncode}):\n{run.stdout}\n{run.stderr}")
    expected = read_landmarks_csv(f"{a.out}/landmarks.csv")

    lib = load(a.library)
    if lib.netsketch_c_api_version() != 2:
        sys.exit(f"ctypes_check: interface version {lib.netsketch_c_api_version()}, this script knows 2")
    message = C.create_string_buffer(1024)
    spec = lib.netsketch_rig_sources_default()
    database = (C.c_char_p * len(sources))(*[s.encode() for s in sources])
    spec.database, spec.database_count = database, len(sources)
    spec.sketch, spec.landmarks, spec.k, spec.lambda_ = sketch.encode(), pts.encode(), 10, 0.1
    rig = C.c_void_p()
    status = lib.netsketch_rig_build(C.byref(spec), C.byref(rig), message, len(message))
    if status != 0:
        sys.exit(f"ctypes_check: netsketch_rig_build: {lib.netsketch_status_string(status).decode()}: "
                 f"{message.value.decode()}")
    compare(lib, rig, "built from the files", frames, neutral, expected, a.track)
    lib.netsketch_rig_release(rig)
    if a.bake:
        rig_file = f"{a.out}/ctypes.rig"
        command = [a.bake, "--sketch", sketch, "--landmarks", pts, "--out", rig_file, "--k", "10", "--lambda", "0.1"]
        for s in sources:
            command += ["--database", s]
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"ctypes_check: netsketch-bake failed ({run.returncode}):\n{run.stdout}\n{run.stderr}")
        status = lib.netsketch_rig_load(rig_file.encode(), C.byref(rig), message, len(message))
        if status != 0:
            sys.exit(f"ctypes_check: netsketch_rig_load: {lib.netsketch_status_string(status).decode()}: "
                     f"{message.value.decode()}")
        compare(lib, rig, "loaded from " + rig_file, frames, neutral, expected, a.track)
        lib.netsketch_rig_release(rig)
        with open(rig_file, "rb") as f:
            data = f.read()
        status = lib.netsketch_rig_load_memory(data, len(data), C.byref(rig), message, len(message))
        if status != 0:
            sys.exit(f"ctypes_check: netsketch_rig_load_memory: {lib.netsketch_status_string(status).decode()}: "
                     f"{message.value.decode()}")
        compare(lib, rig, "loaded from the file's bytes in memory", frames, neutral, expected, a.track)
        lib.netsketch_rig_release(rig)


def compare(lib, rig, what, frames, neutral, expected, track):
    """Steps every frame on a performer of `rig`; exits 1 unless each matches `expected`."""
    message = C.create_string_buffer(1024)
    n, m = lib.netsketch_rig_landmark_count(rig), lib.netsketch_rig_sketch_point_count(rig)
    Points = C.c_float * (2 * LANDMARKS)
    performer = C.c_void_p()
    settings = lib.netsketch_performer_settings_default()  # smoothing on, as netsketch-animate
    status = lib.netsketch_performer_create(rig, Points(*neutral), n, C.byref(settings), C.byref(performer),
                                            message, len(message))
    if status != 0:
        sys.exit(f"ctypes_check: netsketch_performer_create: {message.value.decode()}")
    landmarks, points = (C.c_float * (2 * n))(), (C.c_float * (2 * m))()

    worst, where, compared = 0.0, None, 0
    for number, xy in frames:
        status = lib.netsketch_performer_step(performer, Points(*xy), n, number / FPS, landmarks, n, points, m)
        if status != 0:
            sys.exit(f"ctypes_check: frame {number}: {lib.netsketch_status_string(status).decode()}")
        if number not in expected:
            sys.exit(f"ctypes_check: frame {number}: not in netsketch-animate's landmarks.csv")
        for i, (ours, theirs) in enumerate(zip(landmarks, expected[number])):
            d = abs(ours - theirs)
            if not math.isfinite(ours) or d > worst:
                worst, where = (math.inf if not math.isfinite(ours) else d), (number, i)
        compared += 1
    lib.netsketch_performer_release(performer)
    print(f"ctypes_check: the rig {what}: {compared} frames of {track}, {n} landmarks and {m} sketch points "
          f"each; largest difference from netsketch-animate {worst:.2e} px (frame {where[0]}, coordinate {where[1]})")
    if compared != len(expected) or worst > TOLERANCE:
        sys.exit(f"ctypes_check: FAILED: expected {len(expected)} frames within {TOLERANCE} px")


if __name__ == "__main__":
    main()
