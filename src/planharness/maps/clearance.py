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


#: Most lattice points :func:`clearance_lookup` precomputes for one grid.
LATTICE_MAX_POINTS = 1_000_000


def clearance_lookup(grid: OccupancyGrid, points: FloatArray) -> FloatArray:
    """Fast approximate clearance: bilinear interpolation of the exact clearance on a lattice.

    The lattice (spacing ``h`` = a twentieth of a cell, coarser on very large maps so that it has
    at most :data:`LATTICE_MAX_POINTS` points) is computed once per grid with :func:`clearance`
    and cached. Clearance is 1-Lipschitz, so the error is below ``h / 2``; away from obstacle
    corners, where the distance is piecewise linear, it is far smaller. For local planners,
    which need thousands of clearances per control step.

    Parameters
    ----------
    points : (..., 2) float
    """
    table = grid._cache.get("clearance_lattice")
    if table is None:
        x0, x1, y0, y1 = grid.extent
        h = grid.resolution / 20
        while ((x1 - x0) / h + 1) * ((y1 - y0) / h + 1) > LATTICE_MAX_POINTS:
            h *= 1.5
        nx, ny = round((x1 - x0) / h) + 1, round((y1 - y0) / h) + 1
        xs, ys = x0 + np.arange(nx) * h, y0 + np.arange(ny) * h
        gx, gy = np.meshgrid(xs, ys)  # (ny, nx)
        values = clearance(grid, np.stack([gx.ravel(), gy.ravel()], axis=1)).reshape(ny, nx)
        # A ring of zeros around the lattice: off the map is occupied, so a point outside reads
        # 0 after clipping into the ring, with no mask (the border's own clearance is 0 too).
        values = np.pad(values, 1)
        table = (values, h, nx + 2, ny + 2)
        grid._cache["clearance_lattice"] = table
    values, h, nx, ny = table
    p = np.asarray(points, dtype=float)
    # Bilinear interpolation by hand: one gather of four corners beats scipy's map_coordinates
    # (a generic spline transform) several times over at the few thousand points of a step.
    u = (p[..., 0] - grid.origin[0]) / h
    v = (p[..., 1] - grid.origin[1]) / h
    # Into [-1, n - 2]: -1 is the zero ring (indices shift by one below), so no mask is needed.
    np.clip(u, -1.0, nx - 2.000001, out=u)
    np.clip(v, -1.0, ny - 2.000001, out=v)
    j, i = np.floor(u), np.floor(v)
    fu, fv = u - j, v - i
    flat = values.ravel()
    k = (i.astype(np.intp) + 1) * nx + (j.astype(np.intp) + 1)
    low = flat[k] + fu * (flat[k + 1] - flat[k])
    high = flat[k + nx] + fu * (flat[k + nx + 1] - flat[k + nx])
    return np.asarray(low + fv * (high - low), dtype=float)
