"""mink's collision avoidance limit, assembled by two compiled loops around MuJoCo's distance queries."""

from __future__ import annotations

import mink
import mujoco
import numba
import numpy as np


@numba.njit(cache=True)
def _broadphase(xpos: np.ndarray, xmat: np.ndarray, geom1: np.ndarray, geom2: np.ndarray,
                plane_side: np.ndarray, gap_bound: np.ndarray) -> np.ndarray:
    """Indices of the pairs whose bounding spheres (or, when `plane_side` is 0 or 1, geom1 or geom2
    being a plane, the plane's signed distance to the other geom's centre) are within `gap_bound`."""
    out = np.empty(len(geom1), np.int64)
    count = 0
    for p in range(len(geom1)):
        a, b = geom1[p], geom2[p]
        if plane_side[p] == 1:
            a, b = b, a
        dx, dy, dz = xpos[b, 0] - xpos[a, 0], xpos[b, 1] - xpos[a, 1], xpos[b, 2] - xpos[a, 2]
        if plane_side[p] < 0:
            gap = np.sqrt(dx * dx + dy * dy + dz * dz)
        else:  # a plane's normal is its z axis: column 2 of the row-major xmat
            gap = xmat[a, 2] * dx + xmat[a, 5] * dy + xmat[a, 8] * dz
        if gap <= gap_bound[p]:
            out[count] = p
            count += 1
    return out[:count]


@numba.njit(cache=True)
def _rows(fromto: np.ndarray, near: np.ndarray, distances: np.ndarray, cdof: np.ndarray, com: np.ndarray,
          body1: np.ndarray, body2: np.ndarray, moves: np.ndarray, rate: float, minimum: float,
          relaxation: float) -> tuple[np.ndarray, np.ndarray]:
    """G (len(near), nv), h of the pairs `near` (see `CollisionLimit`); `rate` = gain / dt."""
    nv = cdof.shape[0]
    G = np.zeros((len(near), nv))
    h = np.empty(len(near))
    for r in range(len(near)):
        p = near[r]
        n0, n1, n2 = fromto[p, 3] - fromto[p, 0], fromto[p, 4] - fromto[p, 1], fromto[p, 5] - fromto[p, 2]
        length = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        if length > 1e-15:  # mjMINVAL; as mju_normalize3, a zero vector becomes the x axis
            n0, n1, n2 = n0 / length, n1 / length, n2 / length
        else:
            n0, n1, n2 = 1.0, 0.0, 0.0
        sign = -1.0 if distances[p] >= 0 else 1.0
        for side in range(2):
            body = body1[p] if side == 0 else body2[p]
            weight = sign if side == 1 else -sign  # n^T (J_p2 - J_p1)
            x = fromto[p, 3 * side] - com[0]
            y = fromto[p, 3 * side + 1] - com[1]
            z = fromto[p, 3 * side + 2] - com[2]
            c0, c1, c2 = y * n2 - z * n1, z * n0 - x * n2, x * n1 - y * n0  # (p - c) x n
            for k in range(nv):
                if moves[body, k]:
                    G[r, k] += weight * (c0 * cdof[k, 0] + c1 * cdof[k, 1] + c2 * cdof[k, 2]
                                         + n0 * cdof[k, 3] + n1 * cdof[k, 4] + n2 * cdof[k, 5])
        h[r] = rate * max(distances[p] - minimum, 0.0) + relaxation
    return G, h


def _moving_dofs(model: mujoco.MjModel) -> np.ndarray:
    """(nbody, nv) mask: DoF k moves body b (k belongs to b or to one of its ancestors)."""
    moves = np.zeros((model.nbody, model.nv), dtype=bool)
    for b in range(1, model.nbody):
        moves[b] = moves[model.body_parentid[b]]
        start = model.body_dofadr[b]
        moves[b, start : start + model.body_dofnum[b]] = True
    return moves


