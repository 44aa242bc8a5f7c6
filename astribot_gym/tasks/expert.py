"""Scripted experts: privileged policies that act only through the env's public action space."""

from __future__ import annotations

import abc
from collections.abc import Iterator

import gymnasium as gym
import numpy as np

from astribot_gym.tasks.skills import Skills


class Expert(abc.ABC):
    """A scripted expert: `plan` is a generator of actions built from the skill library.

    It reads privileged simulation state (object poses) through `Skills` and returns actions of the
    env's action space (the EE mode, in the env's representation). Small controlled noise (`noise`
    times a per-episode random draw) varies grasp points, speeds and timings between demonstrations.
    `DART_SIGMA`: the standard deviation (vx, vy, wz; m/s, rad/s) of the perturbation the recorder adds
    to the executed base velocity while `perturbable`; `DART_HAND_SIGMA`: that (x, y, z; m/s, base frame)
    of the velocity by which it shifts both hands' targets while `hands_perturbable`
    (`astribot_gym.recording.Perturbation`); zero: none. `fumble`: the fraction of episodes in which an
    expert that can (`FUMBLES`) misses its first grasp on purpose and then grasps again, the frames
    labelled with the grasp it meant (`label_offsets`).
    """

    DART_SIGMA: tuple[float, float, float] = (0.0, 0.0, 0.0)
    DART_HAND_SIGMA: tuple[float, float, float] = (0.0, 0.0, 0.0)
    FUMBLES: bool = False

    def __init__(self, noise: float = 1.0, fumble: float = 0.0):
        self.check_fumble(fumble)
        self.noise = noise
        self.fumble = fumble
        self._plan: Iterator[np.ndarray] | None = None
        self.skills: Skills | None = None

    def reset(self, env: gym.Env, seed: int | None = None) -> None:
        """Start a new plan for the episode `env` was just reset to."""
        self.skills = Skills(env.unwrapped, np.random.default_rng(seed), self.noise)
        self._plan = self.plan(self.skills)

    def act(self, observation: object = None) -> np.ndarray:
        """The next action (holds still once the plan is over)."""
        assert self._plan is not None and self.skills is not None, "call reset(env) first"
        try:
            return next(self._plan)
        except StopIteration:
            return self.skills.action()

    @property
    def perturbable(self) -> bool:
        """Whether the recorder may perturb the base after the last action (`Skills.perturbable`)."""
        assert self.skills is not None, "call reset(env) first"
        return self.skills.perturbable

    @property
    def hands_perturbable(self) -> bool:
        """Whether the recorder may perturb the hands after the last action (`Skills.hands_perturbable`)."""
        assert self.skills is not None, "call reset(env) first"
        return self.skills.hands_perturbable

    @classmethod
    def check_fumble(cls, fumble: float) -> None:
        """Raise ValueError unless `fumble` is a fraction in [0, 1] that this expert can record."""
        if not 0.0 <= fumble <= 1.0:
            raise ValueError(f"fumble is a fraction of episodes in [0, 1], got {fumble}")
        if fumble and not cls.FUMBLES:
            raise ValueError(f"{cls.__name__} cannot miss a grasp on purpose (fumble must be 0)")

    @property
    def label_offsets(self) -> dict[str, np.ndarray]:
        """arm -> how far (m, base frame) the goal of the last action lies from the one the expert means
        (`Skills.label_offsets`): the recorder labels the frame with the meant goal. Empty: none."""
        assert self.skills is not None, "call reset(env) first"
        return dict(self.skills.label_offsets)

    @abc.abstractmethod
    def plan(self, skills: Skills) -> Iterator[np.ndarray]:
        """The episode's actions, built from `skills`."""
