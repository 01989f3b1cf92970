"""Path costs over batches of paths ``(n, k, 2)``: length (Eq. 13) and obstacle violation.

SPEC §4 Reading: the paper does not say how infeasible paths are scored. planharness adds a
penalty proportional to the path length inside occupied cells, plus a step that makes any path
with a violation worse than any path without one, and reports feasibility separately. The
search's violation is *sampled* (cheap); the exact rule decides the archive and the answer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planharness._typing import FloatArray, Paths
from planharness.maps.grid import OccupancyGrid

#: Upper bound on pieces per segment in :func:`sampled_violation`.
MAX_PIECES = 24


def path_lengths(paths: Paths) -> FloatArray:
    """``(n,)`` Euclidean lengths (SPEC §4, Eq. (13))."""
    return np.asarray(np.linalg.norm(np.diff(paths, axis=1), axis=2).sum(axis=1), dtype=float)


def sampled_violation(grid: OccupancyGrid, paths: Paths, step_cells: float = 0.5) -> FloatArray:
    """Approximate length in metres of each path inside occupied cells (or off the map).

    Every segment of the batch is cut into the same number ``S`` of equal pieces, enough that no
    piece is longer than ``step_cells`` cells (but at most :data:`MAX_PIECES`, so a batch with one
    very long segment stays cheap); a piece whose midpoint lies in an occupied cell counts its
    whole length. Exact in the limit; it misses corner cuts shorter than a piece,
    which is why the exact rule decides what enters the archive. One dense broadcast, no gathers
    but the occupancy lookup.

    Parameters
    ----------
    paths : (n, k, 2) float, metres
    step_cells : float

    Returns
    -------
    (n,) float
    """
    uv = (paths - grid.origin) * (1.0 / grid.resolution)
    a = uv[:, :-1]
    d = uv[:, 1:] - a
    seg_len = np.sqrt((d * d).sum(axis=2))  # (n, k-1) cells
    S = min(MAX_PIECES, max(1, int(np.ceil(float(seg_len.max(initial=0.0)) / step_cells))))
    t = (np.arange(S) + 0.5) / S
    u = a[..., 0, None] + d[..., 0, None] * t  # (n, k-1, S)
    v = a[..., 1, None] + d[..., 1, None] * t
    width = grid.width + 2
    # Clip into the padded ring (off-map points count as occupied), then floor by truncation;
    # in place, since this runs once per iteration on every piece of every path.
    np.clip(u, -0.5, grid.width + 0.5, out=u)
    np.clip(v, -0.5, grid.height + 0.5, out=v)
    u += 1.0
    v += 1.0
    idx = v.astype(np.intp)
    idx *= width
    idx += u.astype(np.intp)
    inside = grid.padded().ravel()[idx]
    per_segment = np.count_nonzero(inside, axis=2) / S * seg_len
    return np.asarray(per_segment.sum(axis=1) * grid.resolution, dtype=float)


@dataclass(frozen=True, slots=True, eq=False)
class PenalizedLength:
    """``F = length + penalty · violation + step · [violation > 0]``.

    ``step`` is an upper bound on any encoded path's length (K + 1 map diagonals), so every path
    with a violation ranks behind every path without one.
    """

    grid: OccupancyGrid
    penalty: float
    step: float
    step_cells: float = 0.5

    def __call__(self, paths: Paths) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(F, length, violation)``, each ``(n,)``."""
        length = path_lengths(paths)
        violation = sampled_violation(self.grid, paths, self.step_cells)
        F = length + self.penalty * violation + self.step * (violation > 0)
        return F, length, violation
