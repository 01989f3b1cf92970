"""Generated maps: a pure function of their arguments, of the asked size and look."""

from __future__ import annotations

import numpy as np
import pytest

from planharness.maps.generate import random_blocks, rooms
from planharness.planning import PlanningQuery


@pytest.mark.parametrize("make", [random_blocks, rooms])
def test_same_seed_same_map_other_seed_other_map(make) -> None:  # type: ignore[no-untyped-def]
    a, b, c = make(128, 1), make(128, 1), make(128, 2)
    assert a.shape == (128, 128)
    np.testing.assert_array_equal(a.occ, b.occ)
    assert not np.array_equal(a.occ, c.occ)
    assert not a.occ[:2, :2].any() and not a.occ[-2:, -2:].any()


def test_random_blocks_reach_their_density_with_blocks_of_the_asked_size() -> None:
    g = random_blocks(256, 0, density=0.25, block=(4, 16))
    assert 0.25 <= g.occupied_fraction < 0.30
    assert g.name == "generated/random-256-0"


def test_rooms_are_connected_through_their_doors() -> None:
    g = rooms(256, 3, room=32, door=4)
    q = PlanningQuery(g, np.array([0.5, 0.5]), np.array([255.5, 255.5]))
    assert q.reachable()
    # Walls every 32 cells, pierced by doors: the wall row is mostly occupied, not entirely.
    assert 0.8 < g.occ[31].mean() < 1.0


def test_bad_arguments_are_refused() -> None:
    with pytest.raises(ValueError, match="density"):
        random_blocks(64, 0, density=1.5)
    with pytest.raises(ValueError, match="door"):
        rooms(64, 0, room=8, door=7)
