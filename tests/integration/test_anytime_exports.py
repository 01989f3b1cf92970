"""The field's own tools: OMPL benchmark logs for Planner Arena (export), OMPL logs in (import).

Real runs (a small suite through ``harness run``), the real ``ompl_benchmark_statistics`` from
the installed ompl wheel, and logs written by OMPL's own ``ompl.tools.Benchmark``.
"""

from __future__ import annotations

import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from planharness.results.ompl_log import read_log
from planharness.results.plannerarena import STATUS_TO_OMPL
from planharness.results.store import ResultStore

BIN = Path(sys.executable).parent
HARNESS = str(BIN / "harness")
HERE = Path(__file__).resolve().parent
SUITE = HERE / "anytime.toml"


def harness(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([HARNESS, *args], capture_output=True, text=True, check=False,
                          timeout=600)


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("anytime")
    proc = harness("run", str(SUITE), "--out", str(out), "-j", "2", "--quiet", "--no-report")
    assert proc.returncode == 0, proc.stderr
    return out


@pytest.fixture(scope="module")
def arena(results: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("arena")
    proc = harness("export", str(results), "--format", "plannerarena", "--to", str(d))
    assert proc.returncode == 0, proc.stderr
    # Exactly the command docs/results.md gives, the script from the installed ompl wheel.
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}"}
    proc = subprocess.run(f"ompl_benchmark_statistics {d.name}/*.log -d {d.name}/arena.db",
                          shell=True, cwd=d.parent, env=env, capture_output=True, text=True,
                          check=False, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return d


def _stored(results: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    with ResultStore(results / "results.sqlite", create=False) as store:
        return store.runs(), store.convergence()


def test_one_log_per_scenario_with_every_planner(results: Path, arena: Path) -> None:
    assert sorted(p.name for p in arena.glob("*.log")) == ["dense.log", "sparse.log"]
    exp = read_log(arena / "dense.log")
    assert exp.name == "dense" and exp.properties["optimum"] is not None
    assert [b.name for b in exp.planners] == ["astar", "gwo-small", "idbo-small", "rrtstar"]
    idbo = exp.planners[2]
    assert idbo.settings["plugin"] == '"idbo"' and idbo.settings["n_pop"] == "20"
    assert idbo.settings["budget.max_iterations"] == "30"


def test_the_arena_database_holds_every_run_as_stored(results: Path, arena: Path) -> None:
    runs, conv = _stored(results)
    with sqlite3.connect(arena / "arena.db") as conn:
        db = pd.read_sql_query(
            "SELECT e.name AS experiment, p.name AS planner, r.* FROM runs r "
            "JOIN experiments e ON e.id = r.experimentid JOIN plannerConfigs p "
            "ON p.id = r.plannerid", conn)
        progress = pd.read_sql_query("SELECT * FROM progress", conn)
        enum = conn.execute("SELECT description FROM enums WHERE name = 'status' "
                            "ORDER BY value").fetchall()
    assert enum[6] == ("Exact solution",)
    # Runs per planner and experiment.
    counts = db.groupby(["experiment", "planner"]).size()
    expected = runs.groupby(["scenario", "planner"]).size()
    assert counts.to_dict() == expected.to_dict()
    merged = runs.merge(db, on="run_key", suffixes=("", "_arena"))
    assert len(merged) == len(runs) == 2 * (3 * 3 + 1)  # A* is deterministic: one run each
    # Statuses: OMPL's enum, planharness's own value and the run's ok/failed.
    assert (merged["status_arena"] == merged["plan_status"].map(STATUS_TO_OMPL)).all()
    assert (merged["plan_status_arena"] == merged["plan_status"]).all()
    assert (merged["run_status"] == merged["status"]).all()
    assert (merged["solved"] == merged["feasible"]).all()
    # Lengths and times to 1e-9 (NULL where planharness has none).
    for arena_col, col in (("solution_length", "raw_length"),
                           ("simplified_solution_length", "length"),
                           ("time", "planning_time_s"), ("simplification_time", "postprocess_s")):
        a, b = merged[arena_col].to_numpy(float), merged[col].to_numpy(float)
        assert (np.isnan(a) == np.isnan(b)).all(), col
        np.testing.assert_allclose(a[~np.isnan(a)], b[~np.isnan(b)], rtol=0, atol=1e-9)
    # Progress over time: one sample per convergence row.
    assert len(progress) == int(conv["time_s"].notna().sum())
    assert set(progress.columns) >= {"time", "best_cost", "best_feasible_length",
                                     "evaluations", "iterations"}


def test_import_gives_back_the_same_runs_statuses_and_lengths(results: Path, arena: Path,
                                                               tmp_path: Path) -> None:
    out = tmp_path / "back"
    proc = harness("import", "ompl", *map(str, sorted(arena.glob("*.log"))), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    runs, conv = _stored(results)
    back, back_conv = _stored(out)
    a = runs.set_index("run_key").sort_index()
    b = back.set_index("run_key").sort_index()
    assert list(a.index) == list(b.index)
    for col in ("scenario", "planner", "repetition", "status", "plan_status", "path_source"):
        assert (a[col].fillna("") == b[col].fillna("")).all(), col
    for col in ("length", "raw_length", "feasible", "planning_time_s", "evaluations",
                "iterations", "length_ratio", "own_length"):
        x, y = a[col].to_numpy(float), b[col].to_numpy(float)
        assert (np.isnan(x) == np.isnan(y)).all(), col
        np.testing.assert_allclose(x[~np.isnan(x)], y[~np.isnan(y)], rtol=0, atol=1e-9)
    keep = conv["time_s"].notna()
    cols = ["run_key", "iteration", "evaluations", "best_cost", "best_feasible_length", "time_s"]
    c1 = conv.loc[keep, cols].sort_values(["run_key", "iteration"]).reset_index(drop=True)
    c2 = back_conv[cols].sort_values(["run_key", "iteration"]).reset_index(drop=True)
    pd.testing.assert_frame_equal(c1, c2, check_dtype=False, atol=1e-9, rtol=0)
    # planharness's reports run on it.
    proc = harness("report", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "rrtstar" in (out / "report.md").read_text()


@pytest.fixture(scope="module")
def native_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    log = tmp_path_factory.mktemp("native") / "wall.log"
    proc = subprocess.run([sys.executable, str(HERE / "ompl_benchmark.py"), str(log)],
                          capture_output=True, text=True, check=False, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return log


def test_a_log_from_ompls_own_benchmark_imports_and_reports(native_log: Path,
                                                            tmp_path: Path) -> None:
    from ompl.tools import readBenchmarkLog

    out = tmp_path / "native"
    proc = harness("import", "ompl", str(native_log), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    runs, conv = _stored(out)
    # OMPL's own reader of the same log, for the values.
    ref = tmp_path / "ref.db"
    readBenchmarkLog(str(ref), [str(native_log)], False)
    with sqlite3.connect(ref) as conn:
        db = pd.read_sql_query("SELECT p.name AS planner, r.* FROM runs r JOIN plannerConfigs p "
                               "ON p.id = r.plannerid ORDER BY r.id", conn)
        n_progress = conn.execute("SELECT COUNT(*) FROM progress").fetchone()[0]
    assert sorted(runs["planner"].unique()) == ["geometric_RRTConnect", "geometric_RRTstar"]
    assert runs.groupby("planner").size().to_dict() == db.groupby("planner").size().to_dict()
    statuses = {6: "exact_solution", 5: "approximate_solution", 4: "timeout"}
    assert sorted(runs["plan_status"]) == sorted(db["status"].map(statuses))
    mine = runs.sort_values(["planner", "repetition"])
    theirs = db.assign(rep=db.groupby("planner").cumcount()).sort_values(["planner", "rep"])
    np.testing.assert_allclose(mine["raw_length"], theirs["solution_length"], atol=1e-9, rtol=0)
    np.testing.assert_allclose(mine["length"], theirs["simplified_solution_length"], atol=1e-9,
                               rtol=0)
    np.testing.assert_allclose(mine["planning_time_s"], theirs["time"], atol=1e-9, rtol=0)
    assert len(conv) == n_progress and conv["time_s"].notna().all()
    proc = harness("report", str(out))
    assert proc.returncode == 0, proc.stderr


def test_bad_logs_and_an_existing_database_are_one_line_errors(results: Path,
                                                               tmp_path: Path) -> None:
    bad = tmp_path / "bad.log"
    bad.write_text("OMPL version 2.0\nExperiment x\n0 experiment properties\nnonsense\n")
    proc = harness("import", "ompl", str(bad), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert f"{bad}:4: expected 'Running on <host>'" in proc.stderr
    assert not (tmp_path / "o" / "results.sqlite").exists()
    proc = harness("import", "ompl", str(tmp_path / "missing.log"), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and "missing.log: no such OMPL log file" in proc.stderr
    before = (results / "results.sqlite").stat().st_size
    proc = harness("import", "ompl", str(bad), "--out", str(results))
    assert proc.returncode == 2 and "already there" in proc.stderr
    assert (results / "results.sqlite").stat().st_size == before


def test_iohinspector_loads_the_ioh_export_and_agrees_with_planharness(results: Path,
                                                                       tmp_path: Path) -> None:
    import iohinspector

    from planharness.analysis.anytime import fixed_budget, runtime_table

    d = tmp_path / "ioh"
    proc = harness("export", str(results), "--format", "ioh", "--to", str(d))
    assert proc.returncode == 0, proc.stderr
    manager = iohinspector.DataManager()
    manager.add_folder(str(d))
    data = manager.load(monotonic=False, include_meta_data=True).to_pandas()
    runs, conv = _stored(results)
    overview = manager.overview.to_pandas()
    # One function per scenario, the dimension the encoding's (2 K = 8; 2 for RRT* and A*).
    assert sorted(overview["function_name"].unique()) == ["dense", "sparse"]
    dims = overview.groupby("algorithm_name")["dimension"].first().to_dict()
    assert dims == {"astar": 2, "gwo-small": 8, "idbo-small": 8, "rrtstar": 2}
    assert len(overview) == len(runs)
    with ResultStore(results / "results.sqlite", create=False) as store:
        optima = store.scenarios().set_index("scenario")["optimum"].to_dict()
    f_opt = overview.loc[overview["function_name"] == "sparse", "f_opt"].iloc[0]
    assert f_opt == optima["sparse"]
    # Fixed target: RRT* on sparse, its first run, target (1 + 0.05) f_opt, from the loaded rows.
    one = data[(data["algorithm_name"] == "rrtstar") & (data["function_name"] == "sparse")]
    first = one[one["run_id"] == one["run_id"].min()]
    target = 1.05 * f_opt
    reached = first[first["raw_y"] <= target]
    assert len(reached), "the test's run should reach the target"
    theirs_rt = float(reached["evaluations"].min())
    rt = runtime_table(runs, conv, optima)
    mine = rt[(rt["planner"] == "rrtstar") & (rt["scenario"] == "sparse")
              & (rt["repetition"] == 0) & (rt["epsilon"] == 0.05)]
    assert abs(float(mine["rt_evaluations"].iloc[0]) - theirs_rt) <= 1e-9
    # Fixed budget: GWO on sparse at 500 evaluations, median over runs of best / f_opt.
    g = data[(data["algorithm_name"] == "gwo-small") & (data["function_name"] == "sparse")]
    within = g[g["evaluations"] <= 500].groupby("run_id")["raw_y"].min()
    values = np.sort((within / f_opt).to_numpy())
    theirs_fb = float(values[(len(values) - 1) // 2])  # the median of 3 (an order statistic)
    fb = fixed_budget(runs, conv, optima, np.array([500.0]))
    mine_fb = float(fb[(fb["planner"] == "gwo-small") & (fb["scenario"] == "sparse")]["median"]
                    .iloc[0])
    assert np.isfinite(mine_fb) and abs(mine_fb - theirs_fb) <= 1e-9


def test_the_report_has_the_anytime_section(results: Path) -> None:
    from planharness.analysis.anytime import ert_table, runtime_table

    proc = harness("report", str(results))
    assert proc.returncode == 0, proc.stderr
    text = (results / "report.md").read_text()
    assert "## Anytime: fixed targets and fixed budgets" in text
    for name in ("anytime_runtime_ecdf", "anytime_fixed_budget_evaluations",
                 "anytime_fixed_budget_seconds", "anytime_profiles"):
        assert (results / "figures" / f"{name}.png").stat().st_size > 0
    table = pd.read_csv(results / "tables" / "anytime_ert.csv")
    runs, conv = _stored(results)
    with ResultStore(results / "results.sqlite", create=False) as store:
        optima = store.scenarios().set_index("scenario")["optimum"].to_dict()
    again = ert_table(runtime_table(runs, conv, optima))
    assert len(table) == 2 * 4 * 7
    np.testing.assert_allclose(table["ert_evaluations"], again["ert_evaluations"], rtol=1e-12)
    # A* on sparse: its one row reaches (1 + 0.2) L* at its own expansions.
    row = table[(table["planner"] == "astar") & (table["scenario"] == "sparse")
                & (table["epsilon"] == 0.2)].iloc[0]
    assert row["successes"] == row["runs"] == 1 and row["ert_evaluations"] == 132
