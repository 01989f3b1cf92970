"""``harness export DIR --format ioh``: IOHprofiler's data format, for IOHanalyzer and iohinspector.

The layout and files are those IOHexperimenter's ``Analyzer`` logger (v2) writes
(include/ioh/logger/analyzer.hpp): per algorithm a folder, in it per function
``IOHprofiler_f<id>_<name>.json`` (the metadata: suite, function, algorithm, one scenario per
dimension with its runs) and ``data_f<id>_<name>/IOHprofiler_f<id>_DIM<d>.dat`` (space-separated;
each run starts with the header line and then logs its improvements, from evaluation 1).

Here a function is a scenario (ids in the scenarios' sorted order), an algorithm a planner, a run
a repetition, ``raw_y`` the best feasible path length so far and f_opt the exact optimum L*
(an experiment attribute). docs/results.md#iohprofiler says what each field holds.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from planharness.results.plannerarena import safe_name
from planharness.results.store import DB_NAME, ResultStore

#: The IOHexperimenter data-format version these files follow (the json logger's layout).
IOH_FORMAT_VERSION = "0.3.22"
#: The .dat header: IOH's two columns, then the seconds since the plan started.
DAT_HEADER = "evaluations raw_y time_s"


def dimension(params_json: str) -> int:
    """The search's dimension: ``2 K`` for a waypoint encoding, else 2 (the plane's)."""
    config = (json.loads(params_json).get("global") or {}).get("config") or {}
    waypoints = config.get("waypoints")
    return 2 * int(waypoints) if isinstance(waypoints, int) and waypoints > 0 else 2


def improvements(history: pd.DataFrame) -> np.ndarray:
    """The rows IOH's ``on_improvement`` trigger would log from one run's history.

    Parameters
    ----------
    history : DataFrame
        ``evaluations``, ``best_feasible_length`` and ``time_s`` of one run, in order.

    Returns
    -------
    (r, 3) float
        evaluations, best feasible length so far (``inf`` while none), seconds: a first row at
        evaluation 1 (nothing is known to be feasible before the first iteration ends), every
        row where the length fell, and the run's last row (IOH logs the last evaluation).
    """
    ev = history["evaluations"].to_numpy(dtype=float)
    y = history["best_feasible_length"].to_numpy(dtype=float)
    t = history["time_s"].to_numpy(dtype=float)
    ok = np.isfinite(ev)
    ev, y, t = ev[ok], np.where(np.isfinite(y[ok]), y[ok], np.inf), t[ok]
    y = np.minimum.accumulate(y) if len(y) else y
    previous = np.concatenate([[np.inf], y[:-1]])
    keep = y < previous
    if len(y):
        keep[-1] = True
    rows = np.column_stack([ev[keep], y[keep], t[keep]])
    if not len(rows) or rows[0, 0] > 1:
        rows = np.vstack([[1.0, np.inf, np.nan], rows])
    return rows


def _fmt(x: float) -> str:
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf"
    return repr(float(x))


def export_ioh(out_dir: str | Path, to: Path | None = None) -> list[Path]:
    """Write the IOH files of every plan run into ``to`` (default DIR/ioh); return the .json files."""
    out = Path(out_dir)
    target = to if to is not None else out / "ioh"
    target.mkdir(parents=True, exist_ok=True)
    with ResultStore(out / DB_NAME, create=False) as store:
        runs = store.runs()
        conv = store.convergence()
        scenarios = store.scenarios().set_index("scenario")
        suite = dict(store.conn.execute("SELECT key, value FROM meta").fetchall()).get("suite", "")
    runs = runs[runs["kind"] == "plan"]
    fids = {s: i for i, s in enumerate(sorted(runs["scenario"].unique()), start=1)}
    by_run = {k: g for k, g in conv.groupby("run_key", sort=False)}
    files = []
    for (planner, scenario), group in runs.groupby(["planner", "scenario"], sort=True):
        group = group.sort_values("repetition")
        fid, fname = fids[scenario], safe_name(str(scenario))
        dim = dimension(group["params"].iloc[0])
        folder = target / safe_name(str(planner))
        dat_rel = f"data_f{fid}_{fname}/IOHprofiler_f{fid}_DIM{dim}.dat"
        (folder / dat_rel).parent.mkdir(parents=True, exist_ok=True)
        lines, meta_runs = [], []
        empty = pd.DataFrame({"evaluations": [], "best_feasible_length": [], "time_s": []})
        for _, run in group.iterrows():
            rows = improvements(by_run.get(run["run_key"], empty))
            lines.append(DAT_HEADER)
            lines += [" ".join(_fmt(v) if j else str(int(v)) for j, v in enumerate(r))
                      for r in rows]
            total = run.get("evaluations")
            evals = int(total) if total is not None and np.isfinite(total) else int(rows[-1, 0])
            best = int(np.argmin(rows[:, 1]))
            y = float(rows[best, 1])
            meta_runs.append({"instance": 1, "evals": evals,
                              "best": {"evals": int(rows[best, 0]),
                                       "y": y if math.isfinite(y) else None, "x": []},
                              "repetition": int(run["repetition"])})
        (folder / dat_rel).write_text("\n".join(lines) + "\n")
        optimum = scenarios["optimum"].get(scenario) if scenario in scenarios.index else None
        first = group.iloc[0]
        meta: dict[str, Any] = {
            "version": IOH_FORMAT_VERSION, "suite": suite or "planharness",
            "function_id": fid, "function_name": fname, "maximization": False,
            "algorithm": {"name": str(planner), "info": str(first.get("global_plugin") or "")},
            "experiment_attributes": [
                {"f_opt": repr(float(optimum)) if optimum is not None and np.isfinite(optimum)
                 else "None"},
                {"scenario": str(scenario)}],
            "attributes": DAT_HEADER.split(),
            "scenarios": [{"dimension": dim, "path": dat_rel, "runs": meta_runs}]}
        path = folder / f"IOHprofiler_f{fid}_{fname}.json"
        path.write_text(json.dumps(meta, indent=1))
        files.append(path)
    return files
