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

    so no gap ends below `floor` unless it already was, and then it does not shrink. A sphere
    broad phase keeps the check to the pairs that can be within `floor`.

    Args:
        model: the IK model.
        geom_id_pairs: (geom1, geom2) pairs to check (mink ``CollisionAvoidanceLimit.geom_id_pairs``).
        floor: the distance (m) no step may end below.
        max_halvings: halvings tried before the step is dropped.
    """

    def __init__(
        self, model: mujoco.MjModel, geom_id_pairs: list[tuple[int, int]], floor: float, max_halvings: int = 5
    ):
        self.model = model
        self.data = mujoco.MjData(model)
        self.pairs = np.array(geom_id_pairs, dtype=int).reshape(-1, 2)
        self.floor = floor
        self.max_halvings = max_halvings
        self._rbound = model.geom_rbound[self.pairs].sum(axis=1)
        #: Steps shortened since construction.
        self.backoffs = 0

    def _near_distances(self, q: np.ndarray) -> dict[int, float]:
        """Pair index -> true distance, for the pairs whose bounding spheres come within `floor`."""
        self.data.qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)
        xpos = self.data.geom_xpos
        gap = np.linalg.norm(xpos[self.pairs[:, 0]] - xpos[self.pairs[:, 1]], axis=1) - self._rbound
        return {
            int(i): mujoco.mj_geomDistance(self.model, self.data, *map(int, self.pairs[i]), self.floor, None)
            for i in np.flatnonzero(gap < self.floor)
        }

    def step_fraction(self, q: np.ndarray, dq: np.ndarray) -> float:
        """The largest tried fraction of the displacement `dq` (nv,) from `q` (nq,) that keeps the rule."""
        required = {i: min(self.floor, d) for i, d in self._near_distances(q).items()}
        q_next = np.empty_like(q)
        for k in range(self.max_halvings + 1):
            alpha = 0.5**k
            q_next[:] = q
            mujoco.mj_integratePos(self.model, q_next, dq, alpha)
            after = self._near_distances(q_next)
            if all(d >= required.get(i, self.floor) - 1e-9 for i, d in after.items()):
                self.backoffs += k > 0
                return alpha
        self.backoffs += 1
        return 0.0
