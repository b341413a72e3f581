"""lumina for Python: scenes and meshes rendered to NumPy arrays on the CPU.

The renderer is the ``lumina`` Rust crate (exact fixed-function lighting,
flat, Gouraud and Phong shading, the same bytes as ``lumina render``), built
into this package: no OpenGL, no display, no GPU.

>>> import lumina
>>> image = lumina.render("examples/bunny.toml")["color"]   # (480, 640, 3) uint8
>>> mesh = lumina.Mesh.load("examples/teapot.obj")
>>> scene = lumina.Scene(meshes=[mesh], image={"width": 256, "height": 256})
>>> lumina.render(scene, shading="gouraud")["color"].shape
(256, 256, 3)

Scenes have the structure of lumina's TOML scene files (docs/SCENE.md):
a dict, or :class:`Scene`, is written as that TOML and checked by the same
parser, so keys, defaults, ranges and error messages are the file's.
Errors are :class:`LuminaError` (a ``ValueError``) with lumina's message;
wrong argument types are ``TypeError``.
"""

from __future__ import annotations

import os
import warnings as _warnings
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _lumina
from . import color

__all__ = [
    "LuminaError",
    "LuminaWarning",
    "Mesh",
    "Scene",
    "render",
    "color",
    "OUTPUTS",
    "MAX_SIZE",
    "MAX_SAMPLES",
]

LuminaError = _lumina.LuminaError

#: The outputs :func:`render` draws.
OUTPUTS: Tuple[str, ...] = tuple(_lumina.OUTPUTS)
#: The largest image side, in pixels.
MAX_SIZE: int = _lumina.MAX_SIZE
#: The largest supersampling factor per axis.
MAX_SAMPLES: int = _lumina.MAX_SAMPLES


class LuminaWarning(UserWarning):
    """Something lumina noticed that does not stop the render (an undefined
    ``usemtl``, a key that does not apply to a light's type)."""


def _warn(messages: Iterable[str]) -> None:
    for m in messages:
        _warnings.warn(m, LuminaWarning, stacklevel=3)


def _is_pathlike(x: Any) -> bool:
    return isinstance(x, (str, os.PathLike))


def _array(x: Any, name: str, kinds: str, width: int, dtype: Any) -> np.ndarray:
    """``x`` as a C-contiguous ``(N, width)`` array of ``dtype``, after
    checking that its dtype is of ``kinds`` (NumPy kind letters)."""
    a = np.asarray(x)
    if a.dtype.kind not in kinds:
        want = {"f": "float32 or float64", "iu": "an integer type"}.get(kinds, kinds)
        raise TypeError(f"{name} must be {want}, got dtype {a.dtype}")
    if kinds == "f" and a.dtype.itemsize not in (4, 8):
        raise TypeError(f"{name} must be float32 or float64, got dtype {a.dtype}")
    if a.ndim != 2 or a.shape[1] != width:
        raise LuminaError(f"{name} must have shape (N, {width}), got {a.shape}")
    return np.ascontiguousarray(a, dtype=dtype)


