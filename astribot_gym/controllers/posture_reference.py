"""A reference that moves posture targets (torso, head) without overshoot under acceleration limits."""

from __future__ import annotations

import numpy as np


class PostureReference:
    r"""Per-DoF reference position x and velocity v moving toward a goal g as fast as the limits allow.

    Each update of length dt brakes in time: with e = g - x,

    .. math:: v^* = \operatorname{sign}(e)\,\min(v_{max},\ \sqrt{2 a_{max} |e|},\ |e| / dt),\qquad
              v \leftarrow \operatorname{clip}(v^*, v - a_{max} dt, v + a_{max} dt),\qquad x \leftarrow x + v\,dt.

    The IK follows x with its posture task: a goal step then produces a trapezoidal velocity profile the
    acceleration-limited IK can track, instead of an overshoot.
    """

    def __init__(self, max_velocity: np.ndarray, max_acceleration: np.ndarray):
        self.max_velocity = np.asarray(max_velocity, dtype=np.float64)
        self.max_acceleration = np.asarray(max_acceleration, dtype=np.float64)
        self.position = np.zeros_like(self.max_velocity)
        self.velocity = np.zeros_like(self.max_velocity)

    def reset(self, position: np.ndarray) -> None:
        self.position = np.array(position, dtype=np.float64)
        self.velocity = np.zeros_like(self.position)

    def update(self, goal: np.ndarray, dt: float) -> np.ndarray:
        """Advance by `dt` toward `goal`; returns the new reference position."""
        error = np.asarray(goal, dtype=np.float64) - self.position
        speed = np.minimum(
            np.minimum(self.max_velocity, np.sqrt(2.0 * self.max_acceleration * np.abs(error))), np.abs(error) / dt
        )
        dv = self.max_acceleration * dt
        self.velocity = np.clip(np.sign(error) * speed, self.velocity - dv, self.velocity + dv)
        self.position = self.position + self.velocity * dt
        return self.position.copy()
