"""Whole-body control: the EE action mode tracks precisely and keeps the robot safe."""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np
import pinocchio as pin
import pytest
from gymnasium.utils.env_checker import check_env

import astribot_gym  # noqa: F401
from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.envs.astribot_env import AstribotEnv
from astribot_gym.robot import SCENE_XML
from astribot_gym.wbc import ComTippingLimit, WholeBodyIK, WholeBodyIKConfig
from astribot_gym.wbc.whole_body_ik import IK_DOFS

A = cv.EE_ACTION_SLICES
LEFT, RIGHT = A["ee_left"], A["ee_right"]


def make(representation: str = "ee_delta_ego", **kwargs):
    env = gym.make("Astribot/S1Empty-v0", cameras=(), action_mode="ee", action_representation=representation, **kwargs)
    env.reset(seed=0)
    return env, env.unwrapped


def measured_pose(u, arm: str) -> np.ndarray:
    """The measured end-effector pose vector (base frame) from the observation state."""
    return u.state_vector()[cv.STATE_SLICES[f"ee_{arm}"]]


@pytest.mark.parametrize("representation", cv.EE_REPRESENTATIONS)
def test_free_space_delta_is_reached_within_2mm_and_1deg(representation):
    env, u = make(representation)
    c = u.controller
    start = c.commanded_ee_poses(u.data)["left"]
    target = pm.apply(start, pm.pose_to_vector([0.04, -0.03, 0.05], pin.utils.rpyToMatrix(0.2, -0.15, 0.25)),
                      "ee_delta_ego")
    action = c.hold_action(u.data)
    action[LEFT] = pm.delta(start, target, representation)
    env.step(action)
    hold = c.hold_action(u.data)
    for _ in range(20):
        env.step(hold)
    position_error, rotation_error = pm.pose_error(measured_pose(u, "left"), target)
    assert position_error < 0.002 and rotation_error < np.radians(1.0)
    # the other arm holds still
    right_error = pm.pose_error(measured_pose(u, "right"), c.commanded_ee_poses(u.data)["right"])
    assert right_error[0] < 0.002
    env.close()


def test_floor_target_half_a_metre_ahead_is_reached_by_bending_the_torso():
    env, u = make("ee_abs")
    c = u.controller
    down = np.column_stack([[0, 1, 0], [1, 0, 0], [0, 0, -1]])  # approach -z, jaws along y
    floor = -u.model.body("base").pos[2]  # the floor in the base frame
    target = pm.pose_to_vector([0.5, 0.15, floor + 0.04], down)
    action = c.hold_action(u.data)
    action[LEFT] = target
    for _ in range(80):
        env.step(action)
    position_error, rotation_error = pm.pose_error(measured_pose(u, "left"), target)
    assert position_error < 0.005 and rotation_error < np.radians(3.0)
    torso = u.data.qpos[u.robot.qpos_adr[cv.DOF_SLICES["torso"]]]
    assert torso[2] > 1.0  # the hip flexed
    assert c.ik.failures == 0
    env.close()


def test_unreachable_target_gives_best_effort_within_velocity_limits():
    env, u = make("ee_abs")
    c = u.controller
    action = c.hold_action(u.data)
    start = measured_pose(u, "left")
    target = pm.pose_to_vector([1.4, 0.2, 1.0], pm.vector_to_pose(start)[1])  # 1.4 m ahead of the base
    action[LEFT] = target
    limits = u.robot.rate_high
    for _ in range(60):
        env.step(action)
        assert np.all(np.abs(u.data.ctrl) <= limits + 1e-9)
        joint_speed = np.abs(u.data.qvel[u.robot.dof_adr[3:]])
        assert np.all(joint_speed <= 1.15 * limits[3:23])
    reached = measured_pose(u, "left")
    assert np.linalg.norm(reached[:3] - target[:3]) < np.linalg.norm(start[:3] - target[:3]) - 0.3
    assert c.ik.failures == 0
    env.close()


