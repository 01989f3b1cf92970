"""Timing of core kernels and references (``make bench``; ``make test`` runs each body once).

Medians are what to quote: the machine is shared and noisy.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from planharness.maps import OccupancyGrid, load_map, read_scen, segments_free
from planharness.maps.builtin import builtin_scen_path
from planharness.planning import Budget, PlanningQuery
from planharness.planning.prune import prune_redundant_nodes
from planharness.reference import AStar, Exact, shortest_path


@pytest.fixture(scope="module")
def dense() -> OccupancyGrid:
    return load_map("paper/static-dense")


def test_segments_free_10k_segments_20x20(benchmark: Any, dense: OccupancyGrid) -> None:
    rng = np.random.default_rng(0)
    a, b = rng.uniform(0, 20, (10_000, 2)), rng.uniform(0, 20, (10_000, 2))
    result = benchmark(segments_free, dense, a, b)
    benchmark.extra_info["free_fraction"] = float(result.mean())


def test_segments_free_one_population_of_paths(benchmark: Any, dense: OccupancyGrid) -> None:
    """50 paths of 8 waypoints (9 segments each): one metaheuristic population's exact check."""
    rng = np.random.default_rng(1)
    paths = rng.uniform(0, 20, (50, 10, 2))
    a, b = paths[:, :-1].reshape(-1, 2), paths[:, 1:].reshape(-1, 2)
    benchmark(segments_free, dense, a, b)


def test_segments_free_one_segment(benchmark: Any, dense: OccupancyGrid) -> None:
    """One segment per call, as the repairs, pruning and polishing ask (numpy: fixed cost)."""
    a, b = np.array([[0.5, 0.5]]), np.array([[19.5, 19.5]])
    benchmark(segments_free, dense, a, b)


def test_astar_20x20_dense(benchmark: Any, dense: OccupancyGrid) -> None:
    q = PlanningQuery(dense, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    benchmark(AStar().plan, q, Budget(), np.random.default_rng(0))


def test_astar_room_32x32_longest_problem(benchmark: Any) -> None:
    g = load_map("movingai/room-32-32-4")
    p = read_scen(builtin_scen_path("movingai/room-32-32-4"))[-1]  # type: ignore[arg-type]
    q = PlanningQuery(g, p.start, p.goal)
    benchmark(AStar().plan, q, Budget(), np.random.default_rng(0))


def test_exact_query_20x20_graph_cached(benchmark: Any, dense: OccupancyGrid) -> None:
    start, goal = np.array([0.5, 0.5]), np.array([19.5, 19.5])
    shortest_path(dense, start, goal)  # build and cache the corner graph
    _, length, _ = benchmark(shortest_path, dense, start, goal)
    benchmark.extra_info["length_m"] = length


def test_exact_cold_20x20_including_graph_build(benchmark: Any, dense: OccupancyGrid) -> None:
    def fresh() -> tuple[tuple[Any, ...], dict[str, Any]]:
        g = OccupancyGrid(dense.occ)  # a new grid has no cached graph
        return (PlanningQuery(g, np.array([0.5, 0.5]), np.array([19.5, 19.5])), Budget(),
                np.random.default_rng(0)), {}

    benchmark.pedantic(Exact().plan, setup=fresh, rounds=30, warmup_rounds=1)


def test_exact_cold_random_64x64(benchmark: Any) -> None:
    base = load_map("movingai/random-64-64-20")

    def fresh() -> tuple[tuple[Any, ...], dict[str, Any]]:
        return (OccupancyGrid(base.occ), np.array([0.5, 0.5]), np.array([63.5, 63.5])), {}

    benchmark.pedantic(shortest_path, setup=fresh, rounds=3, warmup_rounds=0)


def test_prune_astar_path_20x20(benchmark: Any, dense: OccupancyGrid) -> None:
    q = PlanningQuery(dense, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    raw = AStar().plan(q, Budget(), np.random.default_rng(0)).path
    benchmark(prune_redundant_nodes, dense, raw)
