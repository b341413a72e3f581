"""Type stubs for lumina: scenes and meshes rendered to NumPy arrays."""

import os
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import color as color

__all__ = ["LuminaError", "LuminaWarning", "Mesh", "Scene", "render", "color", "OUTPUTS", "MAX_SIZE", "MAX_SAMPLES"]

PathLike = Union[str, "os.PathLike[str]"]

class LuminaError(ValueError):
    """An input lumina cannot render or convert: the message says what, where and why."""

class LuminaWarning(UserWarning): ...

OUTPUTS: Tuple[str, ...]
MAX_SIZE: int
MAX_SAMPLES: int

class Mesh:
    def __init__(
        self,
        vertices: npt.ArrayLike,
        faces: npt.ArrayLike,
        normals: Optional[npt.ArrayLike] = ...,
        colors: Optional[npt.ArrayLike] = ...,
        uvs: Optional[npt.ArrayLike] = ...,
    ) -> None: ...
    @classmethod
    def load(cls, path: PathLike) -> "Mesh": ...
    @classmethod
    def coerce(cls, obj: Any) -> "Mesh": ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> npt.NDArray[np.uint32]: ...
    @property
    def colors(self) -> Optional[npt.NDArray[np.float32]]: ...
    @property
    def uvs(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def has_normals(self) -> bool: ...
    @property
    def path(self) -> Optional[str]: ...

MeshLike = Union[Mesh, PathLike, Any]

class Scene:
    def __init__(
        self,
        meshes: Sequence[Union[MeshLike, Mapping[str, Any]]] = ...,
        camera: Optional[Mapping[str, Any]] = ...,
        lights: Optional[Sequence[Mapping[str, Any]]] = ...,
        image: Optional[Mapping[str, Any]] = ...,
        render: Optional[Mapping[str, Any]] = ...,
        lighting: Optional[Mapping[str, Any]] = ...,
    ) -> None: ...
    @classmethod
    def load(cls, path: PathLike) -> "Scene": ...
    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> "Scene": ...
    @property
    def size(self) -> Tuple[int, int]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def toml(self) -> Optional[str]: ...

SceneLike = Union[PathLike, Scene, Mapping[str, Any]]

def render(
    scene: SceneLike,
    *,
    size: Optional[Tuple[int, int]] = ...,
    shading: Optional[str] = ...,
    samples: Optional[int] = ...,
    outputs: Union[str, Sequence[str]] = ...,
    threads: Optional[int] = ...,
    linear: bool = ...,
) -> Dict[str, np.ndarray]: ...
