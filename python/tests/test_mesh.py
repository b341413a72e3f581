"""`lumina.Mesh` from arrays is the mesh `Mesh.load` reads: the same
render, byte for byte."""

import numpy as np
import pytest

import lumina
from conftest import EXAMPLES, parse_obj

SIZE = (200, 150)


def render_mesh(mesh, **kw):
    return lumina.render(lumina.Scene(meshes=[mesh], image={"width": SIZE[0], "height": SIZE[1]}), **kw)["color"]


@pytest.mark.parametrize("name", ["bunny.obj", "teapot.obj"])
def test_arrays_render_as_the_file(name):
    vertices, faces = parse_obj(EXAMPLES / name)
    from_arrays = lumina.Mesh(np.array(vertices), np.array(faces, dtype=np.int32))
    loaded = lumina.Mesh.load(EXAMPLES / name)
    assert not loaded.has_normals, "these OBJ files have no vn: lumina computes normals for both"
    assert np.array_equal(from_arrays.vertices, loaded.vertices)
    assert np.array_equal(from_arrays.faces, loaded.faces)
    want = render_mesh(loaded)
    assert want.any()
    for shading in ("flat", "gouraud", "phong"):
        assert np.array_equal(render_mesh(from_arrays, shading=shading), render_mesh(loaded, shading=shading))


def test_float32_is_taken_as_its_values():
    m = lumina.Mesh.load("examples/teapot.obj")
    v32 = m.vertices.astype(np.float32)
    a = lumina.Mesh(v32, m.faces)
    b = lumina.Mesh(v32.astype(np.float64), m.faces.astype(np.uint64))
    assert np.array_equal(a.vertices, v32.astype(np.float64))
    assert np.array_equal(render_mesh(a), render_mesh(b))


def test_properties():
    m = lumina.Mesh.load("examples/bunny.obj")
    assert m.vertices.shape == (1839, 3) and m.vertices.dtype == np.float64
    assert m.faces.shape == (3674, 3) and m.faces.dtype == np.uint32
    assert m.colors is None and m.uvs is None and m.path.endswith("bunny.obj")
    assert "3674 triangles" in repr(m)


class FakeTrimesh:
    """What lumina reads of a trimesh.Trimesh: `vertices` and `faces`."""

    def __init__(self, vertices, faces):
        self.vertices = vertices
        self.faces = faces


def test_a_trimesh_is_taken_where_a_mesh_is():
    m = lumina.Mesh.load("examples/teapot.obj")
    fake = FakeTrimesh(m.vertices, m.faces.astype(np.int64))
    assert np.array_equal(render_mesh(fake), render_mesh(m))
    doc = {"image": {"width": SIZE[0], "height": SIZE[1]}, "object": [{"mesh": fake}]}
    assert np.array_equal(lumina.render(doc)["color"], render_mesh(m))


def test_trimesh_itself():
    import trimesh  # a test dependency (.ci/run installs it)

    m = lumina.Mesh.load("examples/teapot.obj")
    t = trimesh.Trimesh(m.vertices, m.faces, process=False)
    assert np.array_equal(render_mesh(t), render_mesh(m))


def test_normals_colors_and_uvs():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=np.float64)
    f = np.array([[0, 1, 2], [1, 3, 2]])
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    c = np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255]], dtype=np.uint8)
    uv = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], dtype=np.float32)
    m = lumina.Mesh(v, f, normals=n, colors=c, uvs=uv)
    assert m.has_normals
    assert np.array_equal(m.colors, (c / 255.0).astype(np.float32))
    assert np.array_equal(m.uvs, uv.astype(np.float64))
    doc = {
        "image": {"width": 64, "height": 64},
        "object": [{"mesh": m, "material": {"color": "vertex"}}],
    }
    img = lumina.render(doc)["color"]
    # Vertex colors: red, green and blue corners show.
    assert img[..., 0].max() > 100 and img[..., 1].max() > 100 and img[..., 2].max() > 100
    plain = lumina.render({"image": {"width": 64, "height": 64}, "object": [{"mesh": m}]})["color"]
    assert not np.array_equal(img, plain)


def test_one_mesh_for_two_objects():
    m = lumina.Mesh.load("examples/teapot.obj")
    scene = lumina.Scene(meshes=[m, {"mesh": m, "translate": [5, 0, 0]}], image={"width": 80, "height": 40})
    assert scene.toml.count('"<lumina.Mesh #1>"') == 2
    assert "<lumina.Mesh #2>" not in scene.toml
    assert lumina.render(scene)["color"].any()
