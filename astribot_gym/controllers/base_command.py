"""Base velocity commands: speed limit and acceleration ramp."""

from __future__ import annotations

import math

import numpy as np

from astribot_gym import conventions as cv


def clip_base_velocity(v: np.ndarray) -> np.ndarray:
    """Scale (vx, vy) down to the maximum planar speed and clip wz to the maximum yaw rate."""
    vx, vy, wz = (float(x) for x in v)
    speed = math.hypot(vx, vy)
    if speed > cv.BASE_MAX_SPEED:
        vx, vy = vx * cv.BASE_MAX_SPEED / speed, vy * cv.BASE_MAX_SPEED / speed
    return np.array([vx, vy, min(max(wz, -cv.BASE_MAX_YAW_RATE), cv.BASE_MAX_YAW_RATE)])


class BaseVelocityRamp:
    """Ramps base-frame velocity commands: over a step of `dt` seconds the planar command changes by at
    most BASE_MAX_ACCEL * dt (as a vector) and the yaw rate by at most BASE_MAX_YAW_ACCEL * dt.

    Without it a velocity step would accelerate the 90 kg base at the servo's force limit (> 2 g) and
    whip the torso around.
    """

    def __init__(self):
        self._v = np.zeros(3)

    def reset(self) -> None:
        self._v = np.zeros(3)

    def __call__(self, v_command: np.ndarray, dt: float) -> np.ndarray:
        """The command to apply for the next `dt` seconds on the way to `v_command` (already clipped)."""
        dv_max, dw_max = cv.BASE_MAX_ACCEL * dt, cv.BASE_MAX_YAW_ACCEL * dt
        dx, dy, dw = (float(c - p) for c, p in zip(v_command, self._v))
        planar = math.hypot(dx, dy)
        if planar > dv_max:
            dx, dy = dx * dv_max / planar, dy * dv_max / planar
        dw = min(max(dw, -dw_max), dw_max)
        self._v = self._v + np.array([dx, dy, dw])
        return self._v.copy()