class Mesh:
    """A triangle mesh from NumPy arrays, or read from a file by :meth:`load`.

    ``vertices``: ``(N, 3)`` float32 or float64 positions. ``faces``:
    ``(M, 3)`` integer indices into the vertices (0-based), at least one.
    ``normals``: ``(N, 3)`` float, one per vertex (else lumina computes
    them from the faces, area-weighted unless the scene says otherwise).
    ``colors``: ``(N, 3)`` linear RGB per vertex, float (0..1 for the
    displayable range, never negative) or uint8 (divided by 255, as a PLY
    file's ``uchar`` colors); used where an object's material says
    ``color = "vertex"``. ``uvs``: ``(N, 2)`` float texture coordinates,
    checked and kept (:attr:`uvs`) but not drawn: lumina has no textures.

    Every array is checked: a wrong dtype is a ``TypeError``; a wrong
    shape, a NaN or infinity, a face index out of range, a negative color
    is a :class:`LuminaError` (a ``ValueError``) saying which element.
    """

    __slots__ = ("_native",)

    def __init__(
        self,
        vertices: Any,
        faces: Any,
        normals: Any = None,
        colors: Any = None,
        uvs: Any = None,
    ) -> None:
        v = _array(vertices, "vertices", "f", 3, np.float64)
        f = np.asarray(faces)
        if f.dtype.kind not in "iu":
            raise TypeError(f"faces must be of an integer type, got dtype {f.dtype}")
        if f.ndim != 2 or f.shape[1] != 3:
            raise LuminaError(f"faces must have shape (M, 3), got {f.shape}")
        if f.size and f.dtype.kind == "u" and int(f.max()) > np.iinfo(np.int64).max:
            k = int(np.argmax(f.max(axis=1)))
            raise LuminaError(
                f"faces[{k}] = {f[k].tolist()}: index {int(f[k].max())} is out of range "
                f"for {len(v)} vertices (0..={len(v) - 1})"
            )
        f = np.ascontiguousarray(f, dtype=np.int64)
        n = None if normals is None else _array(normals, "normals", "f", 3, np.float64)
        c = None
        if colors is not None:
            ca = np.asarray(colors)
            if ca.dtype == np.uint8:
                c = _array(ca, "colors", "u", 3, np.float64) / 255.0
            else:
                if ca.dtype.kind != "f":
                    raise TypeError(f"colors must be float or uint8, got dtype {ca.dtype}")
                c = _array(ca, "colors", "f", 3, np.float64)
        uv = None if uvs is None else _array(uvs, "uvs", "f", 2, np.float64)
        self._native = _lumina.Mesh(v, f, n, c, uv)

    @classmethod
    def load(cls, path: Union[str, "os.PathLike[str]"]) -> "Mesh":
        """Reads a mesh file: ``.obj`` (with its ``.mtl`` materials),
        ``.ply``, ``.stl``, ``.ply.gz``, ``.stl.gz``."""
        if not _is_pathlike(path):
            raise TypeError(f"Mesh.load: path must be a str or os.PathLike, got {type(path).__name__}")
        native, warnings = _lumina.Mesh.load(os.fspath(path))
        _warn(warnings)
        return cls._wrap(native)

    @classmethod
    def _wrap(cls, native: Any) -> "Mesh":
        m = cls.__new__(cls)
        m._native = native
        return m

    @classmethod
    def coerce(cls, obj: Any) -> "Mesh":
        """A :class:`Mesh` as it is, or one from anything with ``vertices``
        and ``faces`` arrays (a ``trimesh.Trimesh``: its vertices and faces
        only; lumina computes the normals)."""
        if isinstance(obj, cls):
            return obj
        if hasattr(obj, "vertices") and hasattr(obj, "faces"):
            return cls(np.asarray(obj.vertices), np.asarray(obj.faces))
        raise TypeError(f"not a mesh: {type(obj).__name__} (give a lumina.Mesh, a trimesh.Trimesh or a path)")

    @property
    def vertices(self) -> np.ndarray:
        """``(N, 3)`` float64 positions (a copy)."""
        return self._native.vertices

    @property
    def faces(self) -> np.ndarray:
        """``(M, 3)`` uint32 triangles (a copy); a file's polygons are split
        as a fan from their first corner."""
        return self._native.faces

    @property
    def colors(self) -> Optional[np.ndarray]:
        """``(N, 3)`` float32 linear vertex colors, or None."""
        return self._native.colors

    @property
    def uvs(self) -> Optional[np.ndarray]:
        """The ``(N, 2)`` texture coordinates given, or None (not drawn)."""
        return self._native.uvs

    @property
    def has_normals(self) -> bool:
        """Whether the mesh has normals of its own."""
        return self._native.has_normals

    @property
    def path(self) -> Optional[str]:
        """The file the mesh was read from, or None."""
        p = self._native.path
        return None if p is None else str(p)

    def __repr__(self) -> str:
        return repr(self._native)


def _is_mesh_object(x: Any) -> bool:
    return isinstance(x, Mesh) or (hasattr(x, "vertices") and hasattr(x, "faces") and not isinstance(x, Mapping))


