"""The pruned corner graph against the full one, numba against numpy, and the per-process cache.

Pruning may drop edges but never a shortest path: lengths from the pruned graph equal the full
visibility graph's (every corner pair judged by the exact rule alone) on random grids and on
MovingAI problems. The numba scan and the numpy stages must send the same pairs to the exact
rule, so they give the same edges and the same count of tests.
"""

from __future__ import annotations

import contextlib
import itertools
from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import sparse
from scipy.sparse import csgraph

from planharness import kernels
from planharness.maps import OccupancyGrid, load_map, read_scen, segments_free
from planharness.maps.builtin import builtin_scen_path
from planharness.maps.collision import segments_free_uv
from planharness.planning import Budget, PlanningQuery, PlanStatus
from planharness.reference import Exact
from planharness.reference import visibility as vis
from planharness.reference.exact import query_graph

SMALL_MOVINGAI = ("movingai/arena", "movingai/den312d", "movingai/maze-32-32-2",
                  "movingai/random-32-32-10", "movingai/room-32-32-4")


@contextlib.contextmanager
def choice(use_numba: bool) -> Iterator[None]:
    previous = kernels.select(use_numba)
    try:
        yield
    finally:
        kernels.select(previous)


def random_grid(seed: int, height: int, width: int, density: float) -> OccupancyGrid:
    return OccupancyGrid(np.random.default_rng(seed).random((height, width)) < density)


def free_points(grid: OccupancyGrid, n: int, seed: int) -> np.ndarray:
    """Centroids of ``n`` random free cells, and a few vertices (metres)."""
    rng = np.random.default_rng(seed)
    rows, cols = np.nonzero(~grid.occ)
    if len(rows) == 0:
        return np.zeros((0, 2))
    pick = rng.integers(0, len(rows), n)
    pts = grid.cell_center(rows[pick], cols[pick])
    pts[::3] = np.floor(pts[::3])  # a cell's lower-left vertex: on lines, maybe on a corner
    return np.asarray(pts[grid.point_free(pts)])


def lengths(grid: OccupancyGrid, graph: vis.VisibilityGraph, pts: np.ndarray,
            prune: bool) -> list[float]:
    return [query_graph(grid, graph, a, b, prune=prune)[1] for a, b in itertools.pairwise(pts)]


def dijkstra_length(grid: OccupancyGrid, full: vis.VisibilityGraph, a: np.ndarray,
                    b: np.ndarray) -> float:
    """The full graph's answer by scipy's Dijkstra, nothing of the planner's query code used
    (resolution 1, origin 0: grid units are metres)."""
    m = len(full.corners)
    nodes = np.vstack([full.corners, a, b])
    i, j = np.triu_indices(m + 2, k=1)
    new = j >= m  # the pairs with the start or the goal
    free = segments_free_uv(grid.padded(), nodes[i[new]], nodes[j[new]])
    rows = np.concatenate([full.edges[:, 0], i[new][free]])
    cols = np.concatenate([full.edges[:, 1], j[new][free]])
    w = np.maximum(np.hypot(*(nodes[rows] - nodes[cols]).T), 1e-12)
    matrix = sparse.coo_matrix((w, (rows, cols)), shape=(m + 2, m + 2)).tocsr()
    return float(csgraph.dijkstra(matrix, directed=False, indices=m)[m + 1])


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), height=st.integers(1, 14), width=st.integers(1, 14),
       density=st.floats(0.05, 0.6))
def test_pruned_graph_keeps_every_shortest_path_length(seed: int, height: int, width: int,
                                                      density: float) -> None:
    grid = random_grid(seed, height, width, density)
    pts = free_points(grid, 8, seed)
    if len(pts) < 2:
        return
    full = vis.build_graph(grid, prune=False)
    pruned = vis.build_graph(grid)
    assert set(map(tuple, pruned.edges)) <= set(map(tuple, full.edges))
    want = [dijkstra_length(grid, full, a, b) for a, b in itertools.pairwise(pts)]
    np.testing.assert_allclose(lengths(grid, full, pts, prune=False), want, rtol=0, atol=1e-9)
    np.testing.assert_allclose(lengths(grid, pruned, pts, prune=True), want, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", SMALL_MOVINGAI)
def test_pruned_graph_keeps_movingai_optima(name: str) -> None:
    grid = load_map(name)
    full = vis.build_graph(grid, prune=False)
    pruned = vis.build_graph(grid)
    assert len(pruned.edges) < len(full.edges) and pruned.segment_tests < full.segment_tests
    problems = read_scen(builtin_scen_path(name))  # type: ignore[arg-type]
    for p in problems[::max(1, len(problems) // 12)]:
        want = query_graph(grid, full, p.start, p.goal, prune=False)[1]
        assert query_graph(grid, pruned, p.start, p.goal)[1] == pytest.approx(want, abs=1e-9)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), height=st.integers(1, 18), width=st.integers(1, 18),
       density=st.floats(0.0, 0.7))
def test_numba_scan_sends_the_numpy_stages_pairs_to_the_rule(seed: int, height: int, width: int,
                                                            density: float) -> None:
    pytest.importorskip("numba")
    grid = random_grid(seed, height, width, density)
    with choice(True):
        fast = vis.build_graph(grid)
    with choice(False):
        ref = vis.build_graph(grid)
    np.testing.assert_array_equal(fast.edges, ref.edges)
    assert fast.segment_tests == ref.segment_tests


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), height=st.integers(2, 16), width=st.integers(2, 16),
       density=st.floats(0.05, 0.5))
