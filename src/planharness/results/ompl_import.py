"""``harness import ompl LOG... --out DIR``: OMPL benchmark logs as a planharness results database.

Each log is an experiment, each experiment a scenario; each planner's runs become plan runs with
the values planharness's statistics and reports read. A log written by
``harness export --format plannerarena`` carries planharness's own properties (run key, plan
status, run status, repetition, seed, optimum) and comes back as it went out; a log from OMPL's
C++ or Python benchmark tools gets the mapping in docs/results.md#importing-ompl-benchmark-logs.
The maps are not in a log: reports of an imported database draw no paths.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from planharness.errors import UserError
from planharness.metrics.columns import COLUMNS
from planharness.results.ompl_log import Experiment, Value, read_log
from planharness.results.plannerarena import STATUS_TO_OMPL
from planharness.results.store import DB_NAME, ResultStore

#: OMPL status number -> planharness ``PlanStatus`` value (ABORT has no planharness name of its
#: own: ``unknown``; a planharness export carries the exact value in ``plan status``).
OMPL_TO_STATUS = {0: "unknown", 1: "invalid_start", 2: "invalid_goal", 3: "invalid_goal",
                  4: "timeout", 5: "approximate_solution", 6: "exact_solution", 7: "crash",
                  8: "unknown", 9: "infeasible"}
#: Plan statuses that make a run ``failed`` (as the harness classes them) with their class.
FAILED = {"crash": "crash", "unknown": "crash", "invalid_path": "invalid_path",
          "invalid_result": "invalid_result"}
assert set(STATUS_TO_OMPL) >= {"exact_solution", "crash"}  # the two tables describe one enum


def _num(x: Value) -> float | None:
    return float(x) if isinstance(x, float) else None


def _text(x: Value) -> str | None:
    if x is None:
        return None
    return x if isinstance(x, str) else str(int(x)) if float(x).is_integer() else str(x)


def _run_rows(exp: Experiment, optimum: float | None, scenario: str, suite: str,
              campaign: int) -> tuple[list[tuple[Any, ...]], list[tuple[Any, ...]],
                                   list[tuple[Any, ...]]]:
    """Rows of ``runs``, ``run_values`` and ``convergence`` for one experiment."""
    runs, values, conv = [], [], []
    for block in exp.planners:
        for n, run in enumerate(block.runs):
            key = _text(run.get("run_key")) or hashlib.sha256(
                f"{exp.path.name}\0{exp.name}\0{block.name}\0{n}".encode()).hexdigest()[:20]
            ompl_status = _num(run.get("status"))
            plan_status = _text(run.get("plan_status")) or OMPL_TO_STATUS.get(
                int(ompl_status) if ompl_status is not None else 0, "unknown")
            status = _text(run.get("run_status")) or ("failed" if plan_status in FAILED else "ok")
            status_class = _text(run.get("status_class")) or (
                FAILED.get(plan_status, "crash") if status == "failed" else "")
            solved = _num(run.get("solved"))
            feasible = solved if solved is not None else float(plan_status == "exact_solution")
            raw = _num(run.get("solution_length"))
            simplified = _num(run.get("simplified_solution_length"))
            length = (simplified if simplified is not None else raw) if feasible else None
            repetition = _num(run.get("repetition"))
            seed = _num(run.get("seed"))
            params = {"global": {"id": block.name, "plugin": f"{exp.library.lower()}-log",
                                 "config": dict(sorted(block.settings.items())),
                                 "budget": {"max_time_s": exp.time_limit_s or None}},
                      "local": None}
            runs.append((key, campaign, suite, "plan", scenario, block.name, block.name,
                         f"{exp.library.lower()}-log", int(repetition if repetition is not None
                                                           else n),
                         int(seed) if seed is not None else int(float(exp.seed or 0)),
                         status, f"{plan_status}: from the OMPL log" if status == "failed" else "",
                         plan_status, f"imported from {exp.path.name}",
                         json.dumps(params, sort_keys=True), "[]",
                         _text(run.get("path_source")), status_class))
            figures = {
                "planning_time_s": _num(run.get("time")),
                "postprocess_s": _num(run.get("simplification_time")),
                "feasible": feasible, "raw_length": raw, "length": length,
                "iterations": _num(run.get("iterations")),
                "evaluations": _num(run.get("evaluations")),
                "own_feasible": _num(run.get("own_feasible")),
                "own_length": _num(run.get("own_length")),
                "graph_states": _num(run.get("graph_states")),
                "memory_mb": _num(run.get("memory"))}
            if optimum:
                for name, base in (("length_ratio", length), ("raw_length_ratio", raw),
                                   ("own_length_ratio", figures["own_length"])):
                    figures[name] = base / optimum if base is not None else None
            values += [(key, k, v) for k, v in sorted(figures.items())
                       if v is not None or k in ("length", "length_ratio")]
            samples = block.progress[n] if n < len(block.progress) else []
            for i, s in enumerate(samples):
                # OMPL writes an unknown best cost as inf, which its reader turns into NULL;
                # planharness's histories say inf until a candidate is scored.
                cost = _num(s.get("best_cost"))
                cost = math.inf if cost is None else cost
                feasible_length = _num(s.get("best_feasible_length"))
                if feasible_length is None and "best_feasible_length" not in s:
                    # OMPL's best cost of a path-length objective is a feasible path's length
                    feasible_length = cost if math.isfinite(cost) else None
                iteration = _num(s.get("iterations"))
                evaluations = _num(s.get("evaluations"))
                conv.append((key, int(iteration) if iteration is not None else i,
                             int(evaluations) if evaluations is not None else None,
                             cost, feasible_length, _num(s.get("time"))))
    return runs, values, conv


def import_ompl(logs: Sequence[str | Path], out_dir: str | Path) -> Path:
    """Read every log and write ``out_dir/results.sqlite``; return its path.

    The database must not exist yet (an import never mixes into a suite's results).
    """
    out = Path(out_dir)
    db = out / DB_NAME
    if db.exists():
        raise UserError(f"{db}: a results database is already there; import into a new folder")
    if not logs:
        raise UserError("import ompl: give at least one OMPL benchmark log file")
    experiments = [read_log(p) for p in logs]
    names = [str(e.properties.get("scenario") or e.name) for e in experiments]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise UserError(f"import ompl: two logs hold the experiment {dup!r}; give each once")
    suites = {str(e.properties.get("suite")) for e in experiments if e.properties.get("suite")}
    suite = suites.pop() if len(suites) == 1 else "ompl-import"
    out.mkdir(parents=True, exist_ok=True)
    try:
        _write(db, experiments, names, suite, logs)
    except BaseException:
        for leftover in (db, db.with_name(db.name + "-wal"), db.with_name(db.name + "-shm")):
            leftover.unlink(missing_ok=True)  # only what this import created (it was absent)
        raise
    return db


def _write(db: Path, experiments: list[Experiment], names: list[str], suite: str,
           logs: Sequence[str | Path]) -> None:
    with ResultStore(db) as store, store.conn:
        conn = store.conn
        cur = conn.execute("INSERT INTO campaigns (started_at, finished_at, suite, suite_path, "
                     "executor, workers, runs_planned, runs_skipped, runs_done, runs_failed) "
                     "VALUES (?, ?, ?, ?, 'ompl-import', 0, 0, 0, 0, 0)",
                     (time.time(), time.time(), suite, ";".join(str(p) for p in logs)))
        campaign = int(cur.lastrowid or 1)
        reps = 0
        all_keys = []
        for exp, scenario in zip(experiments, names, strict=True):
            optimum = _num(exp.properties.get("optimum"))
            conn.execute("INSERT INTO scenarios (scenario, map_name, resolution, optimum, "
                         "definition) VALUES (?, ?, ?, ?, ?)",
                         (scenario, _text(exp.properties.get("map")),
                          _num(exp.properties.get("resolution")), optimum,
                          json.dumps({"id": scenario, "ompl_setup": exp.setup})))
            runs, values, conv = _run_rows(exp, optimum, scenario, suite, campaign)
            conn.executemany(
                "INSERT INTO runs (run_key, campaign, suite, kind, scenario, planner, global_id, "
                "global_plugin, repetition, seed, status, reason, plan_status, message, params, "
                "obstacles, path_source, status_class) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                "?, ?, ?, ?, ?, ?, ?)", runs)
            conn.executemany("INSERT INTO run_values VALUES (?, ?, ?)", values)
            conn.executemany("INSERT OR REPLACE INTO convergence (run_key, iteration, "
                             "evaluations, best_cost, best_feasible_length, time_s) "
                             "VALUES (?, ?, ?, ?, ?, ?)", conv)
            all_keys += [r[0] for r in runs]
            reps = max([reps, exp.run_count] + [r[8] + 1 for r in runs])
        if len(set(all_keys)) != len(all_keys):
            raise UserError("import ompl: two runs share a run key; give each log once")
        conn.executemany("INSERT INTO planned VALUES (?, ?)",
                         ((k, i) for i, k in enumerate(all_keys)))
        conn.executemany("INSERT OR REPLACE INTO columns VALUES (?, ?, ?, ?)",
                         ((c.name, c.unit, c.better, c.description) for c in COLUMNS.values()))
        meta = {"suite": suite, "seed": experiments[0].seed, "repetitions": str(reps),
                "description": f"Imported from {len(experiments)} OMPL benchmark log(s) "
                               f"({experiments[0].library} {experiments[0].version}).",
                "report": json.dumps({"reference": [], "metrics": ["length", "planning_time_s"],
                                      "optimum": any(e.properties.get("optimum")
                                                     for e in experiments),
                                      "primary": ["feasible", "length", "spl"]})}
        conn.executemany("INSERT OR REPLACE INTO meta VALUES (?, ?)", meta.items())
