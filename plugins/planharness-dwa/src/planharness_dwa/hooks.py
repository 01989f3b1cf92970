"""Hook implementations of planharness-dwa, found through its ``planharness`` entry point.

A skeleton until its issue lands: it registers through the same hook path as any third-party
plugin, and the planners it will provide (DWA and IDWA local planners (issue 3/5)) are added to the list below.
"""

from __future__ import annotations

from typing import Any

from planharness import hookimpl


@hookimpl
def planharness_register_planners() -> list[type[Any]]:
    return []
