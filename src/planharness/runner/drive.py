"""The driver: expand a suite, skip what is stored, run the rest on an executor, store each
record as it arrives (one transaction per run), and show progress.

Only this process writes the database, and only one driver works on a folder at a time
(:mod:`planharness.runner.lock`). Every planned run is stored exactly once per ``harness run``:
a run whose worker died, was killed at its deadline or was lost by dask is stored as failed with
its status class. The next ``harness run`` keeps the planner's own failures and runs again those
of the machine or harness (:data:`~planharness.suites.runspec.INFRA_FAILURES`);
``retry_failed`` runs every failed run again.

SIGINT and SIGTERM stop the driver cleanly: the executor kills its workers, what finished stays
stored, the campaign is marked interrupted, and the CLI exits 130 or 143.
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Iterator
from concurrent.futures import Future, as_completed
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from planharness.errors import ConfigError
from planharness.metrics.columns import COLUMNS
from planharness.planning.query import PlanningQuery
from planharness.registry import PluginRegistry
from planharness.results.provenance import provenance
from planharness.results.store import DB_NAME, ResultStore
from planharness.runner.isolation import RunKilled, WorkerDied, WorkerError
from planharness.runner.lock import folder_lock
from planharness.runner.run import run_one
from planharness.runner.signals import Terminated, terminate_on_sigterm
from planharness.scenarios.scenario import Scenario
from planharness.suites.expand import expand
from planharness.suites.runspec import INFRA_FAILURES, RunRecord, RunSpec
from planharness.suites.schema import SuiteSpec


@dataclass(frozen=True, slots=True)
class RunSummary:
    """What one ``harness run`` did."""

    out_dir: Path
    planned: int
    skipped: int
    done: int
    failed: int
    lost: int
    wall_s: float
    lost_reasons: tuple[str, ...] = ()
    infra_failed: int = 0


def failure_record(spec: RunSpec, exc: BaseException) -> RunRecord:
    """The stored row for a run that did not come back from its worker."""
    record = RunRecord(run_key=spec.run_key, started_at=time.time())
    if isinstance(exc, RunKilled):
        record.fail("timeout", f"timeout: killed by the harness {spec.timeout_s:g} s past the "
                               f"start (the suite's timeout_s) plus a grace period")
    elif isinstance(exc, WorkerDied):
        record.fail("worker_died", str(exc))
    elif isinstance(exc, WorkerError):
        record.fail("harness_error", f"harness error in the worker: {exc}")
    else:  # e.g. dask's KilledWorker after its allowed failures
        record.fail("worker_lost", f"{type(exc).__name__}: {exc}"[:2000])
    return record


def exact_optimum(scenario: Scenario, registry: PluginRegistry) -> float | None:
    """The any-angle optimum of a scenario's start-goal query (``None`` without ``exact``)."""
    if "exact" not in registry.planners:
        return None
    import numpy as np

    from planharness.planning.budget import Budget
    from planharness.planning.solve import solve_global

    cls = registry.planner("exact", kind="global")
    query = PlanningQuery(scenario.grid, scenario.start, scenario.goal, scenario.robot.radius)
    out = solve_global(cls(cls.Config()), query, Budget(max_iterations=1),
                       np.random.default_rng(0), postprocess=(), planner_id="exact")
    return float(out.length) if out.feasible else None


def _prepare_out(out_dir: Path, fresh: bool) -> Path:
    out_dir.mkdir(parents=True, exist_ok=True)
    db = out_dir / DB_NAME
    if fresh and db.exists():
        # --fresh starts over but loses nothing: the old database is kept beside the new one.
        keep = out_dir / f"results-{time.strftime('%Y%m%d-%H%M%S')}.sqlite"
        for suffix in ("-wal", "-shm"):
            side = db.with_name(db.name + suffix)
            if side.exists():
                side.unlink()
        shutil.move(db, keep)
    return db


def run_suite(suite: SuiteSpec, registry: PluginRegistry, out_dir: Path, *,
              executor: str = "process", workers: int = 1, scheduler: str | None = None,
              fresh: bool = False, show_progress: bool = True,
              retry_failed: bool = False) -> RunSummary:
    """Run every run of ``suite`` not yet stored in ``out_dir/results.sqlite``.

    Runs stored with an infrastructure failure are run again; with ``retry_failed``, every
    failed run is.
    """
    if executor not in registry.executors:
        raise ConfigError(f"--executor {executor!r}: valid: {', '.join(registry.executors.ids())}")
    factory = registry.executors[executor].item
    t0 = time.perf_counter()
    out_dir.mkdir(parents=True, exist_ok=True)
    with folder_lock(out_dir), terminate_on_sigterm():
        db = _prepare_out(out_dir, fresh)
        with ResultStore(db) as store:
            return _run(suite, registry, store, out_dir, factory, executor, workers, scheduler,
                        show_progress, retry_failed, t0)


