"""Unicycle kinematics (SPEC §5, Eq. (14)) and the robot's limits."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from planharness._typing import FloatArray


@dataclass(frozen=True, slots=True)
class RobotSpec:
    """A disc robot with velocity and acceleration limits (SPEC §5 settings by default)."""

    radius: float = field(default=0.2, metadata={"doc": "metres (the paper does not say)"})
    v_min: float = 0.0
    v_max: float = 1.5
    w_max: float = 0.35
    accel_v: float = field(default=0.2, metadata={"doc": "v̇_a, m/s²"})
    brake_v: float = field(default=0.2, metadata={
        "doc": "v̇_b, m/s²",
        "reading": "SPEC §5: the paper lists v̇_b = 0, which forbids slowing down and makes Eq. (17) "
                   "force v = 0; 0.2 m/s² by default, the paper's value one setting away"})
    accel_w: float = field(default=0.9, metadata={"doc": "ω̇_a, rad/s²"})
    brake_w: float = field(default=0.9, metadata={"doc": "ω̇_b, rad/s² (paper: −0.9, a sign)"})

    def __post_init__(self) -> None:
        if self.radius < 0 or self.v_max <= self.v_min or self.w_max <= 0:
            raise ValueError("need radius >= 0, v_max > v_min and w_max > 0")
        if min(self.accel_v, self.accel_w, self.brake_w) <= 0 or self.brake_v < 0:
            raise ValueError("accelerations must be > 0 (brake_v >= 0)")

    def window(self, v: float, w: float, dt: float) -> tuple[float, float, float, float]:
        """The dynamic window ``V_m ∩ V_d`` (SPEC §5, Eqs. (15)–(16)): v_lo, v_hi, w_lo, w_hi."""
        v_lo = max(self.v_min, v - self.brake_v * dt)
        v_hi = min(self.v_max, v + self.accel_v * dt)
        w_lo = max(-self.w_max, w - self.brake_w * dt)
        w_hi = min(self.w_max, w + self.accel_w * dt)
        return v_lo, max(v_lo, v_hi), w_lo, max(w_lo, w_hi)


def step(pose: FloatArray, v: float, w: float, dt: float) -> FloatArray:
    """One Euler step of SPEC §5, Eq. (14): ``x += v dt cos θ``, ``y += v dt sin θ``, ``θ += ω dt``."""
    x, y, theta = pose
    return np.array([x + v * dt * np.cos(theta), y + v * dt * np.sin(theta), theta + w * dt])


def rollout(pose: FloatArray, v: FloatArray, w: FloatArray, dt: float, steps: int) -> FloatArray:
    """Constant-command trajectories of Eq. (14) for every sample at once.

    Parameters
    ----------
    pose : (3,) float
    v, w : (n,) float
    dt : float
    steps : int

    Returns
    -------
    (n, steps, 3) float
        States after 1, 2, ..., ``steps`` Euler steps.
    """
    v = np.asarray(v, dtype=float)[:, None]
    w = np.asarray(w, dtype=float)[:, None]
    k = np.arange(steps)[None, :]
    theta_before = pose[2] + w * dt * k  # heading used for step k
    x = pose[0] + np.cumsum(v * dt * np.cos(theta_before), axis=1)
    y = pose[1] + np.cumsum(v * dt * np.sin(theta_before), axis=1)
    theta = theta_before + w * dt
    return np.stack([x, y, theta], axis=-1)


def braking_rollout(pose: FloatArray, v: FloatArray, w: FloatArray, dt: float,
                    robot: RobotSpec, max_steps: int = 200) -> FloatArray:
    """Apply each ``(v, ω)`` for one step, then brake at ``brake_v`` / ``brake_w`` to a stop.

    Returns ``(n, S, 2)`` positions (the robot stays put once stopped), for the braking-arc
    admissibility check (SPEC §7 Reading).
    """
    v = np.asarray(v, dtype=float)
    w = np.asarray(w, dtype=float)
    steps_v = np.ceil(v / max(robot.brake_v, 1e-9) / dt) if robot.brake_v > 0 else np.full_like(v, max_steps)
    S = int(min(max_steps, max(1, steps_v.max(initial=0)) + 1))
    k = np.arange(S)[None, :]
    vk = np.where(k == 0, v[:, None], np.maximum(v[:, None] - robot.brake_v * dt * k, 0.0))
    wk = np.where(k == 0, w[:, None], np.sign(w[:, None]) *
                  np.maximum(np.abs(w[:, None]) - robot.brake_w * dt * k, 0.0))
    theta = pose[2] + np.concatenate([np.zeros((len(v), 1)), np.cumsum(wk * dt, axis=1)[:, :-1]], axis=1)
    x = pose[0] + np.cumsum(vk * dt * np.cos(theta), axis=1)
    y = pose[1] + np.cumsum(vk * dt * np.sin(theta), axis=1)
    return np.stack([x, y], axis=-1)
