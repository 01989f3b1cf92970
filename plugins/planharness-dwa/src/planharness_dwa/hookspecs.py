"""The hook planharness-dwa adds to planharness (through ``planharness_addhooks``)."""

from __future__ import annotations

import pluggy

hookspec = pluggy.HookspecMarker("planharness")


@hookspec
def planharness_register_critics() -> list[object]:
    """Return :class:`planharness_dwa.critics.Critic` objects: scoring terms DWA and IDWA can
    use by name (``extra_critics = { my_term = 0.1 }`` in a planner's parameters)."""
    return []