def test_compiled_and_python_queries_return_the_same_path(seed: int, height: int, width: int,
                                                         density: float) -> None:
    pytest.importorskip("numba")
    grid = random_grid(seed, height, width, density)
    pts = free_points(grid, 6, seed)
    graph = vis.build_graph(grid)
    for a, b in itertools.pairwise(pts):
        with choice(True):
            fast = query_graph(grid, graph, a, b)
        with choice(False):
            ref = query_graph(grid, graph, a, b)
        assert fast[1:] == ref[1:]
        if fast[0] is None or ref[0] is None:
            assert fast[0] is None and ref[0] is None
        else:
            np.testing.assert_array_equal(fast[0], ref[0])


@pytest.mark.parametrize("name", [*SMALL_MOVINGAI, "movingai/maze-128-128-10"])
def test_numba_and_numpy_graphs_are_equal_on_movingai(name: str) -> None:
    pytest.importorskip("numba")
    grid = load_map(name)
    with choice(True):
        fast = vis.build_graph(grid)
    with choice(False):
        ref = vis.build_graph(grid)
    np.testing.assert_array_equal(fast.edges, ref.edges)
    np.testing.assert_array_equal(fast.weights, ref.weights)
    assert fast.segment_tests == ref.segment_tests


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), height=st.integers(1, 12), width=st.integers(1, 12),
       density=st.floats(0.0, 0.8))
def test_cheap_rejections_agree_with_the_exact_rule(seed: int, height: int, width: int,
                                                   density: float) -> None:
    """The raster rejects only what the rule rejects; on axis-aligned segments the line tables
    are the whole rule."""
    grid = random_grid(seed, height, width, density)
    rng = np.random.default_rng(seed)
    a = rng.integers(0, [width + 1, height + 1], (300, 2))
    b = rng.integers(0, [width + 1, height + 1], (300, 2))
    b[:100, 0] = a[:100, 0]  # vertical
    b[100:200, 1] = a[100:200, 1]  # horizontal
    pad = grid.padded()
    free = segments_free_uv(pad, a.astype(float), b.astype(float))
    raster = vis.raster_blocked_numpy(pad, a, b)
    assert not (raster & free).any()
    axis = (a[:, 0] == b[:, 0]) ^ (a[:, 1] == b[:, 1])
    blocked = vis.axis_blocked_numpy(vis.line_tables(pad), a, b)
    np.testing.assert_array_equal(blocked[axis], ~free[axis])
    assert not blocked[~axis].any()


def test_probes_and_tangency_reject_only_what_they_should() -> None:
    occ = np.zeros((5, 5), bool)
    occ[2, 2] = occ[3, 1] = True
    grid = OccupancyGrid(occ)
    pad = grid.padded()
    # Corner (2, 2) has its occupied cell up-right (quadrant (+1, +1)).
    corner, quad = np.array([[2.0, 2.0]]), np.array([[1, 1]])
    none = np.zeros((1, 2), np.intp)

    def stage(p: tuple[float, float]) -> int:
        return int(vis.pair_stages_numpy(pad, np.array([p], float), none, corner, quad)[0])

    assert stage((0.5, 0.5)) == kernels.NOT_TANGENT  # head-on into the corner's cell
    assert stage((4.5, 4.5)) == kernels.NOT_TANGENT  # through the cell
    assert stage((0.5, 3.5)) == kernels.KEPT  # grazing it
    assert stage((1.0, 5.0)) == kernels.PROBED  # its midpoint is deep inside cell (3, 1)
    assert bool(segments_free(grid, np.array([[0.5, 3.5]]), corner)[0])


def test_cache_is_keyed_by_content_and_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    vis.clear_cache()
    base = random_grid(3, 12, 12, 0.3)
    graph, hit = vis.cached_graph(OccupancyGrid(base.occ))
    assert not hit
    again, hit = vis.cached_graph(OccupancyGrid(base.occ))  # a fresh grid, the same cells
    assert hit and again is graph
    moved = OccupancyGrid(base.occ, origin=np.array([1.0, 0.0]))
    assert not vis.cached_graph(moved)[1]  # the origin is part of the key
    monkeypatch.setattr(vis, "CACHE_GRAPHS", 2)
    vis.cached_graph(random_grid(4, 12, 12, 0.3))
    assert len(vis._graphs) == 2
    assert not vis.cached_graph(OccupancyGrid(base.occ))[1]  # the oldest went first
    with pytest.raises(ValueError):
        graph.edges[0, 0] = 1  # shared by every run that hits it: read-only
    vis.clear_cache()


def test_exact_runs_say_whether_their_graph_was_cached() -> None:
    vis.clear_cache()
    base = load_map("movingai/room-32-32-4")
    p = read_scen(builtin_scen_path("movingai/room-32-32-4"))[-1]  # type: ignore[arg-type]
    results = []
    for _ in range(2):
        q = PlanningQuery(OccupancyGrid(base.occ), p.start, p.goal)  # each run: a fresh grid
        results.append(Exact().plan(q, Budget(), np.random.default_rng(0)))
    cold, warm = results
    assert cold.status is warm.status is PlanStatus.EXACT_SOLUTION
    assert (cold.extra["graph_cached"], warm.extra["graph_cached"]) == (0.0, 1.0)
    assert warm.extra["graph_build_s"] == cold.extra["graph_build_s"] > 0
    assert cold.n_evaluations == warm.n_evaluations  # counters do not depend on the cache
    np.testing.assert_array_equal(cold.path, warm.path)
    vis.clear_cache()
