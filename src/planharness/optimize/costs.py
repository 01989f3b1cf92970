"""Path costs over batches of paths ``(n, k, 2)``: length (Eq. 13) and obstacle violation.

SPEC §4 Reading: the paper does not say how infeasible paths are scored. planharness adds a
penalty proportional to the path length inside occupied cells, plus a step that makes any path
with a violation worse than any path without one, and reports feasibility separately. The
search's violation is *sampled* (cheap); the exact rule decides the archive and the answer.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from planharness import kernels
from planharness._typing import FloatArray, Paths
from planharness.arrays import clip
from planharness.maps.grid import OccupancyGrid

#: Upper bound on pieces per segment in :func:`sampled_violation`.
MAX_PIECES = 24


def path_lengths(paths: Paths) -> FloatArray:
    """``(n,)`` Euclidean lengths (SPEC §4, Eq. (13)) of paths ``(n, k, 2)``."""
    # Coordinates apart (the values of np.linalg.norm over the last axis, at a third the cost).
    dx = paths[:, 1:, 0] - paths[:, :-1, 0]
    dy = paths[:, 1:, 1] - paths[:, :-1, 1]
    return np.asarray(np.sqrt(dx * dx + dy * dy).sum(axis=1), dtype=float)


@functools.lru_cache(maxsize=MAX_PIECES)
def _piece_midpoints(S: int) -> FloatArray:
    """``(S, 1)``: the pieces' midpoints as fractions of their segment (read-only, cached)."""
    t = ((np.arange(S) + 0.5) / S)[:, None]
    t.setflags(write=False)
    return t


def sampled_violation(grid: OccupancyGrid, paths: Paths, step_cells: float = 0.5) -> FloatArray:
    """Approximate length in metres of each path inside occupied cells (or off the map).

    Every segment of the batch is cut into the same number ``S`` of equal pieces, enough that no
    piece is longer than ``step_cells`` cells (but at most :data:`MAX_PIECES`, so a batch with one
    very long segment stays cheap); a piece whose midpoint lies in an occupied cell counts its
    whole length. Exact in the limit; it misses corner cuts shorter than a piece,
    which is why the exact rule decides what enters the archive.

    The per-segment values come from the numba kernel when it is installed
    (:mod:`planharness.kernels`), else from :func:`segment_violation`, the reference;
    they are the same bits, and the sum over each path's segments is numpy's either way.

    Parameters
    ----------
    paths : (n, k, 2) float, metres
    step_cells : float

    Returns
    -------
    (n,) float
    """
    kernel = kernels.segment_violation()
    if kernel is None:
        per_segment = segment_violation(grid, paths, step_cells)
    else:
        per_segment = kernel(np.ascontiguousarray(paths, dtype=float), float(grid.origin[0]),
                             float(grid.origin[1]), 1.0 / grid.resolution, grid.width,
                             grid.height, grid.padded().ravel().view(np.uint8),
                             float(step_cells), MAX_PIECES)
    return np.asarray(per_segment.sum(axis=1) * grid.resolution, dtype=float)


def segment_violation(grid: OccupancyGrid, paths: Paths, step_cells: float = 0.5) -> FloatArray:
    """``(n, k−1)``: each segment's sampled length inside occupied cells, in cells; numpy.

    The reference for :func:`sampled_violation` (see there); the numba kernel computes the same
    values, operation for operation.
    """
    scale = 1.0 / grid.resolution
    # Coordinates apart, pieces on the leading axis: numpy's inner loops are slow over a short
    # trailing axis (2 coordinates, or S pieces), fast over the n·(k-1) segments.
    ux = (paths[..., 0] - grid.origin[0]) * scale  # (n, k) grid units
    uy = (paths[..., 1] - grid.origin[1]) * scale
    dx, dy = ux[:, 1:] - ux[:, :-1], uy[:, 1:] - uy[:, :-1]
    seg_len = np.sqrt(dx * dx + dy * dy)  # (n, k-1) cells
    S = min(MAX_PIECES, max(1, math.ceil(float(seg_len.max(initial=0.0)) / step_cells)))
    t = _piece_midpoints(S)
    # Flat contiguous segment axis (n·(k-1),), so each piece is one long inner loop.
    # Pieces in the padded grid's units (shifted by one, so that its ring, off the map, counts
    # as occupied): the shift is made on the segments' starts rather than on every piece.
    u = (ux[:, :-1].ravel() + 1.0) + dx.ravel() * t  # (S, n·(k-1))
    v = (uy[:, :-1].ravel() + 1.0) + dy.ravel() * t
    width = grid.width + 2
    # Clip into the padded ring, then floor by truncation (all positive now); in place, since
    # this runs once per iteration on every piece of every path. Pieces lie between their
    # nodes, so when every node is within a quarter cell of the map (a metaheuristic's are:
    # its box is the map) the clip changes nothing and is skipped.
    near_map = (ux.min() >= -0.25 and uy.min() >= -0.25
                and ux.max() <= grid.width + 0.25 and uy.max() <= grid.height + 0.25)
    if not near_map:
        clip(u, 0.5, grid.width + 1.5, out=u)
        clip(v, 0.5, grid.height + 1.5, out=v)
    idx = v.astype(np.intp)
    idx *= width
    idx += u.astype(np.intp)
    inside = grid.padded().ravel()[idx]
    # Count occupied pieces per segment in uint8 (S <= MAX_PIECES < 256): several times faster
    # than count_nonzero's intp sum.
    hits = np.add.reduce(inside.view(np.uint8), axis=0, dtype=np.uint8)
    return np.asarray(hits.reshape(seg_len.shape) / S * seg_len, dtype=float)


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
