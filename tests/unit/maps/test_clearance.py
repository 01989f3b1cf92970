"""Clearance queries and inflation against brute force over every occupied square."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planharness.maps import OccupancyGrid, clearance, disc_clearance, distance_field, inflate


def brute_clearance(occ: np.ndarray, uv: np.ndarray) -> np.ndarray:
    pad = np.pad(occ, 1, constant_values=True)
    r, c = np.nonzero(pad)
    centers = np.stack([c - 0.5, r - 0.5], axis=1)
    gap = np.maximum(np.abs(uv[:, None, :] - centers[None]) - 0.5, 0)
    return np.hypot(gap[..., 0], gap[..., 1]).min(axis=1)


def random_grid(h: int, w: int, seed: int) -> tuple[np.random.Generator, np.ndarray, OccupancyGrid]:
    """A random ``h × w`` grid (density itself random) with cells of 0.25 m off the origin."""
    rng = np.random.default_rng(seed)
    occ = rng.random((h, w)) < rng.uniform(0, 0.5)
    return rng, occ, OccupancyGrid(occ, resolution=0.25, origin=np.array([3.0, -1.0]))


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.integers(1, 12), st.integers(0, 2**31 - 1))
def test_clearance_is_exact(h: int, w: int, seed: int) -> None:
    rng, occ, g = random_grid(h, w, seed)
    uv = rng.uniform(0, 1, size=(50, 2)) * [w, h]
    got = clearance(g, g.to_world(uv))
    np.testing.assert_allclose(got, brute_clearance(occ, uv) * 0.25, atol=1e-12)


def test_disc_clearance_sign() -> None:
    g = OccupancyGrid(np.array([[False, False, True]]))
    d = disc_clearance(g, np.array([[0.5, 0.5], [1.5, 0.5]]), 0.3)
    assert d[0] == pytest.approx(0.2)  # 0.5 from the border below/above, minus 0.3
    assert d[1] == pytest.approx(0.2)


def test_distance_field_counts_the_border() -> None:
    g = OccupancyGrid(np.zeros((3, 3), bool))
    field = distance_field(g)
    assert field[1, 1] == pytest.approx(2.0)  # centre to the outside ring's centres
    assert field[0, 0] == pytest.approx(1.0)


@pytest.mark.parametrize("radius", [0.2, 0.5, 1.3])
def test_conservative_inflation_keeps_a_disc_clear(radius: float) -> None:
    rng = np.random.default_rng(1)
    occ = rng.random((15, 15)) < 0.15
    g = OccupancyGrid(occ)
    inflated = inflate(g, radius)
    assert (inflated.occ >= g.occ).all()
    rows, cols = np.nonzero(~inflated.occ)
    # Every point of every remaining free cell (corners included) is >= radius from obstacles.
    corners = np.concatenate([np.stack([cols + dx, rows + dy], axis=1)
                              for dx in (0, 1) for dy in (0, 1)])
    samples = np.concatenate([corners, np.stack([cols + 0.5, rows + 0.5], axis=1)])
    assert (clearance(g, samples) >= radius - 1e-12).all()
    center = inflate(g, radius, mode="center")
    assert (center.occ <= inflated.occ).all()
    assert inflate(g, 0.0) is g


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 12), st.integers(1, 12), st.integers(0, 2**31 - 1))
def test_clearance_lookup_is_within_half_a_lattice_step(h: int, w: int, seed: int) -> None:
    # The lattice samples the exact (1-Lipschitz) clearance every h = resolution / 20; bilinear
    # interpolation, a convex combination of the four corners, is then within h/√2 (a cell
    # centre's distance to its corners) of it, and 0 off the map. It over-estimates (the unsafe
    # side) by at most (1 − 1/√2)/2 · h, the interpolation error of a cone whose apex (an
    # obstacle corner, always a lattice point) is a lattice corner.
    from planharness.maps.clearance import clearance_lookup, clearance_lookup_xy

    rng, _, g = random_grid(h, w, seed)
    uv = rng.uniform(-0.5, 1.5, size=(200, 2)) * [w, h]  # a third of them off the map
    points = g.to_world(uv)
    got = clearance_lookup(g, points)
    exact = clearance(g, points)
    h = 0.25 / 20
    assert (exact - got).max() <= h / np.sqrt(2) + 1e-12
    assert (got - exact).max() <= (1 - 1 / np.sqrt(2)) / 2 * h + 1e-12
    outside = ~g.in_bounds(points).reshape(-1)
    assert (got[outside] == 0).all()
    # The same values through the two-array form and for any leading shape.
    np.testing.assert_array_equal(clearance_lookup_xy(g, points[:, 0], points[:, 1]), got)
    np.testing.assert_array_equal(clearance_lookup(g, points.reshape(10, 20, 2)), got.reshape(10, 20))
