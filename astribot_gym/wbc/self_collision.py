"""Geom groups of the S1 between which the whole-body IK keeps a distance."""

from __future__ import annotations

import mujoco

#: Geoms of an arm from the upper arm outward, and its hand alone. The fingers are represented by the
#: IK model's gripper envelope (`whole_body_ik.GRIPPER_ENVELOPE`), which covers them at any closure.
ARM_GEOMS = ("upper_arm", "elbow", "forearm", "wrist", "hand", "gripper_envelope")
HAND_GEOMS = ("hand", "gripper_envelope")
SHOULDER_GEOMS = ("shoulder", "shoulder_housing")
TORSO_GEOMS = ("shank", "thigh", "hip", "chest")
HEAD_GEOMS = ("neck", "head")


def self_collision_pairs(model: mujoco.MjModel) -> list[tuple[list[str], list[str]]]:
    """Pairs of geom-name groups of the IK model: arm-arm (incl. gripper-gripper and the other shoulder),
    arm-torso, arm-head, arm-base, and each hand against its own upper arm and shoulder.

    The shoulder geoms overlap the chest by construction (an excluded contact pair in s1.xml), so they
    are only checked against the other arm and the own hand.
    """
    def names(side: str, group: tuple[str, ...]) -> list[str]:
        return [f"{side}_{g}" for g in group]

    pairs = [(names("left", ARM_GEOMS), names("right", ARM_GEOMS))]
    for side, other in (("left", "right"), ("right", "left")):
        arm = names(side, ARM_GEOMS)
        pairs += [
            (arm, list(TORSO_GEOMS) + names(other, SHOULDER_GEOMS)),
            (arm, list(HEAD_GEOMS)),
            (arm, ["base_shell"]),
            (names(side, HAND_GEOMS), names(side, SHOULDER_GEOMS + ("upper_arm",))),
        ]
    for group_a, group_b in pairs:
        for name in group_a + group_b:
            model.geom(name)  # raises KeyError for a missing geom
    return pairs


def floor_pairs(model: mujoco.MjModel) -> list[tuple[list[str], list[str]]]:
    """Both arms against the IK model's floor plane."""
    return [([f"{side}_{g}" for g in ARM_GEOMS], ["floor"]) for side in ("left", "right")]


def obstacle_pairs(model: mujoco.MjModel, obstacles: list[str]) -> list[tuple[list[str], list[str]]]:
    """Both arms against the IK model's obstacle geoms `obstacles` (`obstacles.Obstacles.copy_names`)."""
    for name in obstacles:
        model.geom(name)  # raises KeyError for a missing geom
    return [([f"{side}_{g}" for g in ARM_GEOMS], list(obstacles)) for side in ("left", "right")]
