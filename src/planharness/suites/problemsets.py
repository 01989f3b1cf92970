"""A ``[[scenario]]`` entry with ``scen``: the problems of a MovingAI ``.scen`` file as scenarios.

One entry names a ``.scen`` file (a file relative to the suite, or a built-in MovingAI map
name such as ``movingai/Berlin_1_256``) and selects problems from it: every problem of some
``buckets``, a seeded ``sample`` of k problems per bucket, or explicit ``problems`` indices
(0-based, in the file's order). Each problem becomes a scenario ``<id>/b<bucket>/<index>``
with its published 8-connected optimal length beside it (:class:`~planharness.suites.schema.Problem`).
The map is loaded once per entry and shared by its scenarios, so per-map caches (the exact
reference's corner graph, the free regions) are built once. docs/suites.md, "Problem sets".
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

import numpy as np

from planharness.errors import MapFormatError, UserError
from planharness.maps.builtin import builtin_map_names, builtin_map_path, builtin_scen_path
from planharness.maps.loaders import ScenProblem, read_scen
from planharness.scenarios.scenario import Scenario, scenario_from_dict
from planharness.seeds import stable_int
from planharness.suites.format import ScenarioEntry
from planharness.suites.schema import Problem
from planharness.validation import short

#: Fails with one line naming the entry's key (``scenario[3].buckets``).
Fail = Callable[[str, str], UserError]


def scen_file(name: str, base: Path, fail: Fail) -> tuple[Path, Path | None]:
    """The ``.scen`` file of ``scen = name`` and, for a built-in name, its map file."""
    path = base / name
    if path.is_file():
        return path, None
    builtin = builtin_scen_path(name)
    if builtin is not None:
        return builtin, builtin_map_path(name)
    names = [n for n in builtin_map_names() if builtin_scen_path(n) is not None]
    raise fail("scen", f"{short(name)}: no such file in {base} and no built-in map with "
                       f".scen problems of that name; built-in: {', '.join(names)}")


def select(problems: list[ScenProblem], entry: ScenarioEntry, seed: int, set_id: str,
           fail: Fail) -> list[int]:
    """Indices of the selected problems, by bucket, then index.

    ``problems`` picks those indices; otherwise every problem of ``buckets`` (default: every
    bucket), or with ``sample = k`` k of each bucket drawn without replacement (all of a bucket
    that has fewer). Bucket ``b``'s draw comes from ``SeedSequence(seed, spawn_key=
    (stable_int(set_id), b))``: the same suite seed and entry id give the same problems, and
    adding a bucket does not change the others' draws.
    """
    n = len(problems)
    if entry.problems is not None:
        if entry.buckets is not None or entry.sample is not None:
            raise fail("problems", "give either problems (indices) or buckets / sample, "
                                   "not both")
        for k, index in enumerate(entry.problems):
            if index >= n:
                raise fail(f"problems[{k}]", f"{index} is not a problem index of this file; "
                                             f"valid: 0 to {n - 1}")
        if len(set(entry.problems)) != len(entry.problems):
            raise fail("problems", "lists an index twice")
        return sorted(entry.problems, key=lambda i: (problems[i].bucket, i))
    buckets = np.array([p.bucket for p in problems], dtype=np.int64)
    present = sorted({int(b) for b in buckets})
    wanted = present if entry.buckets is None else list(entry.buckets)
    for k, b in enumerate(wanted):
        if b not in present:
            raise fail(f"buckets[{k}]", f"{b} is not a bucket of this file; valid: "
                                        f"{_ranges(present)}")
    if len(set(wanted)) != len(wanted):
        raise fail("buckets", "lists a bucket twice")
    chosen: list[int] = []
    for b in wanted:
        members = np.flatnonzero(buckets == b)
        if entry.sample is not None and entry.sample < len(members):
            rng = np.random.default_rng(np.random.SeedSequence(
                seed, spawn_key=(stable_int(set_id), int(b))))
            members = np.sort(rng.choice(members, size=entry.sample, replace=False))
        chosen += [int(i) for i in members]
    return sorted(chosen, key=lambda i: (problems[i].bucket, i))


def _ranges(values: list[int]) -> str:
    """``0-12, 15`` for a sorted list of integers."""
    parts, start = [], None
    for k, v in enumerate(values):
        start = v if start is None else start
        if k + 1 == len(values) or values[k + 1] != v + 1:
            parts.append(f"{start}" if start == v else f"{start}-{v}")
            start = None
    return ", ".join(parts)


def problem_scenarios(entry: ScenarioEntry, base: Path, seed: int, fail: Fail,
                      suite_file: Path) -> list[tuple[Scenario, Problem]]:
    """Every selected problem of a ``scen`` entry as a scenario with its origin."""
    assert entry.scen is not None
    for key in ("source", "start", "goal"):
        if getattr(entry, key) is not None:
            raise fail(key, "not with scen (each problem gives its own map, start and goal)")
    path, builtin_map = scen_file(entry.scen, base, fail)
    try:
        problems = read_scen(path)
    except MapFormatError as exc:
        raise fail("scen", str(exc)) from None
    if not problems:
        raise fail("scen", f"{path} holds no problems")
    names = sorted({p.map_name for p in problems})
    if entry.map is not None:
        map_source = entry.map
    elif builtin_map is not None:
        map_source = str(builtin_map)
    elif len(names) == 1:
        # MovingAI's convention: the .scen names its map file, which lies beside it.
        map_source = str((path.parent / Path(names[0]).name).resolve())
    else:
        raise fail("map", f"{path} names {len(names)} maps ({', '.join(names[:3])}...); "
                          f"give the map with map = ...")
    set_id = entry.id if entry.id is not None else _set_name(path, builtin_map, names)
    indices = select(problems, entry, seed, set_id, fail)
    first = problems[indices[0]]
    body = {"map": map_source, "start": [float(v) for v in first.start],
            "goal": [float(v) for v in first.goal], "id": set_id}
    if entry.description is not None:
        body["description"] = entry.description
    try:
        template = scenario_from_dict({"scenario": body}, suite_file, dict(entry.overrides))
    except UserError as exc:
        raise fail("map" if entry.map is not None else "scen", str(exc)) from None
    grid = template.grid
    out = []
    for index in indices:
        p = problems[index]
        if (p.width, p.height) != (grid.width, grid.height):
            raise fail("scen", f"problem {index} is for a {p.width} x {p.height} map, but "
                               f"{map_source} is {grid.width} x {grid.height}")
        scenario = dataclasses.replace(template, id=f"{set_id}/b{p.bucket}/{index}",
                                       start=_frozen(p.start), goal=_frozen(p.goal))
        out.append((scenario, Problem(set_id, p.bucket, index, p.optimal_length)))
    return out


def _set_name(path: Path, builtin_map: Path | None, names: list[str]) -> str:
    if builtin_map is not None:
        return builtin_map.stem
    return Path(names[0]).stem if len(names) == 1 else path.stem


def _frozen(xy: np.ndarray) -> np.ndarray:
    out = np.array(xy, dtype=float)
    out.setflags(write=False)
    return out
