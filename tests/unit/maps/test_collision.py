"""The exact collision rule: hand cases, and properties against a slow rational-arithmetic oracle."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planharness.maps import OccupancyGrid, path_free, segments_free
from planharness.maps.collision import paths_free, segments_free_numpy

from .slow_rule import segment_free_slow


def grid_from(rows: list[str]) -> OccupancyGrid:
    """ASCII rows, top row first, '#' occupied."""
    occ = np.array([[c == "#" for c in r] for r in rows[::-1]])
    return OccupancyGrid(occ)


def free(grid: OccupancyGrid, a: tuple[float, float], b: tuple[float, float]) -> bool:
    return bool(segments_free(grid, np.array([a]), np.array([b]))[0])


# -- hand cases, one per clause of the rule ------------------------------------------------------
def test_touching_a_corner_is_allowed() -> None:
    g = grid_from(["..", "#."])  # cell (0, 0) occupied
    assert free(g, (0.0, 2.0), (2.0, 0.0))  # the anti-diagonal touches (1, 1): its corner
    assert not free(g, (0.0, 0.0), (2.0, 2.0))  # the diagonal enters it


def test_sliding_along_a_face_is_allowed_but_not_along_a_shared_edge() -> None:
    g = grid_from(["...", "##.", "..."])  # cells (1, 0) and (1, 1) occupied
    assert free(g, (0.0, 1.0), (3.0, 1.0))  # below the block: faces one occupied cell
    assert free(g, (0.0, 2.0), (3.0, 2.0))  # above it
    assert not free(g, (1.0, 1.0), (1.0, 2.0))  # the edge between (1, 0) and (1, 1)


def test_border_counts_as_occupied() -> None:
    g = grid_from(["#.", ".."])  # top-left occupied
    assert free(g, (0.0, 0.0), (0.0, 1.0))  # along the border beside a free cell
    assert not free(g, (0.0, 1.0), (0.0, 2.0))  # along the border beside an occupied cell
    assert not free(g, (0.5, 0.5), (-0.5, 0.5))  # leaving the map


def test_squeezing_through_a_pinch_vertex_is_forbidden() -> None:
    g = grid_from(["#.", ".#"])  # two cells touching at (1, 1)
    assert not free(g, (0.5, 0.5), (1.5, 1.5))  # through the free diagonal pair
    assert not free(g, (0.0, 1.0), (2.0, 1.0))  # along the line through the pinch
    assert free(g, (0.5, 0.5), (1.0, 1.0))  # ending at the pinch vertex only touches it


def test_inside_a_single_cell_and_points() -> None:
    g = grid_from(["#"])
    assert not free(g, (0.2, 0.2), (0.8, 0.3))
    g = grid_from(["."])
    assert free(g, (0.2, 0.2), (0.8, 0.3))
    assert free(g, (0.0, 0.0), (0.0, 0.0))


def test_world_frame_with_resolution_and_origin() -> None:
    occ = np.array([[False, True], [False, False]])  # cell (0, 1) occupied
    g = OccupancyGrid(occ, resolution=0.5, origin=np.array([-1.0, 2.0]))
    assert not free(g, (-1.0 + 0.75, 2.0 + 0.1), (-1.0 + 0.75, 2.0 + 0.4))
    assert free(g, (-1.0 + 0.25, 2.0 + 0.1), (-1.0 + 0.25, 2.0 + 0.9))


def test_paths_free_matches_path_free(dense_map: OccupancyGrid) -> None:
    rng = np.random.default_rng(3)
    paths = rng.uniform(0, 20, size=(64, 5, 2))
    batched = paths_free(dense_map, paths)
    assert batched.tolist() == [path_free(dense_map, p) for p in paths]


# -- properties -----------------------------------------------------------------------------------
@st.composite
def grid_and_segments(draw: st.DrawFn, quantum: int | None = None
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    h = draw(st.integers(1, 7))
    w = draw(st.integers(1, 7))
    occ = np.array(draw(st.lists(st.booleans(), min_size=h * w, max_size=h * w))).reshape(h, w)
    q = quantum or draw(st.sampled_from([1, 2, 4, 8]))  # lattice points hit corners and faces
    n = draw(st.integers(1, 12))

    def coord(limit: int) -> st.SearchStrategy[float]:
        return st.integers(-1, limit * q + 1).map(lambda k: k / q)

    pts = [draw(st.tuples(coord(w), coord(h))) for _ in range(2 * n)]
    arr = np.array(pts, dtype=float)
    return occ, arr[:n], arr[n:]


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grid_and_segments())
def test_batched_rule_agrees_with_slow_rule(case: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
    occ, a, b = case
    grid = OccupancyGrid(occ)
    got = segments_free(grid, a, b)  # the numba kernel under `make test`
    want = [segment_free_slow(occ, tuple(p), tuple(q)) for p, q in zip(a, b, strict=True)]
    assert got.tolist() == want
    assert segments_free_numpy(grid.padded(), a, b).tolist() == want  # the numpy reference


@settings(max_examples=300, deadline=None)
@given(grid_and_segments())
def test_rule_is_symmetric_in_the_endpoints(case: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
    occ, a, b = case
    g = OccupancyGrid(occ)
    assert segments_free(g, a, b).tolist() == segments_free(g, b, a).tolist()


@settings(max_examples=300, deadline=None)
@given(grid_and_segments(), st.floats(0, 1))
def test_free_segment_has_no_point_strictly_inside_an_occupied_cell(
        case: tuple[np.ndarray, np.ndarray, np.ndarray], jitter: float) -> None:
    occ, a, b = case
    a = a + jitter * 1e-3  # also off-lattice segments
    g = OccupancyGrid(occ)
    ok = segments_free(g, a, b)
    t = np.linspace(0.0, 1.0, 2001)
    for p, q in zip(a[ok], b[ok], strict=True):
        pts = p + t[:, None] * (q - p)
        cell = np.floor(pts).astype(int)
        strictly = (pts > cell + 1e-9).all(axis=1) & (pts < cell + 1 - 1e-9).all(axis=1)
        # Never off the map (up to the documented snap tolerance of 1e-9 cells).
        assert ((pts >= -1e-9) & (pts <= np.array([occ.shape[1], occ.shape[0]]) + 1e-9)).all()
        hit = strictly & occ[cell[:, 1].clip(0, occ.shape[0] - 1), cell[:, 0].clip(0, occ.shape[1] - 1)]
        assert not hit.any()


@pytest.mark.parametrize("seed", range(3))
def test_random_float_segments_agree_with_slow_rule(seed: int) -> None:
    rng = np.random.default_rng(seed)
    occ = rng.random((9, 11)) < 0.35
    a = rng.uniform(-0.2, 11.2, size=(300, 2))
    b = rng.uniform(-0.2, 9.2, size=(300, 2))
    a[:, 1] = rng.uniform(-0.2, 9.2, 300)
    got = segments_free(OccupancyGrid(occ), a, b)
    want = [segment_free_slow(occ, tuple(p), tuple(q)) for p, q in zip(a, b, strict=True)]
    assert got.tolist() == want


@settings(max_examples=300, deadline=None)
@given(grid_and_segments())
def test_scalar_rule_agrees_with_batched_rule(case: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
    from planharness.maps.collision import ScalarRule

    occ, a, b = case
    g = OccupancyGrid(occ, resolution=0.5, origin=np.array([-2.0, 1.0]))
    aw, bw = g.to_world(a), g.to_world(b)
    rule = ScalarRule(g)
    got = [rule.segment_free(*p, *q) for p, q in zip(aw, bw, strict=True)]
    assert got == segments_free(g, aw, bw).tolist()
    assert [rule.point_free(*p) for p in aw] == g.point_free(aw).tolist()
