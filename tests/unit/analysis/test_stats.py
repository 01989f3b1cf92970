"""The report's statistics against hand-computed values and scipy's own tests."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from planharness.analysis.stats import (
    a12,
    a12_magnitude,
    compare,
    friedman,
    holm,
    metric_values,
    summarise,
)


def frame(values: dict[str, list[float]], kind: str = "plan", scenario: str = "s",
          feasible: dict[str, list[float]] | None = None) -> pd.DataFrame:
    rows = []
    for planner, xs in values.items():
        for rep, x in enumerate(xs):
            ok = 1.0 if feasible is None else feasible[planner][rep]
            rows.append({"kind": kind, "scenario": scenario, "planner": planner,
                         "repetition": rep, "status": "ok", "length": x,
                         "feasible" if kind == "plan" else "success": ok})
    return pd.DataFrame(rows)


def test_a12_by_hand() -> None:
    # X = [1, 2, 3], Y = [2, 2]: pairs (x > y): 3>2 twice = 2; ties: 2=2 twice = 2 -> (2 + 1)/6
    assert a12(np.array([1, 2, 3]), np.array([2, 2])) == pytest.approx(0.5)
    assert a12(np.array([5, 6]), np.array([1, 2])) == 1.0
    assert a12(np.array([1.0]), np.array([1.0, 3.0])) == pytest.approx(0.25)
    assert a12_magnitude(0.5) == "negligible" and a12_magnitude(0.1) == "large"
    assert a12_magnitude(0.6) == "small" and a12_magnitude(0.68) == "medium"


def test_holm_by_hand() -> None:
    # sorted 0.01, 0.02, 0.04 -> x3, x2, x1 = 0.03, 0.04, 0.04 (monotone), NaN stays
    out = holm([0.04, 0.01, float("nan"), 0.02])
    assert out[1] == pytest.approx(0.03)
    assert out[3] == pytest.approx(0.04)
    assert out[0] == pytest.approx(0.04)
    assert np.isnan(out[2])
    assert holm([0.9, 0.8])[0] == 1.0


def test_compare_uses_wilcoxon_on_paired_seeds() -> None:
    rng = np.random.default_rng(3)
    ref = rng.normal(30, 1, 20)
    better = ref - rng.uniform(0.5, 1.5, 20)
    same = ref + rng.normal(0, 0.01, 20)
    df = frame({"ref": list(ref), "better": list(better), "same": list(same)})
    out = compare(df, "length", "ref", kind="plan").set_index("planner")
    expected = stats.wilcoxon(better, ref)
    assert out.loc["better", "test"] == "wilcoxon"
    assert out.loc["better", "p"] == pytest.approx(expected.pvalue)
    p_same = stats.wilcoxon(same, ref).pvalue
    assert out.loc["better", "p_holm"] == pytest.approx(min(1.0, 2 * min(expected.pvalue, p_same)))
    assert out.loc["better", "verdict"] == "planner better"
    assert out.loc["better", "a12"] < 0.5
    assert out.loc["better", "n"] == 20


def test_unpaired_when_few_seeds_pair_up() -> None:
    ref = [30.0 + 0.1 * i for i in range(10)]
    other = [31.0 + 0.1 * i for i in range(10)]
    ok_ref = [1.0] * 5 + [0.0] * 5
    ok_other = [0.0] * 5 + [1.0] * 5   # no seed where both are feasible
    df = frame({"ref": ref, "other": other}, feasible={"ref": ok_ref, "other": ok_other})
    out = compare(df, "length", "ref", kind="plan").iloc[0]
    assert out["test"] == "mann-whitney"
    expected = stats.mannwhitneyu(other[5:], ref[:5], alternative="two-sided").pvalue
    assert out["p"] == pytest.approx(expected)


def test_rates_count_failures_and_use_mcnemar() -> None:
    df = frame({"ref": [30.0] * 12, "flaky": [30.0] * 12},
               feasible={"ref": [1.0] * 12, "flaky": [0.0] * 10 + [1.0] * 2})
    df.loc[(df["planner"] == "ref") & (df["repetition"] == 0), "status"] = "failed"
    rates = metric_values(df, "feasible")
    assert rates[df["planner"] == "ref"].sum() == 11  # the failed run counts as a miss
    out = compare(df, "feasible", "ref", kind="plan").iloc[0]
    assert out["test"] == "mcnemar"
    # discordant pairs: ref 1 / flaky 0 on reps 1..9 (9), the reverse none
    assert out["p"] == pytest.approx(stats.binomtest(0, 9, 0.5).pvalue)
    summary = summarise(df, ["length"]).set_index("planner")
    assert summary.loc["flaky", "n"] == 2  # length only over feasible runs
    assert summary.loc["flaky", "success_rate"] == pytest.approx(2 / 12)
    assert summary.loc["ref", "failed"] == 1


def test_friedman_matches_scipy_and_ranks_lower_first() -> None:
    rng = np.random.default_rng(5)
    a = rng.normal(10, 1, 15)
    b = a + 1 + rng.normal(0, 0.1, 15)
    c = a + 2 + rng.normal(0, 0.1, 15)
    df = frame({"a": list(a), "b": list(b), "c": list(c)})
    ranks, info = friedman(df, "length", kind="plan")
    assert ranks["planner"].tolist() == ["a", "b", "c"]
    assert ranks["average_rank"].tolist() == [1.0, 2.0, 3.0]
    expected = stats.friedmanchisquare(a, b, c)
    assert info["statistic"] == pytest.approx(expected.statistic)
    assert info["p"] == pytest.approx(expected.pvalue)
    up, _ = friedman(df, "length", kind="plan", better="higher")
    assert up["planner"].tolist() == ["c", "b", "a"]
