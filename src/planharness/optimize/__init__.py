"""Optimisation for global planning: a batched box problem, an ask/tell population template,
path encodings, path costs, and the planner that combines them (encoding × optimizer × cost).

The optimizer never sees a map (pymoo's Problem ⟂ Algorithm): it works on ``X (n_pop, d)`` in a
box and gets ``F (n_pop,)`` back. The encoding turns ``X`` into paths, the cost scores them.
"""

from planharness.optimize.optimizer import OptimizeResult, PopulationOptimizer, pack_sizes
from planharness.optimize.problem import BoxProblem

__all__ = ["BoxProblem", "OptimizeResult", "PopulationOptimizer", "pack_sizes"]
