"""``harness export DIR --format plannerarena``: OMPL benchmark log files, one per scenario.

OMPL's ``ompl_benchmark_statistics LOG... -d arena.db`` (shipped with the ompl wheel) turns them
into the SQLite database that Planner Arena (plannerarena.org) reads. The format is the one
``ompl::tools::Benchmark::saveResultsToStream`` writes (ompl/tools/benchmark/src/Benchmark.cpp)
and ``ompl_benchmark_statistics.py`` parses: a header per experiment, then per planner its
common properties (its configuration), its run properties (``name TYPE`` lines, one ``v; v; ``
line per run) and its progress properties over time (``v,v,;v,v,;`` per run).
docs/results.md#planner-arena lists every property written.

Only plan runs are written (a pipeline's episode has no place in a motion-planning benchmark).
"""

from __future__ import annotations

import json
import math
import re
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from planharness._version import __version__
from planharness.results.store import DB_NAME, ResultStore

#: OMPL's ``PlannerStatus::StatusType`` in order (the ``status ENUM`` values); the names of
#: ABORT and INFEASIBLE are spelled out (OMPL's ``asString`` calls both "Unknown status").
OMPL_STATUSES = ("Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type",
                 "Timeout", "Approximate solution", "Exact solution", "Crash", "Abort",
                 "Infeasible")

#: planharness ``PlanStatus`` value -> OMPL status number. The harness's own verdicts on a
#: result (invalid path, invalid result, no iteration) have no OMPL name: they are ABORT ("did not
#: find a solution for some other reason"); the exact value travels in ``plan status``.
STATUS_TO_OMPL = {"unknown": 0, "invalid_start": 1, "invalid_goal": 2, "timeout": 4,
                  "approximate_solution": 5, "exact_solution": 6, "crash": 7, "invalid_path": 8,
                  "invalid_result": 8, "no_iteration": 8, "infeasible": 9}

#: Run properties: (OMPL ``name TYPE``, column of the tidy runs frame). Sorted by name, as OMPL
#: writes them.
RUN_PROPERTIES: tuple[tuple[str, str], ...] = (
    ("approximate solution BOOLEAN", "_approximate"),
    ("evaluations INTEGER", "evaluations"),
    ("iterations INTEGER", "iterations"),
    ("own feasible BOOLEAN", "own_feasible"),
    ("own length REAL", "own_length"),
    ("path source VARCHAR(32)", "path_source"),
    ("plan status VARCHAR(32)", "plan_status"),
    ("repetition INTEGER", "repetition"),
    ("run key VARCHAR(64)", "run_key"),
    ("run status VARCHAR(16)", "status"),
    ("seed INTEGER", "seed"),
    ("simplification time REAL", "postprocess_s"),
    ("simplified solution length REAL", "length"),
    ("solution length REAL", "raw_length"),
    ("solved BOOLEAN", "feasible"),
    ("status ENUM", "_ompl_status"),
    ("status class VARCHAR(32)", "status_class"),
    ("time REAL", "planning_time_s"),
)

#: Progress properties: (OMPL ``name TYPE``, convergence column). ``time`` is the seconds since
#: the plan started, as OMPL's benchmark samples it.
PROGRESS_PROPERTIES: tuple[tuple[str, str], ...] = (
    ("best cost REAL", "best_cost"),
    ("best feasible length REAL", "best_feasible_length"),
    ("evaluations INTEGER", "evaluations"),
    ("iterations INTEGER", "iteration"),
    ("time REAL", "time_s"),
)

#: Planner-name characters OMPL's parser and Planner Arena take without trouble.
_SAFE = re.compile(r"[^A-Za-z0-9_.+-]")


def safe_name(text: str) -> str:
    """An experiment or file name without spaces or separators (OMPL reads the last token)."""
    return _SAFE.sub("_", text) or "NO_NAME"


def _value(x: Any, kind: str) -> str:
    """One property value as OMPL writes it: empty for missing, ``repr`` for exact floats."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    if kind in ("INTEGER", "BOOLEAN", "ENUM"):
        return str(int(x))
    if kind == "REAL":
        x = float(x)
        return "inf" if math.isinf(x) else repr(x)
    return str(x).replace(";", ",").replace("\n", " ")


def _settings(params_json: str) -> list[str]:
    """A planner's configuration as OMPL's ``name = value`` common properties, sorted."""
    g = json.loads(params_json).get("global") or {}
    flat: dict[str, Any] = {"plugin": g.get("plugin"), "postprocess": g.get("postprocess")}
    flat.update({f"budget.{k}": v for k, v in (g.get("budget") or {}).items()})
    flat.update(g.get("config") or {})
    return [f"{k} = {json.dumps(v, separators=(',', ':'), sort_keys=True)}"
            for k, v in sorted(flat.items())]


def _progress_line(rows: pd.DataFrame) -> str:
    """One run's progress: ``v,v,v,;`` per sample with a time (OMPL keys samples by time)."""
    rows = rows[np.isfinite(rows["time_s"].to_numpy(dtype=float))]
    rows = rows.drop_duplicates("time_s", keep="last")
    cols = [(rows[c].to_numpy(dtype=float), name.rsplit(" ", 1)[1])
            for name, c in PROGRESS_PROPERTIES]
    out = []
    for i in range(len(rows)):
        out.append("".join(_value(float(v[i]), kind) + "," for v, kind in cols) + ";")
    return "".join(out)


