"""Scenario families, the social-force crowd, observation noise, and the inflated global map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from planharness.errors import UserError
from planharness.maps.clearance import clearance
from planharness.maps.loaders import load_map
from planharness.pipeline import planning_grid, run_pipeline
from planharness.plugins import load_registry
from planharness.reference import shortest_path
from planharness.scenarios import load_scenario
from planharness.scenarios.crowd import SocialForce, social_accelerations
from planharness.scenarios.families import FamilySpec, arrival_time, point_along
from planharness.scenarios.obstacles import ObstacleField
from planharness.scenarios.robot import RobotSpec
from planharness.sim.episode import run_episode

REGISTRY = load_registry()
FAMILIES = ["head-on", "crossing", "overtaking", "random-waypoint", "crowd", "crossing-noisy"]


def _path() -> np.ndarray:
    return np.array([[0.5, 0.5], [19.5, 0.5], [19.5, 19.5]])


@pytest.mark.parametrize("angle", [180.0, 90.0, 0.0])
def test_encounter_discs_reach_their_meeting_point_when_the_robot_would(angle: float) -> None:
    grid = load_map("paper/dynamic-sparse")
    robot = RobotSpec()
    spec = FamilySpec(kind="crossing", count=2, angle_deg=angle, meet_at=8.0, spacing=10.0,
                      jitter_time=0.0, jitter_position=0.0, speed=0.5)
    obs = spec.realise(grid, np.array([0.5, 0.5]), np.array([19.5, 19.5]), _path(), robot,
                       np.random.default_rng(0))
    for n, ob in enumerate(obs):
        s = 8.0 + 10.0 * n
        point, direction = point_along(_path(), s)
        v = np.asarray(ob.velocity)
        assert np.isclose(np.linalg.norm(v), 0.5)
        cos = float(v @ direction) / 0.5
        assert np.isclose(cos, np.cos(np.radians(angle)), atol=1e-9)
        t = arrival_time(s, robot)
        np.testing.assert_allclose(np.asarray(ob.position) + v * t, point, atol=1e-9)


def test_arrival_time_is_the_kinematic_profile() -> None:
    robot = RobotSpec(v_max=1.5, accel_v=0.2)
    assert np.isclose(arrival_time(2.0, robot), np.sqrt(2 * 2.0 / 0.2))
    ramp = 1.5**2 / 0.4  # 5.625 m to reach v_max
    assert np.isclose(arrival_time(ramp + 3.0, robot), 1.5 / 0.2 + 3.0 / 1.5)


def test_walkers_start_free_away_from_the_ends_and_keep_walking() -> None:
    grid = load_map("paper/dynamic-sparse")
    start, goal = np.array([0.5, 0.5]), np.array([19.5, 19.5])
    spec = FamilySpec(kind="random-waypoint", count=12, speed=0.5, keep_clear=2.0)
    obs = spec.realise(grid, start, goal, _path(), RobotSpec(), np.random.default_rng(4))
    pos = np.array([o.position for o in obs])
    assert (clearance(grid, pos) >= 0.3 - 1e-9).all()
    assert (np.linalg.norm(pos - start, axis=1) >= 2.0 - 0.5).all()
    field = ObstacleField(obs, grid, rng=np.random.default_rng(1))
    first = field.targets.copy()
    for _ in range(600):  # 60 s at 0.5 m/s: every walker reaches at least one target
        field.advance(0.1)
        assert np.allclose(np.linalg.norm(field.velocities, axis=1), [o.speed for o in obs])
    assert (np.linalg.norm(field.targets - first, axis=1) > 0).any()


def test_walkers_do_not_aim_at_the_robot() -> None:
    """Their targets come from the environment stream alone: the robot's position changes
    nothing in their motion."""
    grid = load_map("paper/dynamic-sparse")
    spec = FamilySpec(kind="random-waypoint", count=5)
    obs = spec.realise(grid, np.array([0.5, 0.5]), np.array([19.5, 19.5]), _path(), RobotSpec(),
                       np.random.default_rng(2))
    a = ObstacleField(obs, grid, rng=np.random.default_rng(3))
    b = ObstacleField(obs, grid, rng=np.random.default_rng(3))
    for k in range(300):
        a.advance(0.1, np.array([10.0, 10.0]), 0.2)
        b.advance(0.1, np.array([0.1 * k, 5.0]), 0.2)
    np.testing.assert_array_equal(a.positions, b.positions)


def test_social_force_pushes_pedestrians_apart_and_away_from_the_robot() -> None:
    grid = load_map("paper/dynamic-sparse")
    pos = np.array([[10.0, 10.0], [10.4, 10.0]])
    still = np.zeros((2, 2))
    radii = np.full(2, 0.25)
    acc = social_accelerations(SocialForce(tau=1e9), pos, still, radii, pos.copy(), np.zeros(2),
                               grid, None, 0.0)
    assert acc[0, 0] < 0 < acc[1, 0]  # apart, along the line joining them
    np.testing.assert_allclose(acc[0], -acc[1], atol=1e-12)
    alone = social_accelerations(SocialForce(tau=1e9), pos[:1], still[:1], radii[:1], pos[:1],
                                 np.zeros(1), grid, np.array([10.0, 10.5]), 0.2)
    assert alone[0, 1] < 0  # away from the robot above it
    ignore = social_accelerations(SocialForce(tau=1e9, robot_strength=0.0), pos[:1], still[:1],
                                  radii[:1], pos[:1], np.zeros(1), grid, np.array([10.0, 10.5]),
                                  0.2)
    assert abs(ignore[0, 1]) < 1e-9


def test_crowd_pedestrians_walk_at_about_their_desired_speed_and_avoid_one_another() -> None:
    grid = load_map("paper/dynamic-sparse")
    spec = FamilySpec(kind="crowd", count=20, speed=0.6, radius=0.25)
    obs = spec.realise(grid, np.array([0.5, 0.5]), np.array([19.5, 19.5]), _path(), RobotSpec(),
                       np.random.default_rng(5))
    field = ObstacleField(obs, grid, rng=np.random.default_rng(6))
    overlaps = 0
    for _ in range(300):
        field.advance(0.1)
        d = np.linalg.norm(field.positions[:, None] - field.positions[None], axis=-1)
        np.fill_diagonal(d, np.inf)
        overlaps += int((d < 0.5 - 0.1).sum())
    speed = np.linalg.norm(field.velocities, axis=1)
    assert speed.max() <= 1.3 * 0.6 + 1e-9
    assert np.median(speed) > 0.3
    # Soft forces allow a brief overlap now and then: under 0.1 % of the pair-steps.
    assert overlaps < 0.001 * 300 * 20 * 19


def test_noise_changes_what_the_planner_sees_not_the_truth() -> None:
    sc = load_scenario("families/crossing-noisy")
    path, _, _ = shortest_path(sc.grid, sc.start, sc.goal)
    assert path is not None
    obstacles = sc.realise(np.random.default_rng(0), path)
    seen: list[np.ndarray] = []

    class Recorder:
        def reset(self, *args: object) -> None: ...

        def compute_command(self, obs: object) -> object:
            from planharness.planning import Command
            seen.append(np.array(obs.obstacle_positions))  # type: ignore[attr-defined]
            return Command(0.0, 0.0)

    sc_short = __import__("dataclasses").replace(sc, time_limit_s=1.0)
    ep = run_episode(sc_short, Recorder(), path, obstacles, np.random.default_rng(0),
                     np.random.default_rng(7))
    truth = np.array([o.position for o in obstacles])
    err = seen[0] - truth
    assert 0.02 < float(np.std(err)) < 0.3  # about 0.1 m
    np.testing.assert_allclose(ep.steps.obstacles[0], truth + 0.1 * np.array(
        [o.velocity for o in obstacles]), atol=1e-9)  # the truth moved on undisturbed


@pytest.mark.parametrize("family", FAMILIES)
def test_every_family_file_runs_a_paired_pipeline(family: str) -> None:
    sc = load_scenario(f"families/{family}")
    g, lp = REGISTRY.planner("exact"), REGISTRY.planner("dwa")
    sc = __import__("dataclasses").replace(sc, time_limit_s=5.0)
    a = run_pipeline(sc, g(g.Config()), lp(lp.Config()), 3, global_id="exact", local_id="dwa")
    b = run_pipeline(sc, g(g.Config()), lp(lp.Config()), 3, global_id="exact", local_id="dwa")
    assert a.obstacles == b.obstacles and len(a.obstacles) == sc.family.count  # type: ignore[union-attr]
    assert a.episode is not None and b.episode is not None
    np.testing.assert_array_equal(a.episode.steps.pose, b.episode.steps.pose)


def test_a_disc_robot_plans_on_the_map_inflated_by_its_radius() -> None:
    """turtlebot3_world, (-1.9, -0.5) to (1.9, 0.5): a point robot's optimum is 3.944 m and
    touches the pillars; the 0.2 m robot's global path keeps off them."""
    sc = load_scenario("families/tb3-crossing")
    grid = planning_grid(sc)
    assert grid.occ.sum() > sc.grid.occ.sum()
    g = REGISTRY.planner("exact")
    from planharness.planning.budget import Budget
    from planharness.planning.query import PlanningQuery
    from planharness.planning.solve import solve_global

    point = solve_global(g(g.Config()), PlanningQuery(sc.grid, sc.start, sc.goal), Budget(),
                         np.random.default_rng(0), postprocess=(), planner_id="exact")
    disc = solve_global(g(g.Config()), PlanningQuery(grid, sc.start, sc.goal, 0.2), Budget(),
                        np.random.default_rng(0), postprocess=(), planner_id="exact")
    assert np.isclose(point.length, 3.944, atol=0.01)
    assert disc.length > point.length + 0.05
    from planharness.planning.paths import densify

    assert clearance(sc.grid, densify(disc.path, 0.02)).min() >= 0.2 - 0.026  # half a cell
    # The paper's 1 m cells: a 0.2 m robot inflates nothing, so its figures do not move.
    paper = load_scenario("paper/dynamic-multi")
    assert np.array_equal(planning_grid(paper).occ, paper.grid.occ)


@pytest.mark.parametrize(("table", "needle"), [
    ('[family]\nkind = "stampede"\n', "family.kind = 'stampede'"),
    ('[family]\nkind = "crowd"\ncount = 0\n', "family.count = 0"),
    ('[family]\nkind = "crossing"\nangle_deg = 270\n', "family.angle_deg = 270"),
    ('[family]\nkind = "crowd"\nspeed = -1\n', "family.speed = -1"),
    ('[noise]\nposition_std = -0.1\n', "noise.position_std = -0.1"),
    ('[noise]\nvelocity = 0.1\n', "noise.velocity"),
])
def test_bad_family_and_noise_tables_are_one_clear_line(tmp_path: Path, table: str,
                                                        needle: str) -> None:
    f = tmp_path / "s.toml"
    f.write_text('[scenario]\nmap = "paper/dynamic-sparse"\nstart = [0.5, 0.5]\n'
                 'goal = [19.5, 19.5]\n\n' + table)
    with pytest.raises(UserError, match=None) as info:
        load_scenario(str(f))
    assert needle in str(info.value) and "\n" not in str(info.value)
