"""The paper's teleoperation mapping: input messages to the end-effector action (`ee_abs`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.teleop.devices import device_profile
from astribot_gym.teleop.messages import BUTTONS, HandInput, TeleopInput

#: The S1's squat: torso_1..3 move as (1, -2, 1) times the squat level, so the chest stays upright
#: (the model's `squat` keyframe is level 1).
SQUAT_DIRECTION = np.array([1.0, -2.0, 1.0, 0.0])


@dataclass(frozen=True)
class MappingConfig:
    """max_speed (m/s) and max_yaw_rate (rad/s): the base at full stick; squat_rate: squat level per
    second at full stick (level 0 standing, 1 the `squat` keyframe)."""

    max_speed: float = 0.6
    max_yaw_rate: float = 0.8
    squat_rate: float = 0.5
    max_squat: float = 1.0


def _rotation(hand: HandInput) -> np.ndarray:
    w, x, y, z = hand.quaternion
    return pin.Quaternion(w, x, y, z).toRotationMatrix()


def _stick(value: np.ndarray, deadzone: float) -> np.ndarray:
    """Stick with its dead zone removed and the rest rescaled to [-1, 1]."""
    norm = float(np.linalg.norm(value))
    if norm <= deadzone:
        return np.zeros(2)
    return value / norm * min((norm - deadzone) / (1.0 - deadzone), 1.0)


class TeleopMapping:
    r"""Input messages to the 29-D `ee_abs` end-effector action, statefully (clutch anchors, squat level).

    - **Clutching.** When a hand's grip is pressed, the controller pose :math:`C_0` and that arm's
      end-effector target :math:`E_0` (base frame) are anchored. While it is held the target is
      :math:`p = p_{E_0} + s\,(p_C - p_{C_0})`, :math:`R = (R_C R_{C_0}^T) R_{E_0}` (s the device's
      motion scale): the end effector follows the controller's motion since the press, in the
      operator frame (aligned with the base frame). Released, the target stays; gripping again
      re-centres.
    - **Triggers** set the grippers (0 open .. 1 closed).
    - **Left stick** drives the base: forward (y) is +x, right (x) is -y, at up to `max_speed`.
    - **Right stick** turns (x, right is clockwise, up to `max_yaw_rate`) and raises / lowers the body
      (y, forward raises): a squat level moving at up to `squat_rate`, applied as torso deltas along
      `SQUAT_DIRECTION`.
    - **Buttons** are reported on their rising edges (`events`).
    """

    def __init__(self, config: MappingConfig = MappingConfig()):
        self.config = config
        self._anchors: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray] | None] = {a: None for a in cv.ARMS}
        self._buttons = {b: False for b in BUTTONS}
        self.squat = 0.0

    def reset(self, torso_target: np.ndarray) -> None:
        """Forget the anchors and button states; the squat level from the torso target (torso_1)."""
        self._anchors = {a: None for a in cv.ARMS}
        self._buttons = {b: False for b in BUTTONS}
        self.squat = float(np.clip(torso_target[0], 0.0, self.config.max_squat))

    def engaged(self, arm: str) -> bool:
        """Whether `arm` is in follow mode (its grip held)."""
        return self._anchors[arm] is not None

    def action(self, message: TeleopInput, hold: np.ndarray, ee_targets: dict[str, np.ndarray],
               dt: float) -> tuple[np.ndarray, list[str]]:
        """The action for one control tick of `dt` seconds, and the buttons pressed since the last call.

        Args:
            message: the latest input.
            hold: the `ee_abs` action that holds every command (`env.hold_action()`): head, grippers
                and the targets of arms not in follow mode come from it.
            ee_targets: the controller's arm targets (pose vectors, base frame).
        """
        profile, config = device_profile(message.device), self.config
        action = hold.copy()
        at = cv.EE_ACTION_SLICES
        for arm in cv.ARMS:
            hand = message.hands[arm]
            if not hand.grip:
                self._anchors[arm] = None
            elif self._anchors[arm] is None:
                self._anchors[arm] = (hand.position.copy(), _rotation(hand), ee_targets[arm].copy())
            if self._anchors[arm] is not None:
                p_c0, r_c0, e0 = self._anchors[arm]
                p_e0, r_e0 = pm.vector_to_pose(e0)
                position = p_e0 + profile.motion_scale * (hand.position - p_c0)
                rotation = _rotation(hand) @ r_c0.T @ r_e0
                action[at[f"ee_{arm}"]] = pm.pose_to_vector(position, rotation)
            action[at["gripper"].start + cv.ARMS.index(arm)] = hand.trigger
        drive = _stick(message.sticks["left"], profile.deadzone)
        turn = _stick(message.sticks["right"], profile.deadzone)
        action[at["base"]] = [config.max_speed * drive[1], -config.max_speed * drive[0],
                              -config.max_yaw_rate * turn[0]]
        squat = float(np.clip(self.squat - config.squat_rate * turn[1] * dt, 0.0, config.max_squat))
        action[at["torso"]] = (squat - self.squat) * SQUAT_DIRECTION
        self.squat = squat
        events = [b for b in BUTTONS if message.buttons[b] and not self._buttons[b]]
        self._buttons = dict(message.buttons)
        return action, events
