"""Write a real, importable third-party plugin distribution (a ``.dist-info`` on a path).

``importlib.metadata`` finds it exactly as it finds a pip-installed package, in this process (on
``sys.path``) or in a subprocess (on ``PYTHONPATH``): no mock of the entry-point machinery.
"""

from __future__ import annotations

from pathlib import Path

PLANNER_MODULE = '''
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from planharness import hookimpl
from planharness.planning import PlannerSpecs, PlanResult, PlanStatus


@dataclass(frozen=True, slots=True)
class StraightConfig:
    detour: float = field(default=0.0, metadata={"doc": "sideways offset of a middle node"})


class Straight:
    """Third-party test planner: start, an optional offset middle node, goal."""

    id: ClassVar[str] = "{planner_id}"
    specs: ClassVar[PlannerSpecs] = PlannerSpecs(kind="global", stochastic=False)
    Config: ClassVar[type] = StraightConfig

    def __init__(self, config):
        self.config = config

    def plan(self, query, budget, rng):
        mid = (query.start + query.goal) / 2 + self.config.detour
        return PlanResult(PlanStatus.EXACT_SOLUTION, path=np.stack([query.start, mid, query.goal]),
                          n_evaluations=1, n_iterations=1)


@hookimpl
def planharness_register_planners():
    return [Straight]
'''


def write_dist(root: Path, dist: str, module: str, source: str, version: str = "0.1") -> Path:
    """Create ``root/<module>.py`` holding ``source`` and a ``<dist>-<version>.dist-info`` whose
    ``planharness`` entry point names it; return ``root``."""
    root.mkdir(parents=True, exist_ok=True)
    (root / f"{module}.py").write_text(source)
    info = root / f"{dist.replace('-', '_')}-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n")
    (info / "entry_points.txt").write_text(f"[planharness]\n{module} = {module}\n")
    return root


def write_plugin(root: Path, dist: str, module: str, planner_id: str, version: str = "0.1") -> Path:
    """A third-party distribution registering the test planner ``Straight`` as ``planner_id``."""
    return write_dist(root, dist, module, PLANNER_MODULE.replace("{planner_id}", planner_id), version)


FAULTY_MODULE = '''
import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from planharness import hookimpl
from planharness.planning import PlannerSpecs, PlanResult, PlanStatus


@dataclass(frozen=True, slots=True)
class FaultConfig:
    fault: str = "raise"   # raise | invalid | over-budget | hang | ok


class Faulty:
    """Third-party planner that misbehaves on purpose (tests of run isolation)."""

    id: ClassVar[str] = "faulty"
    specs: ClassVar[PlannerSpecs] = PlannerSpecs(kind="global", stochastic=False)
    Config: ClassVar[type] = FaultConfig

    def __init__(self, config):
        self.config = config

    def plan(self, query, budget, rng):
        fault = self.config.fault
        straight = np.stack([query.start, query.goal])
        if fault == "raise":
            raise RuntimeError("deliberate failure inside the planner")
        if fault == "invalid":   # claims a solution straight through the obstacles
            return PlanResult(PlanStatus.EXACT_SOLUTION, path=straight, n_iterations=1)
        if fault == "over-budget":
            return PlanResult(PlanStatus.TIMEOUT, n_iterations=10 * (budget.max_iterations or 1))
        if fault == "hang":
            time.sleep(60)
        return PlanResult(PlanStatus.TIMEOUT, n_iterations=1)


@hookimpl
def planharness_register_planners():
    return [Faulty]
'''


def write_faulty_plugin(root: Path) -> Path:
    """A third-party distribution registering the misbehaving planner ``faulty``."""
    return write_dist(root, "faulty-planners", "faulty_planners", FAULTY_MODULE)
