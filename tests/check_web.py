#!/usr/bin/env python3
"""The browser build against the native one (issue 17).

Serves build-web/ on 127.0.0.1 (http.server, a free port), takes headless Chromium
screenshots of index.html?bare=1&paused=1&frame=N for a few shapes, shadings and frames, and
of the example demo (demo=assets/demos/intro.toml), and checks each equal, pixel for pixel, to
`mode13 capture` (--demo) of the same frame at 640x480.
Then checks that pages with bad parameters show an error, drives a page through a drop of
an OBJ with its .mtl and the keys E, r, W and S (web_interact.mjs: the ramp spec and the
screenshot must arrive as downloads), plays the example demo with its music (web_sound.mjs:
the samples decoded are the module's WAV, the frame follows the AudioContext's time), and
reports the build's size.

Exit 77 (ctest: skipped) with a message when Chromium or the web build is missing.
usage: check_web.py MODE13_EXE BUILD_WEB_DIR
"""
import functools
import gzip
import http.server
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import zlib

SKIP = 77

# (URL parameters, the same scene as mode13 capture options, frame)
CASES = [
    ("shape=sphere&shading=flat&ramp=9", ["--shape", "sphere", "--shading", "flat", "--ramp", "9"], 40),
    ("shape=torus", ["--shape", "torus"], 0),
    ("shape=torus&shading=flat", ["--shape", "torus", "--shading", "flat"], 25),
    ("shape=cube&ambient=6&yaw=30", ["--shape", "cube", "--ambient", "6", "--yaw", "30"], 7),
    ("mesh=assets/l_prism.obj&shading=gouraud", ["--mesh", "assets/l_prism.obj"], 12),
]
# A demo file: the page at frame 700 against capture --demo at 1 frame a second, whose
# frame 10 is the demo's 700 (and frame 9 its 630).
DEMO = ("demo=assets/demos/intro.toml", ["--demo", "assets/demos/intro.toml", "--fps", "1"], 700, 10)
# A demo with music, played with its sound.
SOUND_DEMO = "assets/demos/intro.toml"
# URL parameters a page must refuse with an error on the page, and a word of that error.
BAD = [("shape=dodecahedron", "shape"), ("colour=red", "unknown URL parameter"),
       ("paused=yes", "paused"), ("frame=-3", "frame"), ("yaw=nan", "yaw"),
       ("mesh=assets/l_prism.obj%00.png", "NUL")]


