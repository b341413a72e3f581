"""Color models over NumPy arrays: ``convert`` and ``mix``, by lumina's
``color`` module (docs/COLOR.md), as ``lumina color convert`` and
``lumina color mix`` compute them, one triple at a time.

Models: ``rgb`` (sRGB-encoded device values, 0..1), ``cmy``, ``yiq``,
``hsv`` and ``hls`` (hue in degrees), ``linear`` (linear-light sRGB),
``xyz`` (D65), ``lab`` (CIELAB, D65 white), ``oklab``, ``oklch``.
Inputs are checked as the command line checks them (finite, and within
0..1 where the model is bounded); results are as computed, never clamped
unless ``clamp=True``.
"""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np

from . import _lumina
from ._lumina import LuminaError

__all__ = ["convert", "mix", "MODELS", "HUE_METHODS"]

#: The model names.
MODELS: Tuple[str, ...] = ("rgb", "cmy", "yiq", "hsv", "hls", "linear", "xyz", "lab", "oklab", "oklch")
#: How a polar model's hue goes round (CSS Color 4).
HUE_METHODS: Tuple[str, ...] = ("shorter", "longer", "increasing", "decreasing")


def _triples(x: Any, name: str) -> np.ndarray:
    a = np.asarray(x)
    if a.dtype.kind not in "fiu" or a.dtype == np.bool_:
        raise TypeError(f"{name} must be numbers, got dtype {a.dtype}")
    if a.ndim == 0 or a.shape[-1] != 3:
        raise LuminaError(f"{name} must have shape (..., 3), got {a.shape}")
    return a.astype(np.float64, copy=False)


def _name(x: Any, what: str) -> str:
    if not isinstance(x, str):
        raise TypeError(f"{what} must be a str, got {type(x).__name__}")
    return x


def convert(colors: Any, from_: str, to: str, *, clamp: bool = False) -> np.ndarray:
    """Converts an array of colors, shape ``(..., 3)``, from model ``from_``
    to model ``to``; returns float64 of the same shape. With ``clamp``, a
    color outside the RGB cube is clamped into it on the way (as
    ``lumina color convert --clamp``)."""
    a = _triples(colors, "colors")
    from_, to = _name(from_, "from_"), _name(to, "to")
    flat = np.ascontiguousarray(a.reshape(-1, 3))
    out = _lumina.convert(flat, from_, to, list(a.shape), bool(clamp))
    return out.reshape(a.shape)


def mix(a: Any, b: Any, t: Any, model: str = "rgb", *, hue: str = "shorter", clamp: bool = False) -> np.ndarray:
    """The colors at ``t`` (0 = ``a``, 1 = ``b``) on the straight line from
    ``a`` to ``b`` in ``model``'s coordinates, returned in those coordinates
    (as ``lumina color mix``). ``a`` and ``b`` are RGB (sRGB-encoded, 0..1),
    shape ``(..., 3)``; ``t`` a number or an array; all three broadcast.
    ``hue`` says how a polar model's hue goes round. To get RGB back:
    ``convert(mix(a, b, t, "hsv"), "hsv", "rgb")``."""
    ca, cb = _triples(a, "a"), _triples(b, "b")
    ta = np.asarray(t)
    if ta.dtype.kind not in "fiu" or ta.dtype == np.bool_:
        raise TypeError(f"t must be numbers, got dtype {ta.dtype}")
    model, hue = _name(model, "model"), _name(hue, "hue")
    try:
        ca, cb, tt = np.broadcast_arrays(ca, cb, ta.astype(np.float64)[..., None])
    except ValueError:
        raise LuminaError(f"a {ca.shape}, b {cb.shape} and t {ta.shape} do not broadcast together") from None
    shape = ca.shape
    out = _lumina.mix(
        np.ascontiguousarray(ca.reshape(-1, 3)),
        np.ascontiguousarray(cb.reshape(-1, 3)),
        np.ascontiguousarray(tt[..., 0].reshape(-1)),
        model,
        hue,
        list(shape),
        bool(clamp),
    )
    return out.reshape(shape)
