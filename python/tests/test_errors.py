"""Every bad argument is a TypeError or a ValueError (LuminaError) with
lumina's message; none of them harms the interpreter."""

import subprocess
import sys

import numpy as np  # noqa: F401  (the cases' code uses it)
import pytest

import lumina  # noqa: F401
from conftest import ROOT

V = "np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64)"
F = "np.array([[0, 1, 2]])"
OBJ = "{'mesh': 'examples/teapot.obj'}"

# (code, exception, a part of the message)
CASES = [
    # Mesh arrays
    (f"lumina.Mesh({V}.astype(np.int64), {F})", TypeError, "vertices must be float32 or float64, got dtype int64"),
    (f"lumina.Mesh({V}.astype(np.float16), {F})", TypeError, "got dtype float16"),
    (f"lumina.Mesh({V}[:, :2], {F})", ValueError, "vertices must have shape (N, 3), got (3, 2)"),
    (f"lumina.Mesh({V}.ravel(), {F})", ValueError, "vertices must have shape (N, 3), got (9,)"),
    (f"lumina.Mesh({V}, {F}.astype(np.float64))", TypeError, "faces must be of an integer type, got dtype float64"),
    (f"lumina.Mesh({V}, {F}.reshape(3, 1))", ValueError, "faces must have shape (M, 3), got (3, 1)"),
    (f"lumina.Mesh({V}, np.zeros((0, 3), dtype=np.int64))", ValueError, "faces is empty: the mesh has no triangles"),
    (f"v = {V}; v[1, 2] = np.nan; lumina.Mesh(v, {F})", ValueError, "vertices[1] is not finite"),
    (f"v = {V}; v[2, 0] = np.inf; lumina.Mesh(v, {F})", ValueError, "vertices[2] is not finite"),
    (f"lumina.Mesh({V}, np.array([[0, 1, 2], [0, 1, 3]]))", ValueError,
     "faces[1] = [0, 1, 3]: index 3 is out of range for 3 vertices (0..=2)"),
    (f"lumina.Mesh({V}, np.array([[0, -1, 2]]))", ValueError, "index -1 is out of range for 3 vertices"),
    (f"lumina.Mesh({V}, np.array([[0, 1, 2**63 + 5]], dtype=np.uint64))", ValueError, "is out of range for 3 vertices"),
    (f"lumina.Mesh({V}, {F}, normals=np.zeros((2, 3)))", ValueError, "normals must have shape (3, 3), got [2, 3]"),
    (f"lumina.Mesh({V}, {F}, normals=np.full((3, 3), np.nan))", ValueError, "normals[0] is not finite"),
    (f"lumina.Mesh({V}, {F}, colors=-np.ones((3, 3)))", ValueError, "colors[0] is negative or not finite"),
    (f"lumina.Mesh({V}, {F}, colors=np.ones((3, 3), dtype=np.int32))", TypeError, "colors must be float or uint8"),
    (f"lumina.Mesh({V}, {F}, uvs=np.zeros((3, 3)))", ValueError, "uvs must have shape (N, 2), got (3, 3)"),
    (f"lumina.Mesh({V}, {F}, uvs=np.full((3, 2), np.inf))", ValueError, "uvs[0] is not finite"),
    ("lumina.Mesh.load('examples/missing.obj')", ValueError, "examples/missing.obj"),
    ("lumina.Mesh.load('examples/bunny.toml')", ValueError, "unsupported mesh type"),
    ("lumina.Mesh.load(3)", TypeError, "path must be a str or os.PathLike"),
    # Scenes as dicts: the scene file's checks and messages
    (f"lumina.render({{'image': {{'widht': 10}}, 'object': [{OBJ}]}})", ValueError,
     "<scene dict>: [image] widht: unknown field `widht`, expected one of `width`"),
    (f"lumina.render({{'imag': {{}}, 'object': [{OBJ}]}})", ValueError, "unknown field `imag`"),
    (f"lumina.render({{'image': {{'width': 0}}, 'object': [{OBJ}]}})", ValueError,
     "<scene dict>: [image] width: out of range 1..=16384, got 0"),
    (f"lumina.render({{'image': {{'width': 'big'}}, 'object': [{OBJ}]}})", ValueError, "[image] width: invalid type"),
    ("lumina.render({'image': {'width': 10}})", ValueError, "<scene dict>: the scene has no [[object]]"),
    (f"lumina.render({{'light': [{{'type': 'point', 'position': [0, 0, 0]}}, {{'type': 'spot', "
     f"'position': [0, 0, 0], 'direction': [0, 0, -1], 'cutoff': 95}}], 'object': [{OBJ}]}})", ValueError,
     "<scene dict>: [[light]] #2 cutoff: out of range 0..=90, got 95"),
    (f"lumina.render({{'object': [{{'mesh': 'examples/teapot.obj', 'material': {{'difuse': 1}}}}]}})", ValueError,
     "[[object]] #1 material difuse: unknown field `difuse`"),
    ("lumina.render({'object': [{'mesh': 'examples/none.obj'}]})", ValueError, "examples/none.obj"),
    (f"lumina.render({{'camera': {{'position': [0, 0, float('nan')]}}, 'object': [{OBJ}]}})", ValueError,
     "[camera] position"),
    (f"lumina.render({{'image': {{'width': object()}}, 'object': [{OBJ}]}})", TypeError,
     "scene image.width: a object cannot be a scene value"),
    (f"lumina.render({{1: 2, 'object': [{OBJ}]}})", TypeError, "a key must be a str"),
    (f"lumina.render({{'image': {{'width': 2**70}}, 'object': [{OBJ}]}})", ValueError, "does not fit in 64 bits"),
    (f"lumina.render({{'object': [{{'mesh': {V}}}]}})", ValueError,
     "<scene dict>: [[object]] #1 mesh: invalid type: sequence, expected a string"),
    (f"lumina.Scene(meshes=[{OBJ}], image={{'samples': 9}})", ValueError,
     "<lumina.Scene>: [image] samples: out of range 1..=8, got 9"),
    ("lumina.Scene(meshes=[3])", TypeError, "meshes[0] is a int"),
    ("lumina.Scene(meshes='examples/teapot.obj')", TypeError, "meshes must be a list"),
    # render's arguments
    ("lumina.render(3)", TypeError, "scene must be a path, a lumina.Scene or a dict"),
    ("lumina.render('examples/none.toml')", ValueError, "examples/none.toml: cannot read scene file"),
    ("lumina.render('examples/teapot.bpt')", ValueError, "not a scene (.toml) or a mesh"),
    ("lumina.render('examples/teapot.obj', outputs=('colour',))", ValueError,
     "outputs: 'colour' is unknown; supported: color, depth"),
    ("lumina.render('examples/teapot.obj', outputs=('color', 'depths'))", ValueError,
     "outputs: 'depths' is unknown; supported: color, depth, normals, ids, triangle_ids, alpha"),
    ("lumina.render('examples/teapot.obj', outputs=())", ValueError, "outputs: empty"),
    ("lumina.render('examples/teapot.obj', outputs=('color', 'color'))", ValueError, "asked for twice"),
    ("lumina.render('examples/teapot.obj', outputs=(1,))", TypeError, "outputs must be names"),
    ("lumina.render('examples/teapot.obj', size=(0, 10))", ValueError,
     "size: (0, 10) is not (width, height) with each side in 1..=16384"),
    ("lumina.render('examples/teapot.obj', size=(16385, 10))", ValueError, "each side in 1..=16384"),
    ("lumina.render('examples/teapot.obj', size=(-1, 2**40))", ValueError, "each side in 1..=16384"),
    ("lumina.render('examples/teapot.obj', size=(10,))", TypeError, "size must be (width, height)"),
    ("lumina.render('examples/teapot.obj', size='10x10')", TypeError, "size must be (width, height)"),
    ("lumina.render('examples/teapot.obj', size=(10.5, 10))", TypeError, "size must be whole numbers"),
    ("lumina.render('examples/teapot.obj', samples=0)", ValueError, "samples: 0 is out of range 1..=8"),
    ("lumina.render('examples/teapot.obj', size=(16384, 16384), samples=8)", ValueError,
     "a 16384×16384 image with samples = 8 needs 256.0 GiB of buffers, more than the"),
    ("lumina.render('examples/teapot.obj', samples=True)", TypeError, "samples must be whole numbers"),
    ("lumina.render('examples/teapot.obj', shading='smooth')", ValueError,
     "shading: unknown model 'smooth' (expected flat, gouraud or phong)"),
    ("lumina.render('examples/teapot.obj', shading=1)", TypeError, "shading must be a str"),
    ("lumina.render('examples/teapot.obj', threads=0)", ValueError, "threads: 0 is out of range 1..=1024"),
    ("lumina.render('examples/teapot.obj', linear='yes')", TypeError, "linear must be a bool"),
    # color
    ("lumina.color.convert([[1.5, 0, 0]], 'rgb', 'hsv')", ValueError, "colors[0]: rgb component r = 1.5 is outside 0..1"),
    ("lumina.color.convert(np.zeros((2, 2, 3)) + [0, 0, np.nan], 'lab', 'rgb')", ValueError,
     "colors[0, 0]: lab component b = NaN is not a finite number"),
    ("lumina.color.convert([[0, 0, 0]], 'rgba', 'hsv')", ValueError, "from_: unknown color model 'rgba'"),
    ("lumina.color.convert([0, 0], 'rgb', 'hsv')", ValueError, "colors must have shape (..., 3), got (2,)"),
    ("lumina.color.convert(['a', 'b', 'c'], 'rgb', 'hsv')", TypeError, "colors must be numbers"),
    ("lumina.color.mix([1, 0, 0], [0, 1, 0], 1.5, 'hsv')", ValueError, "t: 1.5 is outside 0..1"),
    ("lumina.color.mix([1, 0, 0], [[0, 1, 0], [0, 2, 0]], 0.5, 'hsv')", ValueError,
     "b[1]: rgb component g = 2 is outside 0..1"),
    ("lumina.color.mix([1, 0, 0], [0, 1, 0], 0.5, 'hsv', hue='up')", ValueError, "hue: unknown hue method 'up'"),
    ("lumina.color.mix(np.zeros((2, 3)), np.zeros((3, 3)), 0.5)", ValueError, "do not broadcast together"),
]


