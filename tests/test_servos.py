"""Servo behaviour users rely on: payload, gripper speed, base speed, velocity limits."""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import astribot_gym  # noqa: F401  (registers the envs)
from astribot_gym import conventions as cv

# Left arm reaching straight forward at shoulder height, gripper horizontal (EE ~0.74 m ahead).
HORIZONTAL_REACH = {
    "arm_left_1": -1.06, "arm_left_2": 0.129, "arm_left_3": -1.787, "arm_left_4": 0.82,
    "arm_left_5": -0.102, "arm_left_6": -0.293, "arm_left_7": 0.034,
}


def _settle(model, data, robot, payload_kg: float) -> np.ndarray:
    robot.load_keyframe(data, "ready")
    for name, q in HORIZONTAL_REACH.items():
        data.qpos[model.joint(name).qposadr[0]] = q
    robot.hold(data)
    site = model.site("ee_left").id
    body = model.body("arm_left_link_7").id
    for _ in range(1500):
        data.qfrc_applied[:] = 0
        weight = np.array([0.0, 0.0, -9.81 * payload_kg])
        mujoco.mj_applyFT(model, data, weight, np.zeros(3), data.site_xpos[site].copy(), body, data.qfrc_applied)
        mujoco.mj_step(model, data)
    return data.site_xpos[site].copy()


def test_arm_holds_5kg_at_horizontal_reach_within_1cm(model, data, robot):
    unloaded = _settle(model, data, robot, 0.0)
    shoulder = data.xpos[model.body("arm_left_link_1").id]
    assert unloaded[0] - shoulder[0] > 0.7 and abs(unloaded[2] - shoulder[2]) < 0.05  # a horizontal reach
    loaded = _settle(model, data, robot, 5.0)
    assert np.linalg.norm(loaded - unloaded) < 0.01


@pytest.mark.parametrize("start, goal", [(0.0, 1.0), (1.0, 0.0)])
def test_gripper_opens_and_closes_within_150ms(model, data, robot, start, goal):
    robot.load_keyframe(data, "ready")
    data.act[robot.act_adr[-2:]] = start
    for _ in range(300):
        mujoco.mj_step(model, data)
    assert robot.gripper_closure(data) == pytest.approx([start, start], abs=0.01)
    data.ctrl[-2:] = 1e3 * (goal - start)  # as fast as the servo allows (ctrl is clipped to its range)
    steps = 0
    while np.any(np.abs(robot.gripper_closure(data) - goal) > 0.05) and steps < 500:
        mujoco.mj_step(model, data)
        steps += 1
    assert steps * model.opt.timestep <= 0.15


@pytest.mark.parametrize("closure", [0.0, 1.0, 0.5])
def test_gripper_servo_settles_without_chattering(model, data, robot, closure):
    """At rest at any closure the fingers stand still and the servo force is steady. With the damping
    saturating the force limit (kv 300 N s/m on 0.19 kg of fingers: explicit once clipped), the open
    gripper flipped between +-140 N every 2 ms step, its fingers bouncing by 1.5 mm, and a closing
    gripper stalled short of a seam 3 mm off its centre."""
    robot.load_keyframe(data, "ready")
    data.act[robot.act_adr[-2:]] = closure
    for _ in range(300):
        mujoco.mj_step(model, data)
    finger = model.joint("gripper_left_l").qposadr[0]
    positions, forces = [], []
    for _ in range(50):
        mujoco.mj_step(model, data)
        positions.append(data.qpos[finger])
        forces.append(data.actuator_force[model.actuator("gripper_left").id])
    assert np.ptp(positions) < 1e-4 and np.ptp(forces) < 1.0
    reached = min(closure * robot.gripper_reach, 1.0)  # (aimed past the stroke, held at the stop)
    assert robot.gripper_closure(data) == pytest.approx([reached, reached], abs=0.01)


def _jaw_gap(model, data) -> float:
    pads = [model.geom(f"left_pad_{f}").id for f in "lr"]
    centres = np.linalg.norm(data.geom_xpos[pads[0]] - data.geom_xpos[pads[1]])
    return float(centres - 2 * model.geom_size[pads[0]][0])


def test_jaw_opens_95mm(model, data, robot):
    robot.load_keyframe(data, "ready")
    assert _jaw_gap(model, data) == pytest.approx(0.095, abs=0.002)
    data.act[robot.act_adr[-2:]] = 1.0
    for _ in range(300):
        mujoco.mj_step(model, data)
    assert _jaw_gap(model, data) == pytest.approx(0.004, abs=0.002)


@pytest.mark.parametrize("command", [(2.0, 0.0, 0.0), (0.0, -2.0, 0.0), (1.2, 1.6, 0.0), (1.0, 0.0, 1.0)])
def test_base_tracks_velocity_commands_up_to_2mps(command):
    env = gym.make("Astribot/S1Empty-v0", cameras=())
    obs, _ = env.reset(seed=0)
    action = np.zeros(25)
    action[3:] = env.unwrapped.data.act[3:]
    action[:3] = command
    for _ in range(30):
        obs, *_ = env.step(action)
    np.testing.assert_allclose(obs["agent_pos"][:3], command, atol=0.03)
    env.close()


def test_servo_targets_respect_joint_velocity_limits():
    env = gym.make("Astribot/S1Empty-v0", cameras=())
    env.reset(seed=0)
    u = env.unwrapped
    action = np.zeros(25)
    action[3:] = u.robot.servo_targets(u.data)[3:]
    elbow = 3 + cv.SERVO_DOFS.index("arm_left_4")
    action[elbow] = 0.2  # from 1.32 rad: a 1.12 rad jump, 0.23 s at the 5 rad/s limit
    adr = u.model.joint("arm_left_4").qposadr[0]
    targets, q = [u.robot.servo_targets(u.data)[elbow]], [u.data.qpos[adr]]
    for _ in range(10):
        env.step(action)
        targets.append(u.robot.servo_targets(u.data)[elbow])
        q.append(u.data.qpos[adr])
    target_speeds = np.abs(np.diff(targets)) * cv.CONTROL_HZ
    assert target_speeds.max() <= 5.0 + 1e-9  # the commanded motion never exceeds the limit
    assert target_speeds.max() > 4.9  # ... and uses it
    assert (np.abs(np.diff(q)) * cv.CONTROL_HZ).max() <= 5.0 * 1.1  # tracking overshoots by < 10 %
    assert q[-1] == pytest.approx(0.2, abs=0.01)
    env.close()


def test_random_joint_targets_stay_stable():
    env = gym.make("Astribot/S1Empty-v0", cameras=())
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(100):
        obs, *_ = env.step(rng.uniform(env.action_space.low, env.action_space.high))
        assert np.all(np.isfinite(obs["agent_pos"]))
    env.close()
