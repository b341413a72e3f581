"""Shared fixtures: the repository's root and the `lumina` command line.

The command line is `$LUMINA_BIN` where that is set (CI builds it with
`cargo build --release` first), else the repository's release build,
built here with cargo if it is missing.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="module")
def root():
    return ROOT


@pytest.fixture(scope="module")
def cli():
    given = os.environ.get("LUMINA_BIN")
    if given:
        path = pathlib.Path(given)
        assert path.is_file(), f"LUMINA_BIN={given} is not a file"
        return path
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = target / "release" / "lumina"
    if not path.is_file():
        subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "lumina"], cwd=ROOT, check=True)
    return path


@pytest.fixture(autouse=True)
def in_root(monkeypatch):
    """Scenes name their meshes relative to the repository's root."""
    monkeypatch.chdir(ROOT)


def read_png(path):
    from PIL import Image
    import numpy as np

    with Image.open(path) as im:
        assert im.mode == "RGB", im.mode
        return np.asarray(im).copy()


def parse_obj(path):
    """The `v` and `f` lines of an OBJ, in pure Python (polygons as fans
    from their first corner, `f a/b/c` forms), independent of lumina."""
    vertices, faces = [], []
    for line in open(path):
        words = line.split()
        if not words:
            continue
        if words[0] == "v":
            vertices.append([float(x) for x in words[1:4]])
        elif words[0] == "f":
            idx = [int(w.split("/")[0]) for w in words[1:]]
            idx = [i - 1 if i > 0 else len(vertices) + i for i in idx]
            for k in range(1, len(idx) - 1):
                faces.append([idx[0], idx[k], idx[k + 1]])
    return vertices, faces
