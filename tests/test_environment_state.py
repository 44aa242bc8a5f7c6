"""The task's privileged object state (`environment_state`): declared names, the values in the env's
observation, absent unless asked for."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import astribot_gym  # noqa: F401
from astribot_gym import pose_math as pm
from astribot_gym.tasks import TASKS, get_task
from astribot_gym.tasks.environment_state import BodyPose, JointPosition, state_names


def test_every_task_declares_its_object_state():
    for name in TASKS:
        entries = get_task(name).environment_state
        assert entries, name
        names = state_names(entries)
        assert len(names) == len(set(names)) == sum(9 if isinstance(e, BodyPose) else 1 for e in entries)
    assert state_names(get_task("StoreCatFood").environment_state)[-1] == "door"
    assert isinstance(get_task("StoreCatFood").environment_state[-1], JointPosition)


def test_the_env_observes_object_poses_in_the_base_frame_when_asked():
    env = gym.make("Astribot/StoreCatFood-v0", cameras=(), environment_state=True)
    u = env.unwrapped
    obs, _ = env.reset(seed=3)
    vector = obs["environment_state"]
    assert vector.dtype == np.float32 and vector.shape == (len(u.environment_state_names),) == (19,)
    np.testing.assert_allclose(vector[:9], pm.pose_to_vector(*u.ctx.pose_in_base("cat_food")), atol=1e-6)
    assert vector[18] == np.float32(u.ctx.joint("door"))
    assert env.observation_space["environment_state"].contains(vector)
    check_env(u, skip_render_check=True)
    for _ in range(3):
        obs, *_ = env.step(u.hold_action())
    np.testing.assert_allclose(obs["environment_state"][:3], u.ctx.pose_in_base("cat_food")[0], atol=1e-6)
    env.close()
    plain = gym.make("Astribot/StoreCatFood-v0", cameras=())
    assert "environment_state" not in plain.reset(seed=3)[0]
    plain.close()
