"""Trials of the tasks' scripted experts (privileged state, EE actions, no cameras rendered)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym

import astribot_gym  # noqa: F401  (registers Astribot/* ids)
from astribot_gym.bench.episode_video import EpisodeVideo
from astribot_gym.bench.outcome import EpisodeOutcome, outcome_from_info


class ExpertRunner:
    """Runs a task's scripted expert for one trial, in a fresh env (so a trial's result depends on
    its seed alone, not on which trials a worker ran before). `configure(expert)`, if given, adjusts
    each trial's expert before its reset (e.g. `benchmarks/grasp_tolerance.py`'s pinch error). The
    outcome's `extra["min_wheel_load"]` is the episode's lowest required wheel load (N; below zero a
    wheel would have to pull on the floor)."""

    def __init__(self, configure: Callable[[object], None] | None = None):
        self.configure = configure

    def run(self, task: str, seed: int, video: Path | None = None) -> EpisodeOutcome:
        wall = time.perf_counter()
        env = gym.make(f"Astribot/{task}-v0", cameras=(), disable_env_checker=True)
        recorder = None
        try:
            obs, info = env.reset(seed=seed)
            unwrapped = env.unwrapped
            expert = unwrapped.task.expert()
            if self.configure is not None:
                self.configure(expert)
            expert.reset(env, seed=seed)
            recorder = EpisodeVideo(unwrapped.model, video) if video is not None else None
            lift, lowest = 0.0, math.inf
            while True:
                obs, _, terminated, truncated, info = env.step(expert.act(obs))
                lift, lowest = max(lift, info["wheel_lift"]), min(lowest, info["min_wheel_load"])
                if recorder is not None:
                    recorder.add(unwrapped.data, task, seed, info)
                if terminated or truncated:
                    break
            return outcome_from_info(task, seed, info, unwrapped.data.time, time.perf_counter() - wall, lift,
                                     {"min_wheel_load": round(float(lowest), 1)})
        finally:
            if recorder is not None:
                recorder.close()
            env.close()
