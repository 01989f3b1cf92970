"""Progress with time: every history row says how long after the plan's start it was recorded."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from planharness.optimize.problem import BoxProblem
from planharness.planning import Budget
from planharness.planning.global_planner import ConvergenceHistory
from planharness.plugins import load_registry


def test_a_history_without_times_gets_nan_and_rows_may_carry_them() -> None:
    old = ConvergenceHistory(iteration=np.arange(3), evaluations=np.arange(3) * 10,
                             best_cost=np.ones(3), best_feasible_length=np.ones(3))
    assert old.time_s.shape == (3,) and np.isnan(old.time_s).all()
    four = ConvergenceHistory.from_rows([(0, 10, 2.0, np.nan), (1, 20, 1.5, 1.5)])
    assert np.isnan(four.time_s).all()
    five = ConvergenceHistory.from_rows([(0, 10, 2.0, np.nan, 0.25), (1, 20, 1.5, 1.5, 0.5)])
    np.testing.assert_array_equal(five.time_s, [0.25, 0.5])
    assert len(ConvergenceHistory().time_s) == 0


def test_optimizer_rows_count_seconds_from_the_given_start() -> None:
    opt = load_registry().planner("gwo")(None).make_optimizer(1)
    sphere = BoxProblem(np.full(3, -1.0), np.full(3, 1.0), lambda X: (X**2).sum(axis=1))
    started = time.perf_counter() - 2.0
    out = opt.run(sphere, Budget(max_iterations=20), np.random.default_rng(0), started=started)
    seconds = np.array([row[3] for row in out.history])
    assert len(seconds) == 21 and np.all(seconds >= 2.0) and np.all(np.diff(seconds) >= 0)
    opt.record_time = False  # the switch the cost benchmark compares against
    off = opt.run(sphere, Budget(max_iterations=5), np.random.default_rng(0))
    assert all(np.isnan(row[3]) for row in off.history)


def test_a_metaheuristic_plan_records_four_values_per_iteration(planharness_query: Any) -> None:
    cls = load_registry().planner("idbo")
    t0 = time.perf_counter()
    result = cls(cls.Config(n_pop=20)).plan(planharness_query, Budget(max_iterations=10),
                                            np.random.default_rng(0))
    wall = time.perf_counter() - t0
    h = result.history
    assert len(h) == 11
    np.testing.assert_array_equal(h.evaluations, 20 * np.arange(1, 12))
    assert np.all(np.diff(h.best_cost) <= 0)
    assert np.all(h.time_s > 0) and np.all(np.diff(h.time_s) >= 0) and h.time_s[-1] <= wall
    feasible = h.best_feasible_length[np.isfinite(h.best_feasible_length)]
    assert np.all(np.diff(feasible) <= 0)
