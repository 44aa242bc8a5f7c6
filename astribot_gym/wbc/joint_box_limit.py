"""Joint range, velocity and acceleration limits of the IK's DoF, as bounds on the QP's variables."""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np


class JointBoxLimit:
    r"""Per-DoF limits on an IK step :math:`\Delta q` over `dt`, as the box :math:`lb \le \Delta q \le ub`.

    For a DoF with range :math:`[q_{min}, q_{max}]`, velocity limit :math:`v`, acceleration limit
    :math:`a` and the previous solve's velocity :math:`v^-`:

    .. math::
        \text{range:}\quad & g\,(q_{min} - q) \le \Delta q \le g\,(q_{max} - q)
            \quad\text{(mink's ConfigurationLimit, gain } g\text{)} \\
        \text{velocity:}\quad & -v\,dt \le \Delta q \le v\,dt \quad\text{(mink's VelocityLimit)} \\
        \text{acceleration:}\quad & dt\,(v^- - a\,dt) \le \Delta q \le dt\,(v^- + a\,dt)

    Every row of these limits bounds one DoF, so they are the QP's variable bounds rather than general
    rows (the same feasible set; an active-set solver handles bounds far more cheaply). The
    acceleration box is kept apart (`acceleration`) because the IK may soften it when a safety limit
    needs a harder stop; it stays feasible with the velocity box as long as :math:`|v^-| \le v`.
    The controller records each executed velocity with `record`; `reset` starts again from rest.

    Args:
        model: the IK model.
        dofs: names of the (hinge or slide) joints the IK moves, in the order of its variables.
        velocities: velocity limit per name (rad/s or m/s).
        accelerations: acceleration limit per name (rad/s^2 or m/s^2).
        range_gain: g, the fraction of the remaining range one step may close.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        dofs: tuple[str, ...],
        velocities: Mapping[str, float],
        accelerations: Mapping[str, float],
        range_gain: float,
    ):
        joints = [model.joint(n) for n in dofs]
        single = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
        for joint in joints:
            if int(model.jnt_type[joint.id]) not in single or not model.jnt_limited[joint.id]:
                raise ValueError(f"joint {joint.name!r} must be a limited hinge or slide")
        if not 0.0 < range_gain <= 1.0:
            raise ValueError(f"range_gain must be in (0, 1], got {range_gain}")
        self.qpos_adr = np.array([model.jnt_qposadr[j.id] for j in joints])
        self.lower = np.array([model.jnt_range[j.id][0] for j in joints])
        self.upper = np.array([model.jnt_range[j.id][1] for j in joints])
        self.velocity = np.array([velocities[n] for n in dofs], dtype=np.float64)
        self.acceleration_limit = np.array([accelerations[n] for n in dofs], dtype=np.float64)
        self.range_gain = range_gain
        self.previous_velocity = np.zeros(len(dofs))

    def reset(self) -> None:
        self.previous_velocity[:] = 0.0

    def record(self, velocity: np.ndarray) -> None:
        """Store the executed velocity of the DoF (in `dofs` order)."""
        self.previous_velocity[:] = velocity

    def bounds(self, q: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(lb, ub) of the range and velocity limits at configuration `q` (nq,)."""
        position = q[self.qpos_adr]
        step = self.velocity * dt
        lb = np.maximum(self.range_gain * (self.lower - position), -step)
        ub = np.minimum(self.range_gain * (self.upper - position), step)
        return lb, ub

    def acceleration(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(lb, ub) of the acceleration limit."""
        reach = self.acceleration_limit * dt
        return dt * (self.previous_velocity - reach), dt * (self.previous_velocity + reach)
