"""The exact collision rule, batched over many segments at once (DESIGN.md).

A segment is **free** iff it

1. never enters the open interior of an occupied cell,
2. never runs along an edge shared by two occupied cells (the map border counts as occupied), and
3. never passes through a *pinch* vertex, where exactly two diagonally opposite cells of the four
   around it are occupied (it would squeeze between two cells that only touch at a corner).

Touching an occupied cell's corner or sliding along its face is allowed. A segment with an endpoint
outside the map is not free. Endpoints may touch obstacles (they are points, judged by
:meth:`OccupancyGrid.point_free`); rule 3 applies to vertices in the segment's relative interior.

How it is computed, without sorting: every open stretch of a segment lies in one cell and ends at a
crossing of a grid line (or at an endpoint). So the cells a segment enters are exactly the cells on
both sides of each crossing, the cells before and after each vertex it passes diagonally, and, for a
segment that crosses no line, the cell holding its midpoint. Segments are processed in chunks sorted
by crossing count so that padding stays small.
"""

from __future__ import annotations

import numpy as np

from planharness._typing import BoolArray, FloatArray, IntArray
from planharness.maps.grid import OccupancyGrid, snap_to_lines

#: Upper bound on ``n_segments * crossings`` per chunk, to bound temporary memory (~50 MB).
CHUNK_ELEMENTS = 400_000


def segments_free(grid: OccupancyGrid, a: FloatArray, b: FloatArray) -> BoolArray:
    """Apply the exact rule to segments ``a[n] -> b[n]`` given in world metres.

    Parameters
    ----------
    grid : OccupancyGrid
    a, b : (n, 2) float
        Segment endpoints in metres.

    Returns
    -------
    (n,) bool
        ``True`` where the segment is free.
    """
    a_uv = grid.to_grid_units(np.asarray(a, dtype=float).reshape(-1, 2))
    b_uv = grid.to_grid_units(np.asarray(b, dtype=float).reshape(-1, 2))
    return segments_free_uv(grid.padded(), a_uv, b_uv)


def path_free(grid: OccupancyGrid, path: FloatArray) -> bool:
    """Whether every segment of one polyline ``(k, 2)`` (metres) is free and its nodes are free."""
    path = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(path) == 0:
        return False
    if not bool(grid.point_free(path).all()):
        return False
    if len(path) == 1:
        return True
    return bool(segments_free(grid, path[:-1], path[1:]).all())


def paths_free(grid: OccupancyGrid, paths: FloatArray) -> BoolArray:
    """``(n,)``: whether each polyline of ``paths (n, k, 2)`` is free (nodes and segments)."""
    paths = np.asarray(paths, dtype=float)
    n, k = paths.shape[:2]
    nodes_ok = grid.point_free(paths.reshape(-1, 2)).reshape(n, k).all(axis=1)
    seg_ok = segments_free(grid, paths[:, :-1].reshape(-1, 2), paths[:, 1:].reshape(-1, 2))
    return nodes_ok & seg_ok.reshape(n, k - 1).all(axis=1)