def read_png(path):
    """(width, height, RGB bytes) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6) and body[12] == 0, f"{path}: not 8-bit RGB(A)"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride = zlib.decompress(idat), width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):  # undo the row filters (PNG spec, 9.2)
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
            if kind == 1: line[i] = (line[i] + a) & 255
            elif kind == 2: line[i] = (line[i] + b) & 255
            elif kind == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line) if channels == 3 else bytes(v for j, v in enumerate(line) if j % 4 != 3))
        prev = line
    return width, height, b"".join(rows)


def chromium_command():
    for name in ("chromium", "chromium-browser"):
        if shutil.which(name):
            return name
    return None


def chromium(browser, profile, url, *what):
    """Runs headless Chromium on url with `what` (--screenshot=... or --dump-dom); stdout."""
    command = [browser, "--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--no-first-run", "--disable-quic", "--disable-gpu-vsync", f"--user-data-dir={profile}",
               "--hide-scrollbars", "--force-device-scale-factor=1", "--window-size=640,480",
               "--virtual-time-budget=4000", *what, url]
    if os.geteuid() == 0:
        command.insert(1, "--no-sandbox")  # Chromium's sandbox refuses to run as root
    # On a loaded machine headless Chromium now and then never ends (its zygote lost): a hang
    # guard, then one more try with a fresh profile. No time is asserted.
    for attempt in range(2):
        try:
            done = subprocess.run(command, capture_output=True, text=True, timeout=180)
            break
        except subprocess.TimeoutExpired:
            print(f"chromium hung on {url}; trying again")
            command[command.index(f"--user-data-dir={profile}")] = f"--user-data-dir={profile}-again"
            profile += "-again"
    else:
        sys.exit(f"chromium hung twice on {url}")
    if done.returncode != 0:
        sys.exit(f"chromium failed ({done.returncode}) on {url}:\n{done.stderr[-2000:]}")
    return done.stdout


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    mode13, web = sys.argv[1], sys.argv[2]
    browser = chromium_command()
    if not browser:
        print("skipped: no chromium (tools/web installs it)")
        return SKIP
    if not all(os.path.exists(os.path.join(web, f)) for f in ("index.html", "mode13.js", "mode13.wasm")):
        print(f"skipped: no web build in {web} (run tools/web)")
        return SKIP
    sizes = {f: os.path.getsize(os.path.join(web, f)) for f in ("mode13.js", "mode13.wasm")}
    both = b"".join(open(os.path.join(web, f), "rb").read() for f in sizes)
    print(f"build size: mode13.js {sizes['mode13.js']} B, mode13.wasm {sizes['mode13.wasm']} B, "
          f"gzip -9 together {len(gzip.compress(both, 9))} B")

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass
    handler = functools.partial(Quiet, directory=web)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)  # port 0: a free one
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/index.html"
    work = tempfile.mkdtemp(prefix="mode13-web-")
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    failures = []
    try:
        cases = [(query, options + ["--frames", str(frame + 1)], frame, frame) for query, options, frame in CASES]
        for n, (query, options, frame, captured) in enumerate(cases + [DEMO]):
            shot = os.path.join(work, f"web-{n}.png")
            chromium(browser, os.path.join(work, f"profile-{n}"),
                     f"{base}?bare=1&paused=1&frame={frame}&{query}", f"--screenshot={shot}")
            folder = os.path.join(work, f"capture-{n}")
            subprocess.run([mode13, "capture", *options, "--size", "640x480",
                            "--out", folder], check=True, capture_output=True, cwd=source)
            want = read_png(os.path.join(folder, f"frame-{captured:04d}.png"))
            got = read_png(shot)
            if got[:2] != want[:2]:
                failures.append(f"{query} frame {frame}: the page is {got[0]}x{got[1]}, not {want[0]}x{want[1]}")
                continue
            differ = [i for i in range(0, len(want[2]), 3) if got[2][i:i + 3] != want[2][i:i + 3]]
            lit = sum(1 for i in range(0, len(want[2]), 3) if want[2][i:i + 3] != b"\0\0\0")
            print(f"{query} frame {frame}: {len(differ)} of {want[0] * want[1]} pixels differ "
                  f"({lit} not black in the capture)")
            if lit == 0:
                failures.append(f"{query} frame {frame}: the capture is all black (no object to compare)")
            if captured > 0:  # the comparison can fail: the frame before differs from the page
                before = read_png(os.path.join(folder, f"frame-{captured - 1:04d}.png"))[2]
                if before == got[2]:
                    failures.append(f"{query} frame {frame}: the page equals the capture's frame {captured - 1} too")
            if differ:
                x, y = (differ[0] // 3) % want[0], (differ[0] // 3) // want[0]
                failures.append(f"{query} frame {frame}: {len(differ)} pixels differ, first at ({x}, {y}); "
                                f"see {shot} and {folder}")
        for n, (query, word) in enumerate(BAD):
            dom = chromium(browser, os.path.join(work, f"profile-bad-{n}"), f"{base}?bare=1&{query}", "--dump-dom")
            found = re.search(r'<div id="error">(.*?)</div>', dom, re.S)
            text = found.group(1).strip() if found else ""
            print(f"?{query}: the page shows {text!r}")
            if word not in text:
                failures.append(f"?{query}: the page shows no error naming {word!r} ({text!r})")
        # Drop, the ramp editor's W and the screenshot's S, through the DevTools protocol
        # (Node's WebSocket); skipped, saying so, with a Node that has none.
        interact = os.path.join(os.path.dirname(os.path.abspath(__file__)), "web_interact.mjs")
        node = shutil.which("node")
        has_socket = node and subprocess.run(
            [node, "--experimental-websocket", "-e", "process.exit(typeof WebSocket === 'function' ? 0 : 1)"],
            capture_output=True).returncode == 0
        if not has_socket:
            print("drop, W and S: skipped (needs Node 20.10 or later for its WebSocket)")
        else:
            done = subprocess.run([node, "--experimental-websocket", interact, browser, f"{base}?shape=cube",
                                   os.path.join(work, "interact")], capture_output=True, text=True, timeout=300)
            print(done.stdout.strip())
            if done.returncode != 0:
                failures.append(f"drop, W and S: {done.stdout.strip()} {done.stderr[-1000:]}")
        # The example demo's music through Web Audio (web_sound.mjs): its samples, and the
        # frame following the AudioContext's time. Skipped, saying so, when the demo has no
        # music or the web build no WAV of it (tools/web renders them).
        demo_text = open(os.path.join(source, SOUND_DEMO)).read()
        music = re.search(r'^music\s*=\s*"([^"]+)"', demo_text, re.M)
        rate = re.search(r'^rate\s*=\s*(\d+)', demo_text, re.M)
        module = os.path.normpath(os.path.join(os.path.dirname(SOUND_DEMO), music.group(1))) if music else None
        if not has_socket:
            print("sound: skipped (needs Node 20.10 or later for its WebSocket)")
        elif not module or not os.path.exists(os.path.join(web, module + ".wav")):
            print(f"sound: skipped ({SOUND_DEMO} has no music, or {web} no WAV of it: run tools/web)")
        else:
            wav = os.path.join(work, "music.wav")
            subprocess.run([mode13, "music", module, "--out", wav], check=True, capture_output=True, cwd=source)
            sound = os.path.join(os.path.dirname(os.path.abspath(__file__)), "web_sound.mjs")
            done = subprocess.run([node, "--experimental-websocket", sound, browser, f"{base}?bare=1&demo={SOUND_DEMO}",
                                   os.path.join(work, "sound"), wav, rate.group(1) if rate else "70"],
                                  capture_output=True, text=True, timeout=300)
            print(done.stdout.strip())
            if done.returncode != 0:
                failures.append(f"sound: {done.stdout.strip()} {done.stderr[-1000:]}")
        # A good page shows none.
        dom = chromium(browser, os.path.join(work, "profile-good"), f"{base}?bare=1&shape=cube", "--dump-dom")
        if not re.search(r'<div id="error"></div>', dom):
            failures.append("?shape=cube: the page shows an error")
    finally:
        server.shutdown()
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
