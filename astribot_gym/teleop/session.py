"""A task driven by teleoperation: a 100 Hz control tick through the whole-body controller, 20 Hz frames."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import gymnasium as gym
import mujoco
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.recording import actions_of_step
from astribot_gym.teleop.mapping import MappingConfig, TeleopMapping
from astribot_gym.teleop.messages import TeleopInput

#: Control tick: 100 Hz, five 2 ms physics steps, five ticks per 50 ms frame.
TICK_STEPS = 5
TICK_DT = TICK_STEPS * cv.PHYSICS_DT
TICKS_PER_FRAME = cv.PHYSICS_STEPS_PER_CONTROL // TICK_STEPS


@dataclass
class Frame:
    """One 20 Hz frame: what the dataset records except the images, and the physics state the images are
    rendered from (`qpos` at the frame's start, when its observation was taken)."""

    qpos: np.ndarray
    values: dict[str, np.ndarray] = field(default_factory=dict)


class TeleopSession:
    """Runs `task` in EE mode (`ee_abs` actions from `TeleopMapping`) one 10 ms `tick` at a time, with
    every safety limit of the whole-body controller active; every fifth tick it judges the task
    (`info`) and completes a `Frame` for the frame listeners (recorder, view).

    Latency: `command_latency` is the time from a message's arrival (`tick`'s `received_at`,
    `time.perf_counter()` seconds) to the first servo command computed from it.
    """

    def __init__(self, task: str, seed: int = 0, mapping: MappingConfig = MappingConfig()):
        self.task = task
        self.env = gym.make(f"Astribot/{task}-v0", cameras=(), action_mode="ee", action_representation="ee_abs",
                            environment_state=True)
        self.u = self.env.unwrapped
        self.mapping = TeleopMapping(mapping)
        self.frame_listeners: list[Callable[[Frame], None]] = []
        self.command_latency: float | None = None
        #: When the last tick issued its first servo command (`time.perf_counter()`).
        self.commanded_at: float | None = None
        robot = self.u.robot
        command = robot.command_servos

        def timed_command(*args, **kwargs):
            if self.commanded_at is None:
                self.commanded_at = time.perf_counter()
            return command(*args, **kwargs)

        robot.command_servos = timed_command
        self.reset(seed)

    @property
    def model(self) -> mujoco.MjModel:
        return self.u.model

    @property
    def data(self) -> mujoco.MjData:
        return self.u.data

    def reset(self, seed: int) -> None:
        """A new episode from `seed` (the scene's randomization); the mapping forgets its anchors."""
        self.seed = seed
        _, self.info = self.env.reset(seed=seed)
        self.mapping.reset(self.u.controller.torso_target)
        self.ticks = 0
        self.done = False
        self._start_frame()

    def tick(self, message: TeleopInput, received_at: float | None = None) -> list[str]:
        """Execute `message` for 10 ms; returns the buttons pressed (rising edges). After the episode
        has ended (a subtask failed, the time ran out, or success) the robot holds still."""
        action, events = self.mapping.action(message, self.u.hold_action(), self.u.controller.ee_targets, TICK_DT)
        if self.done:
            action = self.u.hold_action()
        self.commanded_at = None
        self.u.actuate(action, TICK_STEPS)
        if received_at is not None:
            self.command_latency = self.commanded_at - received_at
        self.ticks += 1
        if self.ticks % TICKS_PER_FRAME == 0:
            _, terminated, truncated, self.info = self.u.evaluate()
            self.done = self.done or terminated or truncated
            self._finish_frame()
            self._start_frame()
        return events

    def _start_frame(self) -> None:
        obs = self.u.observe()
        controller = self.u.controller
        self._frame = Frame(self.data.qpos.copy(), {
            "observation.state": obs["agent_pos"],
            "observation.environment_state": obs["environment_state"],
            "subtask_index": np.array([self.info["subtask_index"]], dtype=np.int64),
            "episode_seed": np.array([self.seed], dtype=np.int64),
        })
        self._targets = {arm: pose.copy() for arm, pose in controller.ee_targets.items()}
        self._torso = controller.torso_target.copy()

    def _finish_frame(self) -> None:
        """The frame's action in every representation: its ticks' net motion (the torso's summed deltas;
        base velocity, head and grippers as last commanded)."""
        applied = self.u.applied_action.copy()
        applied[cv.EE_ACTION_SLICES["torso"]] = self.u.controller.torso_target - self._torso
        self._frame.values.update(actions_of_step(self.u, self._targets, applied))
        for listener in self.frame_listeners:
            listener(self._frame)

    def close(self) -> None:
        self.env.close()
