"""planharness: compare mobile-robot path planners honestly and fast.

Plugin authors import :data:`hookimpl` from here (never build their own marker); the planner
contracts, value objects and references are re-exported below. See ``docs/`` and the README.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

import pluggy

try:
    __version__ = version("planharness")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

#: Marks a plugin's hook implementations: ``@planharness.hookimpl``.
hookimpl = pluggy.HookimplMarker("planharness")

from planharness.errors import UserError  # noqa: E402  (hookimpl must exist first)
from planharness.maps import OccupancyGrid, load_map  # noqa: E402
from planharness.planning import (  # noqa: E402
    Budget,
    Command,
    ConvergenceHistory,
    GlobalPlanner,
    LocalPlanner,
    Observation,
    PlannerSpecs,
    PlanningQuery,
    PlanResult,
    PlanStatus,
)

__all__ = [
    "Budget",
    "Command",
    "ConvergenceHistory",
    "GlobalPlanner",
    "LocalPlanner",
    "Observation",
    "OccupancyGrid",
    "PlanResult",
    "PlanStatus",
    "PlannerSpecs",
    "PlanningQuery",
    "UserError",
    "__version__",
    "hookimpl",
    "load_map",
]
