"""Writes the textured teapot of examples/textured/: the teapot of
examples/teapot.obj with cylindrical texture coordinates (u around the y
axis, v up it), a UV grid texture drawn here, its .mtl, and the GLB that
trimesh converts it to. Run from the repository's root:

    python3 -m venv /tmp/tv && /tmp/tv/bin/pip install trimesh==5.2.5 numpy pillow
    /tmp/tv/bin/python examples/textured/make.py
"""
import math
import pathlib

import numpy as np
import trimesh
from PIL import Image

here = pathlib.Path(__file__).parent
src = here.parent / "teapot.obj"

# The texture: 256×256, a checker of 8×8 cells in two tones, each cell's
# column hue-shifted, with dark grid lines: every part of the mapping shows.
size, cells = 256, 8
y, x = np.mgrid[0:size, 0:size]
cx, cy = x * cells // size, y * cells // size
hue = cx / cells
base = np.stack([0.5 + 0.5 * np.cos(2 * math.pi * (hue + k / 3)) for k in range(3)], axis=-1)
tone = np.where((cx + cy) % 2 == 0, 1.0, 0.55)[..., None]
img = base * tone * 0.85 + 0.1
line = ((x % (size // cells)) < 2) | ((y % (size // cells)) < 2)
img[line] = 0.08
Image.fromarray((img * 255).round().astype(np.uint8)).save(here / "uvgrid.png")

# The mesh with texture coordinates: u the angle around y, v
# the height (v = 0 at the top of the image: written to the OBJ as 1 − v,
# since an OBJ's v grows up).
verts, faces = [], []
for line_ in src.read_text().splitlines():
    if line_.startswith("v "):
        verts.append([float(t) for t in line_.split()[1:4]])
    elif line_.startswith("f "):
        faces.append([int(t.split("/")[0]) for t in line_.split()[1:]])
verts = np.array(verts)
lo, hi = verts[:, 1].min(), verts[:, 1].max()
u = (np.arctan2(verts[:, 2], verts[:, 0]) / (2 * math.pi)) % 1.0
v = (hi - verts[:, 1]) / (hi - lo)
out = ["# The Utah teapot (examples/teapot.obj) with cylindrical texture coordinates, by make.py",
       "mtllib teapot_uv.mtl", "usemtl grid"]
out += [f"v {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}" for p in verts]
# A face across the seam (u = 0 at +x) takes its corners near 0 as near 1:
# texture coordinates per corner.
vt, fs = [], []
for f in faces:
    us = [u[i - 1] for i in f]
    wrap = max(us) - min(us) > 0.5
    corners = []
    for i, uu in zip(f, us):
        vt.append((uu + 1.0 if wrap and uu < 0.5 else uu, v[i - 1]))
        corners.append(f"{i}/{len(vt)}")
    fs.append("f " + " ".join(corners))
out += [f"vt {a:.6f} {1 - b:.6f}" for a, b in vt]
out += fs
(here / "teapot_uv.obj").write_text("\n".join(out) + "\n")
(here / "teapot_uv.mtl").write_text(
    "# The UV grid as the diffuse and ambient color, by make.py\nnewmtl grid\n"
    "Ka 1 1 1\nKd 0.9 0.9 0.9\nKs 0.3 0.3 0.3\nNs 40\nmap_Ka uvgrid.png\nmap_Kd uvgrid.png\n"
)
trimesh.load(here / "teapot_uv.obj", process=False).export(here / "teapot_uv.glb")
print("wrote", *(p.name for p in sorted(here.iterdir())))
