"""Documentation gates: every Reading and every hook is documented; the Quick start is two commands."""

from __future__ import annotations

import re
from pathlib import Path

from planharness import hookspecs
from planharness.plugins import load_registry
from planharness.readings import collect_readings

ROOT = Path(__file__).resolve().parents[2]


def test_every_reading_is_documented() -> None:
    text = (ROOT / "docs" / "readings.md").read_text()
    missing = [r.name for r in collect_readings(load_registry()) if f"`{r.name}`" not in text]
    assert not missing


def test_every_hook_is_documented() -> None:
    text = (ROOT / "docs" / "plugins.md").read_text()
    hooks = [n for n in dir(hookspecs) if n.startswith("planharness_")]
    assert hooks and all(f"`{h}(" in text for h in hooks)


def test_quick_start_is_exactly_make_run_and_make_test() -> None:
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"## Quick start\s+```sh\n(.*?)```", readme, re.S)
    assert block is not None
    assert block.group(1).split("\n")[:-1] == ["make run", "make test"]


def test_ci_runs_make_test() -> None:
    assert "make test" in (ROOT / ".ci" / "run").read_text()
