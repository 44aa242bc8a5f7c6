"""Chunk execution on one robot's actions: policy chunks of a representation in, actions of it out."""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

import numpy as np

from lerobot_policy_duocore.execution.chunk_execution import ChunkExecutor, RTGExecutor
from lerobot_policy_duocore.rtg.action_space import ActionSpace, default_velocity_limits
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator

#: How long issued targets are remembered (s): a chunk is composed from the target issued just
#: before its observation, and a chunk older than its own length is outdated anyway.
HISTORY = 4.0


class ActionStream:
    """A `ChunkExecutor` (RTG or a baseline) in the blending space of `ActionSpace(representation, dim)`.

    `add_chunk` composes a chunk from the target issued just before its first step (at
    observation_time - 1 / fps, from the issued targets' history) and hands it to the executor;
    `action(t)` issues the executor's target at t and returns the action that moves the previously
    issued target there (call it at any rate: 20 Hz for env steps, 250 Hz for servo ticks). Before
    the first chunk the executor starts from a neutral pose (`ActionSpace.initial`).
    """

    def __init__(self, executor: ChunkExecutor, representation: str, dim: int | None = None):
        self.executor = executor
        self.space = ActionSpace(representation, dim)
        self.fps = executor.fps
        self.started = False
        self._issued: np.ndarray | None = None
        self._history: deque[tuple[float, np.ndarray]] = deque()
        #: Where the executor started this episode (blending space), set by the first chunk.
        self.initial: np.ndarray | None = None
        #: The last chunk as the executor received it, in the blending space (for recordings).
        self.last_blended: np.ndarray | None = None

    def reset(self) -> None:
        """Forget everything (a new episode): the next chunk starts from rest."""
        self.started = False
        self._issued = None
        self._history.clear()
        self.initial = self.last_blended = None

    def add_chunk(self, chunk: np.ndarray, observation_time: float, now: float):
        """Hand over a (T, A) chunk of actions observed at `observation_time`, arriving at `now`;
        returns what the executor reports (an `RTGUpdate` for RTG)."""
        chunk = np.asarray(chunk, dtype=np.float64)
        if chunk.ndim != 2 or chunk.shape[1] != self.space.dim:
            raise ValueError(f"a chunk of {self.space.representation} actions must be (T, {self.space.dim}), "
                             f"got {chunk.shape}")
        if not np.all(np.isfinite(chunk)):
            raise ValueError("chunk contains NaN or inf")
        before = observation_time - 1.0 / self.fps
        start = self._issued_at(before) if self.started else self.space.neutral_start()
        blended = self.space.to_blend(chunk, start)
        if not self.started:
            initial = self.space.initial(blended, start)
            self.executor.reset(initial, before)
            self._issued = self.initial = initial
            self._remember(before, initial)
            self.started = True
        self.last_blended = blended
        return self.executor.add_chunk(blended, observation_time, now)

    @property
    def issued(self) -> np.ndarray | None:
        """The last issued target (blending space)."""
        return self._issued

    def target(self, t: float) -> np.ndarray:
        """The executor's target at time t, in the blending space."""
        return self.executor.command(t)

    def action(self, t: float) -> np.ndarray:
        """Issue the target at time t; the action (of the representation) that reaches it."""
        if self._issued is None:
            raise RuntimeError("no chunk yet")
        target = np.array(self.executor.command(t), dtype=np.float64)
        action = self.space.from_blend(self._issued, target)
        self._issued = target
        self._remember(t, target)
        return action

    def actions(self, times: np.ndarray) -> np.ndarray:
        """Issue the targets at increasing times; (N, A) actions."""
        return np.stack([self.action(t) for t in times])

    def _remember(self, t: float, target: np.ndarray) -> None:
        self._history.append((float(t), target))
        while self._history and self._history[0][0] < t - HISTORY:
            self._history.popleft()

    def _issued_at(self, t: float) -> np.ndarray:
        """The target issued at time t (linear between issues, held outside them)."""
        times = np.array([h[0] for h in self._history])
        i = int(np.searchsorted(times, t))
        if i == 0:
            return self._history[0][1]
        if i == len(times):
            return self._history[-1][1]
        (t0, a), (t1, b) = self._history[i - 1], self._history[i]
        return a + (t - t0) / (t1 - t0) * (b - a) if t1 > t0 else b


class ActionStreamExecutor(ChunkExecutor):
    """An `ActionStream` as a `ChunkExecutor` (for `chunk_execution.execute`): chunks of actions in,
    the issued blending-space targets out. Each command issues its target, so delta chunks compose
    from what this executor issued, as on a robot."""

    def __init__(self, stream: ActionStream):
        super().__init__(stream.fps)
        self.stream = stream
        self.name = stream.executor.name

    def reset(self, position, t):
        super().reset(position, t)
        self.stream.reset()

    def add_chunk(self, chunk, observation_time, now):
        return self.stream.add_chunk(chunk, observation_time, now)

    def command(self, t):
        if not self.stream.started:
            return self._hold
        self.stream.action(t)
        return self.stream.issued

    def wants_observation(self, t):
        return not self.stream.started or self.stream.executor.wants_observation(t)

    def paused(self, t):
        return not self.stream.started or self.stream.executor.paused(t)

    def placement(self, observation_time, now):
        return self.stream.executor.placement(observation_time, now)

    def executed_chunk(self, chunk):
        return self.stream.last_blended


class RTGActionStream(ActionStream):
    """`ActionStream` through RTG (`RealTimeTrajectoryGenerator`).

    Args:
        config: `RTGConfig`.
        representation: the actions' representation (`astribot_gym.conventions.ACTION_REPRESENTATIONS`).
        velocity_limits: limits of the blending space (default `default_velocity_limits`).
        dim: the actions' size (None: the representation's; see `ActionSpace`).
    """

    def __init__(self, config: RTGConfig, representation: str, velocity_limits: Sequence[float] | None = None,
                 dim: int | None = None):
        space = ActionSpace(representation, dim)
        limits = (default_velocity_limits(representation, dim) if velocity_limits is None
                  else list(velocity_limits))
        if len(limits) != space.dim:
            raise ValueError(f"{space.representation}: {space.dim} velocity limits expected, "
                             f"got {len(limits)}")
        super().__init__(RTGExecutor(limits, config), representation, dim)
        self.config = config

    @property
    def rtg(self) -> RealTimeTrajectoryGenerator:
        return self.executor.rtg
