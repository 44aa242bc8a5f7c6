"""Backtracking on the true (nonlinear) self-collision distances after an IK step."""

from __future__ import annotations

import mujoco
import numpy as np


class CollisionStepGuard:
    r"""Shortens an IK step whose true motion closes a gap the linearized collision limit kept open.

    mink constrains each geom pair through one closest-point pair, to first order:
    :math:`d + \nabla d \cdot \Delta q \ge \dots`. Two boxes pressed face to face can still rotate about
    that point, so another corner approaches; under a persistent push (two hands commanded into each
    other) the gap creeps through the margin by a millimetre per solve. The guard evaluates the true
    distance of every pair after the step and scales the step by :math:`\alpha = 2^{-k}`
    (k = 0 .. max_halvings, else 0) until, for every pair,

    .. math:: d(q \oplus \alpha \Delta q) \ge \min(d_{floor},\ d(q)),

    so no gap ends below `floor` unless it already was, and then it does not shrink.

    Only pairs that can break the rule are evaluated. No point of a geom moves farther than
    :math:`\delta_g = \|\Delta x_g\| + 2 r_g \sin(\theta_g / 2)` (its centre's displacement plus the
    chord its bounding radius sweeps when it turns by :math:`\theta_g`; :math:`2\sin(\theta/2) =
    \sqrt{3 - \mathrm{tr}(R_0^T R_1)}`), and a distance shrinks by at most the two geoms' displacements,
    so a pair with :math:`d(q) - \delta_{g_1} - \delta_{g_2} \ge d_{floor}` keeps the rule: one
    forward kinematics and a vectorized bound per tried step, and `mj_geomDistance` only for the rest.

    Args:
        model: the IK model.
        geom_id_pairs: (geom1, geom2) pairs to check (`CollisionLimit.pairs`).
        floor: the distance (m) no step may end below.
        max_halvings: halvings tried before the step is dropped.
    """

    def __init__(
        self, model: mujoco.MjModel, geom_id_pairs: np.ndarray, floor: float, max_halvings: int = 5
    ):
        self.model = model
        self.data = mujoco.MjData(model)
        self.pairs = np.array(geom_id_pairs, dtype=int).reshape(-1, 2)
        self.floor = floor
        self.max_halvings = max_halvings
        self.geoms, local = np.unique(self.pairs, return_inverse=True)
        self._pair_geoms = local.reshape(-1, 2)
        self._rbound = model.geom_rbound[self.geoms]
        #: Steps shortened since construction.
        self.backoffs = 0

    def step_fraction(self, data: mujoco.MjData, dq: np.ndarray, distances: np.ndarray) -> float:
        """The largest tried fraction of the displacement `dq` (nv,) from the configuration of `data`
        (kinematics computed) that keeps the rule.

        `distances` are the pairs' distances in `data`, exact below `floor` (a lower bound elsewhere):
        `CollisionLimit.distances` of the same configuration.
        """
        g = self.geoms
        x0, r0 = data.geom_xpos[g], data.geom_xmat[g]
        required = np.minimum(distances, self.floor) - 1e-9
        q_next = np.empty(self.model.nq)
        for k in range(self.max_halvings + 1):
            alpha = 0.5**k
            q_next[:] = data.qpos
            mujoco.mj_integratePos(self.model, q_next, dq, alpha)
            self.data.qpos[:] = q_next
            mujoco.mj_kinematics(self.model, self.data)
            dx = self.data.geom_xpos[g] - x0
            trace = np.einsum("gi,gi->g", r0, self.data.geom_xmat[g])  # tr(R0^T R1) = 1 + 2 cos(theta)
            moved = np.sqrt(np.einsum("gi,gi->g", dx, dx)) + self._rbound * np.sqrt(np.maximum(3.0 - trace, 0.0))
            at_risk = np.flatnonzero(distances - moved[self._pair_geoms].sum(axis=1) < self.floor)
            if all(
                mujoco.mj_geomDistance(self.model, self.data, int(self.pairs[i, 0]), int(self.pairs[i, 1]),
                                       self.floor, None) >= required[i]
                for i in at_risk.tolist()
            ):
                self.backoffs += k > 0
                return alpha
        self.backoffs += 1
        return 0.0
