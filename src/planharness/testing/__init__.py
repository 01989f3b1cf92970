"""For plugin authors: conformance checks and pytest fixtures (docs/plugins.md).

``check_global_planner`` / ``check_local_planner`` run every check on a planner class. The
pytest plugin :mod:`planharness.testing.plugin` (entry point ``pytest11``, loaded automatically
once planharness is installed) provides the fixtures ``planharness_grid``,
``planharness_query``, ``planharness_scenario``, ``planharness_registry`` and
``planharness_check``.
"""

from planharness.testing.checks import (
    GLOBAL_CHECKS,
    LOCAL_CHECKS,
    CheckSetup,
    PlannerCheckError,
    check_global_planner,
    check_local_planner,
    default_setup,
)

__all__ = [
    "GLOBAL_CHECKS",
    "LOCAL_CHECKS",
    "CheckSetup",
    "PlannerCheckError",
    "check_global_planner",
    "check_local_planner",
    "default_setup",
]
