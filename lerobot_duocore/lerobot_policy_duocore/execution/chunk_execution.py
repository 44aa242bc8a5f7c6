"""Ways to execute a stream of timestamped action chunks as a continuous command (the paper's RTG
comparison): synchronous, naive asynchronous switching, ACT's temporal ensembling, LeRobot's async
aggregation, and RTG. All work in one (blending) space, on one clock, at any command rate.

A chunk is (T, D): step i is meant for observation_time + i / fps. `add_chunk(chunk, observed, now)`
hands one over when it arrives; `command(t)` is the command at time t (t non-decreasing);
`wants_observation(t)` says whether the executor asks for a new inference now (the synchronous one
waits for its chunk to finish; the others run inference at their own rate); `paused(t)` whether it
is holding for lack of a chunk covering t; `placement(observation_time, now)` when it executes a
chunk's step 0. `execute` runs one executor against a chunk source on a simulated clock.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator
from lerobot_policy_duocore.rtg.trajectory import ORDER


def interpolate(chunk: np.ndarray, start: float, fps: float, t: float) -> np.ndarray:
    """The chunk at time t (linear between its steps, held beyond its ends), step 0 at `start`."""
    x = np.clip((t - start) * fps, 0.0, len(chunk) - 1)
    i = min(int(x), len(chunk) - 2)
    return chunk[i] + (x - i) * (chunk[i + 1] - chunk[i])


class ChunkExecutor(ABC):
    """Base: holds `position` until the first chunk; `reset` forgets every chunk."""

    name = "base"

    def __init__(self, fps: float = 20.0):
        self.fps = fps
        self._hold: np.ndarray | None = None

    def reset(self, position: Sequence[float], t: float) -> None:
        self._hold = np.asarray(position, dtype=np.float64)

    @abstractmethod
    def add_chunk(self, chunk: np.ndarray, observation_time: float, now: float) -> object:
        """Take a chunk; returns the executor's report (an `RTGUpdate` for RTG, else None)."""

    @abstractmethod
    def command(self, t: float) -> np.ndarray:
        """The command at time t."""

    def wants_observation(self, t: float) -> bool:
        return True

    def paused(self, t: float) -> bool:
        return False

    def placement(self, observation_time: float, now: float) -> float:
        """When step 0 of a chunk observed at `observation_time`, arriving `now`, is executed."""
        return observation_time

    def executed_chunk(self, chunk: np.ndarray) -> np.ndarray:
        """The last chunk handed over, as executed (in the command space)."""
        return chunk


class SynchronousExecutor(ChunkExecutor):
    """Executes each chunk from its arrival to its end, then asks for the next observation and holds
    (pauses) until that chunk arrives; linear interpolation within a chunk."""

    name = "synchronous"

    def __init__(self, fps: float = 20.0):
        super().__init__(fps)
        self._chunk: np.ndarray | None = None
        self._start = 0.0
        self._waiting = False

    def reset(self, position, t):
        super().reset(position, t)
        self._chunk, self._waiting = None, False

    def add_chunk(self, chunk, observation_time, now):
        self._chunk, self._start, self._waiting = np.asarray(chunk, dtype=np.float64), now, False

    def _done(self, t: float) -> bool:
        return self._chunk is None or t >= self._start + (len(self._chunk) - 1) / self.fps

    def command(self, t):
        if self._chunk is None:
            return self._hold
        return interpolate(self._chunk, self._start, self.fps, t)

    def wants_observation(self, t):
        if self._done(t) and not self._waiting:
            self._waiting = True
            return True
        return False

    def paused(self, t):
        return self._done(t)

    def placement(self, observation_time, now):
        return now


