"""lumina from Python against pyrender on OSMesa, side by side, in one run.

    PYOPENGL_PLATFORM=osmesa python python/bench/bench.py [--size 512] [--rounds 5] [--frames 5]

(from the repository's root; pyrender needs `pip install pyrender PyOpenGL==3.1.7`:
pyrender pins PyOpenGL 3.1.0, whose OSMesa binding lacks OSMesaCreateContextAttribs.)

The same geometry goes to both: each mesh is read once by `lumina.Mesh.load` and handed
to pyrender as a `trimesh.Trimesh` of the same vertices and faces (smooth normals). Both
look from the same camera (45° above the front, at 2.2 bounding radii from the centre,
fov 40°) with one directional light, at SIZE × SIZE, one sample per pixel. A frame is
what a Python caller gets: lumina's `render(scene)` (the frame placed: vertex normals,
lighting products; drawn, resolved, returned as an array) against pyrender's
`OffscreenRenderer.render(scene)` (drawn, read back as color and depth arrays).

Rounds are interleaved (each round times every model with lumina, then with pyrender),
after one warm-up frame of each; the table gives each one's median over all its frames.
A `lumina.Scene` keeps the frame it placed for its last render, so lumina's frames after
the first only draw, as pyrender's draw geometry already in buffers; the last column
times, once a round, the first render of a new scene of the same mesh (the mesh placed in
the world, its vertex normals computed, then drawn).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

import numpy as np  # noqa: E402

import lumina  # noqa: E402

MODELS = [
    ("bunny", "examples/bunny.obj"),
    ("teapot", "examples/teapot.obj"),
    ("dragon (res2)", "/work/shared/models/dragon_vrip_res2.ply.gz"),
]


def look_at(eye, target, up=(0.0, 1.0, 0.0)):
    """The camera-to-world pose of a camera at `eye` looking at `target`
    (OpenGL's convention: it looks down its -z)."""
    eye, target, up = (np.asarray(x, dtype=np.float64) for x in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = s, u, -f, eye
    return pose


def view(mesh):
    v = mesh.vertices
    lo, hi = v.min(axis=0), v.max(axis=0)
    centre = (lo + hi) / 2
    radius = float(np.linalg.norm(hi - lo)) / 2
    eye = centre + radius * 2.2 * np.array([0.0, np.sin(np.radians(25)), np.cos(np.radians(25))])
    return centre, eye


def lumina_scene(mesh, size):
    centre, eye = view(mesh)
    return lumina.Scene(
        meshes=[{"mesh": mesh, "material": {"diffuse": [0.8, 0.8, 0.8], "specular": [0.3, 0.3, 0.3]}}],
        camera={"position": eye.tolist(), "target": centre.tolist(), "fov_y": 40},
        lights=[{"type": "directional", "direction": (centre - eye).tolist()}],
        image={"width": size, "height": size, "background": [0.1, 0.1, 0.12], "samples": 1},
        render={"shading": "phong"},
    )


def pyrender_scene(mesh, size):
    import pyrender
    import trimesh

    centre, eye = view(mesh)
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    scene = pyrender.Scene(bg_color=[0.1, 0.1, 0.12, 1.0], ambient_light=[0.2, 0.2, 0.2])
    scene.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
    pose = look_at(eye, centre)
    scene.add(pyrender.PerspectiveCamera(yfov=np.radians(40), aspectRatio=1.0), pose=pose)
    scene.add(pyrender.DirectionalLight(color=[1.0, 1.0, 1.0], intensity=3.0), pose=pose)
    renderer = pyrender.OffscreenRenderer(size, size)
    return scene, renderer


def timed(fn, frames):
    out = []
    for _ in range(frames):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return out


def gl_renderer_name():
    try:
        from OpenGL import GL

        return GL.glGetString(GL.GL_RENDERER).decode()
    except Exception as e:  # noqa: BLE001 - reported, not hidden
        return f"unknown ({e})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=5, help="frames per model and renderer in each round")
    args = ap.parse_args()

    meshes = [(name, lumina.Mesh.load(path)) for name, path in MODELS]
    lum = {name: lumina_scene(m, args.size) for name, m in meshes}
    try:
        pyr = {name: pyrender_scene(m, args.size) for name, m in meshes}
        gl = gl_renderer_name()
    except Exception as e:  # noqa: BLE001 - the reason goes into the table
        pyr, gl = {}, f"pyrender failed: {type(e).__name__}: {e}"
        print(gl, file=sys.stderr)

    times = {(name, who): [] for name, _ in meshes for who in ("lumina", "pyrender", "first")}
    lit = {}
    for name, _ in meshes:  # warm-up: shaders compiled, pages faulted in
        lit[name, "lumina"] = float((lumina.render(lum[name])["color"] > 30).mean())
        if name in pyr:
            scene, renderer = pyr[name]
            color, _ = renderer.render(scene)
            lit[name, "pyrender"] = float((color > 30).mean())
    for _ in range(args.rounds):
        for name, m in meshes:
            fresh = lumina_scene(m, args.size)  # its first render places the frame too
            times[name, "first"] += timed(lambda: lumina.render(fresh), 1)
            times[name, "lumina"] += timed(lambda: lumina.render(lum[name]), args.frames)
            if name in pyr:
                scene, renderer = pyr[name]
                times[name, "pyrender"] += timed(lambda: renderer.render(scene), args.frames)

    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print(f"CPU: {cpu}, {os.cpu_count()} logical cores; Python {platform.python_version()}; "
          f"OSMesa renderer: {gl}")
    print(f"{args.size}×{args.size}, 1 sample per pixel; {args.rounds} interleaved rounds × {args.frames} frames; "
          f"medians\n")
    print("| model | triangles | lumina from Python, ms/frame | pyrender on OSMesa, ms/frame | pyrender ÷ lumina "
          "| lumina, a scene's first render (placing included), ms |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, m in meshes:
        a = statistics.median(times[name, "lumina"]) * 1e3
        first = statistics.median(times[name, "first"]) * 1e3
        if times[name, "pyrender"]:
            b = statistics.median(times[name, "pyrender"]) * 1e3
            print(f"| {name} | {len(m.faces):,} | {a:.1f} | {b:.1f} | {b / a:.1f}× | {first:.1f} |")
        else:
            print(f"| {name} | {len(m.faces):,} | {a:.1f} | (did not run) | | {first:.1f} |")
    print("\nfraction of pixels lit (any channel > 30), as a check that both drew the model:")
    for (name, who), f in sorted(lit.items()):
        print(f"  {name}, {who}: {f:.3f}")


if __name__ == "__main__":
    main()
