"""DART-style perturbation of the executed base velocity (Laskey et al., 2017, "DART: Noise Injection for
Robust Imitation Learning").

The recorder executes v_exec(t) = v_expert(t) + g(t) n(t) and labels the frame with v_expert(t), so the
demonstrations visit states off the expert's path, each labelled with the expert's correction from there.

- n(t): per axis (vx, vy, wz), a C2 random signal: the cubic spline (scipy) through i.i.d. N(0, sigma^2)
  knots every `period` seconds. Its acceleration stays of the order of 6 sigma / period^2 (0.24 m/s^2
  for sigma 0.04 m/s and a 1 s period), gentle beside the base's 2 m/s^2 command ramp.
- g(t) in [0, 1]: rises while the expert's base command is a feedback law and its plan allows it
  (`Expert.perturbable`) and falls otherwise, by dt / `ramp` per step, so a perturbation starts and
  ends smoothly and acts only where the expert corrects it (an open-loop base, e.g. at rest during a
  grasp, would drift uncorrected).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.interpolate import CubicSpline

from astribot_gym import conventions as cv


class BasePerturbation:
    """The perturbation of one episode, stepped once per control step (`cv.CONTROL_DT`)."""

    def __init__(
        self, sigma: Sequence[float], rng: np.random.Generator, horizon: float, period: float = 1.0,
        ramp: float = 0.5,
    ):
        sigma = np.asarray(sigma, dtype=np.float64)
        if sigma.shape != (3,) or np.any(sigma < 0) or not np.all(np.isfinite(sigma)):
            raise ValueError(f"sigma must be 3 finite non-negative values (vx, vy, wz), got {sigma.tolist()}")
        if period <= 0 or ramp <= 0 or horizon <= 0:
            raise ValueError(f"period, ramp and horizon must be positive, got {period}, {ramp}, {horizon}")
        knots = np.arange(0.0, horizon + 2 * period, period)
        self._signal = CubicSpline(knots, rng.standard_normal((len(knots), 3)) * sigma, axis=0)
        self._end = knots[-1]
        self._ramp = ramp
        self._gain = 0.0
        self._steps = 0

    def __call__(self, action: np.ndarray, active: bool) -> np.ndarray:
        """`action` with the perturbation of this step added to its base velocity (a copy)."""
        change = cv.CONTROL_DT / self._ramp
        self._gain = min(1.0, self._gain + change) if active else max(0.0, self._gain - change)
        t = min(self._steps * cv.CONTROL_DT, self._end)
        self._steps += 1
        executed = np.array(action, dtype=np.float64)
        executed[cv.EE_ACTION_SLICES["base"]] += self._gain * self._signal(t)
        return executed
