"""Many box-constrained QPs sharing one Hessian (RTG's fast path)."""

from __future__ import annotations

import daqp
import numpy as np
from scipy.linalg import cho_solve

_BIG = 1e30  # DAQP's 'no bound'


class BoxQPError(RuntimeError):
    """The active-set solver reported no solution for some problems."""

    def __init__(self, unsolved: list[int]):
        super().__init__(f"box QP failed for columns {unsolved}")
        self.unsolved = unsolved


def solve_box_qps(
    H: np.ndarray,
    H_cholesky: tuple[np.ndarray, bool],
    g: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
) -> np.ndarray:
    r"""Solve, for every column d:  min_u  1/2 u^T H u + g_d^T u  s.t.  low_d <= u <= high_d.

    The Cholesky factor of the shared positive-definite H gives every unconstrained minimizer with one
    triangular solve; only the columns whose minimizer leaves its box are solved again, with DAQP's
    dual active-set method (exact; about 25 us for 32 variables here).

    Args:
        H: (K, K) Hessian, positive definite; H_cholesky: `scipy.linalg.cho_factor(H)`.
        g: (K, D) linear terms, one problem per column.
        low, high: (K, D) bounds, low <= high (+-inf allowed).

    Returns:
        (K, D) minimizers.

    Raises:
        BoxQPError: if DAQP found no solution for some columns.
    """
    u = cho_solve(H_cholesky, -g)
    failed = []
    for d in np.flatnonzero(np.any((u < low) | (u > high), axis=0)):
        x, _, exitflag, _ = daqp.solve(
            H, g[:, d].copy(), np.zeros((0, H.shape[0])), np.minimum(high[:, d], _BIG), np.maximum(low[:, d], -_BIG)
        )
        if exitflag < 1:
            failed.append(int(d))
        else:
            u[:, d] = np.clip(x, low[:, d], high[:, d])
    if failed:
        raise BoxQPError(failed)
    return u
