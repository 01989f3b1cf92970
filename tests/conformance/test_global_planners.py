"""Every registered global planner, built-in or third-party, on the same conformance checks
(``planharness.testing``), one test per (planner, check)."""

from __future__ import annotations

import numpy as np
import pytest

from planharness.maps import load_map
from planharness.planning import Budget, PlanningQuery, PlanStatus
from planharness.planning.solve import solve_global
from planharness.plugins import load_registry
from planharness.testing import GLOBAL_CHECKS, default_setup
from planharness.testing.checks import check_declares_contract

REGISTRY = load_registry()
GLOBAL = [e.id for e in REGISTRY.planners if e.item.specs.kind == "global"]


@pytest.mark.parametrize("check", GLOBAL_CHECKS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("pid", GLOBAL)
def test_global_planner_check(pid: str, check: object) -> None:
    cls = REGISTRY.planner(pid)
    check_declares_contract(cls, "global")
    check(cls, default_setup(cls))  # type: ignore[operator]


@pytest.mark.parametrize("pid", GLOBAL)
def test_unreachable_goal_is_a_clean_failure(pid: str) -> None:
    grid = load_map("paper/dynamic-sparse")
    occ = grid.occ.copy()
    occ[:, 10] = True  # a wall from bottom to top
    walled = grid.with_occ(occ)
    q = PlanningQuery(walled, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    cls = REGISTRY.planner(pid)
    budget = Budget(max_iterations=300) if pid.startswith("ompl") else Budget(max_iterations=10)
    out = solve_global(cls(cls.Config()), q, budget, np.random.default_rng(0), planner_id=pid)
    assert not out.feasible
    assert out.status is not PlanStatus.EXACT_SOLUTION
