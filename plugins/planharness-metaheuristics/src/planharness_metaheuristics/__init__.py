"""planharness plugin: DBO, IDBO, SSA and GWO global planners (issue 2/5)."""