def test_torso_command_is_followed_while_hands_hold_in_the_base_frame():
    env, u = make()
    c = u.controller
    before = {arm: measured_pose(u, arm) for arm in cv.ARMS}
    action = c.hold_action(u.data)
    action[A["torso"]] = [0.025, -0.05, 0.025, 0.03]  # a squat (chest upright) and a waist turn
    for _ in range(10):
        env.step(action)
    hold = c.hold_action(u.data)
    for _ in range(20):
        env.step(hold)
    torso = u.data.qpos[u.robot.qpos_adr[cv.DOF_SLICES["torso"]]]
    np.testing.assert_allclose(torso, [0.25, -0.5, 0.25, 0.3], atol=0.01)
    for arm in cv.ARMS:
        assert pm.pose_error(measured_pose(u, arm), before[arm])[0] < 0.005
    env.close()


def test_ik_runs_at_100hz_inside_the_env():
    env, u = make()
    for _ in range(4):
        env.step(u.controller.hold_action(u.data))
    assert u.controller.ik.solves == 4 * 5
    env.close()


def _random_targets(c, data, rng: np.random.Generator) -> np.ndarray:
    """An ee_abs action with random (often unreachable) hand poses, torso, head, base and grippers."""
    a = c.hold_action(data)
    a[A["base"]] = rng.uniform(-0.3, 0.3, 3)
    a[A["torso"]] = rng.uniform(c.action_space.low[A["torso"]], c.action_space.high[A["torso"]])
    for block in (LEFT, RIGHT):
        position = rng.uniform([-0.2, -0.9, -0.2], [1.1, 0.9, 1.8])
        a[block] = pm.pose_to_vector(position, pin.exp3(rng.normal(size=3)))
    a[A["head"]] = rng.uniform(c.action_space.low[A["head"]], c.action_space.high[A["head"]])
    a[A["gripper"]] = rng.uniform(0, 1, 2)
    return a


def _check_random_targets(n_targets: int) -> None:
    env, u = make("ee_abs")
    m, d, c = u.model, u.data, u.controller
    robot_bodies = set(range(m.body("base").id, m.nbody))
    support = ComTippingLimit(m, margin=0.0)  # the true polygon, no margin
    joints = u.robot.joint_ids[3:]
    low, high = m.jnt_range[joints, 0], m.jnt_range[joints, 1]
    rng = np.random.default_rng(0)
    self_contacts, worst_com, worst_limit = [], np.inf, 0.0
    for _ in range(n_targets):
        env.step(_random_targets(c, d, rng))
        for contact in d.contact[: d.ncon]:
            if {m.geom_bodyid[contact.geom1], m.geom_bodyid[contact.geom2]} <= robot_bodies:
                self_contacts.append((m.geom(contact.geom1).name, m.geom(contact.geom2).name))
        worst_com = min(worst_com, support.slack(d).min())
        q = d.qpos[u.robot.qpos_adr[3:]]
        worst_limit = max(worst_limit, float(np.max(np.maximum(low - q, q - high))))
    assert self_contacts == []
    assert worst_com >= 0.0
    assert worst_limit <= 1e-3
    assert c.ik.failures == 0
    env.close()


def test_random_targets_keep_the_robot_safe():
    _check_random_targets(1_000)


@pytest.mark.slow
def test_10000_random_targets_keep_the_robot_safe():
    _check_random_targets(10_000)


def test_com_limit_linearization_matches_finite_differences():
    ik = WholeBodyIK()
    m, limit = ik.model, ik.com_limit
    data = ik.configuration.data
    rng = np.random.default_rng(1)
    q = ik.configuration.q.copy()
    q[ik.free_qpos] = rng.uniform(m.jnt_range[[m.joint(n).id for n in IK_DOFS], 0] * 0.5,
                                  m.jnt_range[[m.joint(n).id for n in IK_DOFS], 1] * 0.5)
    q[:3] = [0.3, -0.2, 0.7]  # a displaced, turned base
    ik.configuration.update(q)
    G = limit.compute_qp_inequalities(ik.configuration, 0.01).G
    slack0 = limit.slack(data)
    dq = np.zeros(m.nv)
    dq[rng.choice(m.nv, 8, replace=False)] = rng.normal(size=8) * 1e-6
    q2 = q.copy()
    mujoco.mj_integratePos(m, q2, dq, 1.0)
    ik.configuration.update(q2)
    np.testing.assert_allclose(slack0 - limit.slack(data), G @ dq, atol=1e-11)


