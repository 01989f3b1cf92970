"""Batches on the wire carry each map once, by digest."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from planharness.maps.grid import OccupancyGrid
from planharness.runner.shipping import pack, unpack


def test_a_batch_carries_its_maps_apart_and_once() -> None:
    big = OccupancyGrid(np.random.default_rng(0).random((200, 200)) < 0.3)
    small = OccupancyGrid(np.zeros((2, 2), dtype=bool))
    batch = [(big, 1), (big, 2), (small, 3)]
    data, grids = pack(batch)
    assert set(grids) == {big.digest(), small.digest()}
    assert len(data) < 1000 < len(pickle.dumps(big))  # the maps are not in the batch itself
    again = unpack(data, grids)
    assert [n for _, n in again] == [1, 2, 3]
    assert again[0][0] is again[1][0] is grids[big.digest()]


def test_a_map_the_receiver_lacks_is_a_clear_error() -> None:
    data, _ = pack([OccupancyGrid(np.zeros((2, 2), dtype=bool))])
    with pytest.raises(pickle.UnpicklingError, match="was not sent"):
        unpack(data, {})
