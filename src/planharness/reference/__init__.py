"""Exact references in core: 8-connected A* (MovingAI rules) and the any-angle optimum."""

from planharness.reference.astar import AStar, AStarConfig, astar_cells
from planharness.reference.exact import Exact, ExactConfig, shortest_path, visibility_graph

__all__ = [
    "AStar",
    "AStarConfig",
    "Exact",
    "ExactConfig",
    "astar_cells",
    "shortest_path",
    "visibility_graph",
]
