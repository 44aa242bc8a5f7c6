"""A recorded episode served as a chunk policy, for the async runner (`benchmarks/runner_replay.py`).

`RecordedChunks` answers an observation taken at sim time t with frames k = round(t * fps) to
k + CHUNK - 1 of the episode's executed actions (absolute targets), then its last targets with the
base and torso still: what a policy that reproduced its demonstration exactly would send. It reads
the time from the observation's "time" entry, which `TimedEnv` adds.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from astribot_gym import conventions as cv
from lerobot_policy_duocore.sim import replay

#: Steps per chunk (DuoCore's horizon).
CHUNK = 32


class TimedEnv:
    """An env whose `observe()` also carries the sim time the observation was taken at ("time")."""

    def __init__(self, env: Any) -> None:
        self.env = env

    def __getattr__(self, name: str) -> Any:
        return getattr(self.env, name)

    def observe(self) -> dict:
        return {**self.env.observe(), "time": self.env.data.time}


class RecordedChunks:
    """Chunk policy of one recorded episode (`executed_action`, `ee_delta_ego`) in `ee_abs`."""

    representation = "ee_abs"

    def __init__(self, env: Any, executed: np.ndarray) -> None:
        self.env, self.executed = env, executed
        self.actions = np.empty((0, executed.shape[1]))

    def reset(self, seed: int | None = None) -> None:
        """Integrate the executed actions from this reset's hand targets (call after `env.reset`)."""
        actions = replay.executed_as(self.executed, self.env.controller.ee_targets, self.representation)
        tail = np.repeat(self.env.hold_action()[None], CHUNK, axis=0)
        held = cv.EE_ACTION_SLICES["torso"].stop  # hands, head and grippers keep their last targets
        tail[:, held:] = actions[-1, held:]
        self.actions = np.concatenate([actions, tail])

    def __call__(self, observation: dict) -> np.ndarray:
        k = round(observation["time"] * cv.CONTROL_HZ)
        return self.actions[np.minimum(np.arange(k, k + CHUNK), len(self.actions) - 1)]
