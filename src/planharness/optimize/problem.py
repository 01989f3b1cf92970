"""A box-bounded, batched objective whose evaluations are counted outside the algorithm."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from planharness._typing import FloatArray
from planharness.arrays import clip

Objective = Callable[[FloatArray], FloatArray]


@dataclass(slots=True)
class BoxProblem:
    """Minimise ``objective(X)`` over ``lb <= x <= ub``.

    Parameters
    ----------
    lb, ub : (d,) float
    objective : callable
        ``X (n, d) -> F (n,)``, batched over the population.

    Attributes
    ----------
    n_evaluations : int
        Rows evaluated so far; budgets read this counter, never the algorithm's own count.
    """

    lb: FloatArray
    ub: FloatArray
    objective: Objective
    n_evaluations: int = field(default=0)

    def __post_init__(self) -> None:
        self.lb = np.asarray(self.lb, dtype=float).reshape(-1)
        self.ub = np.asarray(self.ub, dtype=float).reshape(-1)
        if self.lb.shape != self.ub.shape or not (self.lb < self.ub).all():
            raise ValueError("lb and ub must have the same shape and lb < ub everywhere")

    @property
    def dim(self) -> int:
        return int(self.lb.shape[0])

    def evaluate(self, X: FloatArray) -> FloatArray:
        """``F (n,)`` for ``X (n, d)``; counts ``n`` evaluations."""
        X = np.asarray(X, dtype=float)
        F = np.asarray(self.objective(X), dtype=float).reshape(-1)
        if F.shape[0] != X.shape[0]:
            raise ValueError(f"objective returned {F.shape[0]} values for {X.shape[0]} rows")
        self.n_evaluations += X.shape[0]
        return F

    def clip(self, X: FloatArray) -> FloatArray:
        """``X`` clipped into the box."""
        return clip(X, self.lb, self.ub)
