"""Small array helpers for hot paths, where numpy's per-call cost outweighs the arithmetic.

A control step or a search iteration makes a few hundred numpy calls on arrays of tens to a few
thousand values, so how a call is made matters as much as what it computes. Both helpers give
the values of the obvious numpy spelling, bit for bit.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from planharness._typing import FloatArray


def clip(a: Any, lo: Any, hi: Any, out: np.ndarray | None = None) -> np.ndarray:
    """``np.clip(a, lo, hi)`` as two ufuncs: np.clip's Python wrapper costs more than the
    clipping on arrays of a few hundred values. ``out`` as for a ufunc (``out=a``: in place)."""
    return np.minimum(np.maximum(a, lo, out=out), hi, out=out)  # type: ignore[no-any-return]


def as_complex(points: FloatArray) -> np.ndarray:
    """``(..., 2)`` float points as ``(...)`` complex numbers ``x + iy``.

    A view (no copy) when each coordinate pair is contiguous, so writes go through to
    ``points``; a distance is then two array operations (subtract, abs) instead of five, and a
    cumulative sum moves x and y at once.
    """
    if points.dtype == np.float64 and points.strides[-1] == points.itemsize:
        return points.view(np.complex128)[..., 0]
    return points[..., 0] + 1j * points[..., 1]
