"""Every registered local planner on the same checks: deterministic, commands inside the
window, reaches the goal of the static paper scenario, never collides there."""

from __future__ import annotations

import numpy as np
import pytest

from planharness.metrics.episode import episode_metrics
from planharness.plugins import load_registry
from planharness.reference import shortest_path
from planharness.scenarios import load_scenario
from planharness.sim.episode import run_episode

REGISTRY = load_registry()
LOCAL = [e.id for e in REGISTRY.planners if e.item.specs.kind == "local"]


@pytest.mark.parametrize("pid", LOCAL)
def test_local_planner_contract(pid: str) -> None:
    sc = load_scenario("paper/static")
    path, _, _ = shortest_path(sc.grid, sc.start, sc.goal)
    cls = REGISTRY.planner(pid)
    runs = [run_episode(sc, cls(cls.Config()), path, (), np.random.default_rng(5)) for _ in range(2)]
    np.testing.assert_array_equal(runs[0].steps.pose, runs[1].steps.pose)
    m = episode_metrics(runs[0])
    assert m["success"], m
    s = runs[0].steps
    # The simulator clips to the window; a planner should not need it.
    np.testing.assert_allclose(s.v, s.v_cmd, atol=1e-9)
    np.testing.assert_allclose(s.w, s.w_cmd, atol=1e-9)
