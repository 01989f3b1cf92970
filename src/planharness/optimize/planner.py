"""The global planner that combines a path encoding, a population optimizer and a path cost.

Every metaheuristic plugin (DBO, IDBO, SSA, GWO, a mealpy bridge, ...) subclasses
:class:`MetaheuristicPlanner` and only says how to build its optimizer, so all of them search
with the same encoding, cost, packs, archive and repair: compared on equal terms.

What the search does beyond the optimizer (GLOBAL-PLANNING.md), each a named option:

- ``pack_size``: independent packs of this size inside one vectorised population (diversity across
  corridors, at no extra evaluations);
- a **best-feasible archive** per pack, holding only paths the exact rule has verified (a best
  ranked by the sampled fitness is often a near-miss 0.1 mm inside an obstacle). Candidates with
  no sampled violation that beat their pack's verified best wait in a small pool, verified in one
  batched exact call every ``verify_every`` iterations and at the end (one call per iteration
  would cost more than the search);
- ``repair``: every ``repair_every`` iterations, each pack without a feasible path has its best
  candidate repaired with corner detours (:mod:`planharness.optimize.repair`); the repaired path,
  pruned to fit the encoding, replaces the pack's worst member so the pack can refine inside a
  feasible corridor. If nothing is feasible at the end, the best candidates are repaired once more.

The result's path is the shortest archived path; the other packs' archived paths are returned as
``alternatives``, which the harness post-processes the same way and may choose instead.
"""

from __future__ import annotations

import dataclasses
import typing
from abc import abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

import numpy as np

from planharness._typing import FloatArray
from planharness.maps.collision import paths_free
from planharness.optimize.costs import PenalizedLength
from planharness.optimize.encoding import EncodingName, WaypointEncoding
from planharness.optimize.optimizer import PopulationOptimizer
from planharness.optimize.problem import BoxProblem
from planharness.optimize.repair import corner_detour
from planharness.planning.budget import Budget
from planharness.planning.global_planner import ConvergenceHistory, PlanResult
from planharness.planning.prune import prune_redundant_nodes
from planharness.planning.query import PlanningQuery
from planharness.planning.specs import PlannerSpecs
from planharness.planning.status import PlanStatus


@dataclass(frozen=True)
class SearchOptions:
    """Path-search options shared by every metaheuristic planner (flattened into each Config)."""

    waypoints: int = field(default=6, metadata={"doc": "free waypoints K between start and goal"})
    pack_size: int = field(default=5, metadata={
        "doc": "members per independent pack (n_pop / pack_size packs; must divide n_pop)"})
    encoding: EncodingName = field(default="sorted", metadata={
        "doc": "waypoint encoding: sorted (along start-goal), free, or grid (SPEC §1 centroids)"})
    penalty: float = field(default=100.0, metadata={
        "doc": "cost per metre of path inside obstacles",
        "reading": "SPEC §4: infeasible paths score length + penalty·(length inside occupied "
                   "cells) + a step larger than any path, so any feasible path beats any "
                   "infeasible one; feasibility is reported separately"})
    sample_step: float = field(default=0.5, metadata={
        "doc": "cells between violation samples (search fitness; the exact rule decides the archive)"})
    verify_every: int = field(default=10, metadata={
        "doc": "iterations between batched exact checks of the archive's candidate pool"})
    repair: Literal["corner-detour", "none"] = field(default="corner-detour", metadata={
        "doc": "repair of the best candidate of a pack that has no feasible path"})
    repair_every: int = field(default=25, metadata={
        "doc": "iterations between repairs of infeasible packs during the search; a repaired path "
               "is written back into its pack (0: repair only at the end)"})

    @staticmethod
    def check(config: Any) -> None:
        if config.waypoints < 1:
            raise ValueError(f"waypoints must be >= 1, got {config.waypoints}")
        if config.pack_size < 4 or config.n_pop % config.pack_size:
            raise ValueError(f"pack_size ({config.pack_size}) must be >= 4 and divide n_pop "
                             f"({config.n_pop})")
        if config.penalty <= 0 or config.sample_step <= 0:
            raise ValueError("penalty and sample_step must be > 0")
        if config.verify_every < 1:
            raise ValueError(f"verify_every must be >= 1, got {config.verify_every}")
        if config.repair_every < 0:
            raise ValueError(f"repair_every must be >= 0, got {config.repair_every}")


