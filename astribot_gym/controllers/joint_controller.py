"""Joint-space control: base velocity plus 22 servo targets."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
from gymnasium import spaces

from astribot_gym import conventions as cv
from astribot_gym.controllers.action_validation import validate_action
from astribot_gym.controllers.base_command import BaseVelocityRamp, clip_base_velocity
from astribot_gym.robot import S1


class JointController:
    """The joint action mode (25-D, `conventions.JOINT_ACTION_NAMES`).

    Bounds: vx, vy in [-2, 2] m/s with the planar speed then scaled to at most 2 m/s; wz in [-2, 2] rad/s;
    torso, head and arm targets within their joint ranges; grippers in [0, 1] (0 open, 1 closed).
    Out-of-range components are clipped to these bounds; NaN / inf or a wrong shape raise ValueError.

    Within the step (50 ms; `physics_steps` shorter for 250 Hz servo ticks) each servo target moves
    linearly from its current value to the command, at most at the joint's velocity limit (the
    actuator's ctrl range), so a command that is further away than one step allows is reached over the
    following steps. The base velocity command is ramped at 2 m/s^2 (planar) and 4 rad/s^2 (yaw), then
    held for the step.
    """

    def __init__(self, robot: S1):
        self.robot = robot
        low = np.concatenate(
            [[-cv.BASE_MAX_SPEED, -cv.BASE_MAX_SPEED, -cv.BASE_MAX_YAW_RATE], robot.servo_low]
        )
        high = np.concatenate([[cv.BASE_MAX_SPEED, cv.BASE_MAX_SPEED, cv.BASE_MAX_YAW_RATE], robot.servo_high])
        self.action_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self._base_ramp = BaseVelocityRamp()

    def reset(self, data: mujoco.MjData) -> None:
        del data  # the servos' own state is the joint command
        self._base_ramp.reset()

    def hold_action(self, data: mujoco.MjData) -> np.ndarray:
        """The action that keeps the robot where it is commanded: base at rest, current servo targets."""
        return np.concatenate([np.zeros(3), self.robot.servo_targets(data)[3:]])

    def step(
        self,
        data: mujoco.MjData,
        action: object,
        advance: Callable[[int], None],
        physics_steps: int = cv.PHYSICS_STEPS_PER_CONTROL,
    ) -> np.ndarray:
        """Run one step: write the servo rates, then `advance` the physics by `physics_steps`."""
        applied = self.apply(data, action, physics_steps * cv.PHYSICS_DT)
        advance(physics_steps)
        return applied

    def apply(self, data: mujoco.MjData, action: object, duration: float = cv.CONTROL_DT) -> np.ndarray:
        """Validate and clip an action and write the servo rates for the coming `duration` seconds.

        Returns the command actually applied (clipped).
        """
        a = validate_action(action, self.action_space, cv.JOINT_ACTION_NAMES)
        a[:3] = clip_base_velocity(a[:3])
        targets = self.robot.servo_targets(data)
        rates = np.empty(len(cv.DOF_NAMES))
        rates[:3] = self.robot.base_velocity_command(targets[2], self._base_ramp(a[:3], duration), duration)
        rates[3:] = (a[3:] - targets[3:]) / duration
        self.robot.command_servos(data, targets, rates)
        return a
