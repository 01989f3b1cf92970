"""What a planner is and can do, as data (OMPL's ``PlannerSpecs``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

PlannerKind = Literal["global", "local"]


@dataclass(frozen=True, slots=True)
class PlannerSpecs:
    """Capabilities of a planner.

    Attributes
    ----------
    kind : {"global", "local"}
    optimizing : bool
        Tries to minimise path length (as opposed to returning any feasible path).
    anytime : bool
        Improves with more budget (RRT*, metaheuristics).
    exact : bool
        Returns the true optimum of its cost model (A*, the visibility-graph reference).
    stochastic : bool
        Uses its random generator; a deterministic planner (``stochastic=False``) gives the
        same path for any seed, so a suite runs it once per problem whatever its repetitions
        (docs/suites.md, "Deterministic planners").
    handles_dynamic : bool
        Local planners: uses moving obstacles' velocities.
    """

    kind: PlannerKind = "global"
    optimizing: bool = True
    anytime: bool = False
    exact: bool = False
    stochastic: bool = True
    handles_dynamic: bool = False

    @property
    def deterministic(self) -> bool:
        """The same result for every seed (``not stochastic``): one run per problem is enough."""
        return not self.stochastic
