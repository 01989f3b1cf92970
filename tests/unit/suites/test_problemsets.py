"""Problem sets: a [[scenario]] entry with ``scen`` makes one scenario per selected problem."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from planharness.errors import UserError
from planharness.maps.builtin import builtin_map_path, builtin_scen_path
from planharness.maps.loaders import read_scen
from planharness.plugins import load_registry
from planharness.registry import PluginRegistry
from planharness.suites.expand import expand
from planharness.suites.load import load_suite
from planharness.suites.schema import SuiteSpec

ROOM = read_scen(builtin_scen_path("movingai/room-32-32-4"))  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def registry() -> PluginRegistry:
    return load_registry()


def suite(tmp_path: Path, registry: PluginRegistry, entry: str, *, seed: int = 1,
          planners: str = '[[planner]]\nplugin = "astar"\n', repetitions: int = 3) -> SuiteSpec:
    p = tmp_path / "suite.toml"
    p.write_text(f'[suite]\nname = "ps"\nseed = {seed}\nrepetitions = {repetitions}\n\n'
                 f'[[scenario]]\n{entry}\n\n{planners}')
    return load_suite(p, registry)


def test_buckets_select_every_problem_of_them(tmp_path: Path, registry: PluginRegistry) -> None:
    s = suite(tmp_path, registry, 'scen = "movingai/room-32-32-4"\nbuckets = [12, 0]')
    wanted = [n for n, p in enumerate(ROOM) if p.bucket in (0, 12)]
    assert len(s.scenarios) == len(wanted) == 20
    assert sorted(p.index for p in s.problems.values()) == wanted
    # ordered by bucket, then index; ids name the set, the bucket and the index
    buckets = [s.problems[sid].bucket for sid in s.scenarios]
    assert buckets == sorted(buckets)
    for sid, scenario in s.scenarios.items():
        problem = s.problems[sid]
        published = ROOM[problem.index]
        assert sid == f"room-32-32-4/b{published.bucket}/{problem.index}"
        assert problem.problem_set == "room-32-32-4"
        assert problem.optimum_8c == published.optimal_length
        np.testing.assert_array_equal(scenario.start, published.start)
        np.testing.assert_array_equal(scenario.goal, published.goal)
    # one map per entry, shared, so its caches (the exact reference's graph) are built once
    assert len({id(sc.grid) for sc in s.scenarios.values()}) == 1


def test_no_buckets_is_every_bucket(tmp_path: Path, registry: PluginRegistry) -> None:
    s = suite(tmp_path, registry, 'scen = "movingai/room-32-32-4"\nsample = 1')
    assert sorted(p.bucket for p in s.problems.values()) == sorted({p.bucket for p in ROOM})


def test_sample_is_seeded_and_per_bucket(tmp_path: Path, registry: PluginRegistry) -> None:
    entry = 'scen = "movingai/room-32-32-4"\nbuckets = [3, 7]\nsample = 4'
    a = suite(tmp_path, registry, entry)
    b = suite(tmp_path, registry, entry)
    assert list(a.scenarios) == list(b.scenarios)  # the same seed, the same problems
    assert len(a.scenarios) == 8
    for bucket in (3, 7):
        chosen = [p.index for p in a.problems.values() if p.bucket == bucket]
        assert len(chosen) == 4 and all(ROOM[i].bucket == bucket for i in chosen)
    others = [list(suite(tmp_path, registry, entry, seed=seed).scenarios) for seed in (2, 3, 4)]
    assert any(o != list(a.scenarios) for o in others)  # another seed, another draw
    # adding a bucket leaves the other buckets' draws alone
    more = suite(tmp_path, registry, entry.replace("[3, 7]", "[3, 5, 7]"))
    assert set(a.scenarios) < set(more.scenarios)


def test_a_sample_larger_than_a_bucket_takes_all_of_it(tmp_path: Path,
                                                        registry: PluginRegistry) -> None:
    s = suite(tmp_path, registry, 'scen = "movingai/room-32-32-4"\nbuckets = [2]\nsample = 50')
    assert len(s.scenarios) == sum(p.bucket == 2 for p in ROOM)


def test_explicit_indices(tmp_path: Path, registry: PluginRegistry) -> None:
    s = suite(tmp_path, registry, 'scen = "movingai/room-32-32-4"\nproblems = [129, 0, 7]\n'
                                  'id = "rooms"')
    assert sorted(p.index for p in s.problems.values()) == [0, 7, 129]
    assert all(sid.startswith("rooms/b") for sid in s.scenarios)


def test_a_scen_file_beside_its_map(tmp_path: Path, registry: PluginRegistry) -> None:
    folder = tmp_path / "mine"
    folder.mkdir()
    shutil.copy(builtin_scen_path("movingai/room-32-32-4"), folder / "r.scen")  # type: ignore[arg-type]
    shutil.copy(builtin_map_path("movingai/room-32-32-4"), folder / "room-32-32-4.map")  # type: ignore[arg-type]
    s = suite(tmp_path, registry, 'scen = "mine/r.scen"\nproblems = [4]')
    (sid,) = s.scenarios
    assert sid == f"room-32-32-4/b{ROOM[4].bucket}/4"
    assert s.scenarios[sid].grid.digest() == suite(
        tmp_path, registry, 'scen = "movingai/room-32-32-4"\nproblems = [4]'
    ).scenarios[sid].grid.digest()
    (folder / "room-32-32-4.map").unlink()
    with pytest.raises(UserError, match=r"scenario\[0\]\.scen: .*room-32-32-4\.map"):
        suite(tmp_path, registry, 'scen = "mine/r.scen"\nproblems = [4]')


@pytest.mark.parametrize(("entry", "message"), [
    ('scen = "movingai/room-32-32-4"\nbuckets = [13]', r"buckets\[0\]: 13 is not a bucket of "
                                                         r"this file; valid: 0-12"),
    ('scen = "movingai/room-32-32-4"\nproblems = [130]', r"problems\[0\]: 130 .* 0 to 129"),
    ('scen = "movingai/room-32-32-4"\nproblems = [1]\nsample = 2', "either problems"),
    ('scen = "nowhere.scen"', r"scen: 'nowhere.scen': no such file"),
    ('scen = "movingai/room-32-32-4"\ngoal = [1.5, 1.5]', r"goal: not with scen"),
    ('map = "paper/static-dense"\nstart = [0.5, 0.5]\ngoal = [19.5, 19.5]\nsample = 2',
     r"sample: only with scen"),
    ('scen = "movingai/room-32-32-4"\nbucket = 1', r"bucket: unknown key"),
])
def test_mistakes_are_one_line(tmp_path: Path, registry: PluginRegistry, entry: str,
                               message: str) -> None:
    with pytest.raises(UserError, match=message) as info:
        suite(tmp_path, registry, entry)
    assert "\n" not in str(info.value) and "suite.toml: scenario[0]" in str(info.value)


def test_deterministic_planners_run_once(tmp_path: Path, registry: PluginRegistry) -> None:
    planners = ('[[planner]]\nplugin = "astar"\n\n[[planner]]\nplugin = "exact"\n\n'
                '[[planner]]\nplugin = "gwo"\nbudget = { max_iterations = 2 }\n')
    s = suite(tmp_path, registry, 'scen = "movingai/room-32-32-4"\nproblems = [1, 2]',
              planners=planners, repetitions=4)
    assert s.planners["astar"].deterministic and s.planners["exact"].deterministic
    assert not s.planners["gwo"].deterministic
    runs = expand(s, {})
    per = {p: sorted(r.repetition for r in runs if r.planner == p and r.scenario.id == sid)
           for p in ("astar", "exact", "gwo") for sid in list(s.scenarios)[:1]}
    assert per == {"astar": [0], "exact": [0], "gwo": [0, 1, 2, 3]}
    assert len(runs) == 2 * (1 + 1 + 4)
    # every run knows its problem's published optimum
    assert {r.optimum_8c for r in runs} == {ROOM[1].optimal_length, ROOM[2].optimal_length}


def test_pipelines_keep_every_repetition(tmp_path: Path, registry: PluginRegistry) -> None:
    p = tmp_path / "suite.toml"
    p.write_text('[suite]\nname = "p"\nseed = 1\nrepetitions = 3\n\n[[scenario]]\n'
                 'source = "paper/dynamic-single"\n\n[[pipeline]]\nglobal = "astar"\n'
                 'local = "dwa"\n')
    runs = expand(load_suite(p, registry))
    assert sorted(r.repetition for r in runs) == [0, 1, 2]
