"""Statistics over the tidy runs frame: pure functions, DataFrame in, DataFrame out.

Definitions (docs/reports.md repeats them):

- **Valid runs.** A rate (``success``, ``feasible``) is over every run of a planner, a failed run
  counting as a miss. Any other metric is over the *successful* runs only (a feasible plan; an
  episode that reached the goal without collision): the length of a collided episode is not a
  path length.
- **Paired tests.** Runs of two planners are paired by repetition (same scenario, same
  environment seed). A continuous metric is compared with the Wilcoxon signed-rank test on the
  pairs where both runs are valid (complete cases); when fewer than half of either planner's
  valid runs have a partner (e.g. one planner rarely succeeds) the comparison is unpaired and
  uses the Mann-Whitney U test. A rate is compared with the exact McNemar test on the pairs.
- **Holm.** p-values are Holm-adjusted within each family: every planner against the reference
  on one scenario and one metric.
- **A12** (Vargha and Delaney 2000) is ``P(X > Y) + P(X = Y) / 2`` for planner values ``X`` and
  reference values ``Y``; for a lower-is-better metric, ``A12 < 0.5`` favours the planner.
  Magnitude: negligible below 0.06 from 0.5, small below 0.14, medium below 0.21, else large.
- For a rate, the comparison tables show the two rates (means), not medians.
- **Friedman** over blocks = (scenario, repetition) in which every planner has a valid value;
  average ranks (1 = best) over the same blocks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy import stats

RATE_METRICS = ("success", "feasible")


def valid_mask(df: pd.DataFrame) -> pd.Series:
    """Runs whose non-rate metrics count: ok runs that succeeded (pipeline) or are feasible."""
    ok = df["status"].eq("ok")
    success = df["success"] if "success" in df else pd.Series(np.nan, index=df.index)
    feasible = df["feasible"] if "feasible" in df else pd.Series(np.nan, index=df.index)
    good = np.where(df["kind"].eq("pipeline"), success.fillna(0) > 0.5, feasible.fillna(0) > 0.5)
    return ok & pd.Series(good, index=df.index)


def metric_values(df: pd.DataFrame, metric: str) -> pd.Series:
    """The values of ``metric`` that count (rates over all runs; others over valid runs)."""
    if metric not in df:
        return pd.Series(dtype=float)
    if metric in RATE_METRICS:
        return df[metric].where(df["status"].eq("ok"), 0.0).fillna(0.0).astype(float)
    return df[metric].where(valid_mask(df)).astype(float)


def summarise(df: pd.DataFrame, metrics: Sequence[str]) -> pd.DataFrame:
    """Per (kind, scenario, planner, metric): n, mean, std, median, q1, q3, iqr, plus the
    planner's success rate and failed-run count on that scenario."""
    # The counted values of every metric, once for the whole frame (not once per group).
    wanted = [m for m in dict.fromkeys((*RATE_METRICS, *metrics)) if m in df]
    counted = pd.DataFrame({m: metric_values(df, m) for m in wanted}, index=df.index)
    rows = []
    for (kind, scenario, planner), g in df.groupby(["kind", "scenario", "planner"], sort=True):
        values = counted.loc[g.index]
        rate_col = "success" if kind == "pipeline" else "feasible"
        rate = float(values[rate_col].mean()) if rate_col in values else math.nan
        failed = int((g["status"] != "ok").sum())
        for metric in metrics:
            x = (values[metric].dropna().to_numpy() if metric in values
                 else np.zeros(0))
            q1, med, q3 = (np.percentile(x, [25, 50, 75]) if len(x) else (math.nan,) * 3)
            std = float(x.std(ddof=1)) if len(x) > 1 else math.nan
            if len(x) > 1 and std < 1e-12 * max(1.0, abs(float(x.mean()))):
                std = 0.0  # round-off of identical values, not spread
            rows.append({"kind": kind, "scenario": scenario, "planner": planner,
                         "metric": metric, "runs": len(g), "n": len(x),
                         "mean": float(x.mean()) if len(x) else math.nan, "std": std,
                         "median": float(med), "q1": float(q1), "q3": float(q3),
                         "iqr": float(q3 - q1), "success_rate": rate, "failed": failed})
    return pd.DataFrame(rows)


def a12(x: np.ndarray, y: np.ndarray) -> float:
    """Vargha-Delaney A12: ``P(X > Y) + 0.5 P(X = Y)`` over all pairs (vectorised)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if not len(x) or not len(y):
        return math.nan
    diff = x[:, None] - y[None, :]
    return float(((diff > 0).sum() + 0.5 * (diff == 0).sum()) / diff.size)


def a12_magnitude(a: float) -> str:
    if not math.isfinite(a):
        return ""
    d = abs(a - 0.5)
    return "negligible" if d < 0.06 else "small" if d < 0.14 else "medium" if d < 0.21 else "large"


def holm(p: Sequence[float]) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values (NaN stays NaN)."""
    pv = np.asarray(p, dtype=float)
    out = np.full_like(pv, np.nan)
    idx = np.flatnonzero(np.isfinite(pv))
    if not len(idx):
        return out
    order = idx[np.argsort(pv[idx])]
    m = len(order)
    adjusted = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * pv[order]))
    out[order] = adjusted
    return out


