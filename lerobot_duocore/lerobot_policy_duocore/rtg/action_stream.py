"""RTG on one robot's actions: policy chunks of a representation in, smoothed actions of it out."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lerobot_policy_duocore.rtg.action_space import ActionSpace, default_velocity_limits
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator, RTGUpdate


class RTGActionStream:
    """`RealTimeTrajectoryGenerator` in the blending space of `ActionSpace(representation)`.

    `add_chunk` composes a chunk from the target issued just before its first step (the blended
    trajectory at observation_time - 1 / fps) and blends it in; `action(t)` issues the target at t and
    returns the action that moves the previously issued target there (call it at any rate: 20 Hz for
    env steps, 250 Hz for servo ticks).

    Args:
        config: `RTGConfig`.
        representation: the actions' representation (`astribot_gym.conventions.ACTION_REPRESENTATIONS`).
        velocity_limits: limits of the blending space (default `default_velocity_limits`).
    """

    def __init__(self, config: RTGConfig, representation: str, velocity_limits: Sequence[float] | None = None):
        self.config = config
        self.space = ActionSpace(representation)
        limits = default_velocity_limits(representation) if velocity_limits is None else list(velocity_limits)
        if len(limits) != self.space.dim:
            raise ValueError(f"{representation}: {self.space.dim} velocity limits expected, got {len(limits)}")
        self.rtg = RealTimeTrajectoryGenerator(config, limits)
        self._issued: np.ndarray | None = None
        #: The last chunk as RTG received it, in the blending space (for recordings).
        self.last_blended: np.ndarray | None = None

    def reset(self) -> None:
        """Forget everything (a new episode): the next chunk starts from rest."""
        self.rtg.trajectory = None
        self._issued = None
        self.last_blended = None

    @property
    def started(self) -> bool:
        return self.rtg.trajectory is not None

    def add_chunk(self, chunk: np.ndarray, observation_time: float, now: float) -> RTGUpdate:
        """Blend a (T, A) chunk of actions observed at `observation_time`, arriving at `now`."""
        chunk = np.asarray(chunk, dtype=np.float64)
        if chunk.ndim != 2 or chunk.shape[1] != self.space.dim:
            raise ValueError(f"RTG: a chunk of {self.space.representation} actions must be (T, {self.space.dim}), "
                             f"got {chunk.shape}")
        if not np.all(np.isfinite(chunk)):
            raise ValueError("RTG: chunk contains NaN or inf")
        before = observation_time - 1.0 / self.config.fps
        start = self.rtg.position(before) if self.started else self.space.neutral_start()
        blended = self.space.to_blend(chunk, start)
        if not self.started:
            initial = self.space.initial(blended, start)
            self.rtg.reset(initial, time=before)
            self._issued = initial
        self.last_blended = blended
        return self.rtg.update(blended, observation_time, now)

    def target(self, t: float | np.ndarray) -> np.ndarray:
        """The blended target(s) at time(s) t, in the blending space."""
        return self.rtg.position(t)

    def action(self, t: float) -> np.ndarray:
        """Issue the target at time t; the action (of the representation) that reaches it."""
        if self._issued is None:
            raise RuntimeError("RTG: no chunk yet")
        target = self.rtg.position(t)
        action = self.space.from_blend(self._issued, target)
        self._issued = target
        return action

    def actions(self, times: np.ndarray) -> np.ndarray:
        """Issue the targets at increasing times; (N, A) actions."""
        return np.stack([self.action(t) for t in times])
