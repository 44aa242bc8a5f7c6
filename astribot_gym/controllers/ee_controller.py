"""End-effector control: the paper's action space, executed through the whole-body IK."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mujoco
import numpy as np
import pinocchio as pin
from gymnasium import spaces

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.controllers.action_validation import validate_action
from astribot_gym.controllers.base_command import BaseVelocityRamp, clip_base_velocity
from astribot_gym.controllers.posture_reference import PostureReference
from astribot_gym.robot import S1
from astribot_gym.wbc import WholeBodyIK, WholeBodyIKConfig
from astribot_gym.wbc.held_objects import HeldObjects
from astribot_gym.wbc.obstacles import Obstacles
from astribot_gym.wbc.whole_body_ik import IK_DOFS

#: Per-step bound on an end-effector translation delta (m): 5 m/s relative to the base.
MAX_EE_STEP = 0.25
#: How far a stored end-effector target may lead the commanded pose (m, rad): anti-windup for targets
#: the IK cannot follow (unreachable, blocked, too fast).
EE_TARGET_LEASH = (0.3, 0.8)
#: Reachable box for absolute end-effector positions in the base frame (m).
EE_ABS_LOW = np.array([-0.6, -1.2, -0.3])
EE_ABS_HIGH = np.array([1.4, 1.2, 2.3])


class EEController:
    """The end-effector action mode (29-D, `conventions.EE_ACTION_NAMES`).

    Layout: base vx, vy (m/s), wz (rad/s) | torso_1..4 deltas (rad) | left arm (9) | right arm (9) |
    head_1, head_2 targets (rad) | gripper_left, gripper_right (0 open, 1 closed). Each arm block is a
    position (3) and a 6-D rotation (6) read according to `representation` (see `pose_math`):
    `ee_delta_ego` (default), `ee_delta_base`, or `ee_abs` (pose in the base frame).

    Bounds (clipped, like the joint mode): base as in joint mode; torso deltas up to the torso velocity
    limits times 50 ms; delta positions +-0.25 m per step, absolute positions within EE_ABS_LOW/HIGH;
    6-D rotation entries in [-1, 1] (decoded by Gram-Schmidt; a degenerate rotation raises ValueError);
    head within its joint range; grippers in [0, 1]. NaN / inf or a wrong shape raise ValueError.

    Execution: the controller keeps a target pose per arm and a torso target; deltas apply to these
    targets (so replaying recorded actions reproduces the target trajectory exactly). A hand target
    never leads the commanded pose by more than EE_TARGET_LEASH, so unreachable targets do not wind up;
    the torso target stays within the joint ranges. Within a step the IK's targets move from the
    commanded pose to the new target along the SE(3) geodesic; the IK runs `rate_hz` times per second on
    the commanded configuration (once per tick at 250 Hz servo ticks with `rate_hz=250`), and its joint
    velocities are the servo rates. The torso and head commands are posture targets (the head's a stiff
    one), approached by a `PostureReference` that respects the acceleration limits, which the IK may
    leave to reach the end-effector targets or to avoid a collision; the base follows its (ramped)
    velocity command and carries the end-effector targets, which live in the base frame. `obstacles`
    names static scene geoms the IK keeps the arms clear of (`wbc.obstacles`), placed at each reset;
    `held` names bodies the hands may carry, kept clear of them while a hand touches one (checked at the
    start of every step, `wbc.held_objects`).
    """

    def __init__(
        self,
        robot: S1,
        representation: str = "ee_delta_ego",
        config: WholeBodyIKConfig = WholeBodyIKConfig(),
        obstacles: Sequence[str] = (),
        held: Sequence[str] = (),
    ):
        if representation not in cv.EE_REPRESENTATIONS:
            raise ValueError(f"representation must be one of {cv.EE_REPRESENTATIONS}, got {representation!r}")
        steps_per_solve = round(1.0 / (config.rate_hz * cv.PHYSICS_DT))
        if steps_per_solve < 1 or abs(steps_per_solve * config.rate_hz * cv.PHYSICS_DT - 1.0) > 1e-9:
            raise ValueError(f"rate_hz={config.rate_hz} must divide the physics rate ({round(1 / cv.PHYSICS_DT)} Hz)")
        self.robot = robot
        self.representation = representation
        self.held = HeldObjects(robot.model, held) if held else None
        self.ik = WholeBodyIK(config, obstacles=Obstacles(robot.model, obstacles) if obstacles else None,
                              held=self.held)
        self._steps_per_solve = steps_per_solve
        self._base_ramp = BaseVelocityRamp()

        model = robot.model
        self._ik_index = np.array([cv.DOF_NAMES.index(n) for n in IK_DOFS])
        #: IK qpos addresses of the DoF the IK takes as given: the base.
        self._base_q = np.array([self.ik.qpos_adr[n] for n in cv.BASE_DOFS])
        self._base_height = float(model.body("base").pos[2])
        self._q_from_dof = np.array([self.ik.qpos_adr[n] for n in cv.DOF_NAMES[:23]])
        fingers = [f"gripper_{a}_{f}" for a in cv.ARMS for f in "lr"]
        self._q_fingers = np.array([self.ik.model.jnt_qposadr[self.ik.model.joint(j).id] for j in fingers])
        self._env_fingers = np.array([model.jnt_qposadr[model.joint(j).id] for j in fingers])
        ready = model.key("ready").id
        self._nominal_arms = {
            n: float(model.key_act[ready][robot.act_adr[cv.DOF_NAMES.index(n)]]) for n in IK_DOFS if n.startswith("arm")
        }

        torso_step = np.array([model.actuator(n).ctrlrange[1] for n in cv.TORSO_DOFS]) * cv.CONTROL_DT
        head = model.jnt_range[[model.joint(n).id for n in cv.HEAD_DOFS]]
        if representation == "ee_abs":
            arm_low, arm_high = np.concatenate([EE_ABS_LOW, -np.ones(6)]), np.concatenate([EE_ABS_HIGH, np.ones(6)])
        else:
            arm_low = np.concatenate([np.full(3, -MAX_EE_STEP), -np.ones(6)])
            arm_high = np.concatenate([np.full(3, MAX_EE_STEP), np.ones(6)])
        base = np.array([cv.BASE_MAX_SPEED, cv.BASE_MAX_SPEED, cv.BASE_MAX_YAW_RATE])
        low = np.concatenate([-base, -torso_step, arm_low, arm_low, head[:, 0], [0.0, 0.0]])
        high = np.concatenate([base, torso_step, arm_high, arm_high, head[:, 1], [1.0, 1.0]])
        self.action_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self._q = np.zeros(self.ik.model.nq)
        posture_dofs = cv.TORSO_DOFS + cv.HEAD_DOFS
        max_velocity = config.velocity_scale * np.array([model.actuator(n).ctrlrange[1] for n in posture_dofs])
        times = np.array([config.acceleration_time(n) for n in posture_dofs])
        self._posture_reference = PostureReference(max_velocity, max_velocity / times)
        self._posture_q = np.array([self.ik.qpos_adr[n] for n in posture_dofs])
        #: Target pose vector (base frame) per arm, and the torso target; set by `reset`.
        self.ee_targets: dict[str, np.ndarray] = {}
        self.torso_target = np.zeros(len(cv.TORSO_DOFS))

    # --------------------------------------------------------------------------------------- interface
    def reset(self, data: mujoco.MjData) -> None:
        """Start from rest with the targets at the commanded configuration."""
        self._base_ramp.reset()
        self.ik.reset()
        self.ik.place_obstacles(data)
        self.ee_targets = self.commanded_ee_poses(data)
        self.torso_target = self.robot.servo_targets(data)[3:7].copy()
        self._posture_reference.reset(self.robot.servo_targets(data)[3:9])

    def commanded_configuration(self, data: mujoco.MjData) -> np.ndarray:
        """The IK-model configuration the servos are commanded to, fingers as measured.

        Returns an internal buffer, overwritten by the next call.
        """
        q = self._q
        q[self._q_from_dof] = self.robot.servo_targets(data)[:23]
        q[self._q_fingers] = data.qpos[self._env_fingers]
        return q

    def commanded_ee_poses(self, data: mujoco.MjData) -> dict[str, np.ndarray]:
        """Commanded end-effector pose vectors (9) in the base frame, arm -> pose."""
        conf = self.ik.configuration
        conf.update(self.commanded_configuration(data))
        base = conf.get_transform_frame_to_world("base", "body")
        out = {}
        for arm in cv.ARMS:
            ee = base.inverse() @ conf.get_transform_frame_to_world(f"ee_{arm}", "site")
            out[arm] = pm.pose_to_vector(ee.translation(), ee.rotation().as_matrix())
        return out

    def hold_action(self, data: mujoco.MjData) -> np.ndarray:
        """The action that keeps every target where it is (identity deltas, current head and grippers)."""
        a = np.zeros(len(cv.EE_ACTION_NAMES))
        for arm in cv.ARMS:
            pose = self.ee_targets[arm] if self.representation == "ee_abs" else pm.IDENTITY
            a[cv.EE_ACTION_SLICES[f"ee_{arm}"]] = pose
        targets = self.robot.servo_targets(data)
        a[cv.EE_ACTION_SLICES["head"]] = targets[cv.DOF_SLICES["head"]]
        a[cv.EE_ACTION_SLICES["gripper"]] = targets[cv.DOF_SLICES["gripper"]]
        return a

    def step(
        self,
        data: mujoco.MjData,
        action: object,
        advance: Callable[[int], None],
        physics_steps: int = cv.PHYSICS_STEPS_PER_CONTROL,
    ) -> np.ndarray:
        """Run one step of `physics_steps` (default the 50 ms control step; 2 for a 250 Hz servo tick)
        through the IK; returns the applied (clipped) action.

        The IK solves every 1 / rate_hz seconds; a step that is not a whole number of solve periods ends
        with a shorter solve.
        """
        duration = physics_steps * cv.PHYSICS_DT
        a = validate_action(action, self.action_space, cv.EE_ACTION_NAMES)
        a[:3] = clip_base_velocity(a[:3])
        if self.held is not None:
            for arm, body in self.held.touching(data).items():
                self.ik.grasp(arm, body, data)
        start = self.commanded_ee_poses(data)
        goal = {}
        for arm in cv.ARMS:
            try:
                arm_action = a[cv.EE_ACTION_SLICES[f"ee_{arm}"]]
                target = pm.apply(self.ee_targets[arm], arm_action, self.representation)
            except ValueError as err:
                raise ValueError(f"action for ee_{arm}: {err}") from None
            goal[arm] = pm.limit_distance(target, start[arm], *EE_TARGET_LEASH)
        self.ee_targets = goal

        start_se3 = {arm: pm.to_se3(start[arm]) for arm in cv.ARMS}
        goal_se3 = {arm: pm.to_se3(goal[arm]) for arm in cv.ARMS}
        robot = self.robot
        targets = robot.servo_targets(data)
        rates = np.zeros(len(cv.DOF_NAMES))
        rates[:3] = robot.base_velocity_command(targets[2], self._base_ramp(a[:3], duration), duration)
        rates[23:25] = (a[27:29] - targets[23:25]) / duration  # grippers
        rates = np.clip(rates, robot.rate_low, robot.rate_high)
        base_start = targets[:3].copy()  # the base moves at its (clipped) rate over the step

        posture = self.commanded_configuration(data).copy()
        torso_goal = np.clip(self.torso_target + a[3:7], robot.servo_low[:4], robot.servo_high[:4])
        self.torso_target = torso_goal
        posture_goal = np.concatenate([torso_goal, a[25:27]])
        for name, value in self._nominal_arms.items():
            posture[self.ik.qpos_adr[name]] = value

        per_solve = self._steps_per_solve
        whole, rest = divmod(physics_steps, per_solve)
        solves = [per_solve] * whole + ([rest] if rest else [])
        elapsed = 0
        for n in solves:
            elapsed += n
            dt = n * cv.PHYSICS_DT
            q = self.commanded_configuration(data)
            base = base_start + rates[:3] * (elapsed * cv.PHYSICS_DT)
            q[self._base_q] = base
            base_pos = np.array([base[0], base[1], self._base_height])
            c, s = np.cos(base[2]), np.sin(base[2])
            base_rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            posture[self._posture_q] = self._posture_reference.update(posture_goal, dt)
            ee_targets = {}
            for arm in cv.ARMS:
                pose = pin.SE3.Interpolate(start_se3[arm], goal_se3[arm], elapsed / physics_steps)
                ee_targets[arm] = (base_pos + base_rot @ pose.translation, base_rot @ pose.rotation)
            rates[self._ik_index] = self.ik.solve(q, ee_targets, posture, dt)
            robot.command_servos(data, robot.servo_targets(data), rates)
            advance(n)
        return a