def planner_config(algorithm_config: type[Any], name: str, module: str) -> type[Any]:
    """A frozen dataclass with the algorithm's fields followed by :class:`SearchOptions`.

    Assign the result to ``name`` in ``module`` (pass ``__name__``): pickle finds the class by
    that name, and runs are pickled to reach worker processes.
    """
    hints = typing.get_type_hints(SearchOptions)  # real types, not postponed strings
    extra = [(f.name, hints[f.name], field(default=f.default, metadata=f.metadata))
             for f in dataclasses.fields(SearchOptions)]

    def post_init(self: Any) -> None:
        algorithm_config.__post_init__(self)
        SearchOptions.check(self)

    cls = dataclasses.make_dataclass(name, extra, bases=(algorithm_config,), frozen=True,
                                     namespace={"__post_init__": post_init,
                                                "__module__": module})
    cls.__doc__ = (algorithm_config.__doc__ or "") + "\n\nPlus the path-search options."
    return cls


class _Archive:
    """Best exact-feasible path per pack, fed from a pool of unverified candidates."""

    #: candidates kept per pack between verifications (the shortest ones)
    POOL = 8

    def __init__(self, grid: Any, packs: int) -> None:
        self.grid = grid
        self.length = np.full(packs, np.inf)
        self.paths: list[FloatArray | None] = [None] * packs
        self.pool: list[tuple[int, float, FloatArray]] = []
        self.segment_tests = 0

    def propose(self, pack: np.ndarray, paths: np.ndarray, lengths: np.ndarray) -> None:
        better = lengths < self.length[pack]
        for p, length, path in zip(pack[better].tolist(), lengths[better].tolist(),
                                   paths[better], strict=True):
            self.pool.append((p, length, path.copy()))
        if len(self.pool) > self.POOL * len(self.length):
            self.pool.sort(key=lambda c: c[1])
            kept: dict[int, int] = {}
            pool = []
            for c in self.pool:
                if kept.get(c[0], 0) < self.POOL:
                    kept[c[0]] = kept.get(c[0], 0) + 1
                    pool.append(c)
            self.pool = pool

    def verify(self) -> None:
        """One batched exact check of the pool; the shortest feasible candidate per pack wins."""
        if not self.pool:
            return
        paths = np.stack([c[2] for c in self.pool])
        ok = paths_free(self.grid, paths, check_nodes=False)
        self.segment_tests += paths.shape[0] * (paths.shape[1] - 1)
        for (p, length, path), good in zip(self.pool, ok.tolist(), strict=True):
            if good and length < self.length[p]:
                self.length[p] = length
                self.paths[p] = path
        self.pool = []

    def best(self) -> float:
        return float(self.length.min())


