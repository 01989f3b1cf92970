"""An example planharness plugin: random-restart hill climbing as a global planner."""

from planharness_example.planner import HillClimbing, HillClimbingPlanner

__all__ = ["HillClimbing", "HillClimbingPlanner"]
