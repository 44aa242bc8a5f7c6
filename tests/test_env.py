"""The base env's Gymnasium contract."""

from __future__ import annotations

import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import astribot_gym
from astribot_gym import conventions as cv

gym.register_envs(astribot_gym)


@pytest.fixture
def env():
    env = gym.make("Astribot/S1Empty-v0", image_size=64)
    yield env
    env.close()


def _hold(env) -> np.ndarray:
    action = np.zeros(25)
    action[3:] = env.unwrapped.data.act[3:]
    return action


def test_check_env_passes():
    env = gym.make("Astribot/S1Empty-v0", image_size=64).unwrapped
    check_env(env, skip_render_check=True)  # rendering is tested below
    env.close()


def test_observation_layout(env):
    obs, info = env.reset(seed=0)
    assert set(obs) == {"agent_pos", "pixels"}
    assert set(obs["pixels"]) == set(cv.CAMERAS)
    assert obs["agent_pos"].shape == (len(cv.STATE_NAMES),) == (43,)
    for image in obs["pixels"].values():
        assert image.shape == (64, 64, 3) and image.dtype == np.uint8 and image.std() > 1.0
    assert env.observation_space.contains(obs)
    # the ready posture: both end effectors ahead of the base at table height, grippers open
    state = dict(zip(cv.STATE_NAMES, obs["agent_pos"]))
    assert state["ee_left_x"] > 0.4 and state["ee_left_y"] > 0.15 and state["ee_right_y"] < -0.15
    assert state["gripper_left"] == pytest.approx(0.0, abs=1e-3)


def test_configurable_cameras_and_resolution():
    env = gym.make("Astribot/S1Empty-v0", cameras=("head", "chest"), image_size=(48, 80))
    obs, _ = env.reset(seed=0)
    assert {k: v.shape for k, v in obs["pixels"].items()} == {"head": (48, 80, 3), "chest": (48, 80, 3)}
    env.close()
    env = gym.make("Astribot/S1Empty-v0", cameras=())
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"agent_pos"}
    env.close()


def test_same_seed_gives_identical_observations():
    def rollout(seed: int):
        env = gym.make("Astribot/S1Empty-v0", image_size=48)
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        frames = [obs]
        for _ in range(5):
            obs, *_ = env.step(env.action_space.sample())
            frames.append(obs)
        env.close()
        return frames

    a, b = rollout(3), rollout(3)
    for oa, ob in zip(a, b):
        np.testing.assert_array_equal(oa["agent_pos"], ob["agent_pos"])
        for cam in cv.CAMERAS:
            np.testing.assert_array_equal(oa["pixels"][cam], ob["pixels"][cam])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_actions_raise_naming_the_component(env, bad):
    env.reset(seed=0)
    action = _hold(env)
    action[3 + cv.SERVO_DOFS.index("arm_left_4")] = bad
    with pytest.raises(ValueError, match="arm_left_4"):
        env.step(action)


@pytest.mark.parametrize("shape", [(24,), (26,), (1, 25), ()])
def test_wrong_shape_actions_raise(env, shape):
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(25,\)"):
        env.step(np.zeros(shape))


def test_non_numeric_action_raises(env):
    env.reset(seed=0)
    with pytest.raises(ValueError, match="numeric"):
        env.step(["a"] * 25)


def test_out_of_range_actions_are_clipped(env):
    env.reset(seed=0)
    u = env.unwrapped
    action = _hold(env)
    action[:3] = [5.0, 0.0, -9.0]
    elbow = 3 + cv.SERVO_DOFS.index("arm_left_4")
    action[elbow] = 9.0  # beyond the 2.55 rad limit
    action[-1] = 3.0  # gripper beyond "closed"
    applied = u.controller.apply(u.data, action)
    assert applied[0] == pytest.approx(cv.BASE_MAX_SPEED) and applied[2] == pytest.approx(-cv.BASE_MAX_YAW_RATE)
    assert applied[elbow] == pytest.approx(u.model.joint("arm_left_4").range[1])
    assert applied[-1] == 1.0
    for _ in range(20):
        obs, *_ = env.step(action)
    q = u.data.qpos[u.model.joint("arm_left_4").qposadr[0]]
    assert q <= u.model.joint("arm_left_4").range[1] + 1e-3
    assert obs["agent_pos"][0] == pytest.approx(cv.BASE_MAX_SPEED, abs=0.05)


def test_rgb_array_render():
    env = gym.make("Astribot/S1Empty-v0", cameras=(), render_mode="rgb_array", render_size=(120, 160))
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 1.0
    env.close()


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="action_mode"):
        gym.make("Astribot/S1Empty-v0", action_mode="torque")
    with pytest.raises(ValueError, match="unknown camera"):
        gym.make("Astribot/S1Empty-v0", cameras=("belly",))
    with pytest.raises(ValueError, match="init_keyframe"):
        gym.make("Astribot/S1Empty-v0", init_keyframe="lying")


def _python(code: str) -> str:
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_make_by_module_prefix_without_prior_import():
    out = _python(
        "import gymnasium as gym\n"
        "env = gym.make('astribot_gym:Astribot/S1Empty-v0', cameras=())\n"
        "obs, _ = env.reset(seed=0)\n"
        "print(obs['agent_pos'].shape)\n"
    )
    assert out.strip() == "(43,)"


def test_import_is_light():
    out = _python(
        "import sys, time\n"
        "t = time.perf_counter()\n"
        "import astribot_gym, astribot_gym.conventions\n"
        "print(time.perf_counter() - t, 'mujoco' in sys.modules, 'torch' in sys.modules, "
        "'lerobot' in sys.modules)\n"
    )
    seconds, mujoco_loaded, torch_loaded, lerobot_loaded = out.split()
    assert (mujoco_loaded, torch_loaded, lerobot_loaded) == ("False", "False", "False")


def test_human_mode_without_display_raises_clearly(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = gym.make("Astribot/S1Empty-v0", cameras=(), render_mode="human")
    env.reset(seed=0)
    with pytest.raises(RuntimeError, match="needs a display"):
        env.render()
    env.close()
