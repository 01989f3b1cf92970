"""The references against real data: MovingAI's published optima and the paper maps' README.

``astar`` must reproduce every ``.scen`` optimal length to 1e-6 (a sample of each file here, all
4,620 problems in the ``slow`` test), and ``exact`` is never longer than ``astar``.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest

from planharness.maps import OccupancyGrid, builtin_map_names, load_map, path_free, read_scen
from planharness.maps.builtin import builtin_scen_path
from planharness.maps.loaders import ScenProblem
from planharness.planning import Budget, PlanningQuery, PlanStatus
from planharness.planning.global_planner import path_length
from planharness.reference import AStar, AStarConfig, Exact, astar_cells, shortest_path

MOVINGAI = [n for n in builtin_map_names() if n.startswith("movingai/")]


@cache
def grid(name: str) -> OccupancyGrid:
    return load_map(name)


def problems(name: str) -> list[ScenProblem]:
    return read_scen(builtin_scen_path(name))  # type: ignore[arg-type]


def sample(name: str, per_file: int = 6) -> list[ScenProblem]:
    """Spread over the buckets: short, medium and the longest problems of the file."""
    ps = problems(name)
    idx = np.unique(np.linspace(0, len(ps) - 1, per_file).round().astype(int))
    return [ps[i] for i in idx]


def check_problem(name: str, p: ScenProblem, with_exact: bool) -> None:
    g = grid(name)
    cells, cost, _ = astar_cells(~g.occ, (g.height - 1 - p.start_xy[1], p.start_xy[0]),
                                 (g.height - 1 - p.goal_xy[1], p.goal_xy[0]))
    assert cells is not None
    assert cost == pytest.approx(p.optimal_length, abs=1e-6), (name, p)
    if with_exact:
        path, length, _ = shortest_path(g, p.start, p.goal)
        assert path is not None and path_free(g, path)
        assert length <= cost + 1e-9, (name, p, length, cost)
        assert np.allclose(path[0], p.start) and np.allclose(path[-1], p.goal)


@pytest.mark.parametrize("name", MOVINGAI)
def test_astar_reproduces_published_optima_and_exact_is_never_longer_sample(name: str) -> None:
    for p in sample(name):
        check_problem(name, p, with_exact=True)


@pytest.mark.slow
@pytest.mark.parametrize("name", MOVINGAI)
def test_all_4620_problems(name: str) -> None:
    for p in problems(name):
        check_problem(name, p, with_exact=True)


def test_the_scen_files_hold_4620_problems() -> None:
    assert sum(len(problems(n)) for n in MOVINGAI) == 4620


@pytest.mark.parametrize(("name", "optimum", "astar_ratio"), [
    ("paper/static-dense", 28.301068, 1.156),
    ("paper/dynamic-sparse", 27.558543, 1.103),
])
def test_paper_maps_optima_from_their_readme(name: str, optimum: float, astar_ratio: float) -> None:
    g = grid(name)
    q = PlanningQuery(g, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    res = Exact().plan(q, Budget(), np.random.default_rng(0))
    assert res.status is PlanStatus.EXACT_SOLUTION
    assert path_length(res.path) == pytest.approx(optimum, abs=5e-7)
    assert path_free(g, res.path)
    a = AStar().plan(q, Budget(), np.random.default_rng(0))
    assert path_length(a.path) / optimum == pytest.approx(astar_ratio, abs=5e-4)


def test_exact_bends_only_at_convex_corners(dense_map: OccupancyGrid) -> None:
    path, _, _ = shortest_path(dense_map, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    assert path is not None
    interior = path[1:-1]
    assert np.allclose(interior, np.round(interior))  # grid vertices (resolution 1)


def test_exact_with_resolution_and_origin() -> None:
    occ = np.zeros((4, 4), bool)
    occ[1:3, 1:3] = True
    g = OccupancyGrid(occ, resolution=0.5, origin=np.array([10.0, -3.0]))
    s, t = np.array([10.25, -2.75]), np.array([11.75, -1.25])
    path, length, _ = shortest_path(g, s, t)
    assert path is not None and path_free(g, path)
    # Around the 1 m block: two legs from the corners at (10.5, -1.5) or (11.5, -2.5).
    want = 2 * math.hypot(0.25, 1.25)
    assert length == pytest.approx(want)


def test_unreachable_goal_is_infeasible_not_an_error() -> None:
    occ = np.zeros((3, 3), bool)
    occ[:, 1] = True
    g = OccupancyGrid(occ)
    q = PlanningQuery(g, np.array([0.5, 0.5]), np.array([2.5, 2.5]))
    assert not q.reachable()
    for planner in (AStar(), Exact()):
        assert planner.plan(q, Budget(), np.random.default_rng(0)).status is PlanStatus.INFEASIBLE


def test_four_connected_astar_is_manhattan(sparse_map: OccupancyGrid) -> None:
    q = PlanningQuery(sparse_map, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    res = AStar(AStarConfig(connectivity=4)).plan(q, Budget(), np.random.default_rng(0))
    assert path_length(res.path) == pytest.approx(38.0)  # 19 + 19 cells: no detour needed


def test_astar_respects_its_iteration_budget(dense_map: OccupancyGrid) -> None:
    q = PlanningQuery(dense_map, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    res = AStar().plan(q, Budget(max_iterations=5), np.random.default_rng(0))
    assert res.status is PlanStatus.TIMEOUT and res.n_iterations <= 6
