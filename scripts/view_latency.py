#!/usr/bin/env python3
"""Latency and idle load of `lumina view`, under Xvfb, from its --log lines.

    scripts/view_latency.py LUMINA SCENE [--size WxH] [--steps N] [--follow S] [--idle S]

Starts Xvfb, opens SCENE, and then:
  * drags N separate steps (mouse down, one move, up, waiting for each to
    settle) and reports, per step, the time from the handled drag event to
    the first frame of that view shown (the preview, or the exact frame when
    the scene has one sample) and to its exact frame;
  * drags continuously for S seconds (a move every 8 ms) and reports the
    frames shown per second while the mouse moves;
  * leaves the window alone for S seconds and reports the processor time the
    process used (utime + stime from /proc), as a share of one core.
Needs Xvfb and xdotool (apt-get install xvfb xdotool).
"""

import argparse
import os
import re
import statistics
import subprocess
import tempfile
import threading
import time

LINE = re.compile(r"lumina: view: (?P<what>.*) t_ms=(?P<t>[0-9.]+)$")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lumina")
    ap.add_argument("scene")
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--follow", type=float, default=3.0)
    ap.add_argument("--idle", type=float, default=10.0)
    a = ap.parse_args()

    tmp = tempfile.mkdtemp()
    fd = os.path.join(tmp, "display")
    xvfb = subprocess.Popen(
        f"exec Xvfb -displayfd 3 -screen 0 1920x1080x24 -nolisten tcp -noreset 3>'{fd}'",
        shell=True, stderr=subprocess.DEVNULL)
    while not (os.path.exists(fd) and open(fd).read().endswith("\n")):
        time.sleep(0.02)
    env = dict(os.environ, DISPLAY=":" + open(fd).read().strip())
    view = subprocess.Popen([a.lumina, "view", a.scene, "--size", a.size, "--log"],
                            cwd=tmp, env=env, stderr=subprocess.PIPE, text=True)
    lines = []

    def read():
        for line in view.stderr:
            m = LINE.search(line.strip())
            if m:
                lines.append((float(m["t"]), m["what"]))

    threading.Thread(target=read, daemon=True).start()

    def xdo(*args):
        subprocess.run(["xdotool", *map(str, args)], env=env, check=True)

    def wait(pred, timeout=120):
        start = time.time()
        while time.time() - start < timeout:
            for t, w in list(lines):
                if pred(w):
                    return t
            time.sleep(0.005)
        raise SystemExit(f"timed out; log: {lines[-20:]}")

    wait(lambda w: w.startswith("frame gen=1 exact"))
    wid = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", os.path.basename(a.scene)],
                         env=env, capture_output=True, text=True).stdout.split()[0]
    xdo("windowfocus", "--sync", wid)
    w, h = map(int, a.size.split("x"))

    first, exact = [], []
    for i in range(a.steps):
        n = len(lines)
        x0, y0 = w // 2, h // 2
        xdo("mousemove", "--window", wid, x0, y0, "mousedown", 1,
            "mousemove", "--window", wid, x0 + 12, y0 + (3 if i % 2 else -3), "mouseup", 1)
        start = time.time()
        while not [x for _, x in lines[n:] if x.startswith("event drag")]:
            if time.time() - start > 60:
                raise SystemExit(f"no drag event; log: {lines[-20:]}")
            time.sleep(0.005)
        t_event, what = [(t, x) for t, x in lines[n:] if x.startswith("event drag")][0]
        gen = what.split("gen=")[1].split()[0]
        t_first = wait(lambda s: s.startswith(f"frame gen={gen} "))
        t_exact = wait(lambda s: s.startswith(f"frame gen={gen} exact"))
        first.append(t_first - t_event)
        exact.append(t_exact - t_event)
        time.sleep(0.2)

    n = len(lines)
    xdo("mousemove", "--window", wid, w // 4, h // 2, "mousedown", 1)
    start = time.time()
    k = 0
    while time.time() - start < a.follow:
        xdo("mousemove_relative", "--", 2 if (k // 100) % 2 == 0 else -2, 0)
        k += 1
        time.sleep(0.008)
    xdo("mouseup", 1)
    moves = [t for t, s in lines[n:] if s.startswith("event drag")]
    frames = [t for t, s in lines[n:] if s.startswith("frame") and moves and moves[0] <= t <= moves[-1]]
    fps = (len(frames) - 1) / ((frames[-1] - frames[0]) / 1000) if len(frames) > 1 else 0.0

    time.sleep(1.0)
    stat = lambda: sum(int(v) for v in open(f"/proc/{view.pid}/stat").read().rsplit(")", 1)[1].split()[11:13])
    tick = os.sysconf("SC_CLK_TCK")
    c0, t0 = stat(), time.time()
    time.sleep(a.idle)
    c1, t1 = stat(), time.time()
    idle = (c1 - c0) / tick / (t1 - t0) * 100

    xdo("key", "q")
    view.wait(timeout=30)
    xvfb.kill()
    ms = lambda v: f"median {statistics.median(v):.1f} ms, max {max(v):.1f} ms"
    print(f"scene {a.scene} at {a.size}, {a.steps} drag steps")
    print(f"  first frame after the drag event: {ms(first)}")
    print(f"  exact frame after the drag event: {ms(exact)}")
    print(f"  following a {a.follow:.0f} s drag: {len(moves)} drag events, {len(frames)} frames shown, {fps:.1f} frames/s")
    print(f"  idle over {a.idle:.0f} s: {idle:.2f} % of one core")


if __name__ == "__main__":
    main()