class CollisionLimit(mink.CollisionAvoidanceLimit):
    r"""The same constraint as `mink.CollisionAvoidanceLimit` (same pairs, rows and bounds), cheaper.

    For each geom pair closer than the detection distance :math:`d_{det}`, with closest points
    :math:`p_1, p_2` and unit normal :math:`n = (p_2 - p_1) / \|p_2 - p_1\|`,

    .. math:: \mathrm{sign}(d)\, n^T (J_{p_2} - J_{p_1}) \Delta q \ge
              -\text{gain} \cdot \max(0, d - d_{min}) / dt .

    What differs from mink is only how it is computed, in two compiled loops (numba) around MuJoCo's
    `mj_geomDistance`: mink's broad phase (bounding spheres; a plane against the other geom's bounding
    sphere), then, instead of two `mj_jac` calls per pair, every row from MuJoCo's motion subspaces
    (`cdof` = :math:`[\omega_k; v_k]` at the tree's subtree COM :math:`c`, as `mj_jac` uses them): for a
    point :math:`p` on body b, :math:`n^T J_p e_k = [k \text{ moves } b]\,(n^T v_k + \omega_k^T ((p - c)
    \times n))`. Rows of pairs beyond :math:`d_{det}` (all zeros in mink) are left out. The pairs'
    bodies must form one kinematic tree (besides the world), so :math:`c` is one point.

    `distances` holds, after each call, every pair's distance at that configuration (capped at
    :math:`d_{det}`), for `CollisionStepGuard` to reuse.
    """

    def __init__(self, model: mujoco.MjModel, geom_pairs, **kwargs):
        super().__init__(model, geom_pairs, **kwargs)
        self.pairs = np.array(self.geom_id_pairs, dtype=np.int64).reshape(-1, 2)
        self._pair_list = [(int(a), int(b)) for a, b in self.pairs]
        is_plane = model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
        if np.any(is_plane[self.pairs].all(axis=1)):
            raise ValueError("a collision pair of two planes")
        bodies = model.geom_bodyid[self.pairs].astype(np.int64)
        roots = set(model.body_rootid[bodies].ravel().tolist()) - {0}
        if len(roots) > 1:
            raise ValueError(f"the collision pairs' bodies span {len(roots)} kinematic trees; "
                             "CollisionLimit needs one")
        self._root = roots.pop() if roots else 0
        self._geom1, self._geom2 = self.pairs[:, 0].copy(), self.pairs[:, 1].copy()
        self._body1, self._body2 = bodies[:, 0].copy(), bodies[:, 1].copy()
        plane_side = np.where(is_plane[self._geom1], 0, np.where(is_plane[self._geom2], 1, -1))
        self._plane_side = plane_side.astype(np.int64)
        # centre distance (or a plane's signed distance) at which a pair can be within detection distance
        self._gap_bound = model.geom_rbound[self.pairs].sum(axis=1) + self.collision_detection_distance
        self._moves = _moving_dofs(model)
        self._fromto = np.zeros((len(self.pairs), 6))
        self._fromto_rows = list(self._fromto)  # row views, made once: mj_geomDistance writes into them
        self.distances = np.full(len(self.pairs), self.collision_detection_distance)

    def candidates(self, data: mujoco.MjData) -> np.ndarray:
        """Indices of the pairs whose bounding spheres (or sphere and plane) are within the detection
        distance: a lower bound on the distance, so no pair that would give a row is skipped."""
        return _broadphase(data.geom_xpos, data.geom_xmat, self._geom1, self._geom2, self._plane_side,
                           self._gap_bound)

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        model, data = self.model, configuration.data
        d_det, distances = self.collision_detection_distance, self.distances
        fromto, pairs = self._fromto_rows, self._pair_list
        distances[:] = d_det
        near = []
        for i in self.candidates(data).tolist():
            distance = distances[i] = mujoco.mj_geomDistance(model, data, *pairs[i], d_det, fromto[i])
            if distance < d_det:
                near.append(i)
        G, h = _rows(self._fromto, np.array(near, dtype=np.int64), distances, data.cdof,
                     data.subtree_com[self._root], self._body1, self._body2, self._moves, self.gain / dt,
                     self.minimum_distance_from_collisions, self.bound_relaxation)
        return mink.Constraint(G=G, h=h)
