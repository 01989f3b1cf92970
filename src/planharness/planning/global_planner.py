"""The global planner contract and its result.

A global planner is a class with three class attributes and one method::

    class MyPlanner:
        id = "my-planner"                    # registry id, lower-case kebab
        specs = PlannerSpecs(kind="global")  # capabilities
        Config = MyConfig                    # frozen dataclass; defaults = the original algorithm's

        def __init__(self, config: MyConfig) -> None: ...   # stores the config, nothing else
        def plan(self, query, budget, rng) -> PlanResult: ...

The harness builds a fresh planner per run, so ``plan`` may keep state on ``self``. It then checks
the returned path with the exact rule and applies the same post-processing to every planner
(:mod:`planharness.planning.solve`); a planner never prunes its own path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Protocol

import numpy as np

from planharness._typing import FloatArray, Path
from planharness.planning.budget import Budget
from planharness.planning.query import PlanningQuery
from planharness.planning.specs import PlannerSpecs
from planharness.planning.status import PlanStatus


@dataclass(frozen=True, slots=True)
class ConvergenceHistory:
    """Per-iteration progress of a planner (OMPL's ``best cost`` / ``iterations`` properties).

    Attributes
    ----------
    iteration : (t,) int
    evaluations : (t,) int
        Objective evaluations used so far.
    best_cost : (t,) float
        Best cost found so far (``inf`` until a candidate is scored).
    best_feasible_length : (t,) float
        Length of the best path known to be collision-free so far (``nan`` while none).
    time_s : (t,) float
        Wall time since the plan started, seconds, when the row was recorded (``nan`` where a
        planner does not say). A history built without it gets ``nan`` throughout, so planners
        written before it existed stay valid.
    """

    iteration: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    evaluations: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    best_cost: np.ndarray = field(default_factory=lambda: np.zeros(0))
    best_feasible_length: np.ndarray = field(default_factory=lambda: np.zeros(0))
    time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        n = len(np.asarray(self.iteration))
        if len(np.asarray(self.time_s)) == 0 and n:
            object.__setattr__(self, "time_s", np.full(n, np.nan))

    def __len__(self) -> int:
        return len(self.iteration)

    @classmethod
    def from_rows(cls, rows: Sequence[tuple[float, ...]]) -> ConvergenceHistory:
        """Rows of (iteration, evaluations, best cost, best feasible length[, time_s])."""
        if not rows:
            return cls()
        arr = np.asarray(rows, dtype=float)
        time_s = arr[:, 4] if arr.shape[1] > 4 else np.full(len(arr), np.nan)
        return cls(iteration=arr[:, 0].astype(np.int64), evaluations=arr[:, 1].astype(np.int64),
                   best_cost=arr[:, 2], best_feasible_length=arr[:, 3], time_s=time_s)


#: Who made a result's path: the planner's own search, or a harness step run inside plan()
#: (docs/results.md#who-made-the-path): a repaired path written back into the search and refined
#: there, or the repair of the final candidates.
PathSource = Literal["planner", "search-repair", "final-repair"]
PATH_SOURCES: tuple[str, ...] = ("planner", "search-repair", "final-repair")


@dataclass(frozen=True, slots=True)
class OwnResult:
    """What a planner's own search found, apart from any harness step inside ``plan()``.

    Attributes
    ----------
    path : (k, 2) float
        The shortest feasible path the search found without help; empty ``(0, 2)`` if none.
    first_evaluations : int
        Evaluations used when the search first found a feasible path on its own (-1: never).
    """

    path: Path = field(default_factory=lambda: np.zeros((0, 2)))
    first_evaluations: int = -1

    def __post_init__(self) -> None:
        path = np.array(self.path, dtype=float, copy=True).reshape(-1, 2)
        path.setflags(write=False)
        object.__setattr__(self, "path", path)


@dataclass(frozen=True, slots=True)
class PlanResult:
    """What a global planner returns.

    Attributes
    ----------
    status : PlanStatus
    path : (k, 2) float
        Nodes in metres, start first and goal last; empty ``(0, 2)`` when there is none.
    n_evaluations, n_iterations : int
        Work done, for budget checks and reports.
    history : ConvergenceHistory
    alternatives : tuple of (k, 2) float
        Other feasible candidates (e.g. the best of each pack). The harness post-processes each
        the same way as ``path`` and reports the shortest result; ``path`` stays the raw answer.
    message : str
        Why a run failed, or anything the planner wants a reader to know.
    extra : mapping of str to float
        Planner-specific figures (e.g. RRT* graph size), stored with the run.
    source : {"planner", "search-repair", "final-repair"}
        Who made ``path``. Anything but ``"planner"`` is a harness step the planner ran (the
        built-in metaheuristics' repair), and then ``own`` says what the search found alone.
    own : OwnResult, optional
        The search's own result when a harness step helped; ``None`` means ``path`` is the
        planner's own (the harness then takes the first feasible evaluation from ``history``).
    """

    status: PlanStatus
    path: Path = field(default_factory=lambda: np.zeros((0, 2)))
    n_evaluations: int = 0
    n_iterations: int = 0
    history: ConvergenceHistory = field(default_factory=ConvergenceHistory)
    alternatives: tuple[Path, ...] = ()
    message: str = ""
    extra: Mapping[str, float] = field(default_factory=dict)
    source: PathSource = "planner"
    own: OwnResult | None = None

    def __post_init__(self) -> None:
        path = np.array(self.path, dtype=float, copy=True).reshape(-1, 2)
        path.setflags(write=False)
        object.__setattr__(self, "path", path)
        alts = tuple(np.array(a, dtype=float, copy=True).reshape(-1, 2) for a in self.alternatives)
        for a in alts:
            a.setflags(write=False)
        object.__setattr__(self, "alternatives", alts)


class GlobalPlanner(Protocol):
    """The contract every global planner satisfies (no inheritance needed)."""

    id: ClassVar[str]
    specs: ClassVar[PlannerSpecs]
    Config: ClassVar[type[Any]]

    def __init__(self, config: Any) -> None: ...

    def plan(self, query: PlanningQuery, budget: Budget, rng: np.random.Generator) -> PlanResult:
        """Plan a path for ``query`` within ``budget``, drawing all randomness from ``rng``."""
        ...


def path_length(path: FloatArray) -> float:
    """Sum of Euclidean segment lengths of one path ``(k, 2)`` (docs/paper.md §4, Eq. (13))."""
    path = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(path) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
