"""One suite run end to end (expand, executor, SQLite, no report): suites/smoke.toml with one
and with two worker processes, a fresh database each round. ``make bench`` gives the medians;
the -j 1 / -j 2 figure of the whole paper suite is in docs/suites.md."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import pytest

from planharness.plugins import load_registry
from planharness.runner.drive import run_suite
from planharness.suites.load import load_suite

SMOKE = Path(__file__).resolve().parents[2] / "suites" / "smoke.toml"


@pytest.mark.parametrize("workers", [1, 2])
def test_smoke_suite_run(benchmark: Any, tmp_path: Path, workers: int) -> None:
    registry = load_registry()
    suite = load_suite(SMOKE, registry)
    rounds = itertools.count()

    def once() -> Any:
        return run_suite(suite, registry, tmp_path / str(next(rounds)), workers=workers,
                         show_progress=False)

    summary = benchmark.pedantic(once, rounds=1 if benchmark.disabled else 3, iterations=1)
    assert summary.done == summary.planned and summary.failed == 0
    benchmark.extra_info["runs"] = summary.planned
