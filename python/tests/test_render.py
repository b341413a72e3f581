"""`lumina.render` gives the bytes `lumina render` writes, from every entry
point: a scene file's path, a dict, a `Scene`, a bare mesh file."""

import subprocess
import numpy as np
import pytest

import lumina
from conftest import EXAMPLES, read_png


def load_toml(path):
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib

    with open(path, "rb") as f:
        return tomllib.load(f)


def cli_render(cli, tmp_path, scene, *flags):
    out = tmp_path / "cli.png"
    subprocess.run([str(cli), "render", str(scene), "-o", str(out), *flags], check=True)
    return read_png(out)


def test_bunny_matches_the_command_line(cli, tmp_path):
    want = cli_render(cli, tmp_path, EXAMPLES / "bunny.toml")
    got = lumina.render("examples/bunny.toml")
    assert list(got) == ["color"]
    color = got["color"]
    assert color.shape == (480, 640, 3) and color.dtype == np.uint8
    assert np.array_equal(color, want)
    assert color.any(), "the bunny is drawn"


@pytest.mark.parametrize(
    "flags,kwargs",
    [
        (["--size", "200x150", "--shading", "gouraud"], dict(size=(200, 150), shading="gouraud")),
        (["--samples", "1", "--shading", "flat", "--threads", "1"], dict(samples=1, shading="flat", threads=1)),
    ],
)
def test_overrides_match_the_command_lines(cli, tmp_path, flags, kwargs):
    want = cli_render(cli, tmp_path, EXAMPLES / "teapot.toml", *flags)
    got = lumina.render(EXAMPLES / "teapot.toml", **kwargs)["color"]
    assert np.array_equal(got, want)


def test_a_bare_mesh_matches_the_command_line(cli, tmp_path):
    want = cli_render(cli, tmp_path, EXAMPLES / "teapot.obj", "--size", "160x120")
    got = lumina.render("examples/teapot.obj", size=(160, 120))["color"]
    assert got.shape == (120, 160, 3)
    assert np.array_equal(got, want)


def bunny_dict():
    doc = load_toml(EXAMPLES / "bunny.toml")
    doc["object"][0]["mesh"] = "examples/bunny.obj"  # the file's is relative to examples/
    return doc


def test_path_dict_and_scene_give_the_same_bytes():
    by_path = lumina.render("examples/bunny.toml", size=(160, 120))["color"]
    doc = bunny_dict()
    by_dict = lumina.render(doc, size=(160, 120))["color"]
    scene = lumina.Scene(
        meshes=doc["object"],
        camera=doc["camera"],
        lights=doc["light"],
        image=doc["image"],
        render=doc["render"],
    )
    by_scene = lumina.render(scene, size=(160, 120))["color"]
    by_loaded = lumina.render(lumina.Scene.load("examples/bunny.toml"), size=(160, 120))["color"]
    for other in (by_dict, by_scene, by_loaded):
        assert np.array_equal(by_path, other)


def test_a_dict_scene_is_not_changed():
    doc = bunny_dict()
    before = repr(doc)
    lumina.render(doc, size=(32, 24))
    assert repr(doc) == before


def test_overrides_change_the_image():
    base = lumina.render("examples/bunny.toml", size=(160, 120))["color"]
    flat = lumina.render("examples/bunny.toml", size=(160, 120), shading="flat")["color"]
    assert base.shape == flat.shape and not np.array_equal(base, flat)
    assert lumina.render("examples/bunny.toml", size=(33, 17))["color"].shape == (17, 33, 3)


def test_linear_color_is_what_the_bytes_encode():
    # One sample per pixel and a linear gamma: each byte is
    # floor(255 * clamp(v) + 0.5) of the linear value (docs/SCENE.md).
    kw = dict(size=(160, 120), samples=1)
    linear = lumina.render("examples/bunny.toml", linear=True, **kw)["color"]
    assert linear.shape == (120, 160, 3) and linear.dtype == np.float32
    want = lumina.render("examples/bunny.toml", **kw)["color"]
    encoded = np.floor(255.0 * np.clip(linear.astype(np.float64), 0.0, 1.0) + 0.5).astype(np.uint8)
    assert np.array_equal(encoded, want)


def test_linear_is_the_mean_of_the_samples():
    one = lumina.render("examples/bunny.toml", size=(40, 30), samples=1, linear=True)["color"]
    four = lumina.render("examples/bunny.toml", size=(40, 30), samples=4, linear=True)["color"]
    # The background (0.1, 0.1, 0.12) is exact where nothing is drawn.
    assert np.allclose(one[0, 0], [0.1, 0.1, 0.12]) and np.allclose(four[0, 0], [0.1, 0.1, 0.12])
    assert not np.array_equal(one, four)


def test_outputs_accepts_a_name():
    assert list(lumina.render("examples/bunny.toml", size=(8, 8), outputs="color")) == ["color"]


def test_the_scene_is_reused():
    scene = lumina.Scene.load("examples/teapot.toml")
    a = lumina.render(scene, size=(64, 48))["color"]
    b = lumina.render(scene, size=(64, 48))["color"]
    assert np.array_equal(a, b)
    assert scene.size == (lumina.render(scene)["color"].shape[1], lumina.render(scene)["color"].shape[0])


def test_surfaces_render_from_a_dict():
    doc = {
        "image": {"width": 64, "height": 64},
        "object": [{"surface": {"type": "sphere", "radius": 1.0}}],
    }
    img = lumina.render(doc)["color"]
    assert img[32, 32].any() and not img[0, 0].any()


def test_the_kept_frame_follows_the_overrides():
    # A scene keeps the frame it last placed; any other override places anew.
    settings = [
        dict(size=(64, 48)),
        dict(size=(48, 64)),
        dict(size=(48, 64), shading="flat"),
        dict(size=(48, 64), samples=3),
        dict(size=(64, 48)),
        dict(size=(64, 48), linear=True),
    ]
    kept = lumina.Scene.load("examples/bunny.toml")
    for kw in settings:
        fresh = lumina.Scene.load("examples/bunny.toml")
        assert np.array_equal(lumina.render(kept, **kw)["color"], lumina.render(fresh, **kw)["color"]), kw
