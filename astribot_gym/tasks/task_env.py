"""`TaskEnv`: an AstribotEnv judged by a task's ordered subtasks."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from astribot_gym import conventions as cv
from astribot_gym.envs.astribot_env import AstribotEnv
from astribot_gym.robot import load_model
from astribot_gym.tasks import get_task
from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.environment_state import state_names, state_vector
from astribot_gym.tasks.object_signals import mechanism_joints, object_bodies, object_sensors
from astribot_gym.tasks.spec import TaskSpec
from astribot_gym.tasks.subtask_tracker import SubtaskTracker

REWARD_TYPES = ("dense", "sparse")


class TaskEnv(AstribotEnv):
    """A task of the suite (`Astribot/<Task>-v0`): scene, randomized initial state, subtasks.

    Episodes end (`terminated`) at the first subtask failure or when every subtask succeeded, and are
    truncated at the task's time limit. `info` holds `subtasks` (name -> "pending" / "success" /
    "failed"), `conditions` (subtask -> the named flags behind its verdict, as of its last
    evaluation), `subtask_seconds` (subtask -> how long it was active, once it ended), `subtask_index`
    (the active subtask; its count once all succeeded), `is_success` and `measures` (the task's named
    quantities, e.g. ThrowToy's `landing_distance`; None until defined).
    A tip of the robot (`info["tipped"]`, `TipMonitor`) fails the running subtask (`tipped` in its
    conditions); with `fail_on_tip=False` it is only noted there (to study a motion that tips).

    Rewards: "dense" (default) is the staged progress in [0, 1] each step, completed subtasks plus the
    active one's shaping term over the number of subtasks; "sparse" is 1 on the step the task
    succeeds, else 0.

    With `environment_state=True` the observation also holds `environment_state`: the task's
    privileged object state (`TaskSpec.environment_state`, names in `environment_state_names`; float32),
    LeRobot's `observation.environment_state`.

    Args:
        task: a task name (e.g. "StoreCatFood") or a `TaskSpec`.
        reward_type: "dense" or "sparse".
        fail_on_tip: whether a tip of the robot fails the running subtask (default) or is only noted.
        environment_state: also observe the task's object state.
        action_mode: "ee" (default for tasks) or "joint"; other keyword arguments as `AstribotEnv`.
    """

    def __init__(
        self,
        task: str | TaskSpec,
        *,
        reward_type: str = "dense",
        action_mode: str = "ee",
        fail_on_tip: bool = True,
        environment_state: bool = False,
        **kwargs: Any,
    ):
        self.task = get_task(task) if isinstance(task, str) else task
        if reward_type not in REWARD_TYPES:
            raise ValueError(f"reward_type must be one of {REWARD_TYPES}, got {reward_type!r}")
        self.reward_type = reward_type
        self.fail_on_tip = fail_on_tip
        kwargs.setdefault("init_keyframe", self.task.init_keyframe)
        kwargs.setdefault("render_camera", self.task.render_camera)
        kwargs.setdefault("ik_obstacles", self.task.ik_obstacles)
        kwargs.setdefault("ik_held", self.task.ik_held)
        super().__init__(self.task.scene, action_mode=action_mode, **kwargs)
        self.ctx = TaskContext(self.model, self.data, self.robot, self.physics_log)
        self.tracker = SubtaskTracker(self.task.subtasks)
        self.max_episode_steps = round(self.task.episode_seconds * cv.CONTROL_HZ)
        self._steps = 0
        self.environment_state_names = state_names(self.task.environment_state)
        self._observe_environment_state = environment_state
        if environment_state:
            size = len(self.environment_state_names)
            self.observation_space = spaces.Dict({**self.observation_space.spaces, "environment_state": spaces.Box(
                -np.inf, np.inf, (size,), dtype=np.float32)})

    def _load_model(self, scene_xml):
        """The task scene with the physics-rate signals of its objects (`object_signals`)."""
        bare = load_model(scene_xml)
        return load_model(scene_xml, sensors=object_sensors(object_bodies(bare), mechanism_joints(bare)))

    def _observation(self) -> dict[str, Any]:
        obs = super()._observation()
        if self._observe_environment_state:
            obs["environment_state"] = state_vector(self.ctx, self.task.environment_state).astype(np.float32)
        return obs

    @property
    def task_description(self) -> str:
        """The task's language instruction (what LeRobot's evaluation passes to language policies)."""
        return self.task.instruction

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        obs, info = super().reset(seed=seed, options=options)
        self.tracker.reset(self.ctx)
        self._steps = 0
        return obs, self._info()

    def _initialize_episode(self) -> None:
        self.ctx.reset()
        self.task.initialize(self.ctx, self.np_random)

    def _evaluate(self) -> tuple[float, bool, bool]:
        self._steps += 1
        self.tracker.update(self.ctx)
        if self.tip_monitor.tipped:
            self.tracker.note_active("tipped")
            if self.fail_on_tip:
                self.tracker.fail_active("tipped")
        if self.reward_type == "dense":
            reward = self.tracker.progress(self.ctx)
        else:
            reward = 1.0 if self.tracker.succeeded else 0.0
        terminated = self.tracker.failed or self.tracker.succeeded
        truncated = not terminated and self._steps >= self.max_episode_steps
        return reward, terminated, truncated

    def _info(self) -> dict[str, Any]:
        info = super()._info()
        if hasattr(self, "tracker") and self.tracker.status:
            info["subtasks"] = dict(self.tracker.status)
            info["conditions"] = {name: dict(flags) for name, flags in self.tracker.conditions.items()}
            info["subtask_seconds"] = dict(self.tracker.seconds)
            info["subtask_index"] = self.tracker.active
            info["is_success"] = self.tracker.succeeded
            info["measures"] = {name: measure(self.ctx) for name, measure in self.task.measures.items()}
        return info
