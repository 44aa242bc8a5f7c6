"""A command trajectory as a uniform cubic B-spline over control points on a fixed time grid."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline

#: Control points that shape one span of a cubic B-spline.
ORDER = 4


class ControlPointTrajectory:
    r"""s(t) = sum_j c_j B((t - g_j) / h), g_j = origin + j h, B the centred cubic B-spline.

    Why this form: its derivative is a quadratic B-spline whose coefficients are (c_j - c_{j-1}) / h,
    so |s'(t)| <= max_j |c_j - c_{j-1}| / h everywhere (convex hull property): bounding the control
    points' steps bounds the velocity of the continuous curve, between grid points too. And the curve
    on [g_k, g_{k+1}) depends on c_{k-1} .. c_{k+2} only, so replacing the control points after
    c_{k+2} changes nothing before g_{k+1}: splices are C2-continuous by construction.

    Control points are stored for global indices `first .. last`; past the last one the curve holds
    (the last point repeated), before the first it holds the first.
    """

    def __init__(self, origin: float, step: float, position: np.ndarray):
        self.origin = float(origin)
        self.step = float(step)
        self.first = -ORDER
        self.points = np.repeat(np.asarray(position, dtype=np.float64)[None], 2 * ORDER, axis=0)
        self._spline: BSpline | None = None

    @property
    def last(self) -> int:
        return self.first + len(self.points) - 1

    def grid_time(self, index: np.ndarray | int) -> np.ndarray:
        return self.origin + np.asarray(index) * self.step

    def span(self, t: float) -> int:
        """Global index k of the grid interval [g_k, g_k+1) containing t."""
        return int(np.floor((t - self.origin) / self.step + 1e-9))

    def point(self, index: int | np.ndarray) -> np.ndarray:
        """Control point(s) at global index(es) (the held end values outside the stored ones)."""
        return self.points[np.clip(np.asarray(index) - self.first, 0, len(self.points) - 1)]

    def splice(self, last_kept: int, new_points: np.ndarray) -> None:
        """Keep control points up to global index `last_kept`, then `new_points` (K, D), then hold."""
        kept = self.point(np.arange(self.first, last_kept + 1))
        tail = np.repeat(new_points[-1:] if len(new_points) else kept[-1:], ORDER, axis=0)
        self.points = np.concatenate([kept, new_points, tail])
        self._spline = None

    def forget_before(self, t: float) -> None:
        """Drop control points no longer needed for times >= t."""
        drop = self.span(t) - ORDER - self.first
        if drop > 0 and len(self.points) - drop > 2 * ORDER:
            self.points = self.points[drop:]
            self.first += drop
            self._spline = None

    def _build(self) -> None:
        """The scipy B-spline of the current control points (built lazily, after changes)."""
        if self._spline is None:
            n = len(self.points)
            knots = self.grid_time(np.arange(self.first - 2, self.first + n + 2))
            self._spline = BSpline(knots, self.points, 3, extrapolate=False)
            self._velocity = self._spline.derivative()
            # Where the curve is defined by stored points: [g_{first+1}, g_{last-1}].
            self._domain = (knots[3], knots[n])

    def __call__(self, t: np.ndarray | float) -> np.ndarray:
        """Positions at times t: (D,) for a scalar, (N, D) for an array."""
        self._build()
        return self._spline(np.clip(t, *self._domain))

    def velocity(self, t: np.ndarray | float) -> np.ndarray:
        """Velocities at times t (zero where the curve holds)."""
        self._build()
        t = np.asarray(t, dtype=np.float64)
        inside = (t >= self._domain[0]) & (t <= self._domain[1])
        return np.where(np.expand_dims(inside, -1), self._velocity(np.clip(t, *self._domain)), 0.0)
