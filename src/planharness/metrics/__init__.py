"""Metrics: named, unit-carrying measures of paths (and, later, of episodes)."""

from planharness.metrics.base import Metric
from planharness.metrics.path import PATH_METRICS, heading_change, min_clearance, turn_count
from planharness.planning.global_planner import path_length

__all__ = ["PATH_METRICS", "Metric", "heading_change", "min_clearance", "path_length", "turn_count"]
