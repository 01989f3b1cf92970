"""A worker's start-up (imports, plugins, compiled kernels, lazily imported scipy parts, the
clearance tree of its map) is paid once, before the first run's timer starts."""

from __future__ import annotations

import statistics
from pathlib import Path

from planharness.plugins import load_registry
from planharness.runner.isolation import Slot
from planharness.runner.run import run_one
from planharness.suites.expand import expand
from planharness.suites.load import load_suite

SUITE = """
[suite]
name = "warm"
seed = 1
repetitions = 12

[[scenario]]
id = "dense"
map = "paper/static-dense"
start = [0.5, 0.5]
goal = [19.5, 19.5]

[[planner]]
plugin = "gwo"
params = { n_pop = 10 }
budget = { max_iterations = 3 }

[report]
optimum = false
"""


def test_the_first_run_does_not_pay_for_the_workers_start_up(tmp_path: Path) -> None:
    path = tmp_path / "warm.toml"
    path.write_text(SUITE)
    specs = expand(load_suite(path, load_registry()))
    slot = Slot()
    try:
        slot.start()
        records = slot.call_many(run_one, [(s,) for s in specs])
    finally:
        slot.stop()
    assert slot.ready_info["warm_up_s"] > 0
    walls = [r.values["wall_s"] for r in records]
    median = statistics.median(walls[1:])
    # Before, the first run's timer held a fifth of a second of scipy imports (50-100 times a
    # run on this map); now it is a run like the others.
    assert walls[0] < 5 * median + 0.02, (walls[0], median)
