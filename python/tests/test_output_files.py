"""`lumina render`'s extra outputs read by NumPy and Pillow, not by lumina:
the depth of a plane at a known pose against the ray–plane formula per
pixel, unit normals equal to the plane's, ids, and a 16-bit PNG."""

import math
import subprocess

import numpy as np

SCENE = """
[image]
width = 80
height = 60
[camera]
position = [0, 0, 5]
target = [0, 0, 0]
fov_y = 50
near = 0.5
far = 40
[[object]]
mesh = "sq.obj"
rotate = [-50, 1, 0, 0]
translate = [0, 0, -2]
"""

SQUARE = "v -4 -4 0\nv 4 -4 0\nv 4 4 0\nv -4 4 0\nf 1 2 3 4\n"


def render(cli, tmp_path, *args):
    (tmp_path / "scene.toml").write_text(SCENE)
    (tmp_path / "sq.obj").write_text(SQUARE)
    run = subprocess.run([str(cli), "render", str(tmp_path / "scene.toml"), *args], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


def test_plane_depth_normals_and_ids_from_numpy(cli, tmp_path):
    render(cli, tmp_path, "-o", str(tmp_path / "c.png"), "--depth", str(tmp_path / "d.npy"),
           "--normals", str(tmp_path / "n.npy"), "--ids", str(tmp_path / "i.npy"))
    depth, normals, ids = (np.load(tmp_path / f) for f in ["d.npy", "n.npy", "i.npy"])
    assert (depth.shape, depth.dtype) == ((60, 80), np.float32)
    assert (normals.shape, ids.dtype) == ((60, 80, 3), np.uint32)
    # The ray through each pixel centre of the camera at (0, 0, 5) looking
    # down -z meets the plane through (0, 0, -2) with normal (0, sin 50°,
    # cos 50°) at depth s along the view axis.
    a = math.radians(50)
    n = np.array([0.0, math.sin(a), math.cos(a)])
    t = math.tan(math.radians(25))
    x = ((np.arange(80) + 0.5) / 80 * 2 - 1) * t * 80 / 60
    y = (1 - (np.arange(60) + 0.5) / 60 * 2) * t
    dirs = np.stack(np.broadcast_arrays(x[None, :], y[:, None], -1.0), axis=-1)
    want = ((np.array([0, 0, -2.0]) - np.array([0, 0, 5.0])) @ n) / (dirs @ n)
    covered = ids == 1
    assert covered.sum() > 2000
    assert set(np.unique(ids)) == {0, 1}
    np.testing.assert_allclose(depth[covered], want[covered], rtol=1e-5)
    assert np.all(np.isinf(depth[~covered]))
    np.testing.assert_allclose(normals[covered], np.broadcast_to(n, normals[covered].shape), atol=1e-6)
    assert np.all(normals[~covered] == 0)


def test_a_16_bit_png_depth_holds_its_scale(cli, tmp_path):
    from PIL import Image

    render(cli, tmp_path, "-o", str(tmp_path / "c.png"), "--depth", str(tmp_path / "d.png"))
    with Image.open(tmp_path / "d.png") as im:
        text = im.text["lumina:depth"]
        v = np.asarray(im).astype(np.float64)
    assert v.max() <= 65535 and v.max() > 1000, v.max()
    near = float(text.split("near=")[1].split(" ")[0])
    far = float(text.split("far=")[1].split(":")[0])
    assert math.isclose(near, 0.5, rel_tol=1e-12) and math.isclose(far, 40.0, rel_tol=1e-12)
    render(cli, tmp_path, "-o", str(tmp_path / "c.png"), "--depth", str(tmp_path / "d.npy"))
    depth = np.load(tmp_path / "d.npy")
    covered = np.isfinite(depth)
    back = near + (v[covered] - 1) / 65534 * (far - near)
    assert np.all(v[~covered] == 0)
    assert np.abs(back - depth[covered]).max() <= (far - near) / 65534


def test_the_outputs_from_python_are_the_command_lines(cli, tmp_path):
    import lumina

    render(cli, tmp_path, "-o", str(tmp_path / "c.png"), "--depth", str(tmp_path / "d.npy"),
           "--normals", str(tmp_path / "n.npy"), "--ids", str(tmp_path / "i.npy"),
           "--triangle-ids", str(tmp_path / "t.npy"))
    got = lumina.render(tmp_path / "scene.toml", outputs=("color", "depth", "normals", "ids", "triangle_ids", "alpha"))
    for name, f in [("depth", "d.npy"), ("normals", "n.npy"), ("ids", "i.npy"), ("triangle_ids", "t.npy")]:
        want = np.load(tmp_path / f)
        assert got[name].dtype == want.dtype and np.array_equal(got[name], want), name
    assert np.array_equal(got["alpha"], (got["ids"] > 0).astype(np.float32))
    assert set(got) == {"color", "depth", "normals", "ids", "triangle_ids", "alpha"}
