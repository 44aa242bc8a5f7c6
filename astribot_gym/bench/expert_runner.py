"""Trials of the tasks' scripted experts (privileged state, EE actions, no cameras rendered)."""

from __future__ import annotations

import time
from pathlib import Path

import gymnasium as gym

import astribot_gym  # noqa: F401  (registers Astribot/* ids)
from astribot_gym.bench.episode_video import EpisodeVideo
from astribot_gym.bench.outcome import EpisodeOutcome, outcome_from_info


class ExpertRunner:
    """Runs a task's scripted expert for one trial, in a fresh env (so a trial's result depends on
    its seed alone, not on which trials a worker ran before)."""

    def run(self, task: str, seed: int, video: Path | None = None) -> EpisodeOutcome:
        wall = time.perf_counter()
        env = gym.make(f"Astribot/{task}-v0", cameras=(), disable_env_checker=True)
        recorder = None
        try:
            obs, info = env.reset(seed=seed)
            unwrapped = env.unwrapped
            expert = unwrapped.task.expert()
            expert.reset(env, seed=seed)
            recorder = EpisodeVideo(unwrapped.model, video) if video is not None else None
            lift = 0.0
            while True:
                obs, _, terminated, truncated, info = env.step(expert.act(obs))
                lift = max(lift, info["wheel_lift"])
                if recorder is not None:
                    recorder.add(unwrapped.data, task, seed, info)
                if terminated or truncated:
                    break
            return outcome_from_info(task, seed, info, unwrapped.data.time, time.perf_counter() - wall, lift)
        finally:
            if recorder is not None:
                recorder.close()
            env.close()
