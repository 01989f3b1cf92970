"""The benchmark queries: the paper maps corner to corner, and one mid-file problem of each
32×32 MovingAI map (the .scen files are sorted by difficulty)."""

from __future__ import annotations

import numpy as np

from planharness.maps import load_map, read_scen
from planharness.maps.builtin import builtin_scen_path
from planharness.planning import PlanningQuery

MAPS = ("paper/static-dense", "paper/dynamic-sparse", "movingai/room-32-32-4",
        "movingai/maze-32-32-2", "movingai/random-32-32-10")


def benchmark_query(name: str) -> PlanningQuery:
    grid = load_map(name)
    if name.startswith("paper/"):
        return PlanningQuery(grid, np.array([0.5, 0.5]), np.array([19.5, 19.5]))
    problems = read_scen(builtin_scen_path(name))  # type: ignore[arg-type]
    p = problems[len(problems) // 2]
    return PlanningQuery(grid, p.start, p.goal)
