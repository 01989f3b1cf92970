"""Scenarios: a map, a start and goal, a robot, moving obstacles, the simulation settings."""

from planharness.scenarios.obstacles import MovingObstacle, ObstacleField
from planharness.scenarios.scenario import Scenario, builtin_scenario_names, load_scenario

__all__ = ["MovingObstacle", "ObstacleField", "Scenario", "builtin_scenario_names", "load_scenario"]
