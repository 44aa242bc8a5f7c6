"""The S1 inside a compiled MuJoCo model: where its DoF, actuators, sites and cameras live.

Every task scene includes the same robot file, so one `S1` index map serves the empty room and all tasks.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from xml.etree import ElementTree

import mujoco
import numpy as np

from astribot_gym import conventions as cv

ASSET_DIR = Path(__file__).resolve().parent / "assets" / "astribot_s1"
ROBOT_XML = ASSET_DIR / "s1.xml"
SCENE_XML = ASSET_DIR / "scene.xml"

KEYFRAMES = ("home", "ready", "squat")


def load_model(scene_xml: str | Path, sensors: Sequence[tuple[str, Mapping[str, str]]] = ()) -> mujoco.MjModel:
    """Compile a scene that includes the robot as `astribot_s1/scene.xml` (or is the robot's own scene),
    with extra `sensors` ((MJCF sensor element, attributes), e.g. ("framepos", {"name": ..., ...})).

    Task scenes live outside the robot's asset folder, so the robot files are served to MuJoCo's include
    resolver by name.
    """
    robot_files = {
        "astribot_s1/scene.xml": SCENE_XML.read_bytes(),
        "astribot_s1/s1.xml": ROBOT_XML.read_bytes(),
    }
    if not sensors:
        return mujoco.MjModel.from_xml_path(str(scene_xml), assets=robot_files)
    root = ElementTree.parse(scene_xml).getroot()
    block = ElementTree.SubElement(root, "sensor")
    for tag, attributes in sensors:
        ElementTree.SubElement(block, tag, dict(attributes))
    return mujoco.MjModel.from_xml_string(ElementTree.tostring(root, encoding="unicode"), assets=robot_files)


class S1:
    """Index maps from the project's DoF names into `model` (which must contain s1.xml once).

    Gripper DoF are reported as closure in [0, 1] (0 open, 1 closed): the finger tendon length divided by
    the finger stroke. A closing command c aims the gripper servo at c x `gripper_reach` of the stroke.
    """

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        joints = cv.BASE_DOFS + cv.TORSO_DOFS + cv.HEAD_DOFS + cv.ARM_DOFS["left"] + cv.ARM_DOFS["right"]
        self.joint_ids = np.array([model.joint(n).id for n in joints])
        #: qpos / qvel addresses of the 23 joint DoF (base, torso, head, arms), in DOF_NAMES order.
        self.qpos_adr = model.jnt_qposadr[self.joint_ids]
        self.dof_adr = model.jnt_dofadr[self.joint_ids]
        self.actuator_ids = np.array([model.actuator(n).id for n in cv.DOF_NAMES])
        if not np.array_equal(self.actuator_ids, np.arange(len(cv.DOF_NAMES))):
            raise ValueError("the S1 actuators must come first in the model, in DOF_NAMES order")
        #: Activation address of each actuator (the servo's position reference).
        self.act_adr = model.actuator_actadr[self.actuator_ids]
        if np.any(self.act_adr < 0):
            raise ValueError("every S1 actuator must integrate its target (intvelocity / integrator)")
        if not np.array_equal(self.act_adr, np.arange(self.act_adr[0], self.act_adr[0] + len(self.act_adr))):
            raise ValueError("the S1 actuator activations must be contiguous, in DOF_NAMES order")
        #: data.act / data.ctrl slices of the 25 S1 servos.
        self.act_slice = slice(int(self.act_adr[0]), int(self.act_adr[0]) + len(cv.DOF_NAMES))
        self.ctrl_slice = slice(0, len(cv.DOF_NAMES))
        ids = self.actuator_ids
        #: Velocity feed-forward lead kv / kp of each servo (s), see `command_servos`.
        self.servo_lead = model.actuator_biasprm[ids, 2] / model.actuator_biasprm[ids, 1]
        self.rate_low, self.rate_high = model.actuator_ctrlrange[ids, 0], model.actuator_ctrlrange[ids, 1]
        self._act_low, self._act_high = model.actuator_actrange[ids, 0], model.actuator_actrange[ids, 1]
        self.gripper_tendon_ids = np.array([model.tendon(n).id for n in cv.GRIPPER_DOFS])
        finger = model.joint("gripper_left_l")
        #: Travel of each finger from open to closed (m).
        self.finger_stroke = float(finger.range[1] - finger.range[0])
        gripper = model.actuator("gripper_left")
        #: The fraction of the stroke the gripper servo aims at per unit of command (gain / (kp stroke)):
        #: above 1 it aims past the fingers' stop, so a command short of 1 still squeezes a thin object
        #: and free fingers close fully from 1 / reach on.
        self.gripper_reach = float(gripper.gainprm[0] / (-gripper.biasprm[1] * self.finger_stroke))
        self.base_body_id = model.body("base").id
        self.ee_site_ids = {arm: model.site(f"ee_{arm}").id for arm in cv.ARMS}
        self._ee_sites = np.array([self.ee_site_ids[arm] for arm in cv.ARMS])
        self._base_dofs = self.dof_adr[:3]
        self._yaw_qpos = int(self.qpos_adr[2])
        #: Lower / upper bounds of the 22 servo DoF (joint ranges; grippers 0..1).
        self.servo_low = np.concatenate([model.jnt_range[self.joint_ids[3:], 0], [0.0, 0.0]])
        self.servo_high = np.concatenate([model.jnt_range[self.joint_ids[3:], 1], [1.0, 1.0]])

    def dof_positions(self, data: mujoco.MjData) -> np.ndarray:
        """The 25 DoF positions: base x, y, yaw (world), torso, head, arms (rad), grippers (closure)."""
        return np.concatenate([data.qpos[self.qpos_adr], self.gripper_closure(data)])

    def gripper_closure(self, data: mujoco.MjData) -> np.ndarray:
        return data.ten_length[self.gripper_tendon_ids] / self.finger_stroke

    def base_velocity(self, data: mujoco.MjData) -> np.ndarray:
        """(vx, vy, wz) of the base in its own frame."""
        vx, vy, wz = data.qvel[self._base_dofs].tolist()
        yaw = float(data.qpos[self._yaw_qpos])
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([c * vx + s * vy, -s * vx + c * vy, wz])

    def base_pose(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of the `base` body."""
        return data.xpos[self.base_body_id], data.xmat[self.base_body_id].reshape(3, 3)

    def ee_poses_in_base(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Positions (2, 3) and rotation matrices (2, 3, 3) of ee_left, ee_right in the base frame."""
        p_base, r_base = self.base_pose(data)
        p = (data.site_xpos[self._ee_sites] - p_base) @ r_base
        # R_base^T R_ee for both sites at once: (3 x 3)^T times the two matrices side by side
        r = (r_base.T @ data.site_xmat[self._ee_sites].reshape(2, 3, 3).transpose(1, 0, 2).reshape(3, 6))
        return p, r.reshape(3, 2, 3).transpose(1, 0, 2)

    def servo_targets(self, data: mujoco.MjData) -> np.ndarray:
        """The 25 commanded servo positions (base x, y, yaw in the world, joints, gripper closure).

        Assumes the rates in ctrl were written by `command_servos` (within their ranges).
        """
        return data.act[self.act_slice] - self.servo_lead * data.ctrl[self.ctrl_slice]

    def command_servos(self, data: mujoco.MjData, targets: np.ndarray, rates: np.ndarray) -> None:
        """Make the servos' commanded positions start at `targets` (25,) and move at `rates` (25,).

        Rates are clipped to the velocity limits (the ctrl ranges) and integrated by MuJoCo. The servo
        reference leads the commanded trajectory by kv/kp times its rate,
        act = q* + (kv / kp) dq*,  so  kp (act - q) - kv dq = kp (q* - q) + kv (dq* - dq):
        a PD servo with velocity feed-forward, which tracks a moving target without lag.
        """
        rates = np.clip(rates, self.rate_low, self.rate_high)
        data.ctrl[self.ctrl_slice] = rates
        data.act[self.act_slice] = np.clip(targets + self.servo_lead * rates, self._act_low, self._act_high)

    @staticmethod
    def base_velocity_command(yaw_target: float, v_base: np.ndarray, horizon: float) -> np.ndarray:
        """World-frame base servo rates (3,) for a base-frame (vx, vy, wz) held for `horizon` seconds.

        The base turns at wz meanwhile, so (vx, vy) is rotated by the heading the base servo will track
        halfway through, yaw_target + wz * horizon / 2 (yaw_target: the commanded yaw now). The
        displacement then points along the chord of the arc, exact to first order in wz * horizon.
        """
        yaw = float(yaw_target) + float(v_base[2]) * horizon / 2
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([c * v_base[0] - s * v_base[1], s * v_base[0] + c * v_base[1], v_base[2]])

    def load_keyframe(self, data: mujoco.MjData, name: str) -> None:
        """Reset `data` to keyframe `name` with every servo holding it, and run forward kinematics."""
        mujoco.mj_resetDataKeyframe(self.model, data, self.model.key(name).id)
        self.hold(data)
        mujoco.mj_forward(self.model, data)

    def hold(self, data: mujoco.MjData) -> None:
        """Make every servo hold the current configuration: targets = positions, rates = 0."""
        data.ctrl[self.ctrl_slice] = 0.0
        data.act[self.act_slice] = self.dof_positions(data)