def test_com_limit_stops_a_forward_lean():
    """Reaching far ahead at knee height would tip the robot: the COM stops at the margin."""
    config = WholeBodyIKConfig()
    ik = WholeBodyIK(config)
    m = ik.model
    q = m.key_qpos[m.key("ready").id].copy()
    ik.configuration.update(q)
    rot = ik.configuration.get_transform_frame_to_world("ee_left", "site").rotation().as_matrix()
    targets = {"left": (np.array([1.6, 0.2, 0.45]), rot), "right": (np.array([1.6, -0.2, 0.45]), rot)}
    slacks = []
    for _ in range(600):
        v = ik.solve(q, targets, q, 0.01)
        q[ik.free_qpos] += v * 0.01
        ik.configuration.update(q)
        slacks.append(ik.com_limit.slack(ik.configuration.data).min())
    assert min(slacks) > -1e-3  # never beyond the margin
    assert slacks[-1] < 0.01  # and the limit is what stopped the lean
    assert ik.failures == 0



def test_hands_driven_into_each_other_stop_at_the_collision_margin():
    """Both hands commanded through each other at full speed: the gap closes gradually and stops at the
    margin (the collision bound has the right units: a fraction of the gap per solve, not per second)."""
    config = WholeBodyIKConfig()
    ik = WholeBodyIK(config)
    m = ik.model
    q = m.key_qpos[m.key("ready").id].copy()
    ik.configuration.update(q)
    data = ik.configuration.data
    hands = [m.geom(f"{arm}_gripper_envelope").id for arm in cv.ARMS]
    rot = {arm: ik.configuration.get_transform_frame_to_world(f"ee_{arm}", "site").rotation().as_matrix()
           for arm in cv.ARMS}
    # Each hand aims 0.1 m past the midline, into the other.
    targets = {"left": (np.array([0.55, -0.1, 1.0]), rot["left"]), "right": (np.array([0.55, 0.1, 1.0]), rot["right"])}
    gaps = []
    for _ in range(300):
        v = ik.solve(q, targets, q, 1.0 / config.rate_hz)
        q[ik.free_qpos] += v / config.rate_hz
        ik.configuration.update(q)
        gaps.append(mujoco.mj_geomDistance(m, data, hands[0], hands[1], 1.0, None))
    assert min(gaps) > config.collision_guard_distance - 1e-6
    assert gaps[-1] < config.collision_min_distance + 0.01  # it was the collision limit that stopped them
    assert ik.failures == 0


def _scene_with_a_shelf(path, height_above_hand: float):
    """The S1's empty room with a static 30 x 30 x 4 cm shelf whose underside is `height_above_hand` (m)
    above the right hand at reset (`ready`)."""
    env = AstribotEnv(action_mode="ee", cameras=())
    env.reset(seed=0)
    hand = env.data.site_xpos[env.model.site("ee_right").id].copy()
    env.close()
    spec = mujoco.MjSpec.from_file(str(SCENE_XML))
    spec.worldbody.add_geom(name="shelf", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.15, 0.15, 0.02],
                            pos=hand + [0.0, 0.0, height_above_hand + 0.02])
    path.write_text(spec.to_xml())
    return path


@pytest.mark.parametrize("avoid", [True, False])
def test_a_hand_sent_up_through_a_shelf_stops_its_arm_at_the_obstacle_margin(tmp_path, avoid):
    """The right hand commanded 20 cm up through a shelf 10 cm above it: with the shelf as an IK obstacle
    every right-arm geom (fingers included) stops about `obstacle_min_distance` below it and never comes
    nearer than `obstacle_guard_distance` (the hand's box face to face with the shelf), the hand having
    risen to there; without, the arm is driven into the shelf (what tipped StoreCatFood's policies)."""
    scene = _scene_with_a_shelf(tmp_path / "shelf.xml", 0.10)
    env = AstribotEnv(scene, action_mode="ee", cameras=(), action_representation="ee_abs",
                      ik_obstacles=("shelf",) if avoid else ())
    env.reset(seed=0)
    m, d = env.model, env.data
    arm = [g for g in range(m.ngeom)  # the right arm's collision geoms, not the visual ones
           if m.body(m.geom_bodyid[g]).name.startswith(("arm_right", "gripper_right"))
           and (m.geom_contype[g] or m.geom_conaffinity[g])]
    shelf = m.geom("shelf").id
    start = d.site_xpos[m.site("ee_right").id].copy()
    action = env.controller.hold_action(d)
    action[RIGHT][2] += 0.2
    gaps = []
    for _ in range(40):
        env.step(action)
        gaps.append(min(mujoco.mj_geomDistance(m, d, g, shelf, 0.5, None) for g in arm))
    risen = d.site_xpos[m.site("ee_right").id][2] - start[2]
    env.close()
    config = WholeBodyIKConfig()
    if avoid:
        assert min(gaps) > config.obstacle_guard_distance - 0.003, min(gaps)  # the servos' tracking error
        assert gaps[-1] < config.obstacle_min_distance + 0.01 and risen > 0.03  # it rose until stopped
    else:
        assert min(gaps) < 0.002