class MetaheuristicPlanner:
    """Base class of the metaheuristic global planners: subclasses build the optimizer."""

    id: ClassVar[str]
    specs: ClassVar[PlannerSpecs] = PlannerSpecs(kind="global", anytime=True)
    Config: ClassVar[type[Any]]
    #: Used when a run gives no budget at all: the paper's T = 100 iterations.
    default_budget: ClassVar[Budget] = Budget(max_iterations=100)

    def __init__(self, config: Any = None) -> None:
        self.config = self.Config() if config is None else config

    @abstractmethod
    def make_optimizer(self, packs: int) -> PopulationOptimizer:
        """The optimizer for this run (fresh per plan)."""

    def plan(self, query: PlanningQuery, budget: Budget, rng: np.random.Generator) -> PlanResult:
        c = self.config
        budget = self.default_budget if budget.unlimited else budget
        grid = query.grid
        enc = WaypointEncoding(grid, query.start, query.goal, c.waypoints, c.encoding)
        x0, x1, y0, y1 = grid.extent
        step = 2.0 * (c.waypoints + 1) * float(np.hypot(x1 - x0, y1 - y0))
        cost = PenalizedLength(grid, c.penalty, step, c.sample_step)
        packs = c.n_pop // c.pack_size
        optimizer = self.make_optimizer(packs)
        m = optimizer.m
        archive = _Archive(grid, packs)
        best_any: dict[str, Any] = {"F": np.inf, "path": None}

        pack_of = np.arange(c.n_pop) // m

        def objective(X: FloatArray) -> FloatArray:
            paths = enc.decode(X)
            F, length, violation = cost(paths)
            pack = pack_of[: len(X)]
            # Candidates: clean under the sampled measure and shorter than their pack's best.
            better = (violation == 0) & (length < archive.length[pack])
            if better.any():
                archive.propose(pack[better], paths[better], length[better])
            i = int(np.argmin(F))
            if F[i] < best_any["F"]:
                best_any.update(F=float(F[i]), path=paths[i].copy())
            return F

        repair_stats = {"tests": 0, "repaired": 0}

        def repair_packs(which: np.ndarray, write_back: bool, search: bool = False) -> None:
            best_x, _ = optimizer.best()
            for p in which.tolist():
                if search and np.isfinite(archive.best()):
                    break  # the costly search stops at its first success
                candidate = enc.decode(best_x[p][None])[0]
                fixed, tests = corner_detour(grid, candidate, search=search)
                repair_stats["tests"] += tests
                if fixed is None:
                    continue
                fixed, tests = prune_redundant_nodes(grid, fixed)
                repair_stats["tests"] += tests
                length = float(np.linalg.norm(np.diff(fixed, axis=0), axis=1).sum())
                repair_stats["repaired"] += 1
                if length < archive.length[p]:
                    archive.length[p], archive.paths[p] = length, fixed
                if write_back and len(fixed) - 2 <= c.waypoints:
                    optimizer.inject(p, enc.encode(fixed), length)

        def on_iteration(iteration: int, evaluations: int) -> None:
            if iteration % c.verify_every == 0:
                archive.verify()
            if (c.repair != "none" and c.repair_every and iteration
                    and iteration % c.repair_every == 0 and iteration < budget_iterations):
                archive.verify()
                repair_packs(np.flatnonzero(~np.isfinite(archive.length)), write_back=True)
            feasible_history.append(archive.best())

        problem = BoxProblem(*enc.bounds(), objective)
        feasible_history: list[float] = []
        budget_iterations = budget.max_iterations or 10**9
        result = optimizer.run(problem, budget, rng, on_iteration=on_iteration)
        archive.verify()
        if feasible_history:
            feasible_history[-1] = archive.best()
        if c.repair != "none" and not np.isfinite(archive.best()):
            # The last attempt: the greedy detour, then with the corner search (mazes).
            repair_packs(np.argsort(result.pack_best_f), write_back=False)
            if not np.isfinite(archive.best()):
                repair_packs(np.argsort(result.pack_best_f), write_back=False, search=True)
        repaired, repair_tests = repair_stats["repaired"], repair_stats["tests"]
        rows = [(it, ev, f, fl if np.isfinite(fl) else np.nan)
                for (it, ev, f), fl in zip(result.history, feasible_history, strict=True)]
        history = ConvergenceHistory.from_rows(rows)
        extra = {"exact_segment_tests": float(archive.segment_tests),
                 "repair_segment_tests": float(repair_tests), "repaired_packs": float(repaired),
                 "feasible_packs": float(sum(p is not None for p in archive.paths))}
        order = np.argsort(archive.length)
        found = [archive.paths[i] for i in order if archive.paths[i] is not None]
        if not found:
            return PlanResult(PlanStatus.APPROXIMATE_SOLUTION, path=best_any["path"],
                              n_evaluations=result.n_evaluations, n_iterations=result.n_iterations,
                              history=history, message="no collision-free path found", extra=extra)
        return PlanResult(PlanStatus.EXACT_SOLUTION, path=found[0],
                          alternatives=tuple(found[1:]), n_evaluations=result.n_evaluations,
                          n_iterations=result.n_iterations, history=history, extra=extra)