def _run(suite: SuiteSpec, registry: PluginRegistry, store: ResultStore, out_dir: Path,
         factory: Any, executor: str, workers: int, scheduler: str | None, show_progress: bool,
         retry_failed: bool, t0: float) -> RunSummary:
    optima = {sid: exact_optimum(s, registry) if suite.report.optimum else None
              for sid, s in suite.scenarios.items()}
    runs = expand(suite, {k: v for k, v in optima.items() if v is not None})
    for sid, scenario in suite.scenarios.items():
        store.put_scenario(scenario, optima[sid], suite.problems.get(sid))
    store.set_plan(runs)
    columns = [(c.name, c.unit, c.better, c.description) for c in COLUMNS.values()]
    columns += [(e.id, e.item.unit, e.item.better, e.item.description)
                for e in registry.metrics if e.id not in COLUMNS]
    store.put_columns(columns)
    _put_meta(store, suite)
    stored = store.stored_keys(keep_failed=not retry_failed, retry_classes=INFRA_FAILURES)
    pending = [r for r in runs if r.run_key not in stored]
    prov = provenance(registry, suite.path, suite.sha256, executor, workers)
    campaign = store.begin_campaign(
        suite=suite.name, suite_path=str(suite.path), suite_sha256=suite.sha256,
        suite_text=suite.path.read_text(), executor=executor, workers=workers, provenance=prov)
    done = failed = infra = 0
    lost: list[str] = []
    interrupted = False
    try:
        with _progress(show_progress, len(runs), len(runs) - len(pending)) as bar, \
                factory.open(workers, scheduler) as pool:
            futures: dict[Future[RunRecord], RunSpec] = {
                pool.submit(run_one, spec): spec for spec in pending}
            for fut in as_completed(futures):
                spec = futures[fut]
                try:
                    record = fut.result()
                except Exception as exc:  # the worker, not the planner, failed
                    record = failure_record(spec, exc)
                if not isinstance(record, RunRecord):  # a third-party executor's mistake
                    record = failure_record(spec, TypeError(
                        f"the executor returned {type(record).__name__}, not a RunRecord"))
                store.put(spec, record, campaign)
                done += 1
                failed += record.status != "ok"
                if record.status_class in INFRA_FAILURES:
                    infra += 1
                    lost.append(f"{spec.planner} on {spec.scenario.id} rep {spec.repetition}: "
                                f"{record.status_class}: {record.reason}")
                bar.advance(failed)
    except (KeyboardInterrupt, Terminated):
        interrupted = True
        raise
    finally:
        store.end_campaign(campaign, planned=len(runs), skipped=len(runs) - len(pending),
                           done=done, failed=failed, interrupted=interrupted)
    return RunSummary(out_dir, len(runs), len(runs) - len(pending), done, failed, 0,
                      time.perf_counter() - t0, tuple(lost), infra)


def _put_meta(store: ResultStore, suite: SuiteSpec) -> None:
    report = asdict(suite.report)
    with store.conn:
        for key, value in (("suite", suite.name), ("description", suite.description),
                           ("report", json.dumps(report)), ("seed", str(suite.seed)),
                           ("repetitions", str(suite.repetitions)),
                           ("deterministic", json.dumps(sorted(
                               p.id for p in suite.planners.values() if p.deterministic)))):
            store.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))


class _Bar:
    """The progress bar's handle: ``advance`` after each finished run (a no-op when hidden)."""

    def __init__(self, progress: Any = None, task: Any = None) -> None:
        self.progress, self.task = progress, task

    def advance(self, failed: int) -> None:
        if self.progress is not None:
            self.progress.update(self.task, advance=1, failed=failed)


@contextmanager
def _progress(show: bool, total: int, already: int) -> Iterator[_Bar]:
    """A rich progress bar on stderr: runs done, failed, elapsed and time left."""
    if not show:
        yield _Bar()
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    progress = Progress(TextColumn("runs"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("failed {task.fields[failed]}"), TextColumn("elapsed"),
                        TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
                        console=Console(stderr=True))
    with progress:
        yield _Bar(progress, progress.add_task("runs", total=total, completed=already, failed=0))
