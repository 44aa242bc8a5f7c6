"""`AstribotEnv`: the S1 in a MuJoCo scene, as a Gymnasium environment."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from astribot_gym import conventions as cv
from astribot_gym.controllers import EEController, JointController
from astribot_gym.physics_log import PhysicsLog
from astribot_gym.pose_math import pose_to_vector
from astribot_gym.rendering import CameraRenderer, Viewer
from astribot_gym.robot import KEYFRAMES, SCENE_XML, S1, load_model
from astribot_gym.tip_monitor import TipMonitor
from astribot_gym.wbc import WholeBodyIKConfig

ACTION_MODES = ("joint", "ee")


def _image_shape(image_size: int | Sequence[int]) -> tuple[int, int]:
    if isinstance(image_size, int):
        return image_size, image_size
    height, width = (int(v) for v in image_size)
    return height, width


class AstribotEnv(gym.Env):
    """The Astribot S1 in a MuJoCo scene (default: the empty room, `Astribot/S1Empty-v0`).

    Timing: physics 500 Hz (servo targets move at that rate), one `step` = 50 ms (20 Hz).

    Actions:
    - `action_mode="ee"` (29-D, the paper's): base velocity, torso deltas, one end-effector action per arm
      in `action_representation` (`ee_delta_ego`, `ee_delta_base`, `ee_abs`), head and gripper targets,
      executed by the whole-body IK (`EEController`, `wbc.WholeBodyIK`).
    - `action_mode="joint"` (25-D): base velocity (vx, vy, wz) in the base frame, then targets for
      torso_1..4, head_1..2, arm_left_1..7, arm_right_1..7 (rad) and gripper_left / gripper_right
      (0 open, 1 closed); see `JointController`.

    Safety: `info["tipped"]`, `info["min_wheel_load"]` (N) and `info["wheel_lift"]` (m) come from
    `TipMonitor`, which checks at every physics step that four wheels could carry the robot's actual
    motion (the base itself rides on planar joints and cannot fall) and integrates the pivot where
    they could not; `tipped` stays true for the rest of the episode.

    Observation: `agent_pos` (43-D float32, `conventions.STATE_NAMES`) and, unless `cameras` is empty,
    `pixels`: one uint8 H x W x 3 image per camera.

    Args:
        scene_xml: MJCF scene that includes the S1 robot file.
        action_mode: "joint" or "ee".
        cameras: cameras rendered into `pixels` (from head, left_wrist, right_wrist, chest); () for none.
        image_size: observation image size, an int or (height, width).
        render_mode: None, "rgb_array" (frames from `render_camera`) or "human" (MuJoCo's viewer).
        render_size: (height, width) of `render()` frames.
        render_camera: camera used by `render()`.
        init_keyframe: robot posture at reset: "home", "ready" or "squat".
        action_representation: end-effector representation of the "ee" mode.
        ik_config: whole-body IK settings of the "ee" mode (solver, rate, weights, margins).
        ik_obstacles: names of static scene geoms the "ee" mode's IK keeps the arms clear of
            (`wbc.obstacles`; a task env passes its task's `ik_obstacles`).
        ik_held: names of scene bodies the hands may carry, kept clear of the obstacles while a hand
            touches one (`wbc.held_objects`; a task env passes its task's `ik_held`).
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": cv.CONTROL_HZ}

    def __init__(
        self,
        scene_xml: str | Path = SCENE_XML,
        *,
        action_mode: str = "joint",
        cameras: Sequence[str] = cv.CAMERAS,
        image_size: int | Sequence[int] = 224,
        render_mode: str | None = None,
        render_size: Sequence[int] = (480, 640),
        render_camera: str = "follow",
        init_keyframe: str = "ready",
        action_representation: str = "ee_delta_ego",
        ik_config: WholeBodyIKConfig | None = None,
        ik_obstacles: Sequence[str] = (),
        ik_held: Sequence[str] = (),
    ):
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}")
        if init_keyframe not in KEYFRAMES:
            raise ValueError(f"init_keyframe must be one of {KEYFRAMES}, got {init_keyframe!r}")
        self.model = self._load_model(scene_xml)
        if abs(self.model.opt.timestep - cv.PHYSICS_DT) > 1e-12:
            raise ValueError(f"{scene_xml} must use timestep {cv.PHYSICS_DT}, not {self.model.opt.timestep}")
        self.data = mujoco.MjData(self.model)
        self.robot = S1(self.model)
        #: Every physics step's sensor readings since the last `evaluate` (events at physics rate).
        self.physics_log = PhysicsLog(self.model)
        self.tip_monitor = TipMonitor(self.model)
        self.controller: JointController | EEController = (
            JointController(self.robot)
            if action_mode == "joint"
            else EEController(self.robot, action_representation, ik_config or WholeBodyIKConfig(),
                              ik_obstacles, ik_held)
        )
        self.action_space = self.controller.action_space
        self.render_mode = render_mode
        self._init_keyframe = init_keyframe
        self._image_shape = _image_shape(image_size)
        self._cameras = tuple(cameras)
        self._camera_renderer = (
            CameraRenderer(self.model, self._cameras, *self._image_shape) if self._cameras else None
        )
        self._render_size = tuple(render_size)
        self._render_camera = render_camera
        self._frame_renderer: CameraRenderer | None = None
        self._viewer: Viewer | None = None
        self._state = np.zeros(len(cv.STATE_NAMES))
        #: The last action as executed: validated and clipped to the action space.
        self.applied_action = np.zeros(self.action_space.shape)
        self._bad_qacc = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC]

        obs_spaces: dict[str, spaces.Space] = {"agent_pos": self._state_space()}
        if self._cameras:
            obs_spaces["pixels"] = spaces.Dict(
                {c: spaces.Box(0, 255, (*self._image_shape, 3), dtype=np.uint8) for c in self._cameras}
            )
        self.observation_space = spaces.Dict(obs_spaces)

    # ----------------------------------------------------------------------------------------- gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        super().reset(seed=seed)
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key(self._init_keyframe).id)
        self._initialize_episode()
        self.robot.hold(self.data)
        mujoco.mj_forward(self.model, self.data)
        self.physics_log.clear()
        self.tip_monitor.reset(self.data)
        self.controller.reset(self.data)
        return self._observation(), self._info()

    def step(self, action: object) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        self.actuate(action)
        reward, terminated, truncated, info = self.evaluate()
        return self.observe(), reward, terminated, truncated, info

    # ------------------------------------------------------------ the step's parts, for faster loops
    # `step` = `actuate` for 50 ms, `evaluate`, `observe`. A runner that commands the servos at 250 Hz
    # (RTG) calls `actuate(action, cv.PHYSICS_STEPS_PER_SERVO)` per tick, `evaluate` every 50 ms and
    # `observe` (which renders) only when the policy needs an observation.
    def actuate(self, action: object, physics_steps: int = cv.PHYSICS_STEPS_PER_CONTROL) -> np.ndarray:
        """Execute `action` for `physics_steps` physics steps (default one 50 ms control step), without
        observing or judging; returns the applied (clipped) action. Delta components (EE mode) are
        deltas over this step; velocities and targets mean the same at any step length."""
        if not isinstance(physics_steps, (int, np.integer)) or physics_steps < 1:
            raise ValueError(f"physics_steps must be a positive int, got {physics_steps!r}")
        self.applied_action = self.controller.step(self.data, action, self._advance, int(physics_steps))
        self._check_physics()
        if self._viewer is not None:
            self._viewer.sync()
        return self.applied_action

    def evaluate(self) -> tuple[float, bool, bool, dict[str, Any]]:
        """(reward, terminated, truncated, info) of the state now, judging every physics step since the
        last call (`physics_log`: tipping, task events); call once per 50 ms control step (tasks count
        their time limit in calls)."""
        self.tip_monitor.update(self.physics_log)
        reward, terminated, truncated = self._evaluate()
        self.physics_log.clear()
        return reward, terminated, truncated, self._info()

    def observe(self) -> dict[str, Any]:
        """The observation now (renders the cameras)."""
        return self._observation()

    def render(self) -> np.ndarray | None:
        if self.render_mode == "rgb_array":
            if self._frame_renderer is None:
                self._frame_renderer = CameraRenderer(self.model, (self._render_camera,), *self._render_size)
            return self._frame_renderer.render(self.data)[self._render_camera]
        if self.render_mode == "human":
            if self._viewer is None:
                self._viewer = Viewer(self.model, self.data)
            self._viewer.sync()
        return None

    def close(self) -> None:
        for closable in (self._camera_renderer, self._frame_renderer, self._viewer):
            if closable is not None:
                closable.close()
        self._camera_renderer = self._frame_renderer = self._viewer = None

    # ----------------------------------------------------------------------------------------- helpers
    def _state_space(self) -> spaces.Box:
        """Bounds of `agent_pos`: what the robot can reach, with margins for soft limits and transients."""
        joints = self.model.jnt_range[self.robot.joint_ids[3:]]
        speed = [cv.BASE_MAX_SPEED + 1.0] * 2 + [cv.BASE_MAX_YAW_RATE + 1.0]
        pose = [2.5] * 3 + [1.0] * 6
        high = np.concatenate([speed, joints[:6, 1] + 0.1, pose, pose, [1.1, 1.1], joints[6:, 1] + 0.1])
        low = np.concatenate(
            [np.negative(speed), joints[:6, 0] - 0.1, np.negative(pose), np.negative(pose), [-0.1, -0.1],
             joints[6:, 0] - 0.1]
        )
        return spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)

    def hold_action(self) -> np.ndarray:
        """An action (of the current action mode) that holds every command where it is."""
        return self.controller.hold_action(self.data)

    def state_vector(self) -> np.ndarray:
        """`agent_pos` (float64), laid out as `conventions.STATE_NAMES`."""
        d, robot, out = self.data, self.robot, self._state
        q, at, dof = d.qpos[robot.qpos_adr], cv.STATE_SLICES, cv.DOF_SLICES
        out[at["base"]] = robot.base_velocity(d)
        out[at["torso"]] = q[dof["torso"]]
        out[at["head"]] = q[dof["head"]]
        out[at["ee_left"]], out[at["ee_right"]] = pose_to_vector(*robot.ee_poses_in_base(d))
        out[at["gripper"]] = robot.gripper_closure(d)
        out[at["arm_left"]] = q[dof["arm_left"]]
        out[at["arm_right"]] = q[dof["arm_right"]]
        return out.copy()

    def _advance(self, physics_steps: int) -> None:
        self.physics_log.step(self.data, physics_steps)

    def _observation(self) -> dict[str, Any]:
        obs: dict[str, Any] = {"agent_pos": self.state_vector().astype(np.float32)}
        if self._camera_renderer is not None:
            obs["pixels"] = self._camera_renderer.render(self.data)
        return obs

    def _load_model(self, scene_xml: str | Path) -> mujoco.MjModel:
        """Hook: compile the scene (a task adds its objects' sensors)."""
        return load_model(scene_xml)

    def _initialize_episode(self) -> None:
        """Hook: draw the episode's initial state into `self.data` (after the keyframe, before the
        servos take hold). The empty room has nothing to randomize."""

    def _evaluate(self) -> tuple[float, bool, bool]:
        """Hook: (reward, terminated, truncated) after a step. The empty room has no task."""
        return 0.0, False, False

    def _info(self) -> dict[str, Any]:
        return {"sim_time": self.data.time, "tipped": self.tip_monitor.tipped,
                "min_wheel_load": self.tip_monitor.min_wheel_load, "wheel_lift": self.tip_monitor.wheel_lift}

    def _check_physics(self) -> None:
        if self._bad_qacc.number:
            raise RuntimeError(
                f"the simulation became unstable at t={self.data.time:.3f} s (bad accelerations); "
                "reset the environment"
            )