def test_ik_obstacles_must_exist_and_stand_still_and_held_objects_exist():
    with pytest.raises(ValueError, match="'no_such_geom' is not a geom"):
        gym.make("Astribot/StoreCatFood-v0", cameras=(), ik_obstacles=("no_such_geom",))
    with pytest.raises(ValueError, match="'door' is on body 'door', which moves"):
        gym.make("Astribot/StoreCatFood-v0", cameras=(), ik_obstacles=("door",))
    with pytest.raises(ValueError, match="held object 'no_such_body' is not a body"):
        gym.make("Astribot/StoreCatFood-v0", cameras=(), ik_held=("no_such_body",))


def test_solvers_agree():
    """daqp (active set) and clarabel (interior point) move both end effectors the same way; the
    joint solutions may differ along the arms' redundant, almost cost-free null-space direction."""
    reached = {}
    for solver in ("daqp", "clarabel"):
        ik = WholeBodyIK(WholeBodyIKConfig(solver=solver))
        m = ik.model
        q = m.key_qpos[m.key("ready").id].copy()
        ik.configuration.update(q)
        frame = ik.configuration.get_transform_frame_to_world("ee_left", "site")
        target = (frame.translation() + [0.3, -0.25, 0.1], frame.rotation().as_matrix())
        right = ik.configuration.get_transform_frame_to_world("ee_right", "site")
        hold = (right.translation(), right.rotation().as_matrix())
        v = ik.solve(q, {"left": target, "right": hold}, q, 0.01)
        q[ik.free_qpos] += v * 0.01
        ik.configuration.update(q)
        reached[solver] = [ik.configuration.get_transform_frame_to_world(f"ee_{arm}", "site") for arm in cv.ARMS]
    for a, b in zip(reached["daqp"], reached["clarabel"]):
        np.testing.assert_allclose(a.translation(), b.translation(), atol=1e-4)  # 0.1 mm
        np.testing.assert_allclose(a.rotation().as_matrix(), b.rotation().as_matrix(), atol=1e-3)


def test_unknown_solver_raises():
    with pytest.raises(ValueError, match="not installed"):
        WholeBodyIK(WholeBodyIKConfig(solver="no-such-solver"))


def test_ee_mode_passes_check_env():
    env = gym.make("Astribot/S1Empty-v0", image_size=48, action_mode="ee").unwrapped
    check_env(env, skip_render_check=True)
    env.close()


def test_bad_ee_actions_raise_clear_errors():
    env, u = make()
    action = u.controller.hold_action(u.data)
    bad = action.copy()
    bad[LEFT][3:9] = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0]  # parallel columns
    with pytest.raises(ValueError, match="ee_left.*parallel"):
        env.step(bad)
    bad = action.copy()
    bad[RIGHT][1] = np.nan
    with pytest.raises(ValueError, match="ee_right_y"):
        env.step(bad)
    with pytest.raises(ValueError, match=r"shape \(29,\)"):
        env.step(np.zeros(25))
    with pytest.raises(ValueError, match="representation"):
        gym.make("Astribot/S1Empty-v0", action_mode="ee", action_representation="joint_delta")
    env.close()


def test_large_ee_steps_are_clipped():
    env, u = make()
    c = u.controller
    start = c.commanded_ee_poses(u.data)["left"]
    action = c.hold_action(u.data)
    action[7] = 5.0  # 5 m in one step: clipped to the 0.25 m step bound
    applied = c.step(u.data, action, u._advance)
    assert applied[7] == pytest.approx(0.25)
    for _ in range(20):
        env.step(c.hold_action(u.data))
    moved = pm.delta(start, c.commanded_ee_poses(u.data)["left"], "ee_delta_ego")[:3]
    np.testing.assert_allclose(moved, [0.25, 0.0, 0.0], atol=2e-3)
    env.close()
