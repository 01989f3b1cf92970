"""Report figures. Each takes a tidy DataFrame (or arrays) and returns a Figure; none writes.

Colours are fixed per planner across every figure of a report (``palette``), so a reader can
follow one planner from the box plots to the trajectories.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from planharness.analysis.stats import metric_values
from planharness.maps.grid import OccupancyGrid
from planharness.report.mapplot import draw_grid


def palette(planners: Sequence[str]) -> dict[str, Any]:
    """One colour per planner, stable for a sorted list of names."""
    colors = sns.color_palette("tab10" if len(planners) <= 10 else "husl", len(planners))
    return dict(zip(sorted(planners), colors, strict=True))


def _scenario_axes(n: int, width: float = 4.2, height: float = 3.6) -> tuple[Figure, list[Any]]:
    fig, axes = plt.subplots(1, n, figsize=(width * n + 0.6, height), squeeze=False)
    return fig, list(axes[0])


def metric_figure(df: pd.DataFrame, metric: str, *, label: str = "",
                  colors: dict[str, Any] | None = None) -> Figure:
    """Box plot with every run as a point, one panel per scenario (valid runs only)."""
    data = df.assign(value=metric_values(df, metric)).dropna(subset=["value"])
    scenarios = sorted(df["scenario"].unique())
    order = sorted(df["planner"].unique())
    colors = colors or palette(order)
    fig, axes = _scenario_axes(len(scenarios), width=max(3.6, 0.75 * len(order) + 1.5))
    for ax, scenario in zip(axes, scenarios, strict=True):
        d = data[data["scenario"].eq(scenario)]
        present = [p for p in order if p in set(d["planner"])]
        if present:
            sns.boxplot(data=d, x="planner", y="value", hue="planner", order=present,
                        hue_order=present, palette=colors, ax=ax, fliersize=0, width=0.6,
                        legend=False)
            # seaborn jitters with numpy's global generator: seed it for this call only, so
            # the same results draw the same figure (and the caller's state is left alone).
            state = np.random.get_state()  # noqa: NPY002 - seaborn reads the legacy global
            np.random.seed(0)  # noqa: NPY002 - ditto
            try:
                sns.stripplot(data=d, x="planner", y="value", order=present, color="0.25",
                              size=2.5, alpha=0.6, jitter=0.2, ax=ax)
            finally:
                np.random.set_state(state)  # noqa: NPY002 - ditto
        ax.set_title(scenario, fontsize=10)
        ax.set_xlabel("")
        ax.set_ylabel(label or metric)
        ax.tick_params(axis="x", rotation=30, labelsize=8)
        for tick in ax.get_xticklabels():
            tick.set_horizontalalignment("right")
    fig.tight_layout()
    return fig


def convergence_figure(conv: pd.DataFrame, *, colors: dict[str, Any] | None = None,
                       optima: dict[str, float] | None = None) -> Figure:
    """Best feasible length against the share of the iteration budget used (planners iterate on
    different scales: 100 generations, 3000 RRT* samples): median over seeds and the IQR band,
    one panel per scenario, the exact optimum dashed. A seed counts once it has a feasible path.
    Planners with fewer than three history rows (A*, the exact reference) are not drawn."""
    scenarios = sorted(conv["scenario"].unique())
    colors = colors or palette(sorted(conv["planner"].unique()))
    fig, axes = _scenario_axes(len(scenarios), width=5.0)
    for ax, scenario in zip(axes, scenarios, strict=True):
        c = conv[conv["scenario"].eq(scenario)]
        for planner, g in c.groupby("planner", sort=True):
            wide = g.pivot_table(index="iteration", columns="repetition",
                                 values="best_feasible_length", aggfunc="first")
            if len(wide) < 3 or wide.isna().all().all():
                continue
            it = wide.index.to_numpy(dtype=float)
            vals = wide.to_numpy(dtype=float)
            have = np.isfinite(vals).sum(axis=1)
            with np.errstate(all="ignore"):
                q1, med, q3 = (np.nanpercentile(np.where(have[:, None] > 0, vals, 0.0), q, axis=1)
                               for q in (25, 50, 75))
            show = have > 0
            x = it / max(it.max(), 1.0)
            col = colors.get(planner)
            ax.plot(x[show], med[show], color=col, lw=1.6, label=f"{planner} ({int(it.max())} it.)")
            ax.fill_between(x[show], q1[show], q3[show], color=col, alpha=0.2, lw=0)
        if optima and np.isfinite(optima.get(scenario, np.nan)):
            ax.axhline(optima[scenario], color="0.3", ls="--", lw=0.9, label="exact optimum")
        ax.set_title(scenario, fontsize=10)
        ax.set_xlabel("iteration / iteration budget")
        ax.set_ylabel("best feasible length (m)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def ecdf_figure(df: pd.DataFrame, column: str = "length_ratio", *,
                colors: dict[str, Any] | None = None) -> Figure:
    """ECDF of length / exact optimum per planner, one panel per scenario."""
    data = df.assign(value=metric_values(df, column)).dropna(subset=["value"])
    scenarios = sorted(df["scenario"].unique())
    colors = colors or palette(sorted(df["planner"].unique()))
    fig, axes = _scenario_axes(len(scenarios), width=5.0)
    for ax, scenario in zip(axes, scenarios, strict=True):
        d = data[data["scenario"].eq(scenario)]
        if len(d):
            sns.ecdfplot(data=d, x="value", hue="planner", palette=colors, ax=ax)
        ax.axvline(1.0, color="0.4", lw=0.8, ls=":")
        ax.set_title(scenario, fontsize=10)
        ax.set_xlabel("length / exact optimum" if column == "length_ratio" else column)
    fig.tight_layout()
    return fig


def paths_figure(grid: OccupancyGrid, start: np.ndarray, goal: np.ndarray,
                 items: Sequence[dict[str, Any]], title: str = "",
                 colors: dict[str, Any] | None = None) -> Figure:
    """A map with each planner's path (``items``: ``label``, ``path (k, 2)``) like the paper's
    Figure 5; for pipelines also ``trajectory (T, 3)`` (solid; the global path dashed),
    ``tracks (T, m, 2)`` and ``radii (m,)`` of the moving discs."""
    fig, ax = plt.subplots(figsize=(6.6, 6.2))
    draw_grid(ax, grid)
    colors = colors or palette([it["label"] for it in items])
    for it in items:
        col = colors.get(it["label"])
        path = np.asarray(it["path"], dtype=float).reshape(-1, 2)
        traj = it.get("trajectory")
        if traj is not None and len(traj):
            if len(path):
                ax.plot(path[:, 0], path[:, 1], "--", color=col, lw=1.0, alpha=0.7)
            ax.plot(traj[:, 0], traj[:, 1], "-", color=col, lw=2.0, label=it["label"])
        elif len(path):
            ax.plot(path[:, 0], path[:, 1], "-o", color=col, lw=1.8, ms=3, label=it["label"])
        tracks = it.get("tracks")
        if tracks is not None and tracks.size and traj is not None and len(traj):
            # discs drawn where they were when this robot came closest to each of them
            d = np.linalg.norm(tracks - traj[: len(tracks), None, :2], axis=2)
            for j in range(tracks.shape[1]):
                ax.plot(tracks[:, j, 0], tracks[:, j, 1], ":", color=col, lw=0.8, alpha=0.8)
                k = int(np.argmin(d[:, j]))
                ax.add_patch(Circle(tuple(tracks[k, j]), float(it["radii"][j]), color=col,
                                    alpha=0.25))
    ax.plot(*start, "s", ms=9, color="tab:green", ls="none", label="start")
    ax.plot(*goal, "*", ms=13, color="tab:red", ls="none", label="goal")
    ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig
