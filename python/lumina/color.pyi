from typing import Tuple

import numpy as np
import numpy.typing as npt

MODELS: Tuple[str, ...]
HUE_METHODS: Tuple[str, ...]

def convert(colors: npt.ArrayLike, from_: str, to: str, *, clamp: bool = ...) -> npt.NDArray[np.float64]: ...
def mix(
    a: npt.ArrayLike,
    b: npt.ArrayLike,
    t: npt.ArrayLike,
    model: str = ...,
    *,
    hue: str = ...,
    clamp: bool = ...,
) -> npt.NDArray[np.float64]: ...
