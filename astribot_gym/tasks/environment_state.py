"""A task's privileged object state: the fixed-size vector LeRobot calls `observation.environment_state`.

A task declares what a state-based policy needs as entries: object poses in the robot's base frame
(`BodyPose`: position 3 + 6-D rotation 6, the state's pose convention) and mechanism joints
(`JointPosition`: one value). The vector is their concatenation, in order; `names` labels each entry.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm

if TYPE_CHECKING:
    from astribot_gym.tasks.context import TaskContext


@dataclass(frozen=True)
class BodyPose:
    """Body `body`'s pose in the robot's base frame (9 values)."""

    body: str

    @property
    def names(self) -> tuple[str, ...]:
        return cv.pose_names(self.body)

    def value(self, ctx: TaskContext) -> np.ndarray:
        return pm.pose_to_vector(*ctx.pose_in_base(self.body))


@dataclass(frozen=True)
class JointPosition:
    """Joint `joint`'s position (rad or m; 1 value)."""

    joint: str

    @property
    def names(self) -> tuple[str, ...]:
        return (self.joint,)

    def value(self, ctx: TaskContext) -> np.ndarray:
        return np.array([ctx.joint(self.joint)])


StateEntry = BodyPose | JointPosition


def state_names(entries: Sequence[StateEntry]) -> tuple[str, ...]:
    """The vector's labels, entry by entry."""
    return tuple(name for entry in entries for name in entry.names)


def state_vector(ctx: TaskContext, entries: Sequence[StateEntry]) -> np.ndarray:
    """The vector now (float64)."""
    return np.concatenate([entry.value(ctx) for entry in entries]) if entries else np.zeros(0)