class Scene:
    """A scene: what the TOML scene file says, with the same keys.

    ``meshes``: the ``[[object]]`` tables, each a mesh (a :class:`Mesh`, a
    ``trimesh.Trimesh``, or a mesh file's path) or a dict with an
    ``[[object]]``'s keys (``mesh`` or ``surface``, ``translate``,
    ``scale``, ``rotate``, ``shading``, ``material``, ...), whose ``mesh``
    may be an in-memory mesh too. ``camera``, ``image``, ``render``,
    ``lighting``: the tables of those names, as dicts. ``lights``: the
    ``[[light]]`` tables (None or ``[]``: the headlight). A key left out or
    given as None takes the file format's default.

    The scene is checked, and its mesh files read, when it is made: an
    error is a :class:`LuminaError` naming the table and key. Relative
    mesh paths are taken from the current folder. The frame placed for the
    last render (the meshes in the world, their vertex normals, the
    lighting products) is kept with the scene, so rendering it again with
    the same ``size``, ``samples`` and ``shading`` only draws.
    """

    __slots__ = ("_native", "_doc")

    def __init__(
        self,
        meshes: Sequence[Any] = (),
        camera: Optional[Mapping[str, Any]] = None,
        lights: Optional[Sequence[Mapping[str, Any]]] = None,
        image: Optional[Mapping[str, Any]] = None,
        render: Optional[Mapping[str, Any]] = None,
        lighting: Optional[Mapping[str, Any]] = None,
    ) -> None:
        if isinstance(meshes, (str, os.PathLike, Mesh, Mapping)) or _is_mesh_object(meshes):
            raise TypeError("Scene: meshes must be a list (of meshes, paths or [[object]] dicts)")
        objects = []
        for i, m in enumerate(meshes):
            if isinstance(m, Mapping):
                objects.append(dict(m))
            elif _is_pathlike(m) or _is_mesh_object(m):
                objects.append({"mesh": m})
            else:
                raise TypeError(
                    f"Scene: meshes[{i}] is a {type(m).__name__}: give a lumina.Mesh, a trimesh.Trimesh, "
                    "a path or an [[object]] dict"
                )
        doc: Dict[str, Any] = {"object": objects}
        for key, table in (("camera", camera), ("image", image), ("render", render), ("lighting", lighting)):
            if table is not None:
                doc[key] = table
        if lights is not None:
            doc["light"] = list(lights)
        self._doc = doc
        self._native = _from_dict(doc, "<lumina.Scene>")

    @classmethod
    def load(cls, path: Union[str, "os.PathLike[str]"]) -> "Scene":
        """Reads a scene file (``.toml``) or a bare mesh file (every
        default, the auto camera, the headlight), as ``lumina render``."""
        if not _is_pathlike(path):
            raise TypeError(f"Scene.load: path must be a str or os.PathLike, got {type(path).__name__}")
        native = _lumina.load_scene(os.fspath(path))
        _warn(native.warnings)
        return cls._wrap(native, None)

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> "Scene":
        """A scene from a dict with the TOML file's structure: ``image``,
        ``camera``, ``render``, ``lighting`` tables, ``light`` and
        ``object`` lists of tables. An object's ``mesh`` may be a path or
        an in-memory mesh."""
        if not isinstance(doc, Mapping):
            raise TypeError(f"Scene.from_dict: want a dict, got {type(doc).__name__}")
        return cls._wrap(_from_dict(doc, "<scene dict>"), doc)

    @classmethod
    def _wrap(cls, native: Any, doc: Optional[Mapping[str, Any]]) -> "Scene":
        s = cls.__new__(cls)
        s._native = native
        s._doc = doc
        return s

    @property
    def size(self) -> Tuple[int, int]:
        """The image size the scene asks for, ``(width, height)``."""
        return self._native.size

    @property
    def warnings(self) -> list:
        """What lumina noticed that does not stop the render."""
        return self._native.warnings

    @property
    def toml(self) -> Optional[str]:
        """The TOML document a dict scene was checked as (in-memory meshes
        under their ``<lumina.Mesh #k>`` names), or None for a file."""
        return self._native.toml

    def __repr__(self) -> str:
        return repr(self._native)


