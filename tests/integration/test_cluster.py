"""A real dask cluster, started as docs/cluster.md says (``dask scheduler``, ``dask worker``
processes on localhost): a suite runs through it, one worker is SIGKILLed mid-suite, and the
suite still completes with every run stored once and the rows of a ``-j 1`` run."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pandas as pd

from planharness.plugins import load_registry
from planharness.runner.drive import run_suite
from planharness.suites.expand import expand
from planharness.suites.load import load_suite
from tests.integration.test_executors import rows

BIN = Path(sys.executable).parent
#: Long enough that a kill lands mid-suite (a few seconds on the cluster), short for a test.
SUITE = """
[suite]
name = "cluster"
seed = 3
repetitions = 40

[[scenario]]
id = "dense"
map = "paper/static-dense"
start = [0.5, 0.5]
goal = [19.5, 19.5]

[[planner]]
id = "gwo-small"
plugin = "gwo"
params = { n_pop = 20 }
budget = { max_iterations = 15 }

[[planner]]
id = "ssa-small"
plugin = "ssa"
params = { n_pop = 20 }
budget = { max_iterations = 15 }

[[planner]]
id = "hill-climbing"
plugin = "hill-climbing"
params = { n_pop = 20 }
budget = { max_iterations = 15 }
"""


def _wait(what: str, check: object, timeout: float) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if check():  # type: ignore[operator]
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")


@contextmanager
def dask_cluster(tmp: Path, workers: int) -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    """A scheduler and ``workers`` worker processes from the dask CLI on random free ports
    (port 0; the scheduler writes its address to a file), all killed on the way out."""
    info = tmp / "scheduler.json"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    procs: list[subprocess.Popen[bytes]] = []
    try:
        procs.append(subprocess.Popen(
            [str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(info)], env=env,
            stdout=subprocess.DEVNULL, stderr=(tmp / "scheduler.log").open("wb")))
        _wait("the scheduler's address", lambda: info.exists() and info.stat().st_size, 60)
        _wait("a complete scheduler file", lambda: "address" in info.read_text(), 10)
        address = json.loads(info.read_text())["address"]
        worker_procs = [subprocess.Popen(
            [str(BIN / "dask"), "worker", address, "--nthreads", "1", "--no-nanny",
             "--no-dashboard", "--host", "127.0.0.1", "--name", f"w{n}"], env=env,
            stdout=subprocess.DEVNULL, stderr=(tmp / f"worker{n}.log").open("wb"))
            for n in range(workers)]
        procs += worker_procs
        from distributed import Client

        with Client(address, timeout="30s") as client:
            _wait(f"{workers} workers", lambda: len(client.nthreads()) == workers, 90)
        yield address, worker_procs
    finally:
        for proc in reversed(procs):
            if proc.poll() is None:
                proc.kill()
            proc.wait(timeout=30)


def _stored(db: Path) -> int:
    if not db.exists():
        return 0
    try:
        with sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True, timeout=5) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
    except sqlite3.OperationalError:  # the driver is creating the schema
        return 0


def test_a_suite_survives_a_killed_worker_of_a_real_cluster(tmp_path: Path) -> None:
    path = tmp_path / "cluster.toml"
    path.write_text(SUITE)
    registry = load_registry()
    planned = len(expand(load_suite(path, registry)))
    assert planned == 3 * 40
    db = tmp_path / "dask" / "results.sqlite"
    with dask_cluster(tmp_path, workers=2) as (address, workers):
        run = subprocess.Popen(
            [str(BIN / "harness"), "run", str(path), "--out", str(db.parent), "--scheduler",
             address, "-j", "2", "--quiet", "--no-report"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            _wait("the first runs stored", lambda: _stored(db) >= planned // 5, 120)
            assert run.poll() is None, "the suite ended before the kill"
            killed_at = _stored(db)
            os.kill(workers[0].pid, signal.SIGKILL)
            out, err = run.communicate(timeout=120)
        finally:
            if run.poll() is None:
                run.kill()
                run.wait()
    assert killed_at < planned, "the kill did not land mid-suite"
    assert run.returncode == 0, err
    assert f"{planned} run now (0 failed)" in out, out
    with sqlite3.connect(db) as conn:
        keys = [r[0] for r in conn.execute("SELECT run_key FROM runs")]
        done = conn.execute("SELECT runs_done FROM campaigns").fetchall()
        workers_seen = {r[0].rsplit(":", 1)[0] for r in conn.execute("SELECT worker FROM runs")}
    assert len(keys) == len(set(keys)) == planned  # every run stored exactly once
    assert done == [(planned,)]  # and reported done once
    assert workers_seen  # the records name the host that ran them
    one = run_suite(load_suite(path, registry), registry, tmp_path / "one", workers=1,
                    show_progress=False)
    assert one.done == planned and one.failed == 0
    a, _ = rows(tmp_path / "one")
    b, _ = rows(db.parent)
    pd.testing.assert_frame_equal(a, b)


def test_the_dask_cli_is_what_the_docs_name() -> None:
    """docs/cluster.md's commands exist in this environment."""
    for args in (["scheduler", "--help"], ["worker", "--help"]):
        proc = subprocess.run([str(BIN / "dask"), *args], capture_output=True, text=True,
                              timeout=60, check=False)
        assert proc.returncode == 0, proc.stderr
    text = (Path(__file__).resolve().parents[2] / "docs" / "cluster.md").read_text()
    assert "dask scheduler" in text and "dask worker" in text and "--nthreads 1" in text

