r"""RTG's blending QP, in two equivalent formulations: the fast per-dimension one and a generic sparse one.

Free control points c_1 .. c_K follow the fixed c_0 (the anchor) and c_{-1} = c_0 - u_0. With
r_i = W1_i o_i + W2_i n_i the blended reference (old trajectory o, new chunk n, W1 + W2 = 1, so
W1 (c - o)^2 + W2 (c - n)^2 = (c - r)^2 + const), each dimension solves

.. math:: \min_c \sum_{i=1}^K (c_i - r_i)^2 + \lambda \sum_{i=1}^K (c_i - 2 c_{i-1} + c_{i-2})^2
          \quad \text{s.t.} \quad |c_i - c_{i-1}| \le \bar v h \quad (S3 + S2, S1, C1).

Dimensions do not interact, and scaling a dimension scales all its terms alike, so the weights need
no units. In velocity variables u_i = c_i - c_{i-1} (c = c_0 + L u, L lower-triangular ones) the
constraints are a box and the Hessian H = L^T L + \lambda D^T D (D: first differences) is the same for
every dimension: one Cholesky factor serves all of them (`solve_fast`). `solve_sparse` states the
same problem over all dimensions at once in position variables, for any qpsolvers backend.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import qpsolvers
from scipy import sparse
from scipy.linalg import cho_factor

from lerobot_policy_duocore.rtg.box_qp import solve_box_qps


@dataclass
class BlendProblem:
    """One blending QP. anchor (D,): c_0; anchor_step (D,): u_0 = c_0 - c_{-1}; reference (K, D): r;
    max_step (D,): the largest |c_i - c_{i-1}| (velocity limit times grid step, may be inf);
    smoothing: lambda."""

    anchor: np.ndarray
    anchor_step: np.ndarray
    reference: np.ndarray
    max_step: np.ndarray
    smoothing: float


@lru_cache(maxsize=64)
def _velocity_hessian(K: int, smoothing: float) -> tuple[np.ndarray, tuple[np.ndarray, bool], np.ndarray]:
    L = np.tril(np.ones((K, K)))
    D = np.eye(K) - np.eye(K, k=-1)
    H = L.T @ L + smoothing * D.T @ D
    return H, cho_factor(H), L


def solve_fast(problem: BlendProblem) -> np.ndarray:
    """The (K, D) free control points, through per-dimension box QPs in velocity variables."""
    K = len(problem.reference)
    H, H_cholesky, L = _velocity_hessian(K, float(problem.smoothing))
    b = problem.reference - problem.anchor
    g = -(L.T @ b)
    g[0] -= problem.smoothing * problem.anchor_step  # D^T e with e = (u_0, 0, ..., 0)
    bound = np.broadcast_to(problem.max_step, b.shape)
    u = solve_box_qps(H, H_cholesky, g, -bound, bound)
    return problem.anchor + np.cumsum(u, axis=0)


def sparse_problem(problem: BlendProblem) -> qpsolvers.Problem:
    """The same QP over all dimensions in position variables x = vec(c) (dimension-major)."""
    K, D = problem.reference.shape
    c0, u0 = problem.anchor, problem.anchor_step
    lam = problem.smoothing
    second = sparse.diags([np.ones(K), -2 * np.ones(K - 1), np.ones(K - 2)], [0, -1, -2], shape=(K, K), format="csc")
    first = sparse.diags([np.ones(K), -np.ones(K - 1)], [0, -1], shape=(K, K), format="csc")
    P_one = (sparse.identity(K, format="csc") + lam * (second.T @ second)).tocsc()
    P = sparse.kron(sparse.identity(D), P_one, format="csc")
    # Second differences with the fixed points: kappa_1 = -2 c_0 + c_{-1} = -c_0 - u_0, kappa_2 = c_0.
    kappa = np.zeros((K, D))
    kappa[0] = -c0 - u0
    if K > 1:
        kappa[1] = c0
    q = (-problem.reference + lam * (second.T @ kappa)).T.ravel()
    beta = np.zeros((K, D))
    beta[0] = -c0  # first differences: B c + beta, B c_1 = c_1, with c_0 moved to beta
    B = sparse.kron(sparse.identity(D), first, format="csc")
    finite = np.broadcast_to(np.isfinite(problem.max_step), (K, D)).T.ravel()
    step = np.broadcast_to(problem.max_step, (K, D)).T.ravel()[finite]
    rows = B[finite]
    offset = beta.T.ravel()[finite]
    G = sparse.vstack([rows, -rows], format="csc")
    h = np.concatenate([step - offset, step + offset])
    return qpsolvers.Problem(P, q, G, h)


#: Tolerances for the generic path when it stands in for the fast one (clarabel's defaults leave
#: about 1e-4 of error on these problems; these give about 1e-6).
TIGHT = {"clarabel": {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}}


def solve_sparse(problem: BlendProblem, solver: str, **options) -> np.ndarray:
    """The (K, D) free control points from the generic sparse formulation with a qpsolvers backend
    (`options` go to the solver, e.g. `**TIGHT["clarabel"]`).

    Raises:
        RuntimeError: if the solver finds no solution.
    """
    K, D = problem.reference.shape
    solution = qpsolvers.solve_problem(sparse_problem(problem), solver=solver, **options)
    if not solution.found or solution.x is None or not np.all(np.isfinite(solution.x)):
        raise RuntimeError(f"RTG blending QP: {solver} found no solution")
    return solution.x.reshape(D, K).T