def _from_dict(doc: Mapping[str, Any], origin: str) -> Any:
    """Replaces in-memory meshes by names, then checks the dict as TOML."""
    meshes: Dict[str, Any] = {}
    names: Dict[int, str] = {}

    def name_of(m: Any) -> str:
        native = Mesh.coerce(m)._native
        key = id(m)
        if key not in names:
            names[key] = f"<lumina.Mesh #{len(names) + 1}>"
            meshes[names[key]] = native
        return names[key]

    doc = dict(doc)
    objects = doc.get("object")
    if isinstance(objects, (list, tuple)):
        fixed = []
        for o in objects:
            if isinstance(o, Mapping) and "mesh" in o and _is_mesh_object(o["mesh"]):
                o = dict(o)
                o["mesh"] = name_of(o["mesh"])
            fixed.append(o)
        doc["object"] = fixed
    native = _lumina.scene_from_dict(doc, origin, meshes)
    _warn(native.warnings)
    return native


SceneLike = Union[str, "os.PathLike[str]", Scene, Mapping[str, Any]]


def render(
    scene: SceneLike,
    *,
    size: Optional[Tuple[int, int]] = None,
    shading: Optional[str] = None,
    samples: Optional[int] = None,
    outputs: Union[str, Sequence[str]] = ("color",),
    threads: Optional[int] = None,
    linear: bool = False,
) -> Dict[str, np.ndarray]:
    """Renders a scene; returns ``{output name: array}``.

    ``scene``: a path to a scene file (``.toml``) or a bare mesh file, a
    :class:`Scene`, or a dict with the scene file's structure.
    ``size``: ``(width, height)``, each 1..=16384, instead of the scene's.
    ``shading``: ``"flat"``, ``"gouraud"`` or ``"phong"`` for every object.
    ``samples``: supersampling per axis, 1..=8. ``threads``: worker
    threads for this render (default: one per core). These are the
    overrides of ``lumina render``.

    ``outputs``: the names of the arrays to draw. ``"color"``: ``(H, W,
    3)`` uint8, the bytes ``lumina render`` writes to its PNG; with
    ``linear=True``, ``(H, W, 3)`` float32 linear light instead, the mean
    of each pixel's samples, not clamped. From the same rasterization:
    ``"depth"`` ``(H, W)`` float32, the eye-space distance along the view
    axis (inf for the background); ``"normals"`` ``(H, W, 3)`` float32,
    the world-space shading normal (0 for the background); ``"ids"`` and
    ``"triangle_ids"`` ``(H, W)`` uint32, the object's and the triangle's
    index + 1 (0 for the background); ``"alpha"`` ``(H, W)`` float32, the
    share of the pixel's samples covered. With supersampling, depth,
    normals and ids are the pixel's sample nearest its centre. Other names
    raise :class:`LuminaError` listing those that work.

    The GIL is released while the scene is drawn: Python threads render
    in parallel.
    """
    if isinstance(scene, Scene):
        native = scene._native
    elif _is_pathlike(scene):
        s = Scene.load(scene)
        native = s._native
    elif isinstance(scene, Mapping):
        native = _from_dict(scene, "<scene dict>")
    else:
        raise TypeError(f"render: scene must be a path, a lumina.Scene or a dict, got {type(scene).__name__}")
    if isinstance(outputs, str):
        outputs = (outputs,)
    outputs = list(outputs)
    for o in outputs:
        if not isinstance(o, str):
            raise TypeError(f"render: outputs must be names (str), got {type(o).__name__}")
    if size is not None:
        if isinstance(size, (str, bytes)) or not hasattr(size, "__len__") or len(size) != 2:
            raise TypeError(f"render: size must be (width, height), got {size!r}")
        size = tuple(_integer(v, "size") for v in size)
    if samples is not None:
        samples = _integer(samples, "samples")
    if threads is not None:
        threads = _integer(threads, "threads")
    if shading is not None and not isinstance(shading, str):
        raise TypeError(f"render: shading must be a str, got {type(shading).__name__}")
    if not isinstance(linear, (bool, np.bool_)):
        raise TypeError(f"render: linear must be a bool, got {type(linear).__name__}")
    return _lumina.render(
        native,
        size=size,
        shading=shading,
        samples=samples,
        outputs=outputs,
        threads=threads,
        linear=bool(linear),
    )


def _integer(v: Any, name: str) -> int:
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
        raise TypeError(f"render: {name} must be whole numbers, got {v!r}")
    return int(v)
