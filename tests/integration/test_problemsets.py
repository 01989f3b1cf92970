"""A problem-set suite end to end: `harness run` stores the published optimum beside the exact
one, runs deterministic planners once, and reports per map and per bucket."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pandas as pd
import pytest

from planharness.cli import main
from planharness.maps.builtin import builtin_scen_path
from planharness.maps.loaders import read_scen

SUITE = """
[suite]
name = "ps"
seed = 3
repetitions = 3

[[scenario]]
scen = "movingai/room-32-32-4"
buckets = [0, 6, 12]
sample = 2

[[scenario]]
scen = "movingai/maze-32-32-2"
problems = [0, 100]

[[planner]]
plugin = "astar"

[[planner]]
plugin = "exact"

[[planner]]
plugin = "gwo"
params = { n_pop = 10 }
budget = { max_iterations = 3 }

[report]
reference = []
per_scenario = false
metrics = ["length", "length_ratio", "length_ratio_8c", "raw_length_ratio_8c"]
"""


@pytest.fixture(scope="module")
def out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("ps")
    (folder / "ps.toml").write_text(SUITE)
    assert main(["run", str(folder / "ps.toml"), "--out", str(folder / "out"), "-j", "1",
                 "--quiet"]) == 0
    return folder / "out"


def test_each_problem_keeps_its_published_optimum(out: Path) -> None:
    with sqlite3.connect(out / "results.sqlite") as conn:
        rows = conn.execute("SELECT scenario, optimum, optimum_8c, problem_set, bucket, problem "
                            "FROM scenarios").fetchall()
    files = {s: read_scen(builtin_scen_path(f"movingai/{s}"))  # type: ignore[arg-type]
             for s in ("room-32-32-4", "maze-32-32-2")}
    assert len(rows) == 8
    for sid, optimum, optimum_8c, problem_set, bucket, index in rows:
        published = files[problem_set][index]
        assert sid == f"{problem_set}/b{bucket}/{index}" and bucket == published.bucket
        assert optimum_8c == published.optimal_length
        assert optimum <= optimum_8c + 1e-9  # any-angle is never longer than 8-connected


def test_deterministic_planners_run_once_and_astar_matches_the_published_length(
        out: Path) -> None:
    runs = pd.read_csv(out / "tables" / "runs.csv")
    counts = runs.groupby("planner")["run_key"].count().to_dict()
    assert counts == {"astar": 8, "exact": 8, "gwo": 24}
    assert set(runs.loc[runs["planner"] != "gwo", "repetition"]) == {0}
    astar = runs[runs["planner"] == "astar"]
    # A*'s own path is MovingAI's 8-connected optimum, to the published digits
    assert astar["raw_length_ratio_8c"].to_numpy() == pytest.approx(1.0, abs=1e-6)
    assert (runs.loc[runs["planner"] == "exact", "length_ratio_8c"] <= 1 + 1e-9).all()
    with sqlite3.connect(out / "results.sqlite") as conn:
        (text,) = conn.execute("SELECT value FROM meta WHERE key='deterministic'").fetchone()
    assert json.loads(text) == ["astar", "exact"]


def test_the_report_has_per_map_and_per_bucket_tables(out: Path) -> None:
    md = (out / "report.md").read_text()
    assert "## Problem sets" in md and "### Per map" in md and "### Per bucket" in md
    assert "ran once per scenario, whatever the repetitions" in md and "astar, exact" in md
    assert "<details>" not in md  # per_scenario = false: no per-scenario blocks
    assert (out / "figures" / "problemset_by_bucket.png").is_file()
    by_map = pd.read_csv(out / "tables" / "problemset_by_map.csv")
    assert set(by_map["problem_set"]) == {"room-32-32-4", "maze-32-32-2"}
    room = by_map[(by_map["problem_set"] == "room-32-32-4")].set_index("planner")
    assert room.loc["astar", "runs"] == 6 and room.loc["gwo", "runs"] == 18
    assert room.loc["exact", "ratio"] == pytest.approx(1.0)
    assert room.loc["exact", "feasible"] == 1.0
    by_bucket = pd.read_csv(out / "tables" / "problemset_by_bucket.csv")
    assert set(by_bucket["bucket"]) >= {0, 6, 12}
