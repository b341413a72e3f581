"""lumina batch against pyrender on OSMesa: the same objects, the same views.

    PYOPENGL_PLATFORM=osmesa python bench/batch.py [--lumina target/release/lumina]
        [--models ../shared/models] [--objects 200] [--views 12] [--size 512]

(from the repository's root; pyrender needs `pip install pyrender PyOpenGL==3.1.7
trimesh` then `pip install -U networkx` (pyrender pins networkx 2.2, which Python
3.10 and later cannot import), and Mesa's libOSMesa.)

The manifest cycles through the bunny, the teapot and the res3 and res2 dragons
until it names `--objects` objects. lumina renders it with `lumina batch
MANIFEST -o OUT --views N --size S×S` (an orbit at 30° elevation, each object
fitted, a headlight, one sample per pixel), timed from the command's start to
its end: loading each file, placing it, drawing every view, writing the PNGs
and the camera files.

pyrender then does the same work in one process, one object after another: it
reads the mesh file (trimesh; the gzipped PLY inflated first), uploads it, and
for each of lumina's views (the camera-to-world matrices of its
transforms.json, the same 45° vertical field of view) moves the camera and a
directional headlight, renders, reads the color back and writes it as PNG
(Pillow, fast compression), as lumina does. One OffscreenRenderer serves all
objects. Both report objects/s and views/s over the wall-clock time; for
pyrender, the time of its render calls alone is given too.
"""

from __future__ import annotations

import argparse
import gzip
import io
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

MODELS = ["bunny.obj", "teapot.obj", "dragon_vrip_res3.ply.gz", "dragon_vrip_res2.ply.gz"]


def load_trimesh(path):
    import trimesh

    if path.endswith(".gz"):
        with gzip.open(path, "rb") as f:
            data = f.read()
        kind = path[:-3].rsplit(".", 1)[1]
        return trimesh.load(io.BytesIO(data), file_type=kind, process=False, force="mesh")
    return trimesh.load(path, process=False, force="mesh")


def run_pyrender(objects, out, size):
    import numpy as np
    import pyrender
    from PIL import Image

    renderer = pyrender.OffscreenRenderer(size, size)
    views = render_s = 0.0
    t0 = time.perf_counter()
    for i, (path, transforms) in enumerate(objects):
        tm = load_trimesh(path)
        scene = pyrender.Scene(bg_color=[0.0, 0.0, 0.0, 1.0], ambient_light=[0.04, 0.04, 0.04])
        scene.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
        camera = scene.add(pyrender.PerspectiveCamera(yfov=np.radians(45.0), aspectRatio=1.0))
        light = scene.add(pyrender.DirectionalLight(color=[1.0, 1.0, 1.0], intensity=1.0))
        folder = os.path.join(out, f"{i:06d}")
        os.makedirs(folder, exist_ok=True)
        for k, frame in enumerate(transforms["frames"]):
            pose = np.array(frame["transform_matrix"])
            scene.set_pose(camera, pose)
            scene.set_pose(light, pose)
            t = time.perf_counter()
            color, _ = renderer.render(scene)
            render_s += time.perf_counter() - t
            Image.fromarray(color).save(os.path.join(folder, f"{k:03d}.png"), compress_level=1)
            views += 1
    wall = time.perf_counter() - t0
    renderer.delete()
    return wall, render_s, int(views)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lumina", default="target/release/lumina")
    ap.add_argument("--models", default="../shared/models")
    ap.add_argument("--objects", type=int, default=200)
    ap.add_argument("--views", type=int, default=12)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--no-pyrender", action="store_true")
    args = ap.parse_args()

    work = tempfile.mkdtemp(prefix="lumina-batch-bench-")
    manifest = os.path.join(work, "manifest.txt")
    paths = [os.path.abspath(os.path.join(args.models, MODELS[i % len(MODELS)])) for i in range(args.objects)]
    with open(manifest, "w") as f:
        f.write("\n".join(paths) + "\n")

    out = os.path.join(work, "lumina")
    cmd = [args.lumina, "batch", manifest, "-o", out, "--views", str(args.views), "--size", f"{args.size}x{args.size}"]
    print("$", " ".join(cmd), file=sys.stderr)
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    lumina_s = time.perf_counter() - t0
    if done.returncode != 0:
        sys.exit(f"lumina batch failed ({done.returncode}): {done.stderr[-2000:]}")
    summary = done.stdout.strip().splitlines()[-1]
    print(summary, file=sys.stderr)
    lumina_views = args.objects * args.views

    rows = [("lumina batch (CLI)", lumina_s, None, lumina_views)]
    gl = "not run"
    if not args.no_pyrender:
        objects = []
        for i, p in enumerate(paths):
            with open(os.path.join(out, f"{i:06d}", "transforms.json")) as f:
                objects.append((p, json.load(f)))
        try:
            wall, render_s, views = run_pyrender(objects, os.path.join(work, "pyrender"), args.size)
            from OpenGL import GL  # noqa: F401 - the context is gone; name the library instead

            gl = "pyrender on OSMesa"
            rows.append(("pyrender on OSMesa (Python)", wall, render_s, views))
        except Exception as e:  # noqa: BLE001 - the reason goes into the output
            gl = f"pyrender failed: {type(e).__name__}: {e}"
            print(gl, file=sys.stderr)

    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    counts = {m: sum(1 for p in paths if p.endswith(m)) for m in MODELS}
    print(f"CPU: {cpu}, {os.cpu_count()} logical cores; Python {platform.python_version()}; {gl}")
    print(f"{args.objects} objects ({', '.join(f'{n}× {m}' for m, n in counts.items())}), "
          f"{args.views} views each at {args.size}×{args.size}, 1 sample per pixel\n")
    print("| renderer | objects | views | wall s | objects/s | views/s | render calls only, views/s |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, wall, render_s, views in rows:
        only = f"{views / render_s:.1f}" if render_s else ""
        print(f"| {name} | {args.objects} | {views} | {wall:.1f} | {args.objects / wall:.2f} | {views / wall:.1f} | {only} |")
    if len(rows) == 2:
        print(f"\nlumina ÷ pyrender, objects/s: {rows[1][1] / rows[0][1]:.1f}×")
    print(f"\nlumina's own summary: {summary}")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
