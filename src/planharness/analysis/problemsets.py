"""Problem-set summaries: per map and per bucket (difficulty), pooled over problems and seeds.

A problem set (a MovingAI ``.scen`` file in a suite) has hundreds of scenarios, so its results
are read per map and per bucket instead of per scenario. Every figure counts every run:

- the feasibility rate with its Wilson interval;
- a length ratio (to the exact any-angle optimum, or to the published 8-connected one) as the
  median over *every* run with a failure counted as infinitely long, the convention of the
  convergence figure (docs/reports.md). A planner that fails more than half the time has an
  infinite median: it is never summarised by its survivors alone. The median over the feasible
  runs is given beside it with its count, for reading, not as the whole;
- the planning time as the median over every run (a failed search spends its time too);
- SPL, the mean over every run.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from planharness.analysis.intervals import bootstrap_ci, wilson
from planharness.analysis.stats import metric_values

#: Ratios shown per group: the column and the name of its figures. ``raw_*``: the planner's own
#: path, before the suite's post-processing (the harness's pruning), shown beside the
#: post-processed one so the pruning is never credited to the planner unseen.
RATIOS = (("length_ratio", "ratio"), ("raw_length_ratio", "raw_ratio"),
          ("length_ratio_8c", "ratio_8c"), ("raw_length_ratio_8c", "raw_ratio_8c"))
#: Stands for an infinite ratio inside the bootstrap (percentiles of inf are undefined).
_BIG = 1e12


def with_problems(df: pd.DataFrame, scenarios: pd.DataFrame) -> pd.DataFrame:
    """The plan runs of problem-set scenarios, with their ``problem_set`` and ``bucket``
    (``scenarios`` indexed by scenario id, as the store gives it)."""
    if "problem_set" not in scenarios or scenarios["problem_set"].isna().all():
        return df.iloc[0:0]
    origin = scenarios[["problem_set", "bucket"]].dropna()
    sub = df[df["kind"].eq("plan") & df["scenario"].isin(origin.index)]
    return sub.assign(problem_set=sub["scenario"].map(origin["problem_set"]).astype(str),
                      bucket=sub["scenario"].map(origin["bucket"]).astype(int))


def _median_ci(x: np.ndarray) -> tuple[float, float, float]:
    """Median of ``x (n,)`` (inf allowed) and its bootstrap interval."""
    if not len(x):
        return math.nan, math.nan, math.nan
    finite = np.where(np.isinf(x), _BIG, x)
    lo, hi = bootstrap_ci(finite, "median")

    def back(v: float) -> float:
        return math.inf if v >= _BIG / 10 else v

    return back(float(np.median(finite))), back(lo), back(hi)


def group_summary(df: pd.DataFrame, by: str) -> pd.DataFrame:
    """One row per (``by`` value, planner) of the runs ``df`` (from :func:`with_problems`).

    Columns: ``by, planner, runs, problems, feasible, feasible_lo, feasible_hi``; per ratio
    (``ratio``: to the exact optimum, ``ratio_8c``: to the published 8-connected one) the
    median over every run (failure = inf; ``raw_ratio``, ``raw_ratio_8c``: the same for the
    planner's own path, before post-processing) ``<r>, <r>_lo, <r>_hi`` and over feasible runs
    ``<r>_feasible, <r>_feasible_lo, <r>_feasible_hi, <r>_feasible_n``;
    ``planning_time_s, planning_time_s_lo, planning_time_s_hi`` (median over every run);
    ``spl`` (mean over every run).
    """
    feasible = metric_values(df, "feasible")
    ratios = {name: metric_values(df, col) if col in df else pd.Series(np.nan, index=df.index)
              for col, name in RATIOS}
    time = df["planning_time_s"] if "planning_time_s" in df else pd.Series(np.nan, index=df.index)
    rows: list[dict[str, Any]] = []
    for (key, planner), g in df.groupby([by, "planner"], sort=True):
        ok = feasible.loc[g.index].to_numpy(float)
        lo, hi = wilson(float(ok.sum()), len(ok))
        row: dict[str, Any] = {by: key, "planner": planner, "runs": len(g),
                               "problems": g["scenario"].nunique(),
                               "feasible": float(ok.mean()), "feasible_lo": lo,
                               "feasible_hi": hi}
        for name, values in ratios.items():
            v = values.loc[g.index].to_numpy(float)
            # no optimum to divide by (no exact reference, not a .scen problem): no figure
            all_runs = (np.where(ok > 0.5, v, math.inf) if values.notna().any()
                        else np.zeros(0))
            all_runs = all_runs[~np.isnan(all_runs)]
            m, mlo, mhi = _median_ci(all_runs)
            good = v[(ok > 0.5) & ~np.isnan(v)]
            f, flo, fhi = _median_ci(good)
            row.update({name: m, f"{name}_lo": mlo, f"{name}_hi": mhi, f"{name}_feasible": f,
                        f"{name}_feasible_lo": flo, f"{name}_feasible_hi": fhi,
                        f"{name}_feasible_n": len(good)})
        t = time.loc[g.index].dropna().to_numpy(float)
        row.update(zip(("planning_time_s", "planning_time_s_lo", "planning_time_s_hi"),
                       _median_ci(t), strict=True))
        row["spl"] = float(g["spl"].mean()) if "spl" in g and g["spl"].notna().any() else math.nan
        rows.append(row)
    return pd.DataFrame(rows)
