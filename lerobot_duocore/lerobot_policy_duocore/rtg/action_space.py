"""Where RTG blends each component of an Astribot action, and the conversions in and out.

Blending space (the "absolute" representation), per component of the policy's action:

| component | EE actions (29) | joint actions (25) | blended as |
|---|---|---|---|
| base vx, vy, wz | velocity command | velocity command | the command itself (its limit: the base accelerations) |
| torso 1-4 | delta per step | target | absolute target (deltas summed) |
| each arm (9) | pose delta (`ee_delta_ego` / `ee_delta_base`) or pose (`ee_abs`) | 7 joint targets | absolute pose in the base frame: position + 6-D rotation, per entry (deltas composed with `pose_math`); joint targets as they are |
| head 1-2, grippers | target | target | the target itself |

Actions of another size are no Astribot actions (another robot's, e.g. a LeRobot dataset's): every
dimension is then a target, blended as it is, by default without velocity limits (representation
`TARGETS`).

Back from the blending space, a delta action is the motion between consecutive issued targets
(`pose_math.delta`, whose Gram-Schmidt re-orthonormalizes the blended 6-D rotation), so the robot
receives exactly the blended target path.

Delta chunks are composed from the target issued just before the chunk's first step; before any
chunk this is a neutral start (zero torso offset, identity poses): deltas only depend on the
relative motion, so the offset cancels when converting back. The torso is a delta in every EE
representation (DESIGN.md), so it is always summed there.
"""

from __future__ import annotations

import math

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm

#: The representation of another robot's actions (every dimension a target).
TARGETS = "targets"

#: The blocks of an EE action that RTG composes: each arm's pose, and the torso.
ARMS = tuple(cv.EE_ACTION_SLICES[f"ee_{arm}"] for arm in cv.ARMS)
TORSO = cv.EE_ACTION_SLICES["torso"]

#: Default velocity limits of the blending space (units per second). Base commands: the base's
#: accelerations; torso, head, arm joints, grippers: the S1's joint velocity limits; end-effector
#: positions 2 m/s per axis and 6-D rotation entries 6 /s (about 1 rev/s).
EE_POSITION_SPEED = 2.0
EE_ROTATION_RATE = 6.0


def default_velocity_limits(representation: str, dim: int | None = None,
                            ee_position_speed: float = EE_POSITION_SPEED) -> list[float]:
    """Per-dimension limits of the blending space of `ActionSpace(representation, dim)` (`TARGETS`:
    none, inf); `ee_position_speed` (m/s) bounds each hand position axis."""
    space = ActionSpace(representation, dim)
    if space.representation == TARGETS:
        return [math.inf] * space.dim
    base = [cv.BASE_MAX_ACCEL, cv.BASE_MAX_ACCEL, cv.BASE_MAX_YAW_ACCEL]
    servo = cv.SERVO_VELOCITY_LIMITS
    if representation == "joint":
        return base + [servo[n] for n in cv.SERVO_DOFS]
    arm = [ee_position_speed] * 3 + [EE_ROTATION_RATE] * 6
    return (base + [servo[n] for n in cv.TORSO_DOFS] + arm + arm + [servo[n] for n in cv.HEAD_DOFS]
            + [servo[n] for n in cv.GRIPPER_DOFS])


class ActionSpace:
    """Conversions between actions of one representation and RTG's blending space.

    Args:
        representation: the actions' Astribot representation (`conventions.ACTION_REPRESENTATIONS`).
        dim: the actions' size (None: the representation's own). Another size makes them another
            robot's: `representation` is then `TARGETS`.
    """

    def __init__(self, representation: str, dim: int | None = None):
        if representation not in cv.ACTION_REPRESENTATIONS:
            raise ValueError(f"unknown representation {representation!r}; expected one of {cv.ACTION_REPRESENTATIONS}")
        own = len(cv.JOINT_ACTION_NAMES if representation == "joint" else cv.EE_ACTION_NAMES)
        if dim is not None and dim < 1:
            raise ValueError(f"actions need at least one dimension, got dim={dim}")
        self.representation = representation if dim in (None, own) else TARGETS
        self.dim = own if dim is None else dim
        self.ee = self.representation in cv.EE_REPRESENTATIONS
        self.arm_deltas = self.representation in ("ee_delta_ego", "ee_delta_base")

    def neutral_start(self) -> np.ndarray:
        """The issued target assumed before the first chunk (zero torso offset, identity poses)."""
        start = np.zeros(self.dim)
        if self.arm_deltas:
            for arm in ARMS:
                start[arm] = pm.IDENTITY
        return start

    def to_blend(self, chunk: np.ndarray, start: np.ndarray) -> np.ndarray:
        """(T, A) actions -> (T, A) issued targets in the blending space; `start`: the target issued
        before the chunk's first step (only its composed components are used)."""
        out = np.array(chunk, dtype=np.float64)
        if self.ee:
            out[:, TORSO] = start[TORSO] + np.cumsum(out[:, TORSO], axis=0)
        if self.arm_deltas:
            for arm in ARMS:
                out[:, arm] = pm.compose_chunk(start[arm], out[:, arm], self.representation)
        return out

    def initial(self, blended: np.ndarray, start: np.ndarray) -> np.ndarray:
        """Where RTG starts before the first chunk `blended` (T, A): `start` for the composed
        components, the chunk's first step for the absolute ones."""
        out = np.array(blended[0], dtype=np.float64)
        if self.ee:
            out[TORSO] = start[TORSO]
        if self.arm_deltas:
            for arm in ARMS:
                out[arm] = start[arm]
        return out

    def from_blend(self, previous: np.ndarray, target: np.ndarray) -> np.ndarray:
        """The action that moves the issued target `previous` (blending space) to `target`."""
        action = np.array(target, dtype=np.float64)
        if self.ee:
            action[TORSO] = target[TORSO] - previous[TORSO]
            for arm in ARMS:
                action[arm] = pm.delta(previous[arm], target[arm], self.representation)
        return action
