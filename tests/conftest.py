"""Shared fixtures: built-in maps (shipped in the package, never read from outside the repo)."""

from __future__ import annotations

import pytest

from planharness.maps import OccupancyGrid, load_map


@pytest.fixture(scope="session")
def dense_map() -> OccupancyGrid:
    return load_map("paper/static-dense")


@pytest.fixture(scope="session")
def sparse_map() -> OccupancyGrid:
    return load_map("paper/dynamic-sparse")
