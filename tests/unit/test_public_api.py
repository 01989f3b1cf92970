"""The public API cannot drift without notice (httpx's test_exported_members)."""

from __future__ import annotations

import planharness


def test_all_is_sorted_and_resolves() -> None:
    assert planharness.__all__ == sorted(planharness.__all__)
    for name in planharness.__all__:
        assert hasattr(planharness, name), name


def test_hookimpl_is_the_planharness_marker() -> None:
    assert planharness.hookimpl.project_name == "planharness"
