"""The ask/tell population-optimizer template (pymoo's ``Algorithm.next``).

Subclasses implement two pure-array methods over the whole population:

- ``_initialize(rng) -> X0 (n_pop, d)``
- ``_infill(t, rng) -> X (n_pop, d)``: the next population from the state, once per iteration;
- ``_advance(X, F)``: take the evaluated population in (greedy selection, leaders, ...).

:meth:`run` drives ask → evaluate (by the :class:`BoxProblem`, which counts) → tell until the
budget is spent, and records the convergence history. Randomness comes only from ``rng``.

**Packs.** The population can be split into ``packs`` independent sub-populations of equal size
(docs/global-planners.md: diversity is what makes path search feasible). The state is then viewed as
``(packs, m, d)`` and every leader (best, worst, alpha, ...) is per pack, so one array expression
still updates everyone; ``packs = 1`` is the original algorithm.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from planharness._typing import FloatArray
from planharness.optimize.problem import BoxProblem
from planharness.planning.budget import Budget


def pack_sizes(total: int, ratios: tuple[float, ...]) -> tuple[int, ...]:
    """Split ``total`` into integer parts in proportion to ``ratios`` (largest remainder).

    DBO's roles 6/6/7/11 per 30 beetles become 2/2/2/4 for a pack of 10. Every part with a
    positive ratio gets at least one member when ``total`` allows it.
    """
    weights = np.asarray(ratios, dtype=float)
    raw = weights / weights.sum() * total
    parts = np.floor(raw).astype(int)
    if total >= int((weights > 0).sum()):
        parts = np.where((weights > 0) & (parts == 0), 1, parts)
    while parts.sum() > total:
        parts[int(np.argmax(parts))] -= 1
    order = np.argsort(-(raw - np.floor(raw)), kind="stable")
    i = 0
    while parts.sum() < total:
        parts[order[i % len(order)]] += 1
        i += 1
    return tuple(int(p) for p in parts)


@dataclass(frozen=True, slots=True)
class OptimizeResult:
    """What :meth:`PopulationOptimizer.run` returns."""

    x_best: FloatArray
    f_best: float
    n_evaluations: int
    n_iterations: int
    #: rows of (iteration, evaluations so far, best F so far, seconds since ``started``); the
    #: time is ``nan`` when the optimizer's ``record_time`` is off
    history: list[tuple[int, int, float, float]] = field(default_factory=list)
    #: the best position of each pack, (packs, d)
    pack_best_x: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    pack_best_f: FloatArray = field(default_factory=lambda: np.zeros(0))


class PopulationOptimizer(ABC):
    """Base class: the loop for free; subclasses write the update equations."""

    #: The common state layout the default :meth:`best`, :meth:`inject` and :meth:`rescore`
    #: read: personal bests ``(packs, m, d)`` and their values ``(packs, m)``.
    X: FloatArray
    F: FloatArray
    #: Record each history row's wall time. On by default; off only to measure what recording
    #: costs (tests/benchmarks/bench_global.py), its rows' time then ``nan``.
    record_time: bool = True

    def __init__(self, n_pop: int, packs: int = 1) -> None:
        if n_pop < 2 or packs < 1 or n_pop % packs or n_pop // packs < 2:
            raise ValueError(f"n_pop ({n_pop}) must split into {packs} packs of at least 2")
        self.n_pop = n_pop
        self.packs = packs
        self.problem: BoxProblem | None = None
        self.max_iterations = 1

    # -- for subclasses -----------------------------------------------------------------------
    @property
    def m(self) -> int:
        """Members per pack."""
        return self.n_pop // self.packs

    def packed(self, X: FloatArray) -> FloatArray:
        """``(n_pop, ...) -> (packs, m, ...)``."""
        return X.reshape(self.packs, self.m, *X.shape[1:])

    def flat(self, X: FloatArray) -> FloatArray:
        return X.reshape(self.n_pop, *X.shape[2:])

    @property
    def lb(self) -> FloatArray:
        assert self.problem is not None
        return self.problem.lb

    @property
    def ub(self) -> FloatArray:
        assert self.problem is not None
        return self.problem.ub

    def _initialize(self, rng: np.random.Generator) -> FloatArray:
        """Uniform in the box; override for chaotic maps and the like."""
        return self.lb + rng.random((self.n_pop, self.lb.shape[0])) * (self.ub - self.lb)

    @abstractmethod
    def _setup_state(self, X: FloatArray, F: FloatArray) -> None:
        """Take the evaluated initial population."""

    @abstractmethod
    def _infill(self, t: int, rng: np.random.Generator) -> FloatArray:
        """The population to evaluate at iteration ``t`` (1-based), ``(n_pop, d)``, in bounds."""

    @abstractmethod
    def _advance(self, X: FloatArray, F: FloatArray) -> None:
        """Take the evaluated population of this iteration."""

    def best(self) -> tuple[FloatArray, FloatArray]:
        """Best position and value per pack: ``(packs, d)``, ``(packs,)``.

        The default reads the common layout of personal bests ``self.X (P, m, d)`` with values
        ``self.F (P, m)``; optimizers with other state override it.
        """
        i = np.argmin(self.F, axis=1)
        p = np.arange(self.packs)
        return self.X[p, i], self.F[p, i]

    def inject(self, pack: int, x: FloatArray, f: float) -> None:
        """Put an outside solution (a repaired path) into ``pack`` in place of its worst member.

        The default handles the common state layout: personal bests ``self.X (P, m, d)`` with
        values ``self.F (P, m)``; optimizers with other state override it.
        """
        worst = int(np.argmax(self.F[pack]))
        self.X[pack, worst] = x
        self.F[pack, worst] = f

    def rescore(self, problem: BoxProblem) -> None:
        """Score the optimizer's memory again after the objective changed (the ε-constraint's
        level): personal bests ``self.X (P, m, d)`` are re-evaluated through ``problem``, which
        counts the evaluations. Optimizers with other state override it."""
        self.F = self.packed(problem.evaluate(self.flat(self.X)))

    # -- ask / tell -----------------------------------------------------------------------------
    def setup(self, problem: BoxProblem, max_iterations: int) -> None:
        self.problem = problem
        self.max_iterations = max(1, max_iterations)
        self._t = 0

    def ask(self, rng: np.random.Generator) -> FloatArray:
        if self._t == 0:
            return self.problem.clip(self._initialize(rng))  # type: ignore[union-attr]
        return self.problem.clip(self._infill(self._t, rng))  # type: ignore[union-attr]

    def tell(self, X: FloatArray, F: FloatArray) -> None:
        if self._t == 0:
            self._setup_state(X, F)
        else:
            self._advance(X, F)
        self._t += 1

    # -- the loop -------------------------------------------------------------------------------
    def run(self, problem: BoxProblem, budget: Budget, rng: np.random.Generator,
            on_iteration: Callable[[int, int], None] | None = None,
            started: float | None = None) -> OptimizeResult:
        """Optimise until the budget is spent.

        ``budget.max_iterations`` counts update iterations after the initial population
        (the paper's T); ``max_evaluations`` counts rows evaluated, the initial ones included.
        Without an iteration limit, the schedule of time-dependent parameters assumes 100.
        ``started`` is the ``time.perf_counter()`` the history's times count from (the plan's
        start; default: this call's); the time budget always counts from this call.
        """
        t0 = time.perf_counter()
        zero = t0 if started is None else started
        self.setup(problem, budget.max_iterations or 100)
        history: list[tuple[int, int, float, float]] = []
        f_best = math.inf
        while True:
            X = self.ask(rng)
            if budget.max_evaluations is not None and \
                    problem.n_evaluations + len(X) > budget.max_evaluations and self._t > 0:
                break
            F = problem.evaluate(X)
            self.tell(X, F)
            f_best = min(f_best, float(F.min()))
            iteration = self._t - 1
            if on_iteration is not None:
                on_iteration(iteration, problem.n_evaluations)
            # One clock read per iteration serves the history and the budget check (after the
            # callback, whose harness steps may improve the best feasible path).
            now = time.perf_counter()
            history.append((iteration, problem.n_evaluations, f_best,
                            now - zero if self.record_time else math.nan))
            if budget.exhausted(iteration, problem.n_evaluations, now - t0):
                break
        bx, bf = self.best()
        i = int(np.argmin(bf))
        return OptimizeResult(x_best=bx[i].copy(), f_best=float(bf[i]),
                              n_evaluations=problem.n_evaluations, n_iterations=self._t - 1,
                              history=history, pack_best_x=bx.copy(), pack_best_f=bf.copy())