class NaiveAsyncExecutor(ChunkExecutor):
    """Switches to each new chunk the moment it arrives, at the step for the current time."""

    name = "naive async"

    def __init__(self, fps: float = 20.0):
        super().__init__(fps)
        self._chunk: np.ndarray | None = None
        self._observed = 0.0

    def reset(self, position, t):
        super().reset(position, t)
        self._chunk = None

    def add_chunk(self, chunk, observation_time, now):
        self._chunk, self._observed = np.asarray(chunk, dtype=np.float64), observation_time

    def command(self, t):
        if self._chunk is None:
            return self._hold
        return interpolate(self._chunk, self._observed, self.fps, t)

    def paused(self, t):
        return self._chunk is None or t > self._observed + (len(self._chunk) - 1) / self.fps


class TemporalEnsembleExecutor(ChunkExecutor):
    """ACT's temporal ensembling (Zhao et al., 2023): the average of every chunk's prediction for time t,
    weighted exp(-m * i) with i = 0 for the oldest chunk covering t."""

    name = "temporal ensembling"

    def __init__(self, fps: float = 20.0, m: float = 0.01):
        super().__init__(fps)
        self.m = m
        self._chunks: list[tuple[float, np.ndarray]] = []

    def reset(self, position, t):
        super().reset(position, t)
        self._chunks = []

    def add_chunk(self, chunk, observation_time, now):
        self._chunks.append((observation_time, np.asarray(chunk, dtype=np.float64)))

    def _covering(self, t: float) -> list[tuple[float, np.ndarray]]:
        end = lambda start, chunk: start + (len(chunk) - 1) / self.fps  # noqa: E731
        self._chunks = [(s, c) for s, c in self._chunks if end(s, c) >= t - 1.0]  # forget old ones
        return [(s, c) for s, c in self._chunks if s <= t <= end(s, c)]

    def command(self, t):
        covering = self._covering(t)
        if not covering:
            if not self._chunks:
                return self._hold
            start, chunk = self._chunks[-1]
            return interpolate(chunk, start, self.fps, t)
        weights = np.exp(-self.m * np.arange(len(covering)))
        values = np.stack([interpolate(c, s, self.fps, t) for s, c in covering])
        return weights @ values / weights.sum()

    def paused(self, t):
        return not self._covering(t)


class AggregateExecutor(ChunkExecutor):
    """LeRobot's asynchronous client (`async_inference.robot_client`): a queue of actions on the
    20 Hz grid; an incoming chunk's actions for steps already queued are merged with
    `aggregate(old, new)` (default LeRobot's "weighted_average": 0.3 old + 0.7 new), new steps are
    appended, past ones dropped; execution interpolates the queue linearly."""

    name = "lerobot aggregate"

    def __init__(self, fps: float = 20.0, aggregate: Callable | None = None):
        super().__init__(fps)
        if aggregate is None:  # imported here: lerobot.async_inference pulls in grpc
            from lerobot.async_inference.configs import AGGREGATE_FUNCTIONS

            aggregate = AGGREGATE_FUNCTIONS["weighted_average"]
        self.aggregate = aggregate
        self._queue: dict[int, np.ndarray] = {}

    def reset(self, position, t):
        super().reset(position, t)
        self._queue = {}

    def add_chunk(self, chunk, observation_time, now):
        first = int(np.ceil(observation_time * self.fps - 1e-9))
        current = int(np.floor(now * self.fps + 1e-9))
        for i, action in enumerate(np.asarray(chunk, dtype=np.float64)):
            step = first + i
            if step < current:
                continue
            self._queue[step] = self.aggregate(self._queue[step], action) if step in self._queue else action
        self._queue = {k: v for k, v in self._queue.items() if k >= current - 1}

    def command(self, t):
        if not self._queue:
            return self._hold
        x = t * self.fps
        k = int(np.floor(x))
        steps = sorted(self._queue)
        if k < steps[0]:
            return self._queue[steps[0]]
        if k >= steps[-1]:
            return self._queue[steps[-1]]
        a, b = self._queue.get(k), self._queue.get(k + 1)
        if a is None or b is None:
            return self._queue[max(s for s in steps if s <= k)]
        return a + (x - k) * (b - a)

    def paused(self, t):
        return not self._queue or t * self.fps > max(self._queue)


