"""Planner interfaces: queries, budgets, statuses, results, and the harness's post-processing."""

from planharness.planning.budget import Budget
from planharness.planning.global_planner import ConvergenceHistory, GlobalPlanner, PlanResult
from planharness.planning.local_planner import Command, LocalPlanner, Observation
from planharness.planning.prune import prune_redundant_nodes
from planharness.planning.query import PlanningQuery
from planharness.planning.specs import PlannerSpecs
from planharness.planning.status import PlanStatus

__all__ = [
    "Budget",
    "Command",
    "ConvergenceHistory",
    "GlobalPlanner",
    "LocalPlanner",
    "Observation",
    "PlanResult",
    "PlanStatus",
    "PlannerSpecs",
    "PlanningQuery",
    "prune_redundant_nodes",
]
