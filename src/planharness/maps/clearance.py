"""Distance to obstacles: an exact clearance query and a cheap per-cell distance field."""

from __future__ import annotations

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from planharness._typing import FloatArray
from planharness.maps.grid import OccupancyGrid

_HALF_DIAGONAL = np.sqrt(0.5)


def clearance(grid: OccupancyGrid, points: FloatArray) -> FloatArray:
    """Exact Euclidean distance in metres from each point to the nearest occupied cell.

    The occupied set is the union of the closed occupied squares and everything outside the map.
    A point inside (or on) it has clearance 0.

    Parameters
    ----------
    grid : OccupancyGrid
    points : (n, 2) float
        World coordinates in metres.

    Returns
    -------
    (n,) float
    """
    uv = grid.to_grid_units(np.asarray(points, dtype=float).reshape(-1, 2))
    tree, centers = _occupied_tree(grid)
    # The nearest square is not always the one with the nearest centre, but its centre is at
    # most half a diagonal farther than the nearest centre: gather all candidates within that.
    d_center, _ = tree.query(uv, k=1)
    k = 8
    while True:
        kk = min(k, len(centers))
        dist, idx = tree.query(uv, k=kk)
        dist = np.atleast_2d(dist).reshape(len(uv), kk)
        idx = np.atleast_2d(idx).reshape(len(uv), kk)
        complete = (dist[:, -1] > d_center + _HALF_DIAGONAL) | (kk == len(centers))
        if complete.all():
            break
        k *= 2
    gap = np.maximum(np.abs(uv[:, None, :] - centers[idx]) - 0.5, 0.0)
    result = np.hypot(gap[..., 0], gap[..., 1]).min(axis=1) * grid.resolution
    outside = ~grid.in_bounds(points).reshape(-1)
    result[outside] = 0.0
    return np.asarray(result, dtype=float)


def disc_clearance(grid: OccupancyGrid, centers: FloatArray, radius: float | FloatArray) -> FloatArray:
    """Signed gap in metres between discs and the nearest obstacle: ``< 0`` means they overlap.

    Parameters
    ----------
    centers : (n, 2) float
    radius : float or (n,) float
    """
    return clearance(grid, centers) - np.asarray(radius, dtype=float)  # type: ignore[no-any-return]


def distance_field(grid: OccupancyGrid) -> FloatArray:
    """``(H, W)``: distance in metres from each cell centre to the nearest occupied cell centre.

    A cheap lookup table (scipy.ndimage's exact Euclidean distance transform, the border counted
    as occupied); 0 on occupied cells. It measures centre to centre: use :func:`clearance` for
    the exact distance of arbitrary points.
    """
    field = grid._cache.get("distance_field")
    if field is None:
        free = ~grid.padded()
        field = ndimage.distance_transform_edt(free)[1:-1, 1:-1] * grid.resolution
        field.setflags(write=False)
        grid._cache["distance_field"] = field
    return field  # type: ignore[no-any-return]


def _occupied_tree(grid: OccupancyGrid) -> tuple[cKDTree, FloatArray]:
    cached = grid._cache.get("occupied_tree")
    if cached is None:
        pad = grid.padded()
        rows, cols = np.nonzero(pad)
        # Padded index (r, c) is cell (r - 1, c - 1), whose centre is at (c - 0.5, r - 0.5).
        centers = np.stack([cols - 0.5, rows - 0.5], axis=1).astype(float)
        cached = (cKDTree(centers), centers)
        grid._cache["occupied_tree"] = cached
    return cached
