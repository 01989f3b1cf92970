"""planharness-mppi: the MPPI local planner (Williams et al. 2017) with Nav2-like critics."""
