"""Hooks of planharness-ompl, found through its ``planharness`` entry point.

A skeleton until its issue lands: it registers through the same hook path as any
third-party plugin; the planners it will provide are added to the list below:
OMPL RRT* and any OMPL geometric planner (issue 2/5).
"""

from __future__ import annotations

from typing import Any

from planharness import hookimpl


@hookimpl
def planharness_register_planners() -> list[type[Any]]:
    return []
