"""A benchmark made with OMPL's own tools (``ompl.tools.Benchmark`` from the wheel's Python
bindings): RRT* and RRTConnect, 3 runs each, on a 10 x 10 square with a wall; writes the log
given as the only argument. Run in a subprocess by the import tests."""

from __future__ import annotations

import sys

from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot
from ompl import util as ou


def main(log: str) -> None:
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(5)
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0)
    bounds.setHigh(10)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: not (4 < s[0] < 6 and s[1] < 8))  # a wall to go round
    start, goal = space.allocState(), space.allocState()
    start[0], start[1], goal[0], goal[1] = 1.0, 1.0, 9.0, 1.0
    ss.setStartAndGoalStates(start, goal)
    si = ss.getSpaceInformation()
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    bench = ot.Benchmark(ss, "wall")
    bench.addPlanner(og.RRTstar(si))
    bench.addPlanner(og.RRTConnect(si))
    # 0.2 s per run, 100 MB, 3 runs, progress every 0.05 s, no console display or capture
    bench.benchmark(ot.Request(0.2, 100.0, 3, 0.05, False, False, True))
    bench.saveResultsToFile(log)


if __name__ == "__main__":
    main(sys.argv[1])
