"""The corner-detour repair: greedy steps, and the best-first corner search for mazes."""

from __future__ import annotations

import numpy as np

from planharness.maps import load_map, path_free
from planharness.optimize.repair import corner_chain, corner_detour
from planharness.reference.exact import convex_corners_world

#: A DBO candidate on maze-32-32-2 (seed 0): waypoints dragged to the bottom border, with
#: segments that cross maze walls and double back.
MAZE_CANDIDATE = np.array([[27.5, 8.5], [22.91, 0.0], [16.11, 0.0], [13.84, 0.0], [5.44, 0.0],
                           [1.76, 0.0], [1.41, 0.0], [19.5, 0.5]])


def test_the_greedy_detour_fails_in_the_maze_and_the_search_repairs_it() -> None:
    grid = load_map("movingai/maze-32-32-2")
    assert not path_free(grid, MAZE_CANDIDATE)
    greedy, _ = corner_detour(grid, MAZE_CANDIDATE)
    assert greedy is None
    fixed, tests = corner_detour(grid, MAZE_CANDIDATE, search=True)
    assert fixed is not None and path_free(grid, fixed) and tests > 0
    np.testing.assert_array_equal(fixed[0], MAZE_CANDIDATE[0])
    np.testing.assert_array_equal(fixed[-1], MAZE_CANDIDATE[-1])


def test_corner_chain_finds_a_free_chain_or_gives_up_within_its_budget() -> None:
    grid = load_map("movingai/maze-32-32-2")
    corners = convex_corners_world(grid)
    p, q = MAZE_CANDIDATE[0], MAZE_CANDIDATE[-1]
    chain, _ = corner_chain(grid, p, q, corners, np.ones(len(corners), dtype=bool))
    assert chain is not None
    path = np.vstack([p, corners[chain], q])
    assert path_free(grid, path)
    none, tests = corner_chain(grid, p, q, corners, np.ones(len(corners), dtype=bool),
                               max_expansions=1)
    assert none is None and tests <= len(corners) + 1
