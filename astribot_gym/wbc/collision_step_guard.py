"""Backtracking on the true (nonlinear) collision distances after an IK step."""

from __future__ import annotations

import mujoco
import numba
import numpy as np


@numba.njit(cache=True)
def _at_risk(xpos0: np.ndarray, xmat0: np.ndarray, xpos1: np.ndarray, xmat1: np.ndarray, geoms: np.ndarray,
             rbound: np.ndarray, pair_geoms: np.ndarray, distances: np.ndarray, floor: np.ndarray) -> np.ndarray:
    """Indices of the pairs p with distance - delta_1 - delta_2 < floor[p], delta_g the displacement bound of
    geom `geoms[g]` between poses 0 and 1 (see `CollisionStepGuard`)."""
    moved = np.empty(len(geoms))
    for i in range(len(geoms)):
        g = geoms[i]
        dx, dy, dz = xpos1[g, 0] - xpos0[g, 0], xpos1[g, 1] - xpos0[g, 1], xpos1[g, 2] - xpos0[g, 2]
        trace = 0.0  # tr(R0^T R1) = 1 + 2 cos(theta)
        for k in range(9):
            trace += xmat0[g, k] * xmat1[g, k]
        moved[i] = np.sqrt(dx * dx + dy * dy + dz * dz) + rbound[i] * np.sqrt(max(3.0 - trace, 0.0))
    out = np.empty(len(pair_geoms), np.int64)
    count = 0
    for p in range(len(pair_geoms)):
        if distances[p] - moved[pair_geoms[p, 0]] - moved[pair_geoms[p, 1]] < floor[p]:
            out[count] = p
            count += 1
    return out[:count]


class CollisionStepGuard:
    r"""Shortens an IK step whose true motion closes a gap the linearized collision limit kept open.

    mink constrains each geom pair through one closest-point pair, to first order:
    :math:`d + \nabla d \cdot \Delta q \ge \dots`. Two boxes pressed face to face can still rotate about
    that point, so another corner approaches; under a persistent push (two hands commanded into each
    other) the gap creeps through the margin by a millimetre per solve. The guard evaluates the true
    distance of every pair after the step and scales the step by :math:`\alpha = 2^{-k}`
    (k = 0 .. max_halvings, else 0) until, for every pair,

    .. math:: d(q \oplus \alpha \Delta q) \ge \min(d_{floor},\ d(q)),

    so no gap ends below its pair's `floor` unless it already was, and then it does not shrink.

    Only pairs that can break the rule are evaluated. No point of a geom moves farther than
    :math:`\delta_g = \|\Delta x_g\| + 2 r_g \sin(\theta_g / 2)` (its centre's displacement plus the
    chord its bounding radius sweeps when it turns by :math:`\theta_g`; :math:`2\sin(\theta/2) =
    \sqrt{3 - \mathrm{tr}(R_0^T R_1)}`), and a distance shrinks by at most the two geoms' displacements,
    so a pair with :math:`d(q) - \delta_{g_1} - \delta_{g_2} \ge d_{floor}` keeps the rule: one
    forward kinematics and a vectorized bound per tried step, and `mj_geomDistance` only for the rest.

    Args:
        model: the IK model.
        geom_id_pairs: (geom1, geom2) pairs to check (`CollisionLimit.pairs`).
        floor: the distance (m) no step may end below: one for every pair, or one per pair.
        max_halvings: halvings tried before the step is dropped.
    """

    def __init__(
        self, model: mujoco.MjModel, geom_id_pairs: np.ndarray, floor: float | np.ndarray, max_halvings: int = 5
    ):
        self.model = model
        self.data = mujoco.MjData(model)
        self.pairs = np.array(geom_id_pairs, dtype=np.int64).reshape(-1, 2)
        self._pair_list = [(int(a), int(b)) for a, b in self.pairs]
        self.floor = np.broadcast_to(np.asarray(floor, dtype=np.float64), (len(self.pairs),)).copy()
        self.max_halvings = max_halvings
        self.geoms, local = np.unique(self.pairs, return_inverse=True)
        self._pair_geoms = local.reshape(-1, 2)
        self._rbound = model.geom_rbound[self.geoms]
        #: Steps shortened since construction.
        self.backoffs = 0

    def step_fraction(self, data: mujoco.MjData, dq: np.ndarray, distances: np.ndarray) -> float:
        """The largest tried fraction of the displacement `dq` (nv,) from the configuration of `data`
        (kinematics computed) that keeps the rule.

        `distances` are the pairs' distances in `data`, exact below their `floor` (a lower bound elsewhere):
        the `CollisionLimit.distances` of the same configuration.
        """
        model, trial, pairs, floor = self.model, self.data, self._pair_list, self.floor
        required = np.minimum(distances, floor) - 1e-9
        for k in range(self.max_halvings + 1):
            alpha = 0.5**k
            trial.qpos[:] = data.qpos
            mujoco.mj_integratePos(model, trial.qpos, dq, alpha)
            mujoco.mj_kinematics(model, trial)
            at_risk = _at_risk(data.geom_xpos, data.geom_xmat, trial.geom_xpos, trial.geom_xmat, self.geoms,
                               self._rbound, self._pair_geoms, distances, floor)
            if all(
                mujoco.mj_geomDistance(model, trial, *pairs[i], floor[i], None) >= required[i]
                for i in at_risk.tolist()
            ):
                self.backoffs += k > 0
                return alpha
        self.backoffs += 1
        return 0.0
