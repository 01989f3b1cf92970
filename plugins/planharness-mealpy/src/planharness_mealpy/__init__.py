"""planharness-mealpy: any optimizer of the mealpy package as a global planner."""

from planharness_mealpy.bridge import MealpyConfig, MealpyOptimizer, MealpyPlanner, resolve

__all__ = ["MealpyConfig", "MealpyOptimizer", "MealpyPlanner", "resolve"]
