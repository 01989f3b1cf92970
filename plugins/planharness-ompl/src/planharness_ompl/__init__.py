"""planharness plugin: OMPL RRT* and any OMPL geometric planner (issue 2/5)."""
