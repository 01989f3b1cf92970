"""Every registered global planner, built-in or third-party, on the same checks.

A path reported feasible passes the exact rule, starts at the start and ends at the goal; the
same seed gives the same path; an unreachable goal does not crash the harness.
"""

from __future__ import annotations

import numpy as np
import pytest

from planharness.maps import OccupancyGrid, load_map, path_free
from planharness.planning import Budget, PlanningQuery, PlanStatus
from planharness.planning.solve import solve_global
from planharness.plugins import load_registry

REGISTRY = load_registry()
GLOBAL = [e.id for e in REGISTRY.planners if e.item.specs.kind == "global"]
#: Small budgets keep the suite fast; iteration budgets keep sampling planners reproducible.
BUDGET = Budget(max_iterations=30)


@pytest.fixture(scope="module")
def grid() -> OccupancyGrid:
    return load_map("paper/dynamic-sparse")


@pytest.mark.parametrize("pid", GLOBAL)
def test_feasible_paths_pass_the_exact_rule_and_seeds_repeat(pid: str, grid: OccupancyGrid) -> None:
    cls = REGISTRY.planner(pid)
    q = PlanningQuery(grid, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    budget = Budget(max_iterations=1500) if pid.startswith("ompl") else BUDGET
    runs = [solve_global(cls(cls.Config()), q, budget, np.random.default_rng(11), planner_id=pid)
            for _ in range(2)]
    out = runs[0]
    assert not out.status.failed, out.message
    if out.status is PlanStatus.EXACT_SOLUTION:
        assert out.feasible and path_free(grid, out.raw_path) and path_free(grid, out.path)
        np.testing.assert_allclose(out.raw_path[0], q.start)
        np.testing.assert_allclose(out.raw_path[-1], q.goal)
    np.testing.assert_array_equal(runs[0].raw_path, runs[1].raw_path)


@pytest.mark.parametrize("pid", GLOBAL)
def test_query_is_not_mutated_and_config_builds_from_defaults(pid: str, grid: OccupancyGrid) -> None:
    cls = REGISTRY.planner(pid)
    q = PlanningQuery(grid, np.array([0.5, 19.5]), np.array([4.5, 19.5]))
    before = (q.start.copy(), q.goal.copy(), grid.occ.copy())
    budget = Budget(max_time_s=0.2) if pid.startswith("ompl") else BUDGET
    solve_global(cls(cls.Config()), q, budget, np.random.default_rng(0), planner_id=pid)
    np.testing.assert_array_equal(q.start, before[0])
    np.testing.assert_array_equal(q.goal, before[1])
    np.testing.assert_array_equal(grid.occ, before[2])