def run(code):
    exec(code, {"lumina": lumina, "np": np})


@pytest.mark.parametrize("code,kind,message", CASES, ids=[c[0][:60] for c in CASES])
def test_bad_input_raises_with_the_reason(code, kind, message):
    with pytest.raises(kind) as caught:
        run(code)
    assert message in str(caught.value), str(caught.value)
    if kind is ValueError:
        # lumina's own checks raise LuminaError (a ValueError); NumPy's never reach here.
        assert isinstance(caught.value, lumina.LuminaError), type(caught.value)


def test_lumina_error_is_a_value_error():
    assert issubclass(lumina.LuminaError, ValueError)
    assert lumina.LuminaError.__module__ == "lumina"


PROBE = """
import sys, numpy as np, lumina
code = sys.stdin.read()
try:
    exec(code, {"lumina": lumina, "np": np})
except TypeError:
    print("raised TypeError")
except ValueError:
    print("raised ValueError")
else:
    print("no error")
# The interpreter still works: a render after the error.
assert lumina.render("examples/teapot.obj", size=(8, 8))["color"].shape == (8, 8, 3)
print("alive")
"""


def test_no_bad_input_kills_the_interpreter():
    for code, kind, _ in CASES:
        p = subprocess.run(
            [sys.executable, "-c", PROBE], input=code, capture_output=True, text=True, cwd=ROOT, timeout=60
        )
        assert p.returncode == 0, f"{code}: exit {p.returncode}\n{p.stderr}"
        assert p.stdout.split() == ["raised", kind.__name__, "alive"], f"{code}: {p.stdout} {p.stderr}"


def test_trimesh_is_not_imported():
    code = "import sys, lumina; lumina.render('examples/teapot.obj', size=(8, 8)); print('trimesh' in sys.modules)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert p.stdout.strip() == "False"
