"""Joint acceleration limit: bounds the change of the IK velocity from one solve to the next."""

from __future__ import annotations

from collections.abc import Mapping

import mink
import mujoco
import numpy as np


class AccelerationLimit(mink.Limit):
    r"""Bounds joint accelerations of the IK's velocity stream.

    With :math:`v^-` the velocity of the previous solve and :math:`a_{max}` the limit,

    .. math:: dt\,(v^- - a_{max} dt) \le \Delta q \le dt\,(v^- + a_{max} dt).

    The controller records each solution with `record`; `reset` starts again from rest. The bounds stay
    feasible together with mink's velocity limit as long as |v^-| is within it.
    """

    def __init__(self, model: mujoco.MjModel, accelerations: Mapping[str, float]):
        self.indices = np.array([model.jnt_dofadr[model.joint(n).id] for n in accelerations])
        self.limit = np.array(list(accelerations.values()), dtype=np.float64)
        self.previous_velocity = np.zeros(len(self.indices))
        self._projection = np.eye(model.nv)[self.indices]

    def reset(self) -> None:
        self.previous_velocity[:] = 0.0

    def record(self, velocity: np.ndarray) -> None:
        """Store the tangent velocity (nv,) that was executed."""
        self.previous_velocity[:] = velocity[self.indices]

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        del configuration
        upper = dt * (self.previous_velocity + self.limit * dt)
        lower = dt * (self.previous_velocity - self.limit * dt)
        return mink.Constraint(G=np.vstack([self._projection, -self._projection]), h=np.hstack([upper, -lower]))
