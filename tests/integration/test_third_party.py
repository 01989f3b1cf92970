"""Third-party plugins as users install them: the example package builds a wheel whose entry
point registers it, and the example and the mealpy bridge appear in ``harness list`` (both are
pip-installed into the environment by ``make setup``, the way a user installs a plugin)."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

HARNESS = str(Path(sys.executable).with_name("harness"))
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "planharness-example-planner"


def test_the_example_builds_a_wheel_with_its_entry_point(tmp_path: Path) -> None:
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps",
                    "-w", str(tmp_path), str(EXAMPLE)], check=True,
                   capture_output=True, timeout=300)
    wheel = next(tmp_path.glob("planharness_example_planner-*.whl"))
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        entry = next(n for n in names if n.endswith("entry_points.txt"))
        text = z.read(entry).decode()
    assert "[planharness]" in text and "example = planharness_example.hooks" in text
    assert "planharness_example/planner.py" in names


def test_example_and_mealpy_bridge_are_listed_with_their_distributions() -> None:
    proc = subprocess.run([HARNESS, "list", "--json"], capture_output=True, text=True,
                          check=True, timeout=120)
    planners = {p["id"]: p for p in json.loads(proc.stdout)["planners"]}
    assert planners["hill-climbing"]["distribution"] == "planharness-example-planner"
    assert planners["mealpy"]["distribution"] == "planharness-mealpy"
