"""The search cost's hot loop compiled with numba (optional), with numpy as the reference.

A metaheuristic evaluates its whole population once per iteration, and in numpy the largest
part of that is :func:`planharness.optimize.costs.segment_violation`: about 8,400 pieces for
N = 50, K = 6 on a 20×20 map, tested against the grid in a dozen passes over ``(S, segments)``
arrays (multiply, add, truncate, gather, count), each with a temporary, plus some twenty small
calls that cost more than their arithmetic. The numba loop here does it in one pass.
docs/global-planners.md has the figures.

numba is optional (``pip install "planharness[fast]"``; ``make`` installs it). Without it, or
with ``PLANHARNESS_NUMBA=0`` in the environment, :func:`segment_violation` returns ``None`` and
the cost runs the numpy reference. The two give the same bits: each value is the same IEEE
operations in the same order (no fast-math, so no fused multiply-add), truncated the same way,
and the sum over a path's segments stays numpy's (its pairwise summation orders additions
differently from a loop). The tests compare them on random grids, origins and resolutions,
on and off the map, and on cell edges.

numba is imported on first use, not at import, so commands that never search do not load it;
the compiled loop is cached on disk (``cache=True``), so a new process (a worker of ``harness
run``) loads it rather than compiling it again.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import Any

import numpy as np

#: ``PLANHARNESS_NUMBA=0`` (or ``false``, ``no``, ``off``) selects the numpy reference.
ENV_SWITCH = "PLANHARNESS_NUMBA"

#: ``(paths, origin_x, origin_y, scale, width, height, padded_cells, step_cells, max_pieces)``
#: -> ``(n, k−1)`` float, the arguments of :func:`_segment_violation_loop`.
Kernel = Callable[..., np.ndarray]

_kernel: Kernel | None = None
_decided = False


def _segment_violation_loop(paths: Any, ox: float, oy: float, scale: float, width: int,
                            height: int, cells: Any, step_cells: float, max_pieces: int) -> Any:
    """:func:`planharness.optimize.costs.segment_violation`, one piece at a time.

    Parameters
    ----------
    paths : (n, k, 2) float, C-contiguous, metres
    ox, oy, scale : float
        The grid's origin and 1 / resolution.
    width, height : int
        The map in cells.
    cells : ((height + 2) · (width + 2),) uint8
        The padded occupancy grid, flattened row by row (its ring, off the map, occupied).
    step_cells : float
    max_pieces : int

    Returns
    -------
    (n, k−1) float, cells
    """
    n, k = paths.shape[0], paths.shape[1]
    ux = np.empty((n, k))
    uy = np.empty((n, k))
    lo_u = lo_v = math.inf
    hi_u = hi_v = -math.inf
    for i in range(n):
        for j in range(k):
            ux[i, j] = (paths[i, j, 0] - ox) * scale
            uy[i, j] = (paths[i, j, 1] - oy) * scale
            lo_u, hi_u = min(lo_u, ux[i, j]), max(hi_u, ux[i, j])
            lo_v, hi_v = min(lo_v, uy[i, j]), max(hi_v, uy[i, j])
    seg_len = np.empty((n, k - 1))
    longest = 0.0
    for i in range(n):
        for j in range(k - 1):
            dx, dy = ux[i, j + 1] - ux[i, j], uy[i, j + 1] - uy[i, j]
            seg_len[i, j] = np.sqrt(dx * dx + dy * dy)
            longest = max(longest, seg_len[i, j])
    S = min(max_pieces, max(1, math.ceil(longest / step_cells)))
    # No piece can leave the padded grid when every node is within a quarter cell of the map.
    near_map = lo_u >= -0.25 and lo_v >= -0.25 and hi_u <= width + 0.25 and hi_v <= height + 0.25
    row = width + 2
    out = np.empty((n, k - 1))
    for i in range(n):
        for j in range(k - 1):
            u0, v0 = ux[i, j] + 1.0, uy[i, j] + 1.0
            dx, dy = ux[i, j + 1] - ux[i, j], uy[i, j + 1] - uy[i, j]
            count = 0
            for s in range(S):
                t = (s + 0.5) / S
                u, v = u0 + dx * t, v0 + dy * t
                if not near_map:
                    u = min(max(u, 0.5), width + 1.5)
                    v = min(max(v, 0.5), height + 1.5)
                count += cells[int(v) * row + int(u)]
            out[i, j] = count / S * seg_len[i, j]
    return out


def _compile() -> Kernel | None:
    """The numba kernel, or ``None`` when numba is missing or switched off."""
    if os.environ.get(ENV_SWITCH, "1").strip().lower() in ("0", "false", "no", "off"):
        return None
    try:
        import numba
    except ImportError:
        return None
    kernel: Kernel = numba.njit(cache=True, nogil=True)(_segment_violation_loop)
    return kernel


def segment_violation() -> Kernel | None:
    """The compiled :func:`planharness.optimize.costs.segment_violation`, or ``None``.

    ``None`` when numba is not installed or :data:`ENV_SWITCH` turns it off (decided once per
    process, on first use, unless :func:`select` decides it).
    """
    global _kernel, _decided
    if not _decided:
        _kernel, _decided = _compile(), True
    return _kernel


def compiled() -> bool:
    """Whether the search cost runs the numba kernel in this process."""
    return segment_violation() is not None


def select(use_numba: bool) -> bool:
    """Choose for this process: the numba kernel (if importable and not switched off by
    :data:`ENV_SWITCH`) or the numpy reference. Returns :func:`compiled`.

    For benchmarks that time both; results are the same either way.
    """
    global _kernel, _decided
    _kernel, _decided = (_compile() if use_numba else None), True
    return _kernel is not None
