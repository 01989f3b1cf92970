"""Inflating obstacles by a robot radius (configuration space of a disc robot, on the grid)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from planharness.maps.grid import OccupancyGrid

InflationMode = Literal["conservative", "center"]


def inflate(grid: OccupancyGrid, radius: float, mode: InflationMode = "conservative") -> OccupancyGrid:
    """Occupy every cell a disc robot of ``radius`` metres could not use as a point robot.

    Parameters
    ----------
    grid : OccupancyGrid
    radius : float
        Robot radius in metres; ``0`` returns the grid unchanged.
    mode : {"conservative", "center"}
        ``"conservative"`` (default) occupies a cell if *any* point of it is closer than
        ``radius`` to an occupied cell (or the border), so a path that is free under the exact
        rule on the inflated grid keeps the disc clear everywhere. ``"center"`` occupies a cell
        if its *centre* is closer than ``radius``, the usual costmap choice: less room lost,
        no guarantee between centres.

    Returns
    -------
    OccupancyGrid
        Same frame, more occupied cells.
    """
    if radius < 0:
        raise ValueError(f"radius must be >= 0 metres, got {radius}")
    if radius == 0:
        return grid
    r = radius / grid.resolution
    reach = int(np.ceil(r)) + 1
    d = np.arange(-reach, reach + 1, dtype=float)
    di, dj = np.meshgrid(d, d, indexing="ij")
    if mode == "conservative":
        # Square-to-square distance between cells whose centres are (di, dj) apart.
        gap = np.hypot(np.maximum(np.abs(di) - 1, 0), np.maximum(np.abs(dj) - 1, 0))
    elif mode == "center":
        # Centre of one cell to the nearest point of the other.
        gap = np.hypot(np.maximum(np.abs(di) - 0.5, 0), np.maximum(np.abs(dj) - 0.5, 0))
    else:
        raise ValueError(f"mode must be 'conservative' or 'center', got {mode!r}")
    structure = gap < r
    padded = np.pad(grid.occ, reach, constant_values=True)  # the border counts as occupied
    from scipy import ndimage  # here: importing it costs every command a quarter second

    grown = ndimage.binary_dilation(padded, structure=structure)
    return grid.with_occ(grown[reach:-reach, reach:-reach], name=f"{grid.name}+r{radius:g}")
