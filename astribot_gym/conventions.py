"""Names, orders, rates and limits every part of the project shares (see DESIGN.md).

Pure Python: importable without MuJoCo, torch or LeRobot (the policy plugin uses it).
"""

from __future__ import annotations

# Rates. Physics 500 Hz, servo targets 250 Hz (RTG's output rate), env step / dataset frame 20 Hz.
PHYSICS_DT = 0.002
SERVO_HZ = 250
CONTROL_HZ = 20
CHUNK_SIZE = 32
CONTROL_DT = 1.0 / CONTROL_HZ
PHYSICS_STEPS_PER_CONTROL = round(CONTROL_DT / PHYSICS_DT)
PHYSICS_STEPS_PER_SERVO = round(1.0 / (SERVO_HZ * PHYSICS_DT))

ARMS = ("left", "right")

BASE_DOFS = ("base_x", "base_y", "base_yaw")
TORSO_DOFS = ("torso_1", "torso_2", "torso_3", "torso_4")
HEAD_DOFS = ("head_1", "head_2")
ARM_DOFS = {arm: tuple(f"arm_{arm}_{i}" for i in range(1, 8)) for arm in ARMS}
GRIPPER_DOFS = ("gripper_left", "gripper_right")

#: The 25 actuated DoF, in the order used by states, joint actions, logs and the MJCF actuators.
DOF_NAMES = BASE_DOFS + TORSO_DOFS + HEAD_DOFS + ARM_DOFS["left"] + ARM_DOFS["right"] + GRIPPER_DOFS
#: The 22 DoF driven by position servos (everything but the velocity-driven base).
SERVO_DOFS = DOF_NAMES[3:]

BASE_VELOCITY_NAMES = ("base_vx", "base_vy", "base_wz")
#: Joint-space action (25): base velocity in the base frame, then 22 servo targets.
JOINT_ACTION_NAMES = BASE_VELOCITY_NAMES + SERVO_DOFS

#: Base command limits: planar speed (m/s, the paper's 2 m/s) and yaw rate (rad/s), and the
#: accelerations the commands are ramped with (m/s^2, rad/s^2; ours: the paper gives none).
BASE_MAX_SPEED = 2.0
BASE_MAX_YAW_RATE = 2.0
BASE_MAX_ACCEL = 2.0
BASE_MAX_YAW_ACCEL = 4.0

#: Velocity limits of the 22 servo-driven DoF (rad/s; grippers in closure units, 0 open .. 1 closed,
#: per s), from the fact table; the MJCF actuators' ctrlrange equals these (tested). For MuJoCo-free
#: consumers such as RTG.
SERVO_VELOCITY_LIMITS = dict(
    zip(
        SERVO_DOFS,
        (1.5, 2.0, 2.0, 3.0) + (2.0, 2.0) + (3.0, 3.0, 3.0, 5.0, 10.0, 5.0, 5.0) * 2 + (15.0, 15.0),
        strict=True,
    )
)

#: End-effector action representations (see `pose_math`); `joint` is the joint-space ablation.
EE_REPRESENTATIONS = ("ee_delta_ego", "ee_delta_base", "ee_abs")
ACTION_REPRESENTATIONS = EE_REPRESENTATIONS + ("joint",)

CAMERAS = ("head", "left_wrist", "right_wrist")
OPTIONAL_CAMERAS = ("chest",)


def pose_names(prefix: str) -> tuple[str, ...]:
    """Names of a 9-D pose vector: position, then the 6-D rotation (first two columns of R)."""
    return tuple(f"{prefix}_{c}" for c in ("x", "y", "z", "r11", "r21", "r31", "r12", "r22", "r32"))


#: `agent_pos` / `observation.state` (43): base velocity (3), torso (4), head (2), left and right
#: end-effector poses in the base frame (9 each), grippers (2, 0 open .. 1 closed), arm joints (14).
STATE_NAMES = (
    BASE_VELOCITY_NAMES
    + TORSO_DOFS
    + HEAD_DOFS
    + pose_names("ee_left")
    + pose_names("ee_right")
    + GRIPPER_DOFS
    + ARM_DOFS["left"]
    + ARM_DOFS["right"]
)


TORSO_DELTA_NAMES = tuple(f"{n}_delta" for n in TORSO_DOFS)

#: End-effector action (29): base velocity (3), torso deltas (4), left and right end-effector action
#: (position + 6-D rotation, 9 each; a delta or an absolute pose depending on the representation),
#: head targets (2), grippers (2).
EE_ACTION_NAMES = (
    BASE_VELOCITY_NAMES
    + TORSO_DELTA_NAMES
    + pose_names("ee_left")
    + pose_names("ee_right")
    + HEAD_DOFS
    + GRIPPER_DOFS
)


def block(names: tuple[str, ...], subset: tuple[str, ...]) -> slice:
    """The slice of `names` that holds exactly `subset` (a contiguous run of `names`, in order)."""
    for start in range(len(names) - len(subset) + 1):
        if names[start : start + len(subset)] == subset:
            return slice(start, start + len(subset))
    raise ValueError(f"{subset} is not a contiguous run of {names}")


#: Where each group of entries sits in the vectors above, computed from the names (groups: `base`,
#: `torso`, `head`, `arm_<side>` joints, `ee_<side>` poses, `gripper`).
DOF_SLICES = {
    "base": block(DOF_NAMES, BASE_DOFS),
    "torso": block(DOF_NAMES, TORSO_DOFS),
    "head": block(DOF_NAMES, HEAD_DOFS),
    **{f"arm_{arm}": block(DOF_NAMES, ARM_DOFS[arm]) for arm in ARMS},
    "gripper": block(DOF_NAMES, GRIPPER_DOFS),
}
JOINT_ACTION_SLICES = {
    "base": block(JOINT_ACTION_NAMES, BASE_VELOCITY_NAMES),
    "torso": block(JOINT_ACTION_NAMES, TORSO_DOFS),
    "head": block(JOINT_ACTION_NAMES, HEAD_DOFS),
    **{f"arm_{arm}": block(JOINT_ACTION_NAMES, ARM_DOFS[arm]) for arm in ARMS},
    "gripper": block(JOINT_ACTION_NAMES, GRIPPER_DOFS),
}
STATE_SLICES = {
    "base": block(STATE_NAMES, BASE_VELOCITY_NAMES),
    "torso": block(STATE_NAMES, TORSO_DOFS),
    "head": block(STATE_NAMES, HEAD_DOFS),
    **{f"ee_{arm}": block(STATE_NAMES, pose_names(f"ee_{arm}")) for arm in ARMS},
    "gripper": block(STATE_NAMES, GRIPPER_DOFS),
    **{f"arm_{arm}": block(STATE_NAMES, ARM_DOFS[arm]) for arm in ARMS},
}
EE_ACTION_SLICES = {
    "base": block(EE_ACTION_NAMES, BASE_VELOCITY_NAMES),
    "torso": block(EE_ACTION_NAMES, TORSO_DELTA_NAMES),
    **{f"ee_{arm}": block(EE_ACTION_NAMES, pose_names(f"ee_{arm}")) for arm in ARMS},
    "head": block(EE_ACTION_NAMES, HEAD_DOFS),
    "gripper": block(EE_ACTION_NAMES, GRIPPER_DOFS),
}
