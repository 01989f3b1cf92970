"""Every registered local planner on the same conformance checks (``planharness.testing``),
and on the static paper scenario, which every built-in must finish without collision."""

from __future__ import annotations

import numpy as np
import pytest

from planharness.metrics.episode import episode_metrics
from planharness.plugins import load_registry
from planharness.reference import shortest_path
from planharness.scenarios import load_scenario
from planharness.sim.episode import run_episode
from planharness.testing import LOCAL_CHECKS
from planharness.testing.checks import check_declares_contract

REGISTRY = load_registry()
LOCAL = [e.id for e in REGISTRY.planners if e.item.specs.kind == "local"]


@pytest.mark.parametrize("check", LOCAL_CHECKS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("pid", LOCAL)
def test_local_planner_check(pid: str, check: object) -> None:
    cls = REGISTRY.planner(pid)
    check_declares_contract(cls, "local")
    check(cls)  # type: ignore[operator]


@pytest.mark.parametrize("pid", [p for p in LOCAL if REGISTRY.planners[p].distribution
                                 in ("planharness-dwa", "planharness-mppi")])
def test_built_in_local_planners_finish_the_static_scenario(pid: str) -> None:
    sc = load_scenario("paper/static")
    path, _, _ = shortest_path(sc.grid, sc.start, sc.goal)
    cls = REGISTRY.planner(pid)
    m = episode_metrics(run_episode(sc, cls(cls.Config()), path, (), np.random.default_rng(5)))
    assert m["success"], m
