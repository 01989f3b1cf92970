"""The SQLite store: a record goes in whole and comes back as the tidy frame."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import numpy as np
import pytest

from planharness.errors import UserError
from planharness.plugins import load_registry
from planharness.results.store import ResultStore
from planharness.runner.run import run_one
from planharness.suites.expand import expand
from planharness.suites.load import load_suite

SMOKE = Path(__file__).resolve().parents[3] / "suites" / "smoke.toml"


def test_round_trip_of_a_plan_and_a_pipeline_run(tmp_path: Path) -> None:
    runs = expand(load_suite(SMOKE, load_registry()))
    # astar: deterministic and always feasible (a 15-iteration metaheuristic may find no path).
    plan, pipe = next(r for r in runs if r.planner == "astar"), runs[-1]
    with ResultStore(tmp_path / "r.sqlite") as store:
        store.set_plan(runs)
        for spec in (plan, pipe):
            store.put_scenario(spec.scenario, None)
            record = run_one(spec)
            store.put(spec, record, campaign=1)
        assert store.stored_keys() == {plan.run_key, pipe.run_key}
        df = store.runs().set_index("run_key")
        assert df.loc[plan.run_key, "kind"] == "plan"
        assert df.loc[plan.run_key, "feasible"] == 1.0
        path = store.array(plan.run_key, "path")
        assert path is not None and path.shape[1] == 2
        assert df.loc[plan.run_key, "length"] == pytest.approx(
            float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum()))
        assert df.loc[pipe.run_key, "termination"] in ("goal", "collision", "time_limit")
        steps = store.steps()
        assert len(steps) == df.loc[pipe.run_key, "time_steps"]
        traj = store.array(pipe.run_key, "trajectory")
        assert traj is not None and np.allclose(traj[:, 0], steps["x"])
        conv = store.convergence()
        assert set(conv["run_key"]) == {plan.run_key, pipe.run_key}
        # Each row's seconds since its plan started, stored beside its evaluations.
        seconds = conv.loc[conv["run_key"] == plan.run_key, "time_s"].to_numpy()
        assert np.all(seconds >= 0) and np.all(np.diff(seconds) >= 0)
        grid = store.scenarios()
        assert set(grid["scenario"]) == {"dense", "single"}


def test_refuses_a_file_that_is_not_a_store(tmp_path: Path) -> None:
    junk = tmp_path / "junk.sqlite"
    junk.write_text("not a database at all, just text" * 10)
    with pytest.raises(UserError, match="not a planharness results database"):
        ResultStore(junk)
    with pytest.raises(UserError, match="no results database"):
        ResultStore(tmp_path / "none.sqlite", create=False)
    newer = tmp_path / "newer.sqlite"
    ResultStore(newer).close()
    with sqlite3.connect(newer) as conn:
        conn.execute("UPDATE meta SET value='99' WHERE key='schema_version'")
    with pytest.raises(UserError, match="schema version 99"):
        ResultStore(newer)


def test_a_damaged_database_is_refused_with_one_line(tmp_path: Path) -> None:
    import os

    from planharness.errors import UserError
    from planharness.results.store import ResultStore, check_database

    db = tmp_path / "results.sqlite"
    with ResultStore(db) as store:
        store.conn.execute("CREATE TABLE filler (x BLOB)")
        with store.conn:
            store.conn.executemany("INSERT INTO filler VALUES (?)",
                                   [(os.urandom(2000),) for _ in range(200)])
    check_database(db)  # a sound database passes
    size = db.stat().st_size
    with db.open("r+b") as fh:
        fh.seek(size // 2 - (size // 2) % 4096)
        fh.write(b"\xde\xad\xbe\xef" * 1024)
    with pytest.raises(UserError, match="damaged") as info:
        ResultStore(db, create=False)
    assert "\n" not in str(info.value)


def test_failures_extra_and_provenance_are_stored_and_resume_retries_the_machines_faults(
        tmp_path: Path) -> None:
    import json

    from planharness.suites.runspec import INFRA_FAILURES, RunRecord

    runs = expand(load_suite(SMOKE, load_registry()))[:4]
    with ResultStore(tmp_path / "r.sqlite") as store:
        store.set_plan(runs)
        classes = ["", "crash", "worker_died", "overloaded"]
        for spec, cls in zip(runs, classes, strict=True):
            record = RunRecord(run_key=spec.run_key, extra={"repaired_packs": 2.0},
                               provenance={"planharness": "9.9", "planners": {"global": "x 1"}})
            record.values["length"] = 1.0
            if cls:
                record.fail(cls, f"{cls}: because")
            store.put(spec, record, campaign=1)
        ok, crash, died, loaded = (r.run_key for r in runs)
        assert store.stored_keys() == {ok, crash, died, loaded}
        assert store.stored_keys(retry_classes=INFRA_FAILURES) == {ok, crash}
        assert store.stored_keys(keep_failed=False) == {ok}
        df = store.runs().set_index("run_key")
        assert df.loc[crash, "status_class"] == "crash" and df.loc[ok, "status_class"] == ""
        assert json.loads(df.loc[ok, "extra"]) == {"repaired_packs": 2.0}
        prov = store.run_provenance()
        assert prov["runs"].tolist() == [4]
        assert json.loads(prov["provenance"].iloc[0])["planharness"] == "9.9"
        # Stored again (a retried failure): the old values go with the old row.
        again = RunRecord(run_key=died)
        store.put(runs[2], again, campaign=2)
        assert "length" not in store.runs().set_index("run_key").loc[[died]].dropna(axis=1)


def test_an_older_database_gets_the_new_columns(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite"
    ResultStore(db).close()
    with sqlite3.connect(db) as conn:
        for name in ("status_class", "extra", "provenance"):
            conn.execute(f"ALTER TABLE runs DROP COLUMN {name}")
    with ResultStore(db) as store:
        names = {r[1] for r in store.conn.execute("PRAGMA table_info(runs)")}
    assert {"status_class", "extra", "provenance"} <= names


def test_an_older_database_gets_the_convergence_time_column(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite"
    ResultStore(db).close()
    with sqlite3.connect(db) as conn:
        conn.execute("ALTER TABLE convergence DROP COLUMN time_s")
        conn.execute("INSERT INTO convergence VALUES ('k', 0, 50, 3.0, 2.5)")
    with ResultStore(db) as store:
        rows = store.conn.execute("SELECT iteration, time_s FROM convergence").fetchall()
    assert rows == [(0, None)]  # the old row kept, its time unknown
