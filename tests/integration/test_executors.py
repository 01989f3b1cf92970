"""The same suite and seed give identical result rows with 1 worker, 2 workers and dask
(a real ``distributed.LocalCluster``)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from planharness.plugins import load_registry
from planharness.results.store import ResultStore, comparable_extra
from planharness.runner.drive import run_suite
from planharness.suites.load import load_suite

SMOKE = Path(__file__).resolve().parents[2] / "suites" / "smoke.toml"

#: Columns that measure the machine, not the result.
TIMING = {"wall_s", "cpu_time_s", "planning_time_s", "postprocess_s", "global_planning_time_s",
          "global_postprocess_s", "step_time_mean_s", "step_time_p95_s", "worker", "started_at",
          "stored_at", "campaign"}


def rows(out: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    with ResultStore(out / "results.sqlite", create=False) as store:
        df = store.runs()
        steps = store.steps()
    df = df.drop(columns=[c for c in df.columns if c in TIMING]).sort_values("run_key")
    df["extra"] = df["extra"].map(comparable_extra)  # its wall times measure the machine
    steps = steps.drop(columns=["plan_s"]).sort_values(["run_key", "step"])
    return df.reset_index(drop=True), steps.reset_index(drop=True)


#: Plus OMPL, whose planner forks a child per plan: dask's worker processes are daemonic.
OMPL_PLANNER = """
[[planner]]
id = "rrtstar"
plugin = "ompl-rrtstar"
budget = { max_iterations = 500 }
scenarios = ["dense"]
"""


@pytest.mark.parametrize("executor,workers", [("process", 2), ("dask", 2)])
def test_results_do_not_depend_on_the_executor(tmp_path: Path, executor: str, workers: int) -> None:
    registry = load_registry()
    path = tmp_path / "smoke.toml"
    path.write_text(SMOKE.read_text().replace("[report]", OMPL_PLANNER + "\n[report]"))
    suite = load_suite(path, registry)
    one = run_suite(suite, registry, tmp_path / "one", executor="process", workers=1,
                    show_progress=False)
    other = run_suite(suite, registry, tmp_path / "other", executor=executor, workers=workers,
                      show_progress=False)
    assert one.done == other.done == 13 and not one.lost  # astar runs once and not other.lost
    assert one.failed == other.failed == 0
    a, a_steps = rows(tmp_path / "one")
    b, b_steps = rows(tmp_path / "other")
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(a_steps, b_steps)
    assert len(a_steps) > 100


def test_harness_run_on_an_existing_dask_cluster(tmp_path: Path) -> None:
    """``--scheduler ADDR``: the CLI connects to a cluster it did not start."""
    import json
    import os
    import subprocess
    import sys

    from distributed import LocalCluster

    harness = str(Path(sys.executable).with_name("harness"))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        proc = subprocess.run([harness, "run", str(SMOKE), "--out", str(tmp_path / "d"),
                               "--scheduler", cluster.scheduler_address, "--quiet",
                               "--no-report"], capture_output=True, text=True, check=False,
                              env=dict(os.environ), timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "11 run now (0 failed)" in proc.stdout
    with ResultStore(tmp_path / "d" / "results.sqlite", create=False) as store:
        camp = store.campaigns()
    assert camp["executor"].tolist() == ["dask"]
    # What the hot loops ran as: numba under `make test` (the `fast` extra) unless switched off.
    off = os.environ.get("PLANHARNESS_NUMBA", "1").lower() in ("0", "false", "no", "off")
    assert json.loads(camp["provenance"].iloc[0])["kernels"].startswith("numpy" if off else "numba ")
    bad = subprocess.run([harness, "run", str(SMOKE), "--out", str(tmp_path / "e"),
                          "--scheduler", "tcp://127.0.0.1:9", "--quiet"], capture_output=True,
                         text=True, check=False, timeout=120)
    assert bad.returncode == 2 and "cannot connect" in bad.stderr, bad.stderr
