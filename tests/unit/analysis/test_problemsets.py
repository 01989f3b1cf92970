"""Per-map and per-bucket summaries count every run; deterministic planners pair as constants."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from planharness.analysis.compare import compare_section
from planharness.analysis.problemsets import group_summary, with_problems
from planharness.analysis.ranks import block_table


def runs(planner: str, scenario: str, ratios: list[float | None], *, time: float = 0.1
         ) -> pd.DataFrame:
    """One run per ratio; ``None`` is a run without a feasible path."""
    return pd.DataFrame({
        "kind": "plan", "scenario": scenario, "planner": planner, "status": "ok",
        "repetition": range(len(ratios)),
        "feasible": [0.0 if r is None else 1.0 for r in ratios],
        "length_ratio": [np.nan if r is None else r for r in ratios],
        "length_ratio_8c": [np.nan if r is None else 0.95 * r for r in ratios],
        "length": [np.nan if r is None else 10 * r for r in ratios],
        "planning_time_s": time, "spl": [0.0 if r is None else 1 / r for r in ratios]})


SCENARIOS = pd.DataFrame({"scenario": ["m/b0/1", "m/b4/2", "other"],
                          "problem_set": ["m", "m", None], "bucket": [0, 4, None]}
                         ).set_index("scenario")


def test_a_failure_is_infinitely_long_in_the_median() -> None:
    df = with_problems(pd.concat([runs("a", "m/b0/1", [1.0, 1.2, None, None, None]),
                                  runs("b", "m/b0/1", [1.1, 1.3, 1.5, None]),
                                  runs("a", "other", [1.0])], ignore_index=True), SCENARIOS)
    assert set(df["scenario"]) == {"m/b0/1"}  # not a problem-set scenario: left out
    out = group_summary(df, "bucket").set_index("planner")
    a, b = out.loc["a"], out.loc["b"]
    assert a["runs"] == 5 and a["problems"] == 1
    assert a["feasible"] == pytest.approx(0.4) and 0 < a["feasible_lo"] < 0.4 < a["feasible_hi"]
    assert math.isinf(a["ratio"])  # 3 of 5 failed: never its survivors' median as the whole
    assert a["ratio_feasible"] == pytest.approx(1.1) and a["ratio_feasible_n"] == 2
    assert b["ratio"] == pytest.approx(1.4)  # median of 1.1, 1.3, 1.5, inf
    assert b["ratio_8c"] == pytest.approx(0.95 * 1.4)
    assert b["planning_time_s"] == pytest.approx(0.1)


def test_a_suite_without_problem_sets_has_no_section() -> None:
    df = runs("a", "other", [1.0])
    assert with_problems(df, SCENARIOS.iloc[2:]).empty
    assert with_problems(df, SCENARIOS.drop(columns=["problem_set", "bucket"])).empty


def test_a_deterministic_reference_pairs_as_a_constant() -> None:
    # the reference ran once (deterministic); paired, it stands for every repetition
    df = pd.concat([runs("stoch", "s", [1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8]),
                    runs("det", "s", [1.0])], ignore_index=True)
    kw = {"kind": "plan", "metrics": ["length"], "primary": ["length"],
          "better": {"length": "lower"}, "paired": True}
    once = compare_section(df, "det", once=["det"], **kw).iloc[0]
    assert once["n"] == 8 and once["n_planner"] == 8 and once["n_reference"] == 1
    assert once["test"] == "wilcoxon-pratt" and once["p"] < 0.01
    without = compare_section(df, "det", **kw).iloc[0]
    assert without["n"] == 1  # paired by repetition alone, only repetition 0 would pair
    table = block_table(df, "spl", kind="plan", paired=True, once=["det"])
    assert len(table) == 8 and (table["det"] == 1.0).all()
