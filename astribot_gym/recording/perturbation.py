"""DART-style perturbation of what the recorder executes (Laskey et al., 2017, "DART: Noise Injection for
Robust Imitation Learning").

The recorder executes a_exec(t) = a_expert(t) + g(t) n(t) and labels the frame with a_expert(t), so the
demonstrations visit states off the expert's path, each labelled with the expert's correction from there.
Two signals of this kind: the base velocity's (vx, vy, wz) and the hands' (a base-frame velocity x, y, z
by which both hands' targets are shifted together, so a held object is moved, not pulled apart).

The converse, a deliberate error (`Expert.label_offsets`): the expert executes a goal off by an offset and
the frame is labelled with the goal less that offset, the one it meant (a grasp missed on purpose, so
that the demonstrations show a miss and its retry while no label aims beside the object).

- n(t): per axis, a C2 random signal: the cubic spline (scipy) through i.i.d. N(0, sigma^2) knots every
  `period` seconds. Its rate of change stays of the order of 6 sigma / period^2 (0.24 m/s^2 for sigma
  0.04 m/s and a 1 s period).
- g(t) in [0, 1]: rises while the expert corrects what is perturbed (`Expert.perturbable`,
  `Expert.hands_perturbable`) and falls otherwise, by dt / `ramp` per step, so a perturbation starts and
  ends smoothly and acts only where the expert's next commands correct it (an open-loop command, e.g. a
  base at rest during a grasp, or hands holding still, would drift uncorrected).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from scipy.interpolate import CubicSpline

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm


class Perturbation:
    """g(t) n(t) of one episode, stepped once per control step (`cv.CONTROL_DT`)."""

    def __init__(
        self, sigma: Sequence[float], rng: np.random.Generator, horizon: float, period: float = 1.0,
        ramp: float = 0.5,
    ):
        sigma = np.asarray(sigma, dtype=np.float64)
        if sigma.shape != (3,) or np.any(sigma < 0) or not np.all(np.isfinite(sigma)):
            raise ValueError(f"sigma must be 3 finite non-negative values, got {sigma.tolist()}")
        if period <= 0 or ramp <= 0 or horizon <= 0:
            raise ValueError(f"period, ramp and horizon must be positive, got {period}, {ramp}, {horizon}")
        knots = np.arange(0.0, horizon + 2 * period, period)
        self._signal = CubicSpline(knots, rng.standard_normal((len(knots), 3)) * sigma, axis=0)
        self._end = knots[-1]
        self._ramp = ramp
        self._gain = 0.0
        self._steps = 0

    def __call__(self, active: bool) -> np.ndarray:
        """This step's g(t) n(t) (3,), g rising while `active`, falling otherwise."""
        change = cv.CONTROL_DT / self._ramp
        self._gain = min(1.0, self._gain + change) if active else max(0.0, self._gain - change)
        t = min(self._steps * cv.CONTROL_DT, self._end)
        self._steps += 1
        return self._gain * self._signal(t)


def perturbed(
    action: np.ndarray, targets: Mapping[str, np.ndarray], representation: str,
    base_velocity: np.ndarray | None = None, hand_velocity: np.ndarray | None = None,
) -> np.ndarray:
    """`action` (a copy) with `base_velocity` (vx, vy, wz) added to its base command and both arms' target
    motion from `targets` (the controller's, base frame) followed by a base-frame translation of
    `hand_velocity` (m/s) times one control step."""
    executed = np.array(action, dtype=np.float64)
    if base_velocity is not None:
        executed[cv.EE_ACTION_SLICES["base"]] += base_velocity
    if hand_velocity is not None:
        step = np.asarray(hand_velocity) * cv.CONTROL_DT
        executed = shifted(executed, targets, representation, {arm: step for arm in cv.ARMS})
    return executed


def shifted(
    action: np.ndarray, targets: Mapping[str, np.ndarray], representation: str, shifts: Mapping[str, np.ndarray],
) -> np.ndarray:
    """`action` (a copy) whose arm `arm` moves from `targets[arm]` (base frame) to the goal it commands
    translated by `shifts[arm]` (m, base frame); arms without a shift are left as they are."""
    out = np.array(action, dtype=np.float64)
    for arm, shift in shifts.items():
        block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
        goal = pm.apply(targets[arm], out[block], representation)
        goal[:3] += shift
        out[block] = pm.delta(targets[arm], goal, representation)
    return out
