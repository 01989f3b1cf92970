"""Run keys: stable across processes, and changed by anything that changes a result."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from planharness.plugins import load_registry
from planharness.suites.expand import expand
from planharness.suites.load import load_suite

SMOKE = Path(__file__).resolve().parents[3] / "suites" / "smoke.toml"

KEYS = ("from planharness.plugins import load_registry; from planharness.suites.load import "
        "load_suite; from planharness.suites.expand import expand; "
        f"print(' '.join(r.run_key for r in expand(load_suite({str(SMOKE)!r}, load_registry()))))")


def keys(text: str, tmp_path: Path) -> list[str]:
    p = tmp_path / "s.toml"
    p.write_text(text)
    return [r.run_key for r in expand(load_suite(p, load_registry()))]


def test_keys_are_the_same_in_another_process(tmp_path: Path) -> None:
    here = [r.run_key for r in expand(load_suite(SMOKE, load_registry()))]
    there = subprocess.run([sys.executable, "-c", KEYS], capture_output=True, text=True,
                           check=True, env={"PYTHONHASHSEED": "123"}).stdout.split()
    assert here == there and len(set(here)) == len(here) == 11  # astar runs once


def test_keys_change_with_seed_params_budget_and_scenario(tmp_path: Path) -> None:
    text = SMOKE.read_text()
    base = keys(text, tmp_path)
    assert keys(text.replace("seed = 7", "seed = 8"), tmp_path)[0] != base[0]
    params = keys(text.replace("params = { n_pop = 20 }", "params = { n_pop = 30 }", 1), tmp_path)
    assert params[0] != base[0] and params[2] == base[2]  # only idbo-small's runs change
    budget = keys(text.replace("max_iterations = 15", "max_iterations = 16", 1), tmp_path)
    assert budget[0] != base[0]
    moved = keys(text.replace("goal = [19.5, 19.5]", "goal = [18.5, 19.5]"), tmp_path)
    assert moved[0] != base[0]
    # Adding a planner adds runs without changing anyone else's key; exact is deterministic,
    # so it runs once whatever the suite's 2 repetitions.
    more = keys(text + '\n[[planner]]\nplugin = "exact"\nscenarios = ["dense"]\n', tmp_path)
    assert set(base) < set(more) and len(more) == len(base) + 1
