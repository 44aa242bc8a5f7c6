"""The checkpoints shipped under benchmarks/checkpoints/ (the README's trained rows) load with this
code and act sensibly: ThrowToy's state policy reaches for the toy from above in its first chunk."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
from conftest import require

require("lerobot_policy_duocore")
import astribot_gym  # noqa: E402, F401
from astribot_gym import conventions as cv  # noqa: E402
from astribot_gym.bench.seeds import evaluation_seeds  # noqa: E402
from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy  # noqa: E402

CHECKPOINTS = Path(__file__).resolve().parents[1] / "benchmarks" / "checkpoints"


def test_the_throw_toy_state_checkpoint_reaches_above_the_toy():
    policy = LeRobotChunkPolicy.from_pretrained(CHECKPOINTS / "ThrowToy-state")
    assert policy.representation == "ee_abs" and policy.cameras == () and policy.environment_state
    assert policy.n_action_steps == 16  # the checkpoint's config: a new chunk every 0.8 s in astribot-bench
    env = gym.make("Astribot/ThrowToy-v0", cameras=(), action_mode="ee", action_representation="ee_abs",
                   environment_state=True)
    start, end = [], []
    for seed in evaluation_seeds(5):  # no demonstration started here
        obs, _ = env.reset(seed=seed)
        policy.reset(seed=0)
        chunk = policy(obs)
        assert chunk.shape == (32, 29) and np.isfinite(chunk).all()
        toy = obs["environment_state"][:3]  # the toy's position in the base frame
        target = chunk[-1, cv.EE_ACTION_SLICES["ee_right"]][:3]  # the right hand's target 1.6 s ahead
        start.append(np.linalg.norm((obs["agent_pos"][cv.STATE_SLICES["ee_right"]][:3] - toy)[:2]))
        end.append(np.linalg.norm((target - toy)[:2]))
        assert 0.1 < target[2] - toy[2] < 0.3  # above the toy, ready to descend onto it
    env.close()
    assert np.mean(end) < 0.4 * np.mean(start)  # measured: 0.04 m from 0.16 m
