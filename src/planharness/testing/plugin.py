"""pytest fixtures for planharness plugins, registered through the ``pytest11`` entry point.

A plugin's tests (and its pytest-benchmark files) use them without importing anything::

    def test_conforms(planharness_check):
        planharness_check(MyPlanner)              # every check for its kind

    def test_bench(benchmark, planharness_query):
        benchmark(lambda: MyPlanner(MyPlanner.Config()).plan(
            planharness_query, Budget(max_iterations=30), np.random.default_rng(0)))
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from planharness.maps.grid import OccupancyGrid
from planharness.planning.query import PlanningQuery
from planharness.registry import PluginRegistry
from planharness.scenarios.scenario import Scenario


@pytest.fixture(scope="session")
def planharness_grid() -> OccupancyGrid:
    """The dense 20x20 paper map (built in)."""
    from planharness.maps.loaders import load_map

    return load_map("paper/static-dense")


@pytest.fixture(scope="session")
def planharness_query(planharness_grid: OccupancyGrid) -> PlanningQuery:
    """Corner to corner on the dense paper map: the paper's Table 1 query."""
    return PlanningQuery(planharness_grid, np.array([0.5, 0.5]), np.array([19.5, 19.5]))


@pytest.fixture(scope="session")
def planharness_scenario() -> Scenario:
    """``paper/dynamic-single``: one disc crossing the global path."""
    from planharness.scenarios.scenario import load_scenario

    return load_scenario("paper/dynamic-single")


@pytest.fixture(scope="session")
def planharness_registry() -> PluginRegistry:
    """Every installed plugin's planners, loaders, metrics and executors."""
    from planharness.plugins import load_registry

    return load_registry()


@pytest.fixture
def planharness_check() -> Callable[[type[Any]], None]:
    """``planharness_check(PlannerClass)`` runs the conformance checks for its kind."""
    from planharness.testing.checks import check_global_planner, check_local_planner

    def check(cls: type[Any]) -> None:
        if cls.specs.kind == "local":
            check_local_planner(cls)
        else:
            check_global_planner(cls)

    return check
