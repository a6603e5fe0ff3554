#!/usr/bin/env python3
"""End to end test of netsketch-live (ctest tool_live), on loopback only.

netsketch-live replays a shipped track to itself as OpenSeeFace packets, sends VMC to a receiver
written here from the OSC 1.0 specification, and serves its page, which Debian's Chromium opens
headless (driven over its DevTools pipe: no library beyond Python's own). Checks:
  - the page draws the rig's frame (also as a transparent OBS overlay without its panel): a screenshot's dark pixels lie on the strokes of the frame
    the record says was shown (sketch.csv), and the strokes on dark pixels; a later screenshot
    differs; the page reports its packet-to-page latency;
  - the VMC receiver got, bundle for bundle, the ARKit values parameters.csv records;
  - the parameters: in range, at rest (0, the eyes 1) while calibrating, ParamMouthOpenY
    following the performer's mouth (correlation >= 0.9);
  - the run stops by itself (--idle-exit) with every file complete, garbage datagrams counted,
    every packet animated although one page stopped reading its stream;
  - an OpenFace CSV replays, its unsure rows lost; a record that cannot be written fails naming
    the file, leaving nothing complete-looking;
  - refusals: a non-loopback --vmc, a port in use, a replay waiting for a page it does not serve;
  - only its own page is served (another Host, Origin or site: 403).
Usage: check_live.py EXE DATA OUT
"""
import base64, json, math, os, socket, struct, subprocess, sys, tempfile, threading, time, urllib.error, urllib.request, zlib

