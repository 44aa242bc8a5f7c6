"""The vector layouts of `conventions`: each group's slice selects exactly its named entries, the
groups tile their vector in DESIGN.md's order, and `block` refuses a run that is not contiguous."""

from __future__ import annotations

import pytest

from astribot_gym import conventions as cv

JOINT_GROUPS = {
    "torso": cv.TORSO_DOFS,
    "head": cv.HEAD_DOFS,
    "arm_left": cv.ARM_DOFS["left"],
    "arm_right": cv.ARM_DOFS["right"],
    "gripper": cv.GRIPPER_DOFS,
}
EE_POSES = {f"ee_{arm}": cv.pose_names(f"ee_{arm}") for arm in cv.ARMS}
BASE = {"base": cv.BASE_VELOCITY_NAMES}
LAYOUTS = {
    "dof": (cv.DOF_NAMES, cv.DOF_SLICES, {"base": cv.BASE_DOFS, **JOINT_GROUPS}),
    "joint_action": (cv.JOINT_ACTION_NAMES, cv.JOINT_ACTION_SLICES, {**BASE, **JOINT_GROUPS}),
    "state": (cv.STATE_NAMES, cv.STATE_SLICES, {**BASE, **JOINT_GROUPS, **EE_POSES}),
    "ee_action": (cv.EE_ACTION_NAMES, cv.EE_ACTION_SLICES, {
        **BASE, "torso": cv.TORSO_DELTA_NAMES, **EE_POSES, "head": cv.HEAD_DOFS, "gripper": cv.GRIPPER_DOFS}),
}


@pytest.mark.parametrize("layout", LAYOUTS)
def test_slices_select_exactly_the_named_entries_and_tile_the_vector(layout):
    names, slices, groups = LAYOUTS[layout]
    assert set(slices) == set(groups)
    for group, entries in groups.items():
        assert names[slices[group]] == entries, group
    ordered = list(slices.values())  # in the vector's order, back to back, to its end
    assert [s.start for s in ordered] == [0] + [s.stop for s in ordered[:-1]]
    assert ordered[-1].stop == len(names)


def test_layouts_are_the_documented_ones():
    """DESIGN.md's vectors: EE action (29) and state (43)."""
    ee, state = cv.EE_ACTION_SLICES, cv.STATE_SLICES
    assert (ee["torso"], ee["ee_left"], ee["ee_right"], ee["head"], ee["gripper"]) == (
        slice(3, 7), slice(7, 16), slice(16, 25), slice(25, 27), slice(27, 29))
    assert (state["ee_left"], state["gripper"], state["arm_left"], state["arm_right"]) == (
        slice(9, 18), slice(27, 29), slice(29, 36), slice(36, 43))


def test_block_refuses_what_is_not_a_contiguous_run():
    assert cv.block(("a", "b", "c"), ("b", "c")) == slice(1, 3)
    with pytest.raises(ValueError, match="contiguous"):
        cv.block(("a", "b", "c"), ("a", "c"))
    with pytest.raises(ValueError, match="contiguous"):
        cv.block(("a", "b"), ("x",))