def _experiment_log(scenario: pd.Series, runs: pd.DataFrame, conv: pd.DataFrame,
                    meta: dict[str, str], started: float) -> str:
    """The text of one experiment's log (one scenario, every planner that ran on it)."""
    runs = runs.assign(
        _approximate=(runs["plan_status"] == "approximate_solution").astype(int),
        _ompl_status=runs["plan_status"].map(STATUS_TO_OMPL).fillna(0).astype(int))
    budgets = [json.loads(p)["global"]["budget"].get("max_time_s") for p in runs["params"]]
    limits = [b for b in budgets if b is not None]
    times = runs["planning_time_s"].to_numpy(dtype=float)
    timelimit = max([*limits, float(np.nanmax(times)) if len(times) else 0.0])
    hosts = sorted({str(w).split(":")[0] for w in runs["worker"] if w})
    props = {"scenario VARCHAR(512)": scenario["scenario"], "suite VARCHAR(512)": meta.get("suite"),
             "map VARCHAR(512)": scenario["map_name"], "optimum REAL": scenario["optimum"],
             "resolution REAL": scenario["resolution"]}
    props = {k: v for k, v in props.items() if v is not None and not pd.isna(v)}
    lines = [f"planharness version {__version__}",
             f"Experiment {safe_name(str(scenario['scenario']))}",
             f"{len(props)} experiment properties"]
    lines += [f"{k} = {_value(v, k.rsplit(' ', 1)[1])}" for k, v in props.items()]
    lines += [f"Running on {safe_name(hosts[0]) if hosts else 'UNKNOWN'}",
              "Starting at " + time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(started)),
              "<<<|", str(scenario["definition"]).replace("\n", " "), "|>>>",
              "<<<|", "|>>>",
              f"{meta.get('seed', 0)} is the random seed",
              f"{timelimit!r} seconds per run",
              "0 MB per run",
              f"{int(runs.groupby('planner').size().max())} runs per planner",
              f"{float(np.nansum(times) + np.nansum(runs['postprocess_s'])).__repr__()} "
              f"seconds spent to collect the data",
              "1 enum type",
              "status|" + "|".join(OMPL_STATUSES),
              f"{runs['planner'].nunique()} planners"]
    by_run = {k: g for k, g in conv.groupby("run_key", sort=False)}
    for planner, group in runs.groupby("planner", sort=True):
        group = group.sort_values("repetition")
        settings = _settings(group["params"].iloc[0])
        lines += [str(planner), f"{len(settings)} common properties", *settings,
                  f"{len(RUN_PROPERTIES)} properties for each run",
                  *(name for name, _ in RUN_PROPERTIES), f"{len(group)} runs"]
        for _, run in group.iterrows():
            lines.append("".join(_value(run.get(col), name.rsplit(" ", 1)[1]) + "; "
                                 for name, col in RUN_PROPERTIES))
        progress = [_progress_line(by_run[k]) if k in by_run else "" for k in group["run_key"]]
        if any(progress):
            lines += [f"{len(PROGRESS_PROPERTIES)} progress properties for each run",
                      *(name for name, _ in PROGRESS_PROPERTIES), f"{len(group)} runs", *progress]
        lines.append(".")
    return "\n".join(lines) + "\n"


def export_plannerarena(out_dir: str | Path, to: Path | None = None) -> list[Path]:
    """Write ``<scenario>.log`` per scenario with plan runs into ``to`` (default DIR/plannerarena).

    Returns the files written. Only the runs of the suite's current expansion are written.
    """
    out = Path(out_dir)
    target = to if to is not None else out / "plannerarena"
    target.mkdir(parents=True, exist_ok=True)
    with ResultStore(out / DB_NAME, create=False) as store:
        runs = store.runs()
        conv = store.convergence()
        scenarios = store.scenarios().set_index("scenario", drop=False)
        meta = dict(store.conn.execute("SELECT key, value FROM meta").fetchall())
        campaigns = store.campaigns()
    started = float(campaigns["started_at"].min()) if len(campaigns) else time.time()
    runs = runs[runs["kind"] == "plan"]
    for col in ("evaluations", "iterations", "own_feasible", "own_length", "postprocess_s",
                "length", "raw_length", "feasible", "planning_time_s"):
        if col not in runs:
            runs = runs.assign(**{col: np.nan})
    files = []
    for scenario, group in runs.groupby("scenario", sort=True):
        text = _experiment_log(scenarios.loc[scenario], group,
                               conv[conv["run_key"].isin(group["run_key"])], meta, started)
        path = target / f"{safe_name(str(scenario))}.log"
        path.write_text(text)
        files.append(path)
    return files

