"""Streams of timestamped action chunks to compare chunk executors on: a documented synthetic
policy, and chunks recorded from a real policy rollout (`astribot-async-run --record-chunks`).

A source answers request k, observed at task progress s (the time the robot has spent moving; see
`chunk_execution.execute`), with a (T, D) chunk whose step i is meant for i / fps after the
observation; it arrives `latency(k)` later.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class SyntheticChunkSource:
    r"""A policy whose chunks follow an intended path, with the errors real chunks have.

    Intended path per dimension d over task progress s: p_d(s) = sum_j a_j sin(2 pi f_j s + phi_dj)
    (three harmonics, random phases) plus steps of size `switch_size` (random sign) at `switches`
    random progress values: the scene changes and every later observation asks for a different
    motion (an abrupt observation shift). A chunk observed at progress s predicts
    p(s + i / fps) + o_k + e_ki (switches after s not yet seen) with a per-chunk offset
    o_k ~ N(0, shift^2) (the observation differs from the last one: the chunks disagree) and
    intra-chunk jitter e_ki ~ N(0, jitter^2). Latency ~ U(latency_range) per request; `period` is the
    intended inference period (the paper's 10 Hz, whose latency makes it ~7 Hz effective).
    Deterministic given `seed`: request k always gets the same noise and latency.
    """

    dim: int = 3
    chunk_size: int = 32
    fps: float = 20.0
    duration: float = 10.0
    amplitude: float = 0.3
    frequency: float = 0.25
    shift: float = 0.02
    jitter: float = 0.004
    switches: int = 2
    switch_size: float = 0.25
    latency_range: tuple[float, float] = (0.10, 0.18)
    period: float = 0.1
    velocity_limit: float = 1.0
    seed: int = 0
    _phases: np.ndarray = field(init=False, repr=False)
    _switch_times: np.ndarray = field(init=False, repr=False)
    _switch_steps: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.chunk_size < 2 or self.dim < 1:
            raise ValueError("SyntheticChunkSource: chunk_size must be >= 2 and dim >= 1")
        low, high = self.latency_range
        if not 0 <= low <= high:
            raise ValueError(f"SyntheticChunkSource: latency_range must be 0 <= low <= high, got {self.latency_range}")
        rng = np.random.default_rng(self.seed)
        self._phases = rng.uniform(0, 2 * np.pi, (3, self.dim))
        self._switch_times = np.sort(rng.uniform(0.2, 0.8, self.switches)) * self.duration
        self._switch_steps = rng.choice([-1.0, 1.0], (self.switches, self.dim)) * self.switch_size

    @property
    def velocity_limits(self) -> np.ndarray:
        return np.full(self.dim, self.velocity_limit)

    def path(self, s: np.ndarray | float, seen: float = np.inf) -> np.ndarray:
        """The intended path p(s), (D,) or (N, D), with the switches at progress <= `seen` only."""
        s = np.asarray(s, dtype=np.float64)[..., None]
        harmonics = [(1.0, 1.0), (0.35, 2.3), (0.15, 4.1)]
        out = sum(a * self.amplitude * np.sin(2 * np.pi * self.frequency * f * s + self._phases[j])
                  for j, (a, f) in enumerate(harmonics))
        for when, step in zip(self._switch_times, self._switch_steps):
            out = out + ((s >= when) & (when <= seen)) * step
        return out

    def initial_position(self) -> np.ndarray:
        return self.path(0.0)

    def predict(self, k: int, progress: float) -> np.ndarray:
        rng = np.random.default_rng((self.seed, k))
        seen = self.path(progress + np.arange(self.chunk_size) / self.fps, seen=progress)
        return seen + rng.normal(0, self.shift, self.dim) + rng.normal(0, self.jitter, (self.chunk_size, self.dim))

    def latency(self, k: int) -> float:
        return float(np.random.default_rng((self.seed, k, 1)).uniform(*self.latency_range))


@dataclass
class RecordedChunkSource:
    """Chunks recorded from a rollout, replayed in order with their recorded latencies.

    File (npz): `chunks` (K, T, D), `observation_time` (K,), `arrival_time` (K,), `velocity_limits`
    (D,) of the executors' space, `initial_position` (D,), `fps` (), `period` () (the recording's
    shortest time between requests, which a replay keeps) and `representation` (): the chunks'
    action representation ("" if they are already in the executors' space). Chunks of a
    representation are executed through `action_stream.ActionStream`, so each executor composes
    delta chunks from its own issued targets. A replay that observes at other times re-stamps
    chunk k with its own observation time (its content is what the policy predicted then).
    """

    chunks: np.ndarray
    observation_time: np.ndarray
    arrival_time: np.ndarray
    velocity_limits: np.ndarray
    start: np.ndarray
    fps: float
    period: float
    representation: str = ""

    @classmethod
    def load(cls, path: str | Path) -> RecordedChunkSource:
        with np.load(path) as f:
            missing = {"chunks", "observation_time", "arrival_time", "velocity_limits", "initial_position",
                       "fps", "period", "representation"} - set(f.files)
            if missing:
                raise ValueError(f"{path}: not a chunk recording, missing {sorted(missing)}")
            source = cls(f["chunks"], f["observation_time"], f["arrival_time"], f["velocity_limits"],
                         f["initial_position"], float(f["fps"]), float(f["period"]),
                         str(f["representation"]))
        if source.chunks.ndim != 3 or len(source.chunks) != len(source.observation_time):
            raise ValueError(f"{path}: chunks must be (K, T, D) with one observation time each")
        return source

    def save(self, path: str | Path) -> None:
        np.savez_compressed(path, chunks=self.chunks, observation_time=self.observation_time,
                            arrival_time=self.arrival_time, velocity_limits=self.velocity_limits,
                            initial_position=self.start, fps=self.fps, period=self.period,
                            representation=self.representation)

    @property
    def dim(self) -> int:
        return self.chunks.shape[2]

    @property
    def duration(self) -> float:
        return float(self.arrival_time[-1] + (self.chunks.shape[1] - 1) / self.fps)

    def initial_position(self) -> np.ndarray:
        return self.start

    def predict(self, k: int, progress: float) -> np.ndarray:
        return self.chunks[min(k, len(self.chunks) - 1)]

    def latency(self, k: int) -> float:
        k = min(k, len(self.chunks) - 1)
        return float(self.arrival_time[k] - self.observation_time[k])
