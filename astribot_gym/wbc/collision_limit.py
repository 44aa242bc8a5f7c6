"""mink's collision avoidance limit, assembled in one vectorized pass, keeping the distances it found."""

from __future__ import annotations

import mink
import mujoco
import numpy as np


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (n, 3) arrays (np.cross costs more than this on small arrays)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _moving_dofs(model: mujoco.MjModel) -> np.ndarray:
    """(nbody, nv) mask: DoF k moves body b (k belongs to b or to one of its ancestors)."""
    moves = np.zeros((model.nbody, model.nv))
    for b in range(1, model.nbody):
        moves[b] = moves[model.body_parentid[b]]
        start = model.body_dofadr[b]
        moves[b, start : start + model.body_dofnum[b]] = 1.0
    return moves


class CollisionLimit(mink.CollisionAvoidanceLimit):
    r"""The same constraint as `mink.CollisionAvoidanceLimit` (same pairs, rows and bounds), cheaper.

    For each geom pair closer than the detection distance :math:`d_{det}`, with closest points
    :math:`p_1, p_2` and unit normal :math:`n = (p_2 - p_1) / \|p_2 - p_1\|`,

    .. math:: \mathrm{sign}(d)\, n^T (J_{p_2} - J_{p_1}) \Delta q \ge
              -\text{gain} \cdot \max(0, d - d_{min}) / dt .

    What differs from mink is only how it is computed: instead of two `mj_jac` calls per pair, all rows
    at once from MuJoCo's motion subspaces (`cdof` = :math:`[\omega_k; v_k]` at the root's subtree COM
    :math:`c`, as `mj_jac` uses them): for a point :math:`p` on body b,
    :math:`n^T J_p e_k = [k \text{ moves } b]\,(n^T v_k + \omega_k^T ((p - c) \times n))`; and rows of
    pairs beyond :math:`d_{det}` (all zeros in mink) are left out. The broad phase is mink's (bounding spheres; a plane against the other
    geom's bounding sphere).

    `distances` holds, after each call, every pair's distance at that configuration (capped at
    :math:`d_{det}`), for `CollisionStepGuard` to reuse.
    """

    def __init__(self, model: mujoco.MjModel, geom_pairs, **kwargs):
        super().__init__(model, geom_pairs, **kwargs)
        self.pairs = np.array(self.geom_id_pairs, dtype=int).reshape(-1, 2)
        self._pair_list = [(int(a), int(b)) for a, b in self.pairs]
        is_plane = model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
        if np.any(is_plane[self.pairs].all(axis=1)):
            raise ValueError("a collision pair of two planes")
        plane_first = is_plane[self.pairs[:, 0]]
        self._plane_pair = is_plane[self.pairs].any(axis=1)
        self._plane = np.where(plane_first, self.pairs[:, 0], self.pairs[:, 1])
        self._other = np.where(plane_first, self.pairs[:, 1], self.pairs[:, 0])
        self._any_plane = bool(self._plane_pair.any())
        # centre distance (or a plane's signed distance) at which a pair can be within detection distance
        self._gap_bound = model.geom_rbound[self.pairs].sum(axis=1) + self.collision_detection_distance
        self._pair_bodies = model.geom_bodyid[self.pairs]
        self._moves = _moving_dofs(model)[self._pair_bodies]  # (pairs, 2, nv): DoF k moves the side's body
        self._roots = model.body_rootid[self._pair_bodies]
        self._fromto = np.zeros((len(self.pairs), 6))
        self.distances = np.full(len(self.pairs), self.collision_detection_distance)

    def candidates(self, data: mujoco.MjData) -> np.ndarray:
        """Indices of the pairs whose bounding spheres (or sphere and plane) are within the detection
        distance: a lower bound on the distance, so no pair that would give a row is skipped."""
        xpos = data.geom_xpos
        diff = xpos[self._other] - xpos[self._plane]
        if self._any_plane:
            normal = data.geom_xmat[self._plane][:, 2::3]  # a plane's normal is its z axis
            plane_gap = np.einsum("pi,pi->p", normal, diff)
            gap = np.where(self._plane_pair, plane_gap, np.sqrt(np.einsum("pi,pi->p", diff, diff)))
        else:
            gap = np.sqrt(np.einsum("pi,pi->p", diff, diff))
        return np.flatnonzero(gap <= self._gap_bound)

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        model, data = self.model, configuration.data
        d_det = self.collision_detection_distance
        distances, fromto, pairs = self.distances, self._fromto, self._pair_list
        distances[:] = d_det
        idx = self.candidates(data).tolist()
        for i in idx:
            distances[i] = mujoco.mj_geomDistance(model, data, *pairs[i], d_det, fromto[i])
        near = np.array(idx, dtype=int)
        near = near[np.abs(distances[near] - d_det) >= 1e-12]
        if len(near) == 0:
            return mink.Constraint(G=np.zeros((0, model.nv)), h=np.zeros(0))
        p1, p2 = fromto[near, :3], fromto[near, 3:]
        normal = p2 - p1
        length = np.sqrt(np.einsum("ni,ni->n", normal, normal))[:, None]
        # as mju_normalize3: a zero vector becomes the x axis
        normal = np.where(length > mujoco.mjMINVAL, normal / np.maximum(length, mujoco.mjMINVAL), [1.0, 0.0, 0.0])
        cdof, com = data.cdof, data.subtree_com
        along = normal @ cdof[:, 3:].T  # n . v_k, (near, nv)
        roots = self._roots[near]
        turn2 = _cross(p2 - com[roots[:, 1]], normal) @ cdof[:, :3].T
        turn1 = _cross(p1 - com[roots[:, 0]], normal) @ cdof[:, :3].T
        moves = self._moves[near]
        rows = moves[:, 1] * (along + turn2) - moves[:, 0] * (along + turn1)
        dist = distances[near]
        h = self.gain * np.maximum(dist - self.minimum_distance_from_collisions, 0.0) / dt + self.bound_relaxation
        G = np.where(dist[:, None] >= 0, -rows, rows)
        return mink.Constraint(G=G, h=h)