def segments_free_uv(pad: BoolArray, a: FloatArray, b: FloatArray) -> BoolArray:
    """The exact rule in grid units on a padded occupancy (:meth:`OccupancyGrid.padded`).

    Parameters
    ----------
    pad : (H+2, W+2) bool
        Occupancy with a ring of occupied cells; ``pad[i + 1, j + 1]`` is cell ``(i, j)``.
    a, b : (n, 2) float
        Endpoints in grid units (``u`` along columns, ``v`` along rows).

    Returns
    -------
    (n,) bool
    """
    a = snap_to_lines(np.asarray(a, dtype=float).reshape(-1, 2))
    b = snap_to_lines(np.asarray(b, dtype=float).reshape(-1, 2))
    height, width = pad.shape[0] - 2, pad.shape[1] - 2
    lo = np.minimum(a, b)
    hi = np.maximum(a, b)
    inside = (lo[:, 0] >= 0) & (lo[:, 1] >= 0) & (hi[:, 0] <= width) & (hi[:, 1] <= height)
    # Crossings of grid lines strictly inside each segment, per axis.
    n_cross = np.maximum(np.ceil(hi) - np.floor(lo) - 1, 0).astype(np.intp)
    n_cross[~inside] = 0
    free = inside.copy()
    todo = np.flatnonzero(inside)
    totals = n_cross[todo].sum(axis=1)
    order = todo[np.argsort(totals, kind="stable")]
    totals = np.sort(totals)
    start = 0
    while start < len(order):
        # Sorted ascending, so a chunk's widest segment is its last one.
        stop = min(len(order), start + max(1, CHUNK_ELEMENTS // (int(totals[start]) + 2)))
        while stop - start > 1 and (stop - start) * (int(totals[stop - 1]) + 2) > CHUNK_ELEMENTS:
            stop = start + (stop - start) // 2
        idx = order[start:stop]
        free[idx] = _chunk_free(pad, a[idx], b[idx], lo[idx], hi[idx], n_cross[idx])
        start = stop
    return free


def _chunk_free(pad: BoolArray, a: FloatArray, b: FloatArray, lo: FloatArray, hi: FloatArray,
                n_cross: IntArray) -> BoolArray:
    d = b - a
    sign = np.sign(d)
    free = np.ones(len(a), dtype=bool)
    zero = (d[:, 0] == 0) & (d[:, 1] == 0)
    on_line = np.zeros(len(a), dtype=bool)  # runs along a grid line (axis-aligned, integer coord)
    for axis in (0, 1):
        other = 1 - axis
        k_first = np.floor(lo[:, axis]) + 1
        m = int(n_cross[:, axis].max(initial=0))
        if m > 0:
            k = k_first[:, None] + np.arange(m)  # (n, m) integer line coordinates crossed
            valid = np.arange(m) < n_cross[:, axis, None]
            step = np.where(d[:, axis] == 0, 1.0, d[:, axis])  # rows with crossings have d != 0
            t = (k - a[:, axis, None]) / step[:, None]
            w = snap_to_lines(a[:, other, None] + t * d[:, other, None])  # other coordinate
            w = np.where(valid, w, 0.5)  # padding: an interior value, ignored below
            vertex = w == np.round(w)
            kk = np.where(valid, k, 1).astype(np.intp)  # padding: a safe index, masked below
            ww = np.floor(w).astype(np.intp)
            # Non-vertex crossing: the cells on both sides of the line are entered.
            side = valid & ~vertex
            c_lo = _cell(pad, axis, kk - 1, ww)
            c_hi = _cell(pad, axis, kk, ww)
            free &= ~(side & (c_lo | c_hi)).any(axis=1)
            # Vertex crossing: rule 3 (pinch), and a diagonal pass enters the cells before/after it.
            wv = np.round(w).astype(np.intp)
            sw = _cell(pad, axis, kk - 1, wv - 1)
            se = _cell(pad, axis, kk, wv - 1)
            nw = _cell(pad, axis, kk - 1, wv)
            ne = _cell(pad, axis, kk, wv)
            pinch = (sw & ne & ~se & ~nw) | (se & nw & ~sw & ~ne)
            at_vertex = valid & vertex
            diagonal = (sign[:, 0] != 0) & (sign[:, 1] != 0)
            s_ax = (sign[:, axis] > 0)[:, None]
            s_ot = (sign[:, other] > 0)[:, None]
            ahead = _cell(pad, axis, np.where(s_ax, kk, kk - 1), np.where(s_ot, wv, wv - 1))
            behind = _cell(pad, axis, np.where(s_ax, kk - 1, kk), np.where(s_ot, wv - 1, wv))
            hit = pinch | (diagonal[:, None] & (ahead | behind))
            free &= ~(at_vertex & hit).any(axis=1)
        # Rule 2: a segment lying on a line of constant `other` coordinate runs along edges.
        along = (d[:, other] == 0) & (a[:, other] == np.round(a[:, other])) & (d[:, axis] != 0)
        on_line |= along
        if along.any():
            e_first = np.floor(lo[along, axis]).astype(np.intp)
            e_count = (np.ceil(hi[along, axis]) - np.floor(lo[along, axis])).astype(np.intp)
            e_valid = np.arange(int(e_count.max())) < e_count[:, None]
            e = np.where(e_valid, e_first[:, None] + np.arange(int(e_count.max())), 0)
            line = np.round(a[along, other]).astype(np.intp)[:, None]
            both = _cell(pad, axis, e, line - 1) & _cell(pad, axis, e, line)
            free[along] &= ~(e_valid & both).any(axis=1)
    # A segment that crosses no line and does not lie on one sits inside the cell of its midpoint.
    lone = ~zero & ~on_line & (n_cross.sum(axis=1) == 0)
    if lone.any():
        mid = 0.5 * (a[lone] + b[lone])
        free[lone] &= ~pad[np.floor(mid[:, 1]).astype(np.intp) + 1,
                           np.floor(mid[:, 0]).astype(np.intp) + 1]
    if zero.any():
        free[zero] &= _point_touches_free(pad, a[zero])
    return free


def _cell(pad: BoolArray, axis: int, along: IntArray, other: IntArray) -> BoolArray:
    """Occupancy of cells given by an index along ``axis`` (0: column, 1: row) and the other."""
    if axis == 0:
        return pad[other + 1, along + 1]  # type: ignore[no-any-return]
    return pad[along + 1, other + 1]  # type: ignore[no-any-return]


def _point_touches_free(pad: BoolArray, p: FloatArray) -> BoolArray:
    j = np.floor(p[:, 0]).astype(np.intp)
    i = np.floor(p[:, 1]).astype(np.intp)
    on_u = p[:, 0] == j
    on_v = p[:, 1] == i
    ok = np.zeros(len(p), dtype=bool)
    for dj, di in ((0, 0), (1, 0), (0, 1), (1, 1)):
        jj = np.clip(j - dj * on_u, -1, pad.shape[1] - 2)
        ii = np.clip(i - di * on_v, -1, pad.shape[0] - 2)
        ok |= ~pad[ii + 1, jj + 1]
    return ok
