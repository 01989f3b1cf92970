"""Seeded synthetic maps of any size, for scaling figures (docs/maps.md, "Generated maps").

Two families, both a pure function of their arguments (``numpy.random.default_rng(seed)``), so a
benchmark or script makes the same map everywhere and nothing large is committed:

- :func:`random_blocks`: axis-aligned rectangular blocks dropped at random until a density is
  reached, like the paper's 20 × 20 maps, with block sides given in cells.
- :func:`rooms`: a lattice of square rooms with one-cell walls, each wall between two rooms
  pierced by one door at a random place, like MovingAI's ``room-*`` maps.

Both keep the lower-left and upper-right 2 × 2 cells free, and both are 4-connected where the
generator says so (:func:`rooms` always; :func:`random_blocks` not necessarily, as a density
that high can wall off pockets).
"""

from __future__ import annotations

import numpy as np

from planharness.maps.grid import OccupancyGrid


def random_blocks(size: int, seed: int, density: float = 0.2,
                  block: tuple[int, int] | None = None) -> OccupancyGrid:
    """A ``size × size`` map of random rectangular blocks.

    Parameters
    ----------
    size : int
        Cells a side.
    seed : int
    density : float
        Blocks are added until at least this fraction of cells is occupied.
    block : (int, int), optional
        Smallest and largest block side in cells (inclusive). Default ``(size // 128 + 1,
        size // 32 + 1)``: 5-33 cells at 1024, so the map keeps its look as it grows.

    Returns
    -------
    OccupancyGrid
        Named ``generated/random-{size}-{seed}``, resolution 1 m, origin (0, 0).
    """
    if size < 4 or not 0 <= density < 1:
        raise ValueError(f"need size >= 4 and 0 <= density < 1, got {size} and {density}")
    lo, hi = block if block is not None else (size // 128 + 1, size // 32 + 1)
    rng = np.random.default_rng(seed)
    occ = np.zeros((size, size), dtype=bool)
    target = density * size * size
    filled = 0
    while filled < target:
        # A batch of blocks at a time (the density is checked between batches, so this is the
        # same map as one block at a time only up to the last batch: that is the definition).
        n = max(1, int((target - filled) / ((lo + hi) ** 2 / 4)))
        ij = rng.integers(0, size, (n, 2))
        hw = rng.integers(lo, hi + 1, (n, 2))
        for (i, j), (h, w) in zip(ij, hw, strict=True):
            occ[i:i + h, j:j + w] = True
        filled = int(occ.sum())
    occ[:2, :2] = occ[-2:, -2:] = False
    return OccupancyGrid(occ, name=f"generated/random-{size}-{seed}")


def rooms(size: int, seed: int, room: int | None = None, door: int | None = None) -> OccupancyGrid:
    """A ``size × size`` map of square rooms, one door in every wall between two rooms.

    Parameters
    ----------
    size : int
        Cells a side.
    seed : int
    room : int, optional
        Room pitch in cells (wall included). Default ``size // 16`` (64 at 1024, 32 at 512).
    door : int, optional
        Door width in cells. Default ``max(1, room // 8)``.

    Returns
    -------
    OccupancyGrid
        Named ``generated/rooms-{size}-{seed}``, resolution 1 m, origin (0, 0).
    """
    pitch = room if room is not None else max(4, size // 16)
    width = door if door is not None else max(1, pitch // 8)
    if pitch < 3 or not 1 <= width <= pitch - 2 or size < pitch:
        raise ValueError(f"need 3 <= room <= size and 1 <= door <= room - 2, got room {pitch}, "
                         f"door {width}, size {size}")
    rng = np.random.default_rng(seed)
    occ = np.zeros((size, size), dtype=bool)
    walls = np.arange(pitch - 1, size - 1, pitch)  # the wall lines, inside the map
    occ[walls, :] = True
    occ[:, walls] = True
    starts = np.concatenate([[0], walls + 1])
    ends = np.concatenate([walls, [size]])
    for w in walls:  # a door in each wall piece between two rooms, on both axes
        for lo, hi in zip(starts, ends, strict=True):
            if hi - lo >= width:
                at = lo + int(rng.integers(0, hi - lo - width + 1))
                occ[w, at:at + width] = False
                at = lo + int(rng.integers(0, hi - lo - width + 1))
                occ[at:at + width, w] = False
    occ[:2, :2] = occ[-2:, -2:] = False
    return OccupancyGrid(occ, name=f"generated/rooms-{size}-{seed}")
