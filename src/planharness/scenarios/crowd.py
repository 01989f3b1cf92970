"""The social-force model of pedestrian motion (Helbing & Molnár 1995), vectorised over agents.

Each pedestrian ``i`` accelerates towards its desired velocity and is pushed away from the
other pedestrians, from the robot and from walls::

    a_i = (v0_i e_i − v_i) / τ                                      (driving term)
        + Σ_j A exp((r_i + r_j − d_ij) / B) n_ji w(φ_ij)             (pedestrians)
        + A_robot exp((r_i + r_robot − d_ir) / B) n_ri w(φ_ir)       (the robot)
        + A_wall exp((r_i − d_iw) / B_wall) n_wi                     (walls)

with ``n`` the unit vector pushing ``i`` away, and ``w(φ) = λ + (1 − λ)(1 + cos φ)/2`` the
anisotropy: what is ahead of a pedestrian (φ the angle between its heading and the direction
to the other) counts more than what is behind. The circular specification is the common
simplification of the paper's elliptical one. Own code: the maintained packages (PySocialForce,
pedsim_ros) drive their own simulation loop or need ROS; here one function computes every
pedestrian's acceleration for the harness's own loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planharness._typing import FloatArray
from planharness.maps.clearance import clearance_lookup
from planharness.maps.grid import OccupancyGrid


@dataclass(frozen=True, slots=True)
class SocialForce:
    """The model's parameters (Helbing & Molnár 1995; values of the common implementations)."""

    tau: float = 0.5  #: s, relaxation time towards the desired velocity
    strength: float = 2.1  #: A, m/s², between pedestrians
    range_: float = 0.3  #: B, m
    anisotropy: float = 0.35  #: λ in [0, 1]: 1 isotropic
    robot_strength: float = 2.1  #: A for the robot (0: pedestrians ignore the robot)
    wall_strength: float = 5.0  #: m/s²
    wall_range: float = 0.1  #: m
    max_speed_factor: float = 1.3  #: speed cap, × the desired speed

    def __post_init__(self) -> None:
        if min(self.tau, self.range_, self.wall_range) <= 0:
            raise ValueError("tau, range_ and wall_range must be > 0")
        if min(self.strength, self.robot_strength, self.wall_strength) < 0:
            raise ValueError("strengths must be >= 0")
        if not 0 <= self.anisotropy <= 1 or self.max_speed_factor < 1:
            raise ValueError("anisotropy in [0, 1] and max_speed_factor >= 1")


def _weight(heading: FloatArray, away: FloatArray, anisotropy: float) -> FloatArray:
    """``w(φ)``; ``heading (n, 2)`` unit, ``away (n, k, 2)`` unit from the other to the agent:
    the other is ahead when the heading points against ``away``."""
    cos_phi = -(heading[:, None, :] * away).sum(axis=-1)
    return anisotropy + (1 - anisotropy) * (1 + cos_phi) / 2  # type: ignore[no-any-return]


def social_accelerations(params: SocialForce, positions: FloatArray, velocities: FloatArray,
                         radii: FloatArray, targets: FloatArray, desired_speed: FloatArray,
                         grid: OccupancyGrid, robot_position: FloatArray | None,
                         robot_radius: float) -> FloatArray:
    """Every pedestrian's acceleration.

    Parameters
    ----------
    positions, velocities, targets : (n, 2) float
    radii, desired_speed : (n,) float
    robot_position : (2,) float or None

    Returns
    -------
    (n, 2) float
    """
    p = params
    to_target = targets - positions
    dist = np.linalg.norm(to_target, axis=1, keepdims=True)
    e = to_target / np.maximum(dist, 1e-9)
    acc = (desired_speed[:, None] * e - velocities) / p.tau
    speed = np.linalg.norm(velocities, axis=1, keepdims=True)
    heading = np.where(speed > 1e-6, velocities / np.maximum(speed, 1e-9), e)
    n = len(positions)
    if n > 1 and p.strength > 0:
        diff = positions[:, None, :] - positions[None, :, :]  # (n, n, 2), from j to i
        d = np.linalg.norm(diff, axis=-1)
        np.fill_diagonal(d, np.inf)
        away = diff / np.maximum(d, 1e-9)[..., None]
        mag = p.strength * np.exp((radii[:, None] + radii[None, :] - d) / p.range_)
        acc += ((mag * _weight(heading, away, p.anisotropy))[..., None] * away).sum(axis=1)
    if robot_position is not None and p.robot_strength > 0:
        diff = positions - robot_position  # (n, 2), from the robot to i
        d = np.linalg.norm(diff, axis=1)
        away = diff / np.maximum(d, 1e-9)[:, None]
        mag = p.robot_strength * np.exp((radii + robot_radius - d) / p.range_)
        acc += (mag * _weight(heading, away[:, None, :], p.anisotropy)[:, 0])[:, None] * away
    if p.wall_strength > 0:
        ex, ey = np.array([0.02, 0.0]), np.array([0.0, 0.02])
        c = clearance_lookup(grid, positions)
        gx = clearance_lookup(grid, positions + ex) - clearance_lookup(grid, positions - ex)
        gy = clearance_lookup(grid, positions + ey) - clearance_lookup(grid, positions - ey)
        g = np.stack([gx, gy], axis=1)
        g /= np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-9)
        acc += (p.wall_strength * np.exp((radii - c) / p.wall_range))[:, None] * g
    return np.asarray(acc, dtype=float)
