"""Base velocity commands: speed limit and acceleration ramp."""

from __future__ import annotations

import numpy as np

from astribot_gym import conventions as cv


def clip_base_velocity(v: np.ndarray) -> np.ndarray:
    """Scale (vx, vy) down to the maximum planar speed and clip wz to the maximum yaw rate."""
    v = np.array(v, dtype=np.float64)
    speed = float(np.hypot(v[0], v[1]))
    if speed > cv.BASE_MAX_SPEED:
        v[:2] *= cv.BASE_MAX_SPEED / speed
    v[2] = np.clip(v[2], -cv.BASE_MAX_YAW_RATE, cv.BASE_MAX_YAW_RATE)
    return v


class BaseVelocityRamp:
    """Ramps base-frame velocity commands: per step of `dt` seconds the planar command changes by at most
    BASE_MAX_ACCEL * dt (as a vector) and the yaw rate by at most BASE_MAX_YAW_ACCEL * dt.

    Without it a velocity step would accelerate the 90 kg base at the servo's force limit (> 2 g) and
    whip the torso around.
    """

    def __init__(self, dt: float):
        self._dv_max = cv.BASE_MAX_ACCEL * dt
        self._dw_max = cv.BASE_MAX_YAW_ACCEL * dt
        self._v = np.zeros(3)

    def reset(self) -> None:
        self._v = np.zeros(3)

    def __call__(self, v_command: np.ndarray) -> np.ndarray:
        """The command to apply this step on the way to `v_command` (already clipped)."""
        dv = np.asarray(v_command, dtype=np.float64) - self._v
        planar = float(np.hypot(dv[0], dv[1]))
        if planar > self._dv_max:
            dv[:2] *= self._dv_max / planar
        dv[2] = np.clip(dv[2], -self._dw_max, self._dw_max)
        self._v = self._v + dv
        return self._v.copy()
