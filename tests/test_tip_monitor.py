"""The tip-over monitor: wheel loads from the ground wrench, and a pivot that only sustained deficits lift."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import astribot_gym  # noqa: F401
from astribot_gym.tip_monitor import WHEEL_HALF_EXTENTS, wheel_loads


def test_wheel_loads_are_zero_exactly_when_the_zmp_reaches_the_footprint_edge():
    a, b = WHEEL_HALF_EXTENTS
    weight = 900.0
    force = np.array([0.0, 0.0, weight])
    for zmp, load in [((0.0, 0.0), weight / 4), ((a, 0.0), 0.0), ((0.0, -b), 0.0), ((a / 2, b / 2), weight / 8),
                      ((1.2 * a, 0.0), -0.05 * weight)]:
        torque = np.array([zmp[1] * weight, -zmp[0] * weight, 0.0])  # M_x = y F_z, M_y = -x F_z
        assert wheel_loads(force, torque) == pytest.approx(load)


def test_standing_robot_carries_its_weight_on_four_loaded_wheels():
    env = gym.make("Astribot/S1Empty-v0", cameras=()).unwrapped
    _, info = env.reset(seed=0)
    for _ in range(10):
        _, _, _, _, info = env.step(env.hold_action())
    force = env.data.sensor("ground_force").data
    assert force[2] == pytest.approx(env.model.body_subtreemass[env.model.body("base").id] * 9.81, rel=0.01)
    assert not info["tipped"] and info["min_wheel_load"] > 150.0 and info["wheel_lift"] == 0.0


def drive_and_stop(speed: float, env_id: str = "Astribot/S1Empty-v0", **kwargs) -> dict:
    """Lean forward slowly, drive forward at `speed`, stop (the base brakes at its 2 m/s^2 ramp)."""
    env = gym.make(env_id, cameras=(), action_mode="joint", **kwargs).unwrapped
    env.reset(seed=0)
    action = env.hold_action()
    for k in range(1, 61):
        action[3:7] = np.array([0.4, 0.0, 0.4, 0.0]) * k / 60
        _, _, _, _, info = env.step(action)
    assert not info["tipped"]
    for command, steps in ((speed, 40), (0.0, 30)):
        action[0] = command
        for _ in range(steps):
            _, _, terminated, _, info = env.step(action)
            if terminated:
                return info
    return info


def test_a_hard_stop_while_bent_over_tips_and_a_gentle_one_does_not():
    violent, gentle = drive_and_stop(2.0), drive_and_stop(0.1)
    assert violent["tipped"]
    assert not gentle["tipped"]


def test_physics_log_records_every_step_once_and_keeps_the_newest_when_unread():
    from astribot_gym.physics_log import PhysicsLog

    env = gym.make("Astribot/S1Empty-v0", cameras=()).unwrapped
    env.reset(seed=0)
    log = PhysicsLog(env.model, capacity=40)
    start = env.data.time
    log.step(env.data, 25)
    np.testing.assert_allclose(log.times, start + 0.002 * np.arange(25), atol=1e-12)
    log.step(env.data, 100)  # more than fits: the newest steps are kept, in order
    assert len(log) <= 40 and np.all(np.diff(log.times) > 0)
    assert log.times[-1] == pytest.approx(start + 0.002 * 124)
    assert log.sensor("ground_force").shape == (len(log), 3)


def test_a_tip_fails_the_running_subtask_or_is_only_noted_when_asked():
    noted = drive_and_stop(2.0, "Astribot/ThrowToy-v0", fail_on_tip=False)
    assert noted["tipped"] and noted["conditions"]["pick_up"]["tipped"] and noted["subtasks"]["pick_up"] == "pending"
    failed = drive_and_stop(2.0, "Astribot/ThrowToy-v0")
    assert failed["subtasks"]["pick_up"] == "failed" and failed["conditions"]["pick_up"]["tipped"]
