"""Fixed-target and fixed-budget analysis against cases computed by hand."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest

from planharness.analysis.anytime import (
    EPSILONS,
    ert,
    ert_table,
    first_hits,
    fixed_budget,
    performance_profile,
    runtime_ecdf,
    runtime_table,
    targets,
    value_at_budget,
)


def test_targets_are_one_plus_epsilon_times_the_optimum() -> None:
    np.testing.assert_allclose(targets(10.0), [20, 15, 12, 11, 10.5, 10.2, 10.1])
    assert EPSILONS == (1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01)


def test_first_hits_reads_the_running_best() -> None:
    x = np.array([10, 20, 30, 40])
    y = np.array([np.nan, 14.0, 16.0, 10.5])  # 16 after 14: the running best stays 14
    np.testing.assert_array_equal(first_hits(x, y, np.array([20.0, 15.0, 14.0, 11.0, 10.0])),
                                  [20, 20, 20, 40, np.nan])
    assert np.isnan(first_hits(np.zeros(0), np.zeros(0), np.array([1.0]))).all()


def test_value_at_budget_is_the_best_within_it() -> None:
    x = np.array([10, 20, 30])
    y = np.array([np.inf, 14.0, 12.0])
    np.testing.assert_array_equal(value_at_budget(x, y, np.array([5, 10, 25, 30, 99])),
                                  [np.inf, np.inf, 14.0, 12.0, 12.0])


def test_ert_is_cocos_with_the_unsuccessful_budgets() -> None:
    # Two successes at 100 and 300 evaluations, one failure after its whole 1000:
    # (100 + 300 + 1000) / 2 = 700.
    assert ert(np.array([100, 300, np.nan]), np.array([1000, 1000, 1000]),
               np.array([True, True, False])) == 700.0
    assert ert(np.array([np.nan]), np.array([50.0]), np.array([False])) == np.inf


def _case() -> tuple[pd.DataFrame, pd.DataFrame, dict[str, float]]:
    runs = pd.DataFrame({"run_key": ["a", "b", "c"], "scenario": ["s", "s", "s"],
                         "planner": ["p", "p", "q"], "repetition": [0, 1, 0],
                         "status": ["ok", "ok", "ok"], "evaluations": [30.0, 30.0, 20.0],
                         "planning_time_s": [3.0, 3.0, 2.0]})
    conv = pd.DataFrame({
        "run_key": ["a", "a", "a", "b", "b", "b", "c", "c"],
        "evaluations": [10, 20, 30, 10, 20, 30, 10, 20],
        "time_s": [1.0, 2.0, 3.0, 1.0, 2.0, 3.0, 0.5, 1.0],
        "best_feasible_length": [np.nan, 15.0, 10.5, np.nan, np.nan, np.nan, 19.0, 12.0]})
    return runs, conv, {"s": 10.0}


def test_runtime_and_ert_tables_by_hand() -> None:
    runs, conv, optima = _case()
    rt = runtime_table(runs, conv, optima)
    assert len(rt) == 3 * 7
    a = rt[rt["run_key"] == "a"].set_index("epsilon")
    assert a.loc[1.0, "rt_evaluations"] == 20 and a.loc[0.5, "rt_seconds"] == 2.0
    assert a.loc[0.05, "rt_evaluations"] == 30 and not a.loc[0.02, "hit"]
    e = ert_table(rt).set_index(["planner", "epsilon"])
    # p at ε = 0.5: a hits at 20, b fails after 30: (20 + 30) / 1 = 50 evaluations, 5 s.
    assert e.loc[("p", 0.5), "ert_evaluations"] == 50.0
    assert e.loc[("p", 0.5), "ert_seconds"] == 5.0
    assert e.loc[("p", 0.5), "success_rate"] == 0.5
    # q at ε = 0.2: 12 <= 12 at 20 evaluations.
    assert e.loc[("q", 0.2), "ert_evaluations"] == 20.0
    assert e.loc[("q", 0.1), "ert_evaluations"] == np.inf


def test_a_failed_run_never_reaches_a_target() -> None:
    runs, conv, optima = _case()
    runs.loc[2, "status"] = "failed"
    rt = runtime_table(runs, conv, optima)
    assert not rt.loc[rt["run_key"] == "c", "hit"].any()


def test_runtime_ecdf_over_targets_and_scenarios() -> None:
    runs, conv, optima = _case()
    rt = runtime_table(runs, conv, optima)
    ecdf = runtime_ecdf(rt, np.array([10.0, 20.0, 30.0])).set_index(["planner", "budget"])
    # p: run a reaches ε = 1, .5 at 20 and ε = .2, .1, .05 at 30; run b none: 14 pairs in all.
    assert ecdf.loc[("p", 10.0), "fraction"] == 0.0
    assert ecdf.loc[("p", 20.0), "fraction"] == pytest.approx(2 / 14)
    assert ecdf.loc[("p", 30.0), "fraction"] == pytest.approx(5 / 14)
    # q: 19 <= 20 at 10 (ε = 1); 12 at 20 reaches ε = 1, .5, .2.
    assert ecdf.loc[("q", 10.0), "fraction"] == pytest.approx(1 / 7)
    assert ecdf.loc[("q", 20.0), "fraction"] == pytest.approx(3 / 7)


def test_fixed_budget_median_and_quartiles_count_no_path_as_infinite() -> None:
    runs, conv, optima = _case()
    extra = pd.DataFrame({"run_key": ["d"], "scenario": ["s"], "planner": ["p"],
                          "repetition": [2], "status": ["ok"], "evaluations": [30.0],
                          "planning_time_s": [3.0]})
    conv = pd.concat([conv, pd.DataFrame({"run_key": ["d", "d"], "evaluations": [10, 30],
                                          "time_s": [1.0, 3.0],
                                          "best_feasible_length": [11.0, 11.0]})])
    fb = fixed_budget(pd.concat([runs, extra]), conv, optima, np.array([10.0, 20.0, 30.0]))
    p = fb[fb["planner"] == "p"].set_index("budget")
    # Ratios at 20: a 1.5, b inf, d 1.1 -> median 1.5, q1 1.1, q3 inf; at 30: 1.05, inf, 1.1.
    assert p.loc[20.0, "median"] == 1.5 and p.loc[20.0, "q1"] == pytest.approx(1.1)
    assert p.loc[20.0, "q3"] == np.inf
    assert p.loc[30.0, "median"] == pytest.approx(1.1) and p.loc[30.0, "q1"] == 1.05
    assert p.loc[10.0, "feasible_share"] == pytest.approx(1 / 3)
    secs = fixed_budget(runs, conv, optima, np.array([1.0]), unit="seconds")
    assert secs.set_index("planner").loc["q", "median"] == 1.2  # c: 12 at 1.0 s


def test_performance_profile_by_hand() -> None:
    cost = pd.DataFrame({"p": [10.0, 40.0, np.inf, np.inf], "q": [20.0, 20.0, 5.0, np.inf]},
                        index=["s1", "s2", "s3", "s4"])
    prof = performance_profile(cost, np.array([1.0, 2.0, 4.0])).set_index(["planner", "tau"])
    # p: best on s1, 2x on s2, fails s3; s4 nobody solves.
    assert prof.loc[("p", 1.0), "fraction"] == 0.25 and prof.loc[("p", 2.0), "fraction"] == 0.5
    assert prof.loc[("q", 1.0), "fraction"] == 0.5 and prof.loc[("q", 2.0), "fraction"] == 0.75


def test_fixed_budget_pooled_over_scenarios_uses_each_runs_optimum() -> None:
    runs, conv, _ = _case()
    runs.loc[1, "scenario"] = "t"  # run b on a scenario of its own, L* = 5
    pooled = fixed_budget(runs, conv, {"s": 10.0, "t": 5.0}, np.array([30.0]), pool=True)
    p = pooled.set_index("planner").loc["p"]
    assert p["scenario"] == "all scenarios"
    # a: 10.5 / 10; b: no path (inf): the median of two is the lower one (inverted CDF).
    assert p["median"] == 1.05 and p["feasible_share"] == 0.5


def test_a_problem_whose_start_is_its_goal_is_left_out_without_warnings() -> None:
    runs, conv, _ = _case()
    runs.loc[2, "scenario"] = "z"  # run c on a problem with L* = 0 (start = goal)
    optima = {"s": 10.0, "z": 0.0}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division by zero on the way
        rt = runtime_table(runs, conv, optima)
        fb = fixed_budget(runs, conv, optima, np.array([30.0]), pool=True)
    assert set(rt["scenario"]) == {"s"}
    assert set(fb["planner"]) == {"p"}
