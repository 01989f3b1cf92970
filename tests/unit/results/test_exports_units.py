"""The pieces of the field's formats: OMPL log reading, IOH's improvement rows, names."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from planharness.errors import UserError
from planharness.results.ioh import dimension, improvements
from planharness.results.ompl_log import read_log
from planharness.results.plannerarena import STATUS_TO_OMPL, safe_name

LOG = """OMPL version 2.0.1
Experiment wall
1 experiment properties
optimum REAL = 12.5
Running on host
Starting at 2026-12-16 10:00:00
<<<|
setup text
|>>>
<<<|
|>>>
5 is the random seed
0.2 seconds per run
100 MB per run
2 runs per planner
0.5 seconds spent to collect the data
1 enum type
{enum}
1 planners
geometric_RRTstar
1 common properties
range = 2.5
3 properties for each run
solution length REAL
status ENUM
time REAL
2 runs
{run1}
{run2}
2 progress properties for each run
best cost REAL
time REAL
2 runs
14.0,0.05,;13.0,0.1,;
inf,0.05,;
.
""".format(enum="status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
                "Approximate solution|Exact solution|Crash",
           run1="13.0; 6; 0.2; ", run2="; 4; 0.2; ")  # a run's values each end in "; "


def test_reads_every_part_of_an_ompl_log(tmp_path: Path) -> None:
    path = tmp_path / "wall.log"
    path.write_text(LOG)
    exp = read_log(path)
    assert (exp.library, exp.version, exp.name, exp.host) == ("OMPL", "2.0.1", "wall", "host")
    assert exp.properties == {"optimum": 12.5} and exp.setup == "setup text"
    assert (exp.seed, exp.time_limit_s, exp.run_count) == ("5", 0.2, 2)
    assert exp.enums["status"][6] == "Exact solution"
    block = exp.planners[0]
    assert block.name == "geometric_RRTstar" and block.settings == {"range": "2.5"}
    assert block.runs == [{"solution_length": 13.0, "status": 6.0, "time": 0.2},
                          {"solution_length": None, "status": 4.0, "time": 0.2}]
    assert block.progress == [[{"best_cost": 14.0, "time": 0.05}, {"best_cost": 13.0, "time": 0.1}],
                              [{"best_cost": None, "time": 0.05}]]


def test_a_broken_log_names_its_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "broken.log"
    path.write_text(LOG.replace("13.0; 6; 0.2; ", "13.0; 6; "))
    with pytest.raises(UserError, match=r"broken.log:28: expected 3 values"):
        read_log(path)
    path.write_text("")
    with pytest.raises(UserError, match=r"broken.log:1: expected 'Experiment <name>'"):
        read_log(path)


def test_ioh_rows_are_the_improvements_from_evaluation_one() -> None:
    h = pd.DataFrame({"evaluations": [20, 40, 60, 80], "time_s": [0.1, 0.2, 0.3, 0.4],
                      "best_feasible_length": [np.nan, 15.0, 15.0, 12.0]})
    rows = improvements(h)
    np.testing.assert_array_equal(rows[:, 0], [1, 40, 80])
    np.testing.assert_array_equal(rows[:, 1], [np.inf, 15.0, 12.0])
    none = improvements(h.assign(best_feasible_length=np.nan))
    np.testing.assert_array_equal(none[:, 0], [1, 80])  # the start and the last row


def test_names_dimensions_and_statuses() -> None:
    assert safe_name("paper/static dense") == "paper_static_dense"
    assert dimension('{"global": {"config": {"waypoints": 4}}}') == 8
    assert dimension('{"global": {"config": {"connectivity": 8}}}') == 2
    assert STATUS_TO_OMPL["exact_solution"] == 6 and STATUS_TO_OMPL["timeout"] == 4
