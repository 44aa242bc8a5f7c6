"""Tip-over monitor: the wheel loads the robot's actual motion requires, at every physics step."""

from __future__ import annotations

import mujoco
import numpy as np

from astribot_gym.physics_log import PhysicsLog
from astribot_gym.wbc.com_tipping_limit import S1_SUPPORT_POLYGON

#: Half extents (x, y) of the wheel rectangle, centred on the base (m).
WHEEL_HALF_EXTENTS = tuple(np.abs(S1_SUPPORT_POLYGON).max(axis=0))


def wheel_loads(force: np.ndarray, torque: np.ndarray, half_extents=WHEEL_HALF_EXTENTS) -> np.ndarray:
    r"""The largest possible smallest normal force among four wheels at (+-a, +-b) (N), per sample.

    The base rides on actuated planar joints, so MuJoCo holds it up whatever it does; what a real
    wheeled base needs instead is a ground wrench (here `force`, `torque` (..., 3): the wrench the
    world exerts on the robot, at the floor under the base centre, in the base frame) that four wheels
    pushing up (N_i >= 0) can provide. With :math:`\sum N_i = F_z`, :math:`\sum y_i N_i = M_x`,
    :math:`-\sum x_i N_i = M_y`, the best distribution's lightest wheel carries

    .. math:: N_{min} = \tfrac14 \left(F_z - \max(|M_y| / a,\ |M_x| / b)\right),

    which is negative exactly when the zero-moment point :math:`(-M_y / F_z, M_x / F_z)` leaves the
    footprint (or the robot would have to be pulled down).
    """
    a, b = half_extents
    return 0.25 * (force[..., 2] - np.maximum(np.abs(torque[..., 1]) / a, np.abs(torque[..., 0]) / b))


#: A wheel lifted this far off the floor (m) is a tip.
TIP_LIFT = 0.01


class TipMonitor:
    r"""Judges tipping from the `ground_force` / `ground_torque` sensors of s1.xml at every physics step.

    The floor can hold the robot level against a moment about the base's y axis of at most
    :math:`F_z a` either way (the ZMP at an edge), about its x axis :math:`F_z b`. Beyond that the robot
    pivots about the edge. The monitor integrates the pivot about each axis as a rigid body,

    .. math:: I_\ell\, \ddot\theta = M - \mathrm{clip}_{\theta}(M,\ -F_z \ell,\ F_z \ell), \qquad
              I_\ell = m (h^2 + \ell^2),

    (M the moment the motion needs, :math:`M_x` or :math:`-M_y`; the clip is to the side it pivots on
    once :math:`\theta \ne 0`, so the floor's moment brings it back; :math:`\theta` rests at 0 on
    landing; m and h the robot's mass and centre-of-mass height, a point-mass inertia that errs
    toward tipping). The robot has tipped once a wheel lifts :math:`2 \ell |\theta|` > `lift` (1 cm).
    So the 2-4 ms inertial spikes the stiff joint servos put on the required loads (a few mm/s of
    pivot at most) are not tips, while a sustained deficit (a hard stop while bent over, a hard spin)
    is. `min_wheel_load` reports the instantaneous requirement (`wheel_loads`).

    `update(log)` integrates over the steps recorded since the last update. `min_wheel_load` is the
    smallest required load among them (N), `wheel_lift` the largest lift (m); `tipped` becomes (and
    stays, until `reset`) true at the first step past `lift`, `tipped_at` its simulation time.
    """

    def __init__(self, model: mujoco.MjModel, lift: float = TIP_LIFT):
        self.model = model
        self.lift = lift
        self.dt = model.opt.timestep
        self._base = model.body("base").id
        self._levers = np.array(WHEEL_HALF_EXTENTS[::-1])  # pivot about x (roll): b; about y (pitch): a
        self.min_wheel_load = np.inf
        self.wheel_lift = 0.0
        self.tipped = False
        self.tipped_at: float | None = None
        self._angle = np.zeros(2)  # roll, pitch pivot angles (rad)
        self._rate = np.zeros(2)
        self._mass = float(model.body_subtreemass[self._base])
        self._inertia = np.ones(2)

    def reset(self, data: mujoco.MjData) -> None:
        """Start an episode from the state in `data` (sensors computed, e.g. after mj_forward)."""
        self.tipped, self.tipped_at = False, None
        self._angle[:] = self._rate[:] = 0.0
        height = float(data.subtree_com[self._base][2])
        self._inertia = self._mass * (height**2 + self._levers**2)
        self.min_wheel_load = float(wheel_loads(data.sensor("ground_force").data, data.sensor("ground_torque").data))
        self.wheel_lift = 0.0

    def update(self, log: PhysicsLog) -> None:
        if len(log) == 0:
            return
        force, torque = log.sensor("ground_force"), log.sensor("ground_torque")
        loads = wheel_loads(force, torque)
        self.min_wheel_load = float(loads.min())
        if self.min_wheel_load >= 0.0 and not self._angle.any():
            self.wheel_lift = 0.0
            return  # on all four wheels throughout
        moment = np.column_stack([torque[:, 0], -torque[:, 1]])  # needed about x and y (N m)
        capacity = np.maximum(force[:, 2:3], 0.0) * self._levers  # what the floor can hold level
        lift = 0.0
        for i in range(len(moment)):
            pivot = np.where(self._angle > 0, capacity[i], np.where(self._angle < 0, -capacity[i], 0.0))
            held = np.where(self._angle == 0, np.clip(moment[i], -capacity[i], capacity[i]), pivot)
            rate = self._rate + (moment[i] - held) / self._inertia * self.dt
            angle = self._angle + rate * self.dt
            landed = (self._angle != 0) & (np.sign(angle) != np.sign(self._angle))
            angle[landed] = rate[landed] = 0.0
            self._angle, self._rate = angle, rate
            lift = max(lift, float(np.max(2.0 * self._levers * np.abs(angle))))  # the far wheels rise
            if lift > self.lift and not self.tipped:
                self.tipped, self.tipped_at = True, float(log.times[i])
        self.wheel_lift = lift