def _paired_test(x: np.ndarray, y: np.ndarray, rate: bool) -> tuple[str, float, float]:
    d = x - y
    if rate:
        b, c = int((d > 0).sum()), int((d < 0).sum())
        if b + c == 0:
            return "mcnemar", 0.0, 1.0
        return "mcnemar", float(min(b, c)), float(stats.binomtest(b, b + c, 0.5).pvalue)
    if np.all(d == 0):
        return "wilcoxon", 0.0, 1.0
    res = stats.wilcoxon(x, y, zero_method="wilcox")
    return "wilcoxon", float(res.statistic), float(res.pvalue)


def compare(df: pd.DataFrame, metric: str, reference: str, *, kind: str,
            better: str = "lower", alpha: float = 0.05) -> pd.DataFrame:
    """Every planner of ``kind`` against ``reference`` on each scenario, for one metric."""
    sub = df[df["kind"].eq(kind)]
    rows = []
    rate = metric in RATE_METRICS
    for scenario, g in sub.groupby("scenario", sort=True):
        values = g.assign(_v=metric_values(g, metric))
        ref = values[values["planner"].eq(reference)].set_index("repetition")["_v"]
        if ref.empty:
            continue
        family = []
        for planner, pg in values.groupby("planner", sort=True):
            if planner == reference:
                continue
            mine = pg.set_index("repetition")["_v"]
            both = pd.concat([mine.rename("x"), ref.rename("y")], axis=1, join="inner").dropna()
            xa, ya = mine.dropna().to_numpy(), ref.dropna().to_numpy()
            paired = len(both) >= 0.5 * max(len(xa), len(ya), 1) and len(both) > 0
            if paired:
                test, stat, p = _paired_test(both["x"].to_numpy(), both["y"].to_numpy(), rate)
                x, y = both["x"].to_numpy(), both["y"].to_numpy()
            elif len(xa) and len(ya):
                res = stats.mannwhitneyu(xa, ya, alternative="two-sided")
                test, stat, p = "mann-whitney", float(res.statistic), float(res.pvalue)
                x, y = xa, ya
            else:
                test, stat, p, x, y = "none", math.nan, math.nan, xa, ya
            effect = a12(x, y)
            centre = np.mean if rate else np.median  # a rate's "median" is 0 or 1: show the rate
            med_x = float(centre(x)) if len(x) else math.nan
            med_y = float(centre(y)) if len(y) else math.nan
            family.append({"kind": kind, "scenario": scenario, "metric": metric,
                           "planner": planner, "reference": reference, "test": test,
                           "n": len(both) if paired else len(x) + len(y), "statistic": stat,
                           "p": p, "a12": effect, "magnitude": a12_magnitude(effect),
                           "median": med_x, "reference_median": med_y,
                           "relative_change": (med_x / med_y - 1.0) if med_y else math.nan})
        adjusted = holm([r["p"] for r in family])
        for r, p_holm in zip(family, adjusted, strict=True):
            r["p_holm"] = float(p_holm)
            significant = bool(np.isfinite(p_holm) and p_holm < alpha)
            r["significant"] = significant
            a = r["a12"]
            if not significant or not math.isfinite(a):
                r["verdict"] = "no significant difference"
            else:
                planner_better = (a < 0.5) if better == "lower" else (a > 0.5)
                r["verdict"] = "planner better" if planner_better else "reference better"
            rows.append(r)
    return pd.DataFrame(rows)


def friedman(df: pd.DataFrame, metric: str, *, kind: str, better: str = "lower"
             ) -> tuple[pd.DataFrame, dict[str, float]]:
    """Average ranks (1 = best) and the Friedman test over (scenario, repetition) blocks."""
    sub = df[df["kind"].eq(kind)].assign(_v=lambda d: metric_values(d, metric))
    table = sub.pivot_table(index=["scenario", "repetition"], columns="planner", values="_v",
                            aggfunc="first").dropna()
    info = {"blocks": float(len(table)), "planners": float(table.shape[1]),
            "statistic": math.nan, "p": math.nan}
    if table.empty:
        return pd.DataFrame(columns=["planner", "average_rank"]), info
    signed = table if better == "lower" else -table
    ranks = signed.rank(axis=1, method="average").mean(axis=0)
    if table.shape[1] >= 3 and len(table) >= 2:
        if np.ptp(signed.to_numpy(), axis=1).any():
            res = stats.friedmanchisquare(*(table[c].to_numpy() for c in table.columns))
            info["statistic"], info["p"] = float(res.statistic), float(res.pvalue)
        else:
            info["statistic"], info["p"] = 0.0, 1.0
    out = ranks.rename("average_rank").reset_index().sort_values("average_rank")
    return out.reset_index(drop=True), info
