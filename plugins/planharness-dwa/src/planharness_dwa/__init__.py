"""planharness plugin: DWA and IDWA local planners (issue 3/5)."""
