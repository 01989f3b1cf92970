"""Each planner against a reference, over one report section (a family of tests).

- **Pairing.** Pipelines share the environment's randomness per repetition, so their runs are
  *paired* by repetition. Static global planners each draw their own random stream, so their
  runs are *unpaired*, unless the suite declares common random numbers
  (``report.common_random_numbers``).
- **Tests.** Paired continuous metric: Wilcoxon signed-rank with Pratt's treatment of zero
  differences (zeros ranked, then dropped, so ties do not inflate significance), on the
  repetitions where *both* runs are valid: success-conditioned metrics never compare survivors
  of one side with survivors of the other, and a comparison never switches to an unpaired test
  because partners are missing (n says how many pairs remain). Unpaired continuous metric:
  Mann-Whitney U on every valid run of each side. Rates: exact McNemar on the pairs (paired),
  Fisher's exact test (unpaired). SPL scores are over every run, so no run is dropped.
- **Family.** Only the section's *primary* metrics are tested; others are shown with their
  intervals. A metric that duplicates a tested one (a ratio of the same length) is not tested
  twice. Holm runs over every test of the section at once (all scenarios, planners and primary
  metrics), not per metric. A rate comparison with no discordant pair (both 100 %) carries no
  information and is not counted.
- **Intervals.** Each side's median (mean for rates and SPL) with its 95 % interval, and the
  difference of the medians with a seeded bootstrap interval (pairs resampled together when
  paired).
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from planharness.analysis.intervals import difference_ci
from planharness.analysis.power import min_p
from planharness.analysis.stats import (
    RATE_METRICS,
    a12,
    a12_magnitude,
    centre_of,
    describe,
    holm,
    metric_values,
)

#: A metric that repeats another's result (a ratio of the same length to a constant).
DUPLICATES = {"length_ratio": "length", "length_ratio_8c": "length",
              "raw_length_ratio": "raw_length", "raw_length_ratio_8c": "raw_length",
              "own_length_ratio": "own_length"}


def family_metrics(primary: Sequence[str]) -> list[str]:
    """The primary metrics less those that duplicate another primary one."""
    keep = list(dict.fromkeys(primary))
    return [m for m in keep if DUPLICATES.get(m) not in keep]


def run_test(x: np.ndarray, y: np.ndarray, *, paired: bool, rate: bool
             ) -> tuple[str, float, float]:
    """(test name, statistic, two-sided p) for planner values ``x`` and reference values ``y``
    (``(n,)`` each and aligned by repetition when paired)."""
    if rate and paired:
        d = x - y
        b, c = int((d > 0).sum()), int((d < 0).sum())
        if b + c == 0:
            return "mcnemar", 0.0, math.nan
        return "mcnemar", float(min(b, c)), float(stats.binomtest(b, b + c, 0.5).pvalue)
    if rate:
        table = [[int(x.sum()), int(len(x) - x.sum())], [int(y.sum()), int(len(y) - y.sum())]]
        if x.mean() == y.mean() and x.mean() in (0.0, 1.0):
            return "fisher", math.nan, math.nan
        res = stats.fisher_exact(table)
        return "fisher", float(res.statistic), float(res.pvalue)
    if paired:
        if np.all(x == y):
            return "wilcoxon-pratt", 0.0, 1.0
        res = stats.wilcoxon(x, y, zero_method="pratt")
        return "wilcoxon-pratt", float(res.statistic), float(res.pvalue)
    if np.ptp(np.concatenate([x, y])) == 0:
        return "mann-whitney", float(len(x) * len(y) / 2), 1.0
    res = stats.mannwhitneyu(x, y, alternative="two-sided")
    return "mann-whitney", float(res.statistic), float(res.pvalue)


def _sides(planner: pd.Series, reference: pd.Series, paired: bool
           ) -> tuple[np.ndarray, np.ndarray]:
    if paired:
        both = pd.concat([planner.rename("x"), reference.rename("y")], axis=1,
                         join="inner").dropna()
        return both["x"].to_numpy(dtype=float), both["y"].to_numpy(dtype=float)
    return planner.dropna().to_numpy(dtype=float), reference.dropna().to_numpy(dtype=float)


def _broadcast(side: pd.Series, other: pd.Series) -> pd.Series:
    """A deterministic planner's one run, paired with every repetition of the other side: its
    result is the same for every seed, so the pairs compare each seed with that constant (a
    one-sample test), while the planner still counts as one run (``n_planner`` or
    ``n_reference`` is 1)."""
    return pd.Series(side.iloc[0], index=other.index) if len(side) == 1 else side


def compare_section(df: pd.DataFrame, reference: str, *, kind: str, metrics: Sequence[str],
                    primary: Sequence[str], better: Mapping[str, str], alpha: float = 0.05,
                    paired: bool, once: Collection[str] = ()) -> pd.DataFrame:
    """Every planner of ``kind`` against ``reference``, per scenario and metric, with Holm over
    the whole section's tests. One row per (scenario, planner, metric).

    ``once`` names deterministic planners, run once per scenario whatever the repetitions
    (docs/suites.md): when paired, their one run is paired with each repetition of the other
    side (:func:`_broadcast`)."""
    sub = df[df["kind"].eq(kind)]
    tested = set(family_metrics([m for m in primary if m in metrics]))
    values = {m: metric_values(sub, m) for m in metrics if m in sub}
    rows: list[dict[str, Any]] = []
    for scenario, g in sub.groupby("scenario", sort=True):
        is_ref = g["planner"].eq(reference)
        if not is_ref.any():
            continue
        for planner, pg in g[~is_ref].groupby("planner", sort=True):
            for metric in metrics:
                if metric not in values:
                    continue
                v = values[metric]
                mine = pd.Series(v.loc[pg.index].to_numpy(), index=pg["repetition"].to_numpy())
                ref = pd.Series(v.loc[g.index[is_ref]].to_numpy(),
                                index=g.loc[is_ref, "repetition"].to_numpy())
                single = (len(mine.dropna()), len(ref.dropna()))
                if paired and reference in once:
                    ref = _broadcast(ref, mine)
                if paired and planner in once:
                    mine = _broadcast(mine, ref)
                row = _row(kind, str(scenario), str(planner), reference, metric,
                           *_sides(mine, ref, paired), paired=paired,
                           tested=metric in tested, better=better.get(metric, "lower"))
                if paired and reference in once:
                    row["n_reference"] = min(single[1], row["n_reference"])
                if paired and planner in once:
                    row["n_planner"] = min(single[0], row["n_planner"])
                rows.append(row)
    return holm_family(pd.DataFrame(rows), alpha)


def holm_family(frame: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """``frame`` (rows of :func:`compare_section`, possibly several concatenated) with Holm
    over all its tests as one family: ``family_size``, ``p_holm``, ``significant``,
    ``verdict``."""
    if frame.empty:
        return frame
    out = frame.reset_index(drop=True).copy()
    out["family_size"] = int(np.isfinite(out["p"].to_numpy(dtype=float)).sum())
    out["p_holm"] = holm(out["p"].to_numpy(dtype=float))
    out["significant"] = np.isfinite(out["p_holm"]) & (out["p_holm"] < alpha)
    planner_better = np.where(out["better"].eq("lower"), out["a12"] < 0.5, out["a12"] > 0.5)
    out["verdict"] = np.where(~out["significant"], "no significant difference",
                              np.where(planner_better, "planner better", "reference better"))
    return out


def _row(kind: str, scenario: str, planner: str, reference: str, metric: str, x: np.ndarray,
         y: np.ndarray, *, paired: bool, tested: bool, better: str) -> dict[str, Any]:
    centre = centre_of(metric)
    rate = metric in RATE_METRICS
    mine, theirs = describe(x, centre), describe(y, centre)
    test, stat, p, why = "", math.nan, math.nan, ""
    if not tested:
        why = (f"duplicates {DUPLICATES[metric]}" if metric in DUPLICATES else "secondary metric")
    elif len(x) == 0 or len(y) == 0:
        why = "no pair where both succeeded" if paired else "no successful run on one side"
    else:
        test, stat, p = run_test(x, y, paired=paired, rate=rate)
        if not math.isfinite(p):
            why = "no discordant pair" if paired else "both rates 0 % or 100 %"
    effect = a12(x, y)
    lo, hi = difference_ci(x, y, paired=paired, centre="mean" if rate else centre)
    ref_value = theirs["value"]
    return {"kind": kind, "scenario": scenario, "metric": metric, "planner": planner,
            "reference": reference, "pairing": "paired" if paired else "unpaired",
            "centre": centre, "tested": bool(math.isfinite(p)), "why_not_tested": why,
            "test": test, "n": len(x) if paired else len(x) + len(y),
            "n_planner": len(x), "n_reference": len(y), "statistic": stat, "p": p,
            "min_p": min_p(len(x)) if paired else min_p(len(x), len(y)),
            "value": mine["value"], "value_lo": mine["lo"], "value_hi": mine["hi"],
            "reference_value": ref_value, "reference_lo": theirs["lo"],
            "reference_hi": theirs["hi"], "difference": mine["value"] - ref_value,
            "difference_lo": lo, "difference_hi": hi,
            "relative_change": (mine["value"] / ref_value - 1.0) if ref_value else math.nan,
            "a12": effect, "cliffs_delta": 2 * effect - 1 if math.isfinite(effect) else math.nan,
            "magnitude": a12_magnitude(effect), "better": better}
