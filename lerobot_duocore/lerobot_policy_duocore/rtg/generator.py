"""The paper's real-time trajectory generation: action chunks in, one smooth bounded command stream out."""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lerobot_policy_duocore.rtg.blend_qp import TIGHT, BlendProblem, solve_fast, solve_sparse
from lerobot_policy_duocore.rtg.box_qp import BoxQPError
from lerobot_policy_duocore.rtg.config import FAST, RTGConfig
from lerobot_policy_duocore.rtg.trajectory import ControlPointTrajectory

#: Fixed control points after the span of the takeover time (the span's own; see `update`).
_FIXED_AHEAD = 2


@dataclass
class RTGUpdate:
    """What one `update` did.

    delay: t1, time from the chunk's observation to its arrival (s, measured); processing: t2 (s,
    measured wall time); takeover: when the new trajectory starts to differ from the old one;
    discarded: chunk steps already in the past at takeover; dropped: the whole chunk was outdated
    (latency longer than the chunk) and the executing trajectory was kept; fallback: None, or which
    fallback was used.
    """

    delay: float
    processing: float
    takeover: float
    discarded: int
    dropped: bool = False
    fallback: str | None = None


def _resample(chunk: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """The chunk linearly interpolated at fractional step indices (held beyond its ends)."""
    steps = np.clip(steps, 0, len(chunk) - 1)
    low = np.minimum(np.floor(steps).astype(int), len(chunk) - 2)
    w = (steps - low)[:, None]
    return (1.0 - w) * chunk[low] + w * chunk[low + 1]


class RealTimeTrajectoryGenerator:
    r"""RTG (the paper's "Real-time Trajectory Generation Module") for D-dimensional commands.

    The executing trajectory A_old is a `ControlPointTrajectory` on a grid of step h = 1 / fps. A chunk
    A_new[0 : T] stamped with its observation time t = 0 arrives when it arrives; the delay t1 is
    measured (arrival minus stamp, never assumed), t2 is RTG's own time, estimated from its last
    updates (or fixed, `fixed_processing_time`). Then: (1) chunk steps before the takeover
    t_s = now + t2 are discarded; (2) A_old keeps executing until t_s (exactly: the control points
    shaping the span of t_s stay, so the curves agree up to the next grid point); (3) from there the
    free control points solve the blending QP (`blend_qp`): S1 smoothing, S2 deviation from A_old
    weighted W1(t) = exp(-(t - t_s) / decay) up to t_f = t_s + blend_horizon, S3 deviation from A_new
    weighted W2 = 1 - W1, C1 per-dimension velocity limits. The first chunk after `reset` uses
    S1 + S3 (weight 1) + C1 from the reset pose. The result is a C2 cubic B-spline whose velocity
    never exceeds the limits, at any time (see `ControlPointTrajectory`); sample it at any rate
    (250 Hz for the servos).

    Fallbacks (no NaN ever leaves): the fast path's active-set failure -> the sparse formulation with
    clarabel -> keep the executing trajectory (it holds at its end) and report it. A chunk that is
    entirely outdated is dropped the same way. Non-finite or mis-shaped input raises ValueError.

    Args:
        config: `RTGConfig`.
        velocity_limits: (D,) per-dimension limits (units per second; inf for none).
        clock: time source for `update` without `now` (default `time.monotonic`).

    Attributes:
        fixed_processing_time: the t2 every takeover is planned with (s); None (default): the running
            mean of the measured update times, from `config.processing_time` on. Callers on a simulated
            clock fix it, so that a run does not depend on the machine's load and repeats bit for bit.
    """

    def __init__(self, config: RTGConfig, velocity_limits: Sequence[float], clock=time.monotonic):
        limits = np.asarray(velocity_limits, dtype=np.float64)
        if limits.ndim != 1 or np.any(np.isnan(limits)) or np.any(limits <= 0):
            raise ValueError("velocity_limits must be a 1-D sequence of positive numbers (inf allowed)")
        self.config = config
        self.dim = len(limits)
        self.velocity_limits = limits * config.velocity_scale
        self.step = 1.0 / config.fps
        self.clock = clock
        self.trajectory: ControlPointTrajectory | None = None
        self._has_chunk = False
        self._end = 0  # last control point index of the executing chunk
        self._processing = config.processing_time
        self.fixed_processing_time: float | None = None
        #: Reports of the updates since `reset`.
        self.updates: list[RTGUpdate] = []

    def reset(self, position: Sequence[float], time: float | None = None) -> None:
        """Hold `position` (D,) from `time` on (default: now); the next chunk blends from there."""
        position = self._checked(np.asarray(position, dtype=np.float64), (self.dim,), "position")
        now = self.clock() if time is None else float(time)
        self.trajectory = ControlPointTrajectory(now, self.step, position)
        self._has_chunk = False
        self._processing = self.config.processing_time
        self.updates = []

    def update(self, chunk: np.ndarray, observation_time: float, now: float | None = None) -> RTGUpdate:
        """Blend a new (T, D) chunk, whose step i is meant for time observation_time + i / fps."""
        if self.trajectory is None:
            raise RuntimeError("RTG: call reset(position, time) before the first chunk")
        chunk = np.asarray(chunk, dtype=np.float64)
        if chunk.ndim != 2 or chunk.shape[1] != self.dim or len(chunk) < 2:
            raise ValueError(f"RTG: a chunk must have shape (T >= 2, {self.dim}), got {chunk.shape}")
        self._checked(chunk, chunk.shape, "chunk")
        if not math.isfinite(observation_time):
            raise ValueError("RTG: observation_time must be finite")
        start = time.perf_counter()
        now = self.clock() if now is None else float(now)
        traj, h = self.trajectory, self.step
        processing = self._processing if self.fixed_processing_time is None else self.fixed_processing_time
        takeover = now + processing
        fixed = traj.span(takeover) + _FIXED_AHEAD  # last control point kept
        first_free, last = fixed + 1, traj.span(observation_time + (len(chunk) - 1) * h)
        delay = now - observation_time
        discarded = min(len(chunk), max(0, math.ceil((traj.grid_time(first_free) - observation_time) / h - 1e-9)))
        if last < first_free:  # latency longer than the chunk: nothing of it is still ahead
            return self._report(RTGUpdate(delay, 0.0, takeover, len(chunk), dropped=True), start)
        indices = np.arange(first_free, last + 1)
        grid = traj.grid_time(indices)
        new = _resample(chunk, (grid - observation_time) / h)
        reference = new
        if self._has_chunk:  # S2 up to t_f, and only where A_old exists
            since = grid - takeover
            counts = (since <= self.config.blend_horizon) & (indices <= self._end)
            w_old = np.where(counts, np.exp(-np.maximum(since, 0.0) / self.config.blend_decay), 0.0)[:, None]
            reference = w_old * traj.point(indices) + (1.0 - w_old) * new
        anchor = traj.point(fixed)
        problem = BlendProblem(
            anchor=anchor,
            anchor_step=anchor - traj.point(fixed - 1),
            reference=reference,
            max_step=self.velocity_limits * h,
            smoothing=self.config.smoothing,
        )
        points, fallback = self._solve(problem)
        if points is None:
            return self._report(RTGUpdate(delay, 0.0, takeover, discarded, fallback=fallback), start)
        traj.splice(fixed, points)
        traj.forget_before(now)
        self._has_chunk, self._end = True, last
        return self._report(RTGUpdate(delay, 0.0, traj.grid_time(fixed - 1), discarded, fallback=fallback), start)

    def _solve(self, problem: BlendProblem) -> tuple[np.ndarray | None, str | None]:
        """Free control points and the fallback used (None if the configured solver succeeded)."""
        attempts = [self.config.solver] + (["clarabel"] if self.config.solver != "clarabel" else [])
        for i, solver in enumerate(attempts):
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    points = solve_fast(problem) if solver == FAST else solve_sparse(problem, solver, **TIGHT.get(solver, {}))
                if np.all(np.isfinite(points)):
                    return points, (None if i == 0 else f"solved with {solver}")
            except (BoxQPError, RuntimeError, ValueError, np.linalg.LinAlgError):
                pass
        return None, "kept the executing trajectory (no solver succeeded)"

    def _report(self, report: RTGUpdate, start: float) -> RTGUpdate:
        report.processing = time.perf_counter() - start
        self._processing = 0.8 * self._processing + 0.2 * report.processing
        self.updates.append(report)
        return report

    @staticmethod
    def _checked(array: np.ndarray, shape: tuple[int, ...], name: str) -> np.ndarray:
        if array.shape != shape:
            raise ValueError(f"RTG: {name} must have shape {shape}, got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"RTG: {name} contains NaN or inf")
        return array

    def position(self, t: float | np.ndarray) -> np.ndarray:
        """Command(s) at time(s) t: (D,) or (N, D)."""
        if self.trajectory is None:
            raise RuntimeError("RTG: call reset(position, time) first")
        return self.trajectory(t)

    def velocity(self, t: float | np.ndarray) -> np.ndarray:
        if self.trajectory is None:
            raise RuntimeError("RTG: call reset(position, time) first")
        return self.trajectory.velocity(t)