class RTGExecutor(ChunkExecutor):
    """The paper's RTG (`RealTimeTrajectoryGenerator`)."""

    name = "RTG"

    def __init__(self, velocity_limits: Sequence[float], config: RTGConfig | None = None):
        config = config or RTGConfig()
        super().__init__(config.fps)
        self.rtg = RealTimeTrajectoryGenerator(config, velocity_limits)

    def reset(self, position, t):
        super().reset(position, t)
        self.rtg.reset(position, time=t)

    def add_chunk(self, chunk, observation_time, now):
        return self.rtg.update(chunk, observation_time, now=now)

    def command(self, t):
        return self.rtg.position(t)

    def paused(self, t):
        """Past the last chunk's end (where the trajectory holds its repeated last control point)."""
        traj = self.rtg.trajectory
        return traj is None or t > traj.grid_time(traj.last - ORDER)


class ChunkSource(Protocol):
    """What `execute` needs of a policy (`chunk_sources`)."""

    fps: float
    period: float

    def initial_position(self) -> np.ndarray: ...
    def predict(self, k: int, progress: float) -> np.ndarray: ...
    def latency(self, k: int) -> float: ...


@dataclass
class ExecutionTrace:
    """One executor's command stream: `commands[n]` at `times[n]`, whether it was `paused`, and the
    chunks it executed as (placement time of step 0, arrival time, chunk in the command space)."""

    name: str
    times: np.ndarray
    commands: np.ndarray
    paused: np.ndarray
    chunks: list[tuple[float, float, np.ndarray]] = field(default_factory=list)


def execute(executor: ChunkExecutor, source: ChunkSource, duration: float, rate: float = 250.0) -> ExecutionTrace:
    """Run `executor` for `duration` s at `rate` Hz against `source`, one inference at a time.

    A request is made when no inference is running, `source.period` has passed since the last one
    and the executor wants an observation; its chunk arrives `source.latency(k)` later. The source
    is asked for the chunk at the task progress of the observation, the time spent not paused (a
    policy conditioned on the robot's state: after a pause it continues where the robot stopped).
    """
    dt = 1.0 / rate
    steps = int(round(duration * rate))
    executor.reset(source.initial_position(), 0.0)
    trace = ExecutionTrace(executor.name, np.arange(steps) * dt, np.empty((steps, len(source.initial_position()))),
                           np.zeros(steps, dtype=bool))
    pending: tuple[float, float, np.ndarray] | None = None
    requests, last_request, progress = 0, -np.inf, 0.0
    for n, t in enumerate(trace.times):
        if pending is not None and t >= pending[1] - 1e-12:
            observed, _, chunk = pending
            executor.add_chunk(chunk, observed, t)
            trace.chunks.append((executor.placement(observed, t), t, executor.executed_chunk(chunk)))
            pending = None
        if pending is None and t >= last_request + source.period - 1e-9 and executor.wants_observation(t):
            pending = (t, t + source.latency(requests), source.predict(requests, progress))
            requests, last_request = requests + 1, t
        trace.commands[n] = executor.command(t)
        trace.paused[n] = executor.paused(t)
        progress += 0.0 if trace.paused[n] else dt
    return trace


#: `make_executor` kinds, in the comparison's order.
EXECUTOR_KINDS = ("synchronous", "naive", "ensemble", "aggregate", "rtg")


def make_executor(kind: str, velocity_limits: Sequence[float], config: RTGConfig | None = None) -> ChunkExecutor:
    """An executor by kind (`EXECUTOR_KINDS`) at the chunk rate `config.fps`; `velocity_limits` and
    the other `config` fields are RTG's."""
    config = config or RTGConfig()
    if kind == "rtg":
        return RTGExecutor(velocity_limits, config)
    classes = {"synchronous": SynchronousExecutor, "naive": NaiveAsyncExecutor, "ensemble": TemporalEnsembleExecutor,
               "aggregate": AggregateExecutor}
    if kind not in classes:
        raise ValueError(f"unknown executor {kind!r}; expected one of {EXECUTOR_KINDS}")
    return classes[kind](config.fps)
