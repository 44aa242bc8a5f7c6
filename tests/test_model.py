"""The S1 model: names, structure, and kinematics against the fact table."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from astribot_gym import conventions as cv
from astribot_gym.robot import KEYFRAMES, ROBOT_XML

FACTS = Path(__file__).resolve().parent / "data" / "s1_facts.json"


def test_actuators_are_the_25_dof_in_order(model):
    assert model.nu == 25
    assert tuple(model.actuator(i).name for i in range(model.nu)) == cv.DOF_NAMES


def test_robot_has_23_joints_and_two_fingered_grippers():
    robot_only = mujoco.MjModel.from_xml_path(str(ROBOT_XML))
    names = {robot_only.joint(i).name for i in range(robot_only.njnt)}
    assert set(cv.DOF_NAMES[:23]) <= names
    assert names - set(cv.DOF_NAMES) == {f"gripper_{a}_{f}" for a in cv.ARMS for f in "lr"}
    assert robot_only.nq == 27 and robot_only.nv == 27


def test_cameras_sites_and_keyframes(model):
    for cam in cv.CAMERAS + cv.OPTIONAL_CAMERAS:
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, cam) >= 0, cam
    for site in ("ee_left", "ee_right"):
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site) >= 0
    assert {model.key(i).name for i in range(model.nkey)} >= set(KEYFRAMES)


def test_total_mass_is_about_90_kg(model):
    robot_mass = model.body_subtreemass[model.body("base").id]
    assert robot_mass == pytest.approx(90.0, abs=1.0)


def test_every_link_has_collision_geometry(model):
    base = model.body("base").id
    for body in range(1, model.nbody):
        root = body
        while model.body_parentid[root] not in (0,):
            root = model.body_parentid[root]
        if root != base:
            continue
        colliding = [
            g
            for g in range(model.ngeom)
            if model.geom_bodyid[g] == body and (model.geom_contype[g] or model.geom_conaffinity[g])
        ]
        assert colliding, f"body {model.body(body).name} has no collision geom"


@pytest.mark.parametrize("keyframe", KEYFRAMES)
def test_keyframes_are_free_of_contacts(model, data, robot, keyframe):
    robot.load_keyframe(data, keyframe)
    pairs = [(model.geom(c.geom1).name, model.geom(c.geom2).name) for c in data.contact[: data.ncon]]
    assert pairs == []


def _facts() -> dict:
    return json.loads(FACTS.read_text())


def test_zero_pose_matches_fact_table(model, data, robot):
    facts = _facts()["derived_geometry"]
    robot.load_keyframe(data, "home")
    z = lambda body: data.xpos[model.body(body).id][2]  # noqa: E731
    assert z("torso_link_3") == pytest.approx(facts["hip_joint_z"], abs=0.01)
    assert z("torso_link_2") == pytest.approx(facts["knee_joint_z"], abs=0.01)
    assert z("head_link_2") == pytest.approx(facts["head_pan_tilt_centre_z"], abs=0.01)
    shoulder = data.xpos[model.body("arm_left_link_1").id]
    np.testing.assert_allclose(shoulder, facts["shoulder_joint1_centre"], atol=0.01)
    elbow = data.xpos[model.body("arm_left_link_4").id]
    wrist = data.xpos[model.body("arm_left_link_7").id]
    upper = data.xpos[model.body("arm_left_link_3").id]
    assert np.linalg.norm(elbow - shoulder) == pytest.approx(facts["shoulder_to_elbow"], abs=0.01)
    assert np.linalg.norm(wrist - elbow) == pytest.approx(facts["elbow_to_wrist"], abs=0.01)
    assert np.linalg.norm(upper - shoulder) > 0.04  # j3 sits 5 cm along the shoulder link
    right = data.xpos[model.body("arm_right_link_1").id]
    assert np.linalg.norm(shoulder - right) == pytest.approx(facts["shoulder_separation"], abs=0.01)
    np.testing.assert_allclose(_fingertip(model, data, "left"), facts["fingertip_at_q0"], atol=0.01)


def _fingertip(model: mujoco.MjModel, data: mujoco.MjData, arm: str) -> np.ndarray:
    """Midpoint of the two pad tips (pad centre + half its length along the approach axis)."""
    tips = []
    for finger in "lr":
        g = model.geom(f"{arm}_pad_{finger}").id
        approach = data.site_xmat[model.site(f"ee_{arm}").id].reshape(3, 3)[:, 2]
        tips.append(data.geom_xpos[g] + model.geom_size[g][1] * approach)
    return np.mean(tips, axis=0)


def test_t_pose_span_with_grippers(model, data, robot):
    robot.load_keyframe(data, "home")
    data.qpos[model.joint("arm_left_2").qposadr[0]] = -1.222
    data.qpos[model.joint("arm_right_2").qposadr[0]] = -1.222
    mujoco.mj_kinematics(model, data)
    span = np.linalg.norm(_fingertip(model, data, "left") - _fingertip(model, data, "right"))
    assert 1.90 <= span <= 1.94
    assert span == pytest.approx(_facts()["derived_geometry"]["span_T_pose_fingertips_open"], abs=0.01)


def test_joint_limits_match_fact_table(model):
    facts = _facts()["joints"]
    for name in cv.DOF_NAMES[3:23]:
        lo, hi = model.joint(name).range
        assert (lo, hi) == pytest.approx((facts[name]["lower"], facts[name]["upper"]))
        act = model.actuator(name)
        assert act.ctrlrange[1] == pytest.approx(facts[name]["velocity"]), name
    for name, limit in cv.SERVO_VELOCITY_LIMITS.items():  # the MuJoCo-free copy
        assert tuple(model.actuator(name).ctrlrange) == pytest.approx((-limit, limit)), name


def test_cameras_are_upright(model, data, robot):
    """Image up is world up: the head camera at home, every camera in the working posture."""
    robot.load_keyframe(data, "home")
    head = data.cam("head")
    assert head.xmat.reshape(3, 3)[:, 1] @ [0, 0, 1] > 0.99
    assert -head.xmat.reshape(3, 3)[:, 2] @ [1, 0, 0] > 0.99  # looks forward
    robot.load_keyframe(data, "ready")
    for cam in cv.CAMERAS:
        up = data.cam(cam).xmat.reshape(3, 3)[:, 1]
        assert up[2] > 0.8, cam


def test_pinocchio_fk_agrees_with_mujoco(model, data, robot):
    pin = pytest.importorskip("pinocchio")
    pmodel = pin.buildModelFromMJCF(str(ROBOT_XML))
    pdata = pmodel.createData()
    assert pmodel.nq == 27
    robot_only = mujoco.MjModel.from_xml_path(str(ROBOT_XML))
    rdata = mujoco.MjData(robot_only)
    rng = np.random.default_rng(0)
    lo, hi = robot_only.jnt_range[:, 0].copy(), robot_only.jnt_range[:, 1].copy()
    lo[:3], hi[:3] = -3.0, 3.0  # planar base: unlimited
    frames = [pmodel.getFrameId(n) for n in ("ee_left", "ee_right")]
    for _ in range(100):
        q = rng.uniform(lo, hi)
        rdata.qpos[:] = q
        mujoco.mj_kinematics(robot_only, rdata)
        pin.framesForwardKinematics(pmodel, pdata, q)
        for frame, site in zip(frames, ("ee_left", "ee_right")):
            np.testing.assert_allclose(pdata.oMf[frame].translation, rdata.site(site).xpos, atol=1e-6)
            np.testing.assert_allclose(
                pdata.oMf[frame].rotation, rdata.site(site).xmat.reshape(3, 3), atol=1e-6
            )
        for b in range(1, robot_only.nbody):
            pid = pmodel.getFrameId(robot_only.body(b).name)
            np.testing.assert_allclose(pdata.oMf[pid].translation, rdata.xpos[b], atol=1e-6)
