"""The dynamic-obstacle critic's inner loop: numpy (the reference) and an optional numba kernel.

With 1,000 samples × 30 steps × 10 discs the numpy code makes ten passes of a dozen array
operations over 30,000 values; the numba loop touches each (sample, step, disc) once and takes
the square root only inside a disc's influence. numba is optional (``pip install
"planharness-mppi[fast]"``); ``PLANHARNESS_NUMBA=0`` selects numpy, as for the core kernels. The
collision flags are identical; the costs agree to rounding (the loop sums in step order, numpy
pairwise), which the tests check.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import Any

import numpy as np

from planharness._typing import FloatArray


def disc_costs_numpy(x: FloatArray, y: FloatArray, centres: FloatArray, reach: FloatArray,
                     keep: float, influence: float) -> tuple[np.ndarray, FloatArray]:
    """Collision flags and repulsion of each sampled trajectory against the discs.

    Parameters
    ----------
    x, y : (T, K) float
        The trajectories' positions (steps along rows).
    centres : (m, T, 2) float
        Each disc's predicted centre at each step.
    reach : (m,) float
        Each disc's radius plus the robot's.
    keep : float
        The gap (m) below which a trajectory collides.
    influence : float
        The gap (m) below which a disc repels.

    Returns
    -------
    hit : (K,) bool
    cost : (K,) float
        ``Σ`` over steps and discs of ``(influence − max(gap, 0))²`` where positive.
    """
    K = x.shape[1]
    hit = np.zeros(K, dtype=bool)
    cost = np.zeros(K)
    for j in range(len(reach)):  # m discs: a loop of m passes over (T, K), each vectorised
        gap = np.hypot(x - centres[j, :, :1], y - centres[j, :, 1:]) - reach[j]
        hit |= gap.min(axis=0) < keep
        intrusion = np.maximum(influence - np.maximum(gap, 0.0), 0.0)
        cost += (intrusion * intrusion).sum(axis=0)
    return hit, cost


def _disc_costs_loop(x: Any, y: Any, centres: Any, reach: Any, keep: float, influence: float,
                     hit: Any, cost: Any) -> None:
    T, K = x.shape
    m = reach.shape[0]
    for t in range(T):
        for j in range(m):
            cx = centres[j, t, 0]
            cy = centres[j, t, 1]
            r = reach[j]
            outer = r + max(influence, keep)
            outer2 = outer * outer
            for k in range(K):
                dx = x[t, k] - cx
                dy = y[t, k] - cy
                d2 = dx * dx + dy * dy
                if d2 < outer2:
                    gap = math.sqrt(d2) - r
                    if gap < keep:
                        hit[k] = True
                    g = gap if gap > 0.0 else 0.0
                    e = influence - g
                    if e > 0.0:
                        cost[k] += e * e


_COMPILED: list[Callable[..., None] | None] = []


def _compiled() -> Callable[..., None] | None:
    if os.environ.get("PLANHARNESS_NUMBA", "1").lower() in ("0", "false", "no", "off"):
        return None
    if not _COMPILED:
        try:
            import numba
        except ImportError:
            _COMPILED.append(None)
        else:
            _COMPILED.append(numba.njit(cache=True, nogil=True)(_disc_costs_loop))
    return _COMPILED[0]


def disc_costs(x: FloatArray, y: FloatArray, centres: FloatArray, reach: FloatArray,
               keep: float, influence: float) -> tuple[np.ndarray, FloatArray]:
    """:func:`disc_costs_numpy`, by the numba kernel when numba is there."""
    kernel = _compiled()
    if kernel is None:
        return disc_costs_numpy(x, y, centres, reach, keep, influence)
    hit = np.zeros(x.shape[1], dtype=np.bool_)
    cost = np.zeros(x.shape[1])
    kernel(np.ascontiguousarray(x), np.ascontiguousarray(y), np.ascontiguousarray(centres),
           np.ascontiguousarray(reach, dtype=float), float(keep), float(influence), hit, cost)
    return hit, cost