EXE, DATA, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
TRACK = os.path.join(DATA, "tracks/pexels_woman.lm68.txt")
FPS = 50
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def free_port(kind=socket.SOCK_STREAM):
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# --- OSC 1.0, from the specification: 4-byte aligned strings, big-endian numbers --------------
def osc_string(data, i):
    end = data.index(b"\0", i)
    return data[i:end].decode(), (end // 4 + 1) * 4


def osc_message(data):
    address, i = osc_string(data, 0)
    tags, i = osc_string(data, i)
    assert tags.startswith(","), tags
    args = []
    for t in tags[1:]:
        if t == "f":
            args.append(struct.unpack(">f", data[i:i + 4])[0]); i += 4
        elif t == "i":
            args.append(struct.unpack(">i", data[i:i + 4])[0]); i += 4
        elif t == "s":
            s, i = osc_string(data, i); args.append(s)
        else:
            raise ValueError("type tag " + t)
    assert i == len(data), "trailing bytes in a message"
    return address, args


def osc_packet(data):
    """A datagram: a message, or a bundle ("#bundle", 8-byte time tag, size-prefixed elements)."""
    if not data.startswith(b"#bundle\0"):
        return [osc_message(data)]
    out, i = [], 16
    while i < len(data):
        (size,) = struct.unpack(">i", data[i:i + 4])
        assert size % 4 == 0 and size > 0, "element size"
        out += osc_packet(data[i + 4:i + 4 + size])
        i += 4 + size
    assert i == len(data)
    return out


class VmcReceiver(threading.Thread):
    def __init__(self):
        super().__init__(daemon=True)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        self.sock.bind(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.sock.settimeout(0.2)
        self.frames, self.errors, self.done = [], [], False

    def run(self):
        while not self.done:
            try:
                data = self.sock.recv(65536)
            except socket.timeout:
                continue
            try:
                messages = osc_packet(data)
                values = {}
                for address, args in messages[:-1]:
                    assert address == "/VMC/Ext/Blend/Val" and len(args) == 2, (address, args)
                    values[args[0]] = args[1]
                assert messages[-1] == ("/VMC/Ext/Blend/Apply", []), messages[-1]
                self.frames.append(values)
            except Exception as e:  # noqa: BLE001 - any malformed datagram is a finding
                self.errors.append(repr(e))


# --- Chromium over its DevTools pipe (--remote-debugging-pipe: fds 3 and 4, NUL-separated) ----
class Browser:
    def __init__(self):
        to_browser, self.w = os.pipe()
        self.r, from_browser = os.pipe()

        def child():
            a, b = os.dup(to_browser), os.dup(from_browser)
            os.dup2(a, 3); os.dup2(b, 4)

        binary = "/usr/lib/chromium/chromium" if os.path.exists("/usr/lib/chromium/chromium") else "chromium"
        self.p = subprocess.Popen([binary, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
                                   "--no-first-run", "--window-size=900,600", "--user-data-dir=" + tempfile.mkdtemp(dir=OUT),
                                   "about:blank"], preexec_fn=child, close_fds=False,
                                  stdout=subprocess.DEVNULL, stderr=open(os.path.join(OUT, "chromium.log"), "w"))
        os.close(to_browser); os.close(from_browser)
        self.id, self.buffer = 0, b""

    def call(self, method, session=None, **params):
        self.id += 1
        message = {"id": self.id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self.w, json.dumps(message).encode() + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.r, 1 << 20)
                if not chunk:
                    raise RuntimeError("chromium closed its pipe (see chromium.log)")
                self.buffer += chunk
            reply, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(reply)
            if reply.get("id") == self.id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]

    def open(self, url, transparent=False):
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        self.call("Emulation.setDeviceMetricsOverride", session, width=900, height=600, deviceScaleFactor=1, mobile=False)
        if transparent:  # as OBS composites a browser source: no white behind the page
            self.call("Emulation.setDefaultBackgroundColorOverride", session, color={"r": 0, "g": 0, "b": 0, "a": 0})
        self.call("Page.navigate", session, url=url)
        return session

    def evaluate(self, session, expression):
        return self.call("Runtime.evaluate", session, expression=expression, returnByValue=True)["result"].get("value")

    def screenshot(self, session, width=480):
        data = self.call("Page.captureScreenshot", session, format="png",
                         clip={"x": 0, "y": 0, "width": width, "height": 480, "scale": 1})["data"]
        return base64.b64decode(data)

    def close(self):
        try:
            self.call("Browser.close")
        except Exception:  # noqa: BLE001
            pass
        try:
            self.p.wait(10)
        except subprocess.TimeoutExpired:
            self.p.kill()


# --- PNG (8-bit RGB or RGBA, not interlaced: what Chromium writes), from its specification ----
def png_gray(data):
    return png_pixels(data)[0]


def png_pixels(data):
    """Rows of gray levels and rows of alpha (255 where the PNG has none)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    i, idat, width = 8, b"", 0
    while i < len(data):
        (length,) = struct.unpack(">I", data[i:i + 4])
        kind, body = data[i + 4:i + 8], data[i + 8:i + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and color in (2, 6) and interlace == 0, (depth, color, interlace)
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        i += 12 + length
    raw, stride = zlib.decompress(idat), width * channels
    rows, alpha, previous = [], [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = previous[x], previous[x - channels] if x >= channels else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([sum(line[x * channels:x * channels + 3]) // 3 for x in range(width)])
        alpha.append([line[x * channels + 3] if channels == 4 else 255 for x in range(width)])
        previous = line
    return rows, alpha


def stroke_samples(strokes, points, view):
    """Points along every stroke, in canvas pixels (cubic Bezier chains evaluated, polylines
    sampled), as the page draws them."""
    P = lambda i: (view["x"] + view["scale"] * points[2 * i], view["y"] + view["scale"] * points[2 * i + 1])
    out = []
    for s in strokes:
        f, n = s["first"], s["count"]
        if s["cubic"]:
            for k in range(0, n - 3, 3):
                p0, p1, p2, p3 = P(f + k), P(f + k + 1), P(f + k + 2), P(f + k + 3)
                for j in range(21):
                    t = j / 20
                    u = 1 - t
                    out.append(tuple(u ** 3 * p0[d] + 3 * u * u * t * p1[d] + 3 * u * t * t * p2[d] + t ** 3 * p3[d] for d in (0, 1)))
        else:
            for k in range(n - 1):
                a, b = P(f + k), P(f + k + 1)
                for j in range(11):
                    out.append((a[0] + (b[0] - a[0]) * j / 10, a[1] + (b[1] - a[1]) * j / 10))
    return out


def match(gray, samples, radius, inked=lambda v: v < 128):
    """The share of samples with an inked pixel (dark, by default) within `radius`, and of inked
    pixels with a sample within radius + 1."""
    h, w = len(gray), len(gray[0])
    dark = {(x, y) for y in range(h) for x in range(w) if inked(gray[y][x])}
    near = lambda x, y, r: any((x + dx, y + dy) in dark for dx in range(-r, r + 1) for dy in range(-r, r + 1))
    inside = [(x, y) for x, y in samples if 0 <= x < w and 0 <= y < h]
    on_dark = sum(near(round(x), round(y), radius) for x, y in inside) / max(1, len(inside))
    covered = set()
    r = radius + 1
    for x, y in inside:
        for dx in range(-r, r + 1):
            for dy in range(-r, r + 1):
                covered.add((round(x) + dx, round(y) + dy))
    explained = sum(p in covered for p in dark) / max(1, len(dark))
    return on_dark, explained, len(dark)


def read_csv(path):
    rows = [line.rstrip("\n").split(",") for line in open(path) if not line.startswith("#")]
    return rows[0], rows[1:]


def correlation(a, b):
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    sa = math.sqrt(sum((x - ma) ** 2 for x in a)); sb = math.sqrt(sum((y - mb) ** 2 for y in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb)


def refusals():
    rig = ["--sketch", os.path.join(DATA, "london/sketch/001.tem"), "--landmarks", os.path.join(DATA, "london/neutral/001.pts"),
           "--k", "20", "--lambda", "0.1"]
    r = subprocess.run([EXE, *rig, "--vmc", "host.invalid:39539", "--http-port", "0"], capture_output=True, text=True, timeout=60)
    check(r.returncode == 1 and "--vmc" in r.stderr and "loopback" in r.stderr, "a non-loopback --vmc is refused: " + r.stderr.strip()[:120])
    r = subprocess.run([EXE, *rig, "--replay", TRACK, "--replay-delay", "page", "--http-port", "0"], capture_output=True,
                       text=True, timeout=60)
    check(r.returncode == 1 and "--replay-delay page" in r.stderr, "--replay-delay page without a page is refused: " + r.stderr.strip()[:120])
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as busy:
        busy.bind(("127.0.0.1", 0))
        r = subprocess.run([EXE, *rig, "--osf-port", str(busy.getsockname()[1]), "--http-port", "0"],
                           capture_output=True, text=True, timeout=60)
    check(r.returncode == 1 and "--osf-port" in r.stderr, "an --osf-port in use is refused: " + r.stderr.strip()[:120])
    # A port in use must not cost the previous run's record: it is refused before the record is touched.
    kept = os.path.join(OUT, "record_kept")
    os.makedirs(kept, exist_ok=True)
    open(os.path.join(kept, "DONE"), "w").write("an earlier run\n")
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        r = subprocess.run([EXE, *rig, "--http-port", str(busy.getsockname()[1]), "--record", kept,
                            "--osf-port", str(free_port(socket.SOCK_DGRAM))], capture_output=True, text=True, timeout=60)
    check(r.returncode == 1 and "--http-port" in r.stderr and os.path.exists(os.path.join(kept, "DONE")),
          "an --http-port in use is refused, the previous record left as it was: " + r.stderr.strip()[:100])


def openface_replay():
    """An OpenFace FeatureExtraction CSV (written here in RecorderCSV's layout: ", " separators,
    frames from 1, landmarks to 0.1 px) replays too; its unsure rows are lost frames."""
    track = os.path.join(DATA, "tracks/pyfeat_man.lm68.txt")
    header = ["frame", "face_id", "timestamp", "confidence", "success", "pose_Tx"] + \
             [f"x_{i}" for i in range(68)] + [f"y_{i}" for i in range(68)] + ["AU01_r"]
    rows, kept = [", ".join(header)], 0
    for n, line in enumerate(l for l in open(track) if l.strip() and not l.startswith("#")):
        f = [float(v) for v in line.split()]
        unsure = n % 9 == 4
        kept += 0 if unsure else 1
        values = [str(int(f[0]) + 1), "0", f"{f[0] / 25:.3f}", "0.30" if unsure else "0.97", "1", "12.5"] + \
                 [f"{f[1 + 2 * i]:.1f}" for i in range(68)] + [f"{f[2 + 2 * i]:.1f}" for i in range(68)] + ["0.00"]
        rows.append(", ".join(values))
    csv = os.path.join(OUT, "pyfeat_man_openface.csv")
    open(csv, "w").write("\n".join(rows) + "\n")
    record = os.path.join(OUT, "record_openface")
    r = subprocess.run([EXE, "--sketch", os.path.join(DATA, "london/sketch/001.tem"), "--landmarks",
                        os.path.join(DATA, "london/neutral/001.pts"), "--k", "20", "--lambda", "0.1", "--replay", csv,
                        "--fps", "100", "--replay-delay", "0.2", "--osf-port", str(free_port(socket.SOCK_DGRAM)),
                        "--http-port", "0", "--record", record, "--idle-exit", "1"], capture_output=True, text=True, timeout=120)
    _, packets = read_csv(os.path.join(record, "packets.csv")) if r.returncode == 0 else (None, [])
    from_tracker = sum(1 for p in packets if p[3] != "lost")
    superseded = int(r.stdout.split(" superseded")[0].rsplit(", ", 1)[1]) if r.returncode == 0 else -1
    check(r.returncode == 0 and f"{len(rows) - 1} rows: {kept} frames" in r.stdout and from_tracker + superseded == kept,
          f"an OpenFace CSV replays: {kept} of {len(rows) - 1} rows kept, {from_tracker} frames from the tracker "
          f"recorded (exit {r.returncode}) {r.stderr.strip()[:200]}")


def write_error():
    """A record that cannot be written (ulimit -f as a full disk would) ends the run with exit 1
    naming the file and the reason, and leaves no DONE and no .partial file."""
    record = os.path.join(OUT, "record_write_error")
    command = [EXE, "--sketch", os.path.join(DATA, "london/sketch/001.tem"), "--landmarks",
               os.path.join(DATA, "london/neutral/001.pts"), "--k", "20", "--lambda", "0.1", "--replay",
               os.path.join(DATA, "tracks/pyfeat_man.lm68.txt"), "--fps", "100", "--replay-delay", "0.2",
               "--osf-port", str(free_port(socket.SOCK_DGRAM)), "--http-port", "0", "--record", record,
               "--idle-exit", "1"]
    r = subprocess.run(["bash", "-c", 'ulimit -f 100; exec "$0" "$@"', *command], capture_output=True, text=True,
                       timeout=120)
    left = sorted(os.listdir(record)) if os.path.isdir(record) else []
    check(r.returncode == 1 and ".csv: writing failed (File too large)" in r.stderr and
          not any(f == "DONE" or f.endswith(".partial") for f in left),
          f"a record beyond the file size limit: exit {r.returncode}, {r.stderr.strip()[:120]}, left {left}")


def main():
    os.makedirs(OUT, exist_ok=True)
    if not any(os.path.exists(b) for b in ("/usr/lib/chromium/chromium", "/usr/bin/chromium")):
        print("SKIPPED: Debian's chromium is not installed (scripts/install-deps.sh installs it)")
        return
    refusals()
    write_error()
    openface_replay()
    record = os.path.join(OUT, "record")
    vmc = VmcReceiver(); vmc.start()
    osf_port, http_port = free_port(socket.SOCK_DGRAM), free_port()
    command = [EXE, "--sketch", os.path.join(DATA, "london/sketch/001.tem"), "--landmarks", os.path.join(DATA, "london/neutral/001.pts"),
               "--k", "20", "--lambda", "0.1", "--replay", TRACK, "--fps", str(FPS), "--replay-delay", "page",
               "--osf-port", str(osf_port), "--http-port", str(http_port), "--vmc", f"127.0.0.1:{vmc.port}",
               "--record", record, "--idle-exit", "1.5"]
    print(" ".join(command), flush=True)
    log = open(os.path.join(OUT, "netsketch-live.log"), "w")
    tool = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, text=True)
    try:
        run_live(tool, log.name, record, osf_port, http_port, vmc)
    finally:
        if tool.poll() is None:
            tool.kill()


def run_live(tool, log_name, record, osf_port, http_port, vmc):
    deadline = time.time() + 120  # the rig's set-up, on a loaded machine
    while "netsketch-live: ready" not in open(log_name).read():
        if tool.poll() is not None or time.time() > deadline:
            sys.exit("netsketch-live did not get ready: " + open(log_name).read())
        time.sleep(0.1)
    base = f"http://127.0.0.1:{http_port}"
    rig = json.load(urllib.request.urlopen(base + "/rig.json", timeout=10))
    # Only its own page is served: another Host, or a POST from another page's Origin, is refused.
    for path, headers, what in (("/calibrate", {"Host": f"rebound.invalid:{http_port}"}, "another Host"),
                                ("/calibrate", {"Origin": "http://page.invalid"}, "another page's Origin"),
                                ("/events", {"Sec-Fetch-Site": "cross-site"}, "another site's <img>")):
        try:
            urllib.request.urlopen(urllib.request.Request(base + path, data=b"" if path == "/calibrate" else None,
                                                          headers=headers), timeout=10)
            code = 200
        except urllib.error.HTTPError as e:
            code = e.code
        check(code == 403, f"{path} with {what} is refused: HTTP {code}")
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:  # not OpenSeeFace packets: counted, ignored
        for garbage in (b"hello", b"\0" * 1784, b"\xff" * 1786):
            s.sendto(garbage, ("127.0.0.1", osf_port))
    browser = Browser()
    shown = {}
    stalled = None
    try:
        tabs = {n: browser.open(f"{base}/?frames={n}") for n in (30, 200)}
        overlay = browser.open(f"{base}/?frames=40&background=transparent&panel=0&stroke=%23c00", transparent=True)
        # A page that stops reading: its stream fills the socket buffers and its thread waits;
        # the frame loop must not (every packet still becomes a frame, checked below).
        stalled = socket.create_connection(("127.0.0.1", http_port))
        stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        stalled.sendall(f"GET /events HTTP/1.1\r\nHost: 127.0.0.1:{http_port}\r\n\r\n".encode())
        deadline = time.time() + 90
        for n, tab in tabs.items():
            while browser.evaluate(tab, "document.title") != "netsketch-live: stopped":
                if time.time() > deadline:
                    sys.exit(f"the page with frames={n} did not stop in time: {browser.evaluate(tab, 'drawn')} frames drawn")
                time.sleep(0.1)
            time.sleep(0.3)  # the last frame painted
            shown[n] = dict(frame=browser.evaluate(tab, "lastFrame"), view=browser.evaluate(tab, "view"),
                            latency=browser.evaluate(tab, "summary()"), png=browser.screenshot(tab))
            open(os.path.join(OUT, f"page_{n}.png"), "wb").write(shown[n]["png"])
        while browser.evaluate(overlay, "document.title") != "netsketch-live: stopped":
            if time.time() > deadline:
                sys.exit("the overlay page did not stop in time")
            time.sleep(0.1)
        time.sleep(0.3)
        shown["overlay"] = dict(frame=browser.evaluate(overlay, "lastFrame"), view=browser.evaluate(overlay, "view"),
                                png=browser.screenshot(overlay, width=900))
        open(os.path.join(OUT, "page_overlay.png"), "wb").write(shown["overlay"]["png"])
    finally:
        browser.close()
    tool.wait(timeout=120)
    output = open(log_name).read()
    vmc.done = True
    print(output, flush=True)
    check(tool.returncode == 0, f"netsketch-live stopped by itself (--idle-exit), exit {tool.returncode}")
    check(os.path.exists(os.path.join(record, "DONE")), "the record is complete (DONE)")
    check("3 not OpenSeeFace packets" in output, "the three garbage datagrams counted, nothing else")
    if stalled:
        stalled.close()
    replayed = sum(1 for l in open(TRACK) if l.strip() and not l.startswith("#"))
    _, packet_rows = read_csv(os.path.join(record, "packets.csv"))
    animated = sum(1 for p in packet_rows if p[3] != "lost")
    superseded = int(output.split(" superseded")[0].rsplit(", ", 1)[1])
    check(animated + superseded == replayed and f"replay: {replayed} of {replayed} frames sent" in output,
          f"every one of the {replayed} replayed packets became a frame ({animated}) or was superseded by a newer "
          f"one ({superseded}), with a page that stopped reading its stream")

    # The page shows the rig's frames.
    _, sketch_rows = read_csv(os.path.join(record, "sketch.csv"))
    sketch = {int(r[0]): [float(v) for v in r[1:]] for r in sketch_rows}
    overlay = shown.pop("overlay")
    _, alpha = png_pixels(overlay["png"])
    clear = sum(a == 0 for row in alpha for a in row) / (len(alpha) * len(alpha[0]))
    panel = sum(a > 0 for row in alpha for a in row[480:])
    on_ink, explained, inked = match([row[:480] for row in alpha], stroke_samples(rig["strokes"], sketch[overlay["frame"]],
                                     overlay["view"]), 2, inked=lambda a: a > 128)
    check(clear > 0.8 and panel == 0 and on_ink >= 0.9 and explained >= 0.9,
          f"the OBS overlay (?background=transparent&panel=0): {clear:.2f} of the page clear, {panel} pixels where "
          f"the panel was, frame {overlay['frame']}'s strokes on its {inked} opaque pixels {on_ink:.3f}, those on "
          f"the strokes {explained:.3f}")
    for n, s in shown.items():
        gray = png_gray(s["png"])
        on_dark, explained, dark = match(gray, stroke_samples(rig["strokes"], sketch[s["frame"]], s["view"]), 2)
        check(on_dark >= 0.9 and explained >= 0.9 and dark > 500,
              f"page frames={n}: frame {s['frame']}'s strokes on the screenshot's dark pixels {on_dark:.3f}, "
              f"its {dark} dark pixels on the strokes {explained:.3f} (>= 0.9 each)")
        lat = s["latency"]
        check(lat["frames"] > 0 and 0 < lat["median_ms"] < 1000,
              f"page frames={n}: packet to page event median {lat['median_ms']:.2f} ms, p95 {lat['p95_ms']:.2f} ms")
    a, b = (shown[n] for n in (30, 200))
    # The control: the other frame's strokes do not fit a screenshot, so the match can fail.
    on_dark, explained, _ = match(png_gray(b["png"]), stroke_samples(rig["strokes"], sketch[a["frame"]], b["view"]), 2)
    check(min(on_dark, explained) < 0.9, f"control: frame {a['frame']}'s strokes on frame {b['frame']}'s screenshot "
                                         f"{on_dark:.3f} and {explained:.3f} (one below 0.9)")
    moved = max(abs(x - y) for x, y in zip(sketch[a["frame"]], sketch[b["frame"]]))
    ga, gb = png_gray(a["png"]), png_gray(b["png"])
    differing = sum(x != y for ra, rb in zip(ga, gb) for x, y in zip(ra, rb))
    check(b["frame"] > a["frame"] and moved > 1 and differing > 200,
          f"the page updates: frames {a['frame']} and {b['frame']} (points up to {moved:.1f} px apart), {differing} pixels differ")

    # Parameters: in range, at rest while calibrating, the mouth following the performer.
    names, rows = read_csv(os.path.join(record, "parameters.csv"))
    _, packets = read_csv(os.path.join(record, "packets.csv"))
    values = [[float(v) for v in r[1:]] for r in rows]
    ranges = {n: (-30, 30) if n.startswith("ParamAngle") else (-1, 1) if n in ("ParamBrowLY", "ParamBrowRY", "ParamMouthForm") else (0, 1)
              for n in names[1:]}
    check(all(ranges[n][0] <= v[i] <= ranges[n][1] for v in values for i, n in enumerate(names[1:])),
          f"every parameter in its range over {len(values)} frames")
    rest = [v for v, p in zip(values, packets) if p[3] == "calibrating"]
    at_rest = max(abs(x - (1 if n in ("ParamEyeLOpen", "ParamEyeROpen") else 0)) for v in rest for n, x in zip(names[1:], v))
    check(len(rest) > 0 and at_rest <= 0.05, f"{len(rest)} calibrating frames at the neutral: largest |parameter - rest| {at_rest:.3g}")
    track = {}
    for line in open(TRACK):
        if line.startswith("#") or not line.strip():
            continue
        f = [float(v) for v in line.split()]
        track[int(f[0])] = f[1:]
    mouth = lambda p: math.dist(p[124:126], p[132:134]) / math.dist(p[72:74], p[90:92])
    live = [(v[names.index("ParamMouthOpenY") - 1], mouth(track[round(float(p[1]) * FPS)]))
            for v, p in zip(values, packets) if p[3] == "live"]
    r = correlation([x for x, _ in live], [y for _, y in live])
    check(r >= 0.9, f"ParamMouthOpenY follows the performer's mouth opening: correlation {r:.3f} over {len(live)} live frames")

    # VMC: bundle for bundle what parameters.csv says was sent.
    first = names.index("jawOpen")
    sent = [dict(zip(names[first:], v[first - 1:])) for v in values]
    got = vmc.frames
    same = len(got) == len(sent) and all(
        g.keys() == s.keys() and all(abs(g[k] - s[k]) <= 1e-6 * max(1, abs(s[k])) for k in s) for g, s in zip(got, sent))
    check(not vmc.errors and same, f"VMC: {len(got)} bundles received of {len(sent)} frames, each equal to its "
                                   f"parameters.csv row, {len(vmc.errors)} malformed {vmc.errors[:2]}")
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("check_live: all checks passed")


main()
