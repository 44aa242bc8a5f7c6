"""Tipping protection: keep the whole-body centre of mass over the base's support polygon."""

from __future__ import annotations

import mink
import mujoco
import numba
import numpy as np

#: Wheel contact rectangle of the S1 base in the base frame (m): front wheels at x = +0.216,
#: y = +-0.216; rear wheels at x = -0.216, y = +-0.211 (fact table), taken as a rectangle.
S1_SUPPORT_POLYGON = np.array([[0.2163, 0.2113], [-0.2163, 0.2113], [-0.2163, -0.2113], [0.2163, -0.2113]])


class ComTippingLimit(mink.Limit):
    r"""Keeps the ground projection of the robot's centre of mass inside its support polygon.

    The polygon (convex, counter-clockwise vertices in the frame of `root_body`) is shrunk by `margin`.
    With :math:`c_b` the COM in the root frame and edge :math:`i` given by outward normal :math:`n_i`
    and offset :math:`d_i`, the linearised constraint on a displacement :math:`\Delta q` is

    .. math::  n_i^T J_{xy} \Delta q \le \text{gain} \cdot \max(0,\; d_i - \text{margin} - n_i^T c_b),

    where :math:`J_{xy}` is the planar part of the COM Jacobian expressed in the root frame, with the
    columns of the root's own DoF zeroed (moving the base carries the polygon along). Inside the polygon
    the COM may approach an edge at a rate proportional to its distance; outside it may only move back.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        root_body: str = "base",
        polygon: np.ndarray = S1_SUPPORT_POLYGON,
        margin: float = 0.05,
        gain: float = 0.5,
    ):
        polygon = np.asarray(polygon, dtype=np.float64)
        edges = np.roll(polygon, -1, axis=0) - polygon
        turns = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
        if np.any(turns <= 0):
            raise ValueError("support polygon must be convex with counter-clockwise vertices")
        normals = np.column_stack([edges[:, 1], -edges[:, 0]])
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        self.model = model
        self.root = model.body(root_body).id
        self.normals = normals
        self.offsets = np.einsum("ij,ij->i", normals, polygon)
        self.margin = margin
        self.gain = gain
        # DoF that move the root body itself: they move the polygon with the COM.
        body, root_dofs = self.root, []
        while body > 0:
            start, count = model.body_dofadr[body], model.body_dofnum[body]
            root_dofs.extend(range(start, start + count))
            body = model.body_parentid[body]
        self._root_dofs = np.array(root_dofs, dtype=np.int64)
        self._jac = np.zeros((3, model.nv))

    def com_in_root_frame(self, data: mujoco.MjData) -> np.ndarray:
        """Planar COM (x, y) of the root's subtree in the root frame (needs mj_comPos / mj_forward)."""
        rot = data.xmat[self.root].reshape(3, 3)
        return (rot.T @ (data.subtree_com[self.root] - data.xpos[self.root]))[:2]

    def slack(self, data: mujoco.MjData) -> np.ndarray:
        """Distance of the COM inside each (shrunk) edge; negative means outside."""
        return self.offsets - self.margin - self.normals @ self.com_in_root_frame(data)

    def compute_qp_inequalities(self, configuration: mink.Configuration, dt: float) -> mink.Constraint:
        del dt  # the bound is positional
        data = configuration.data
        mujoco.mj_jacSubtreeCom(self.model, data, self._jac, self.root)
        G = _polygon_rows(self._jac, data.xmat[self.root], self.normals, self._root_dofs)
        h = self.gain * np.maximum(self.slack(data), 0.0)
        return mink.Constraint(G=G, h=h)


@numba.njit(cache=True)
def _polygon_rows(jac: np.ndarray, xmat: np.ndarray, normals: np.ndarray,
                  root_dofs: np.ndarray) -> np.ndarray:
    """`ComTippingLimit`'s G = N (R^T J)_xy with the root's DoF columns zeroed, from the world COM
    Jacobian J (3, nv), the root's row-major rotation R and the edge normals N."""
    G = np.zeros((len(normals), jac.shape[1]))
    for e in range(len(normals)):
        for k in range(jac.shape[1]):
            for a in range(2):  # (R^T J)_ak = sum_i R[i, a] J[i, k]
                local = xmat[a] * jac[0, k] + xmat[3 + a] * jac[1, k] + xmat[6 + a] * jac[2, k]
                G[e, k] += normals[e, a] * local
        for k in root_dofs:
            G[e, k] = 0.0
    return G
