"""The whole-body IK's fast assembly solves exactly the QP that mink's own limits would build."""

from __future__ import annotations

import mink
import mujoco
import numpy as np
import pinocchio as pin
import pytest
import qpsolvers

from astribot_gym import conventions as cv
from astribot_gym.wbc import WholeBodyIK, WholeBodyIKConfig
from astribot_gym.wbc.collision_limit import CollisionLimit
from astribot_gym.wbc.self_collision import floor_pairs, self_collision_pairs
from astribot_gym.wbc.whole_body_ik import IK_DOFS, ik_model


@pytest.fixture(scope="module")
def ik() -> WholeBodyIK:
    return WholeBodyIK()


def random_configurations(model: mujoco.MjModel, count: int, seed: int = 0):
    """Configurations with every limited joint uniform in its range (many near-collisions)."""
    rng = np.random.default_rng(seed)
    limited = np.flatnonzero(model.jnt_limited)
    for _ in range(count):
        q = model.qpos0.copy()
        q[model.jnt_qposadr[limited]] = rng.uniform(model.jnt_range[limited, 0], model.jnt_range[limited, 1])
        yield q


@pytest.mark.parametrize("pairs", [self_collision_pairs, floor_pairs])
def test_collision_limit_rows_equal_minks(pairs):
    model = ik_model()
    configuration = mink.Configuration(model)
    kwargs = dict(gain=0.002, minimum_distance_from_collisions=0.03, collision_detection_distance=0.2)
    reference = mink.CollisionAvoidanceLimit(model, pairs(model), **kwargs)
    fast = CollisionLimit(model, pairs(model), **kwargs)
    rows = 0
    for q in random_configurations(model, 100):
        configuration.update(q)
        expected = reference.compute_qp_inequalities(configuration, 0.01)
        got = fast.compute_qp_inequalities(configuration, 0.01)
        active = np.isfinite(expected.h)  # mink keeps a zero row with h = inf for every far pair
        np.testing.assert_allclose(got.G, expected.G[active], atol=1e-12)
        np.testing.assert_allclose(got.h, expected.h[active], atol=1e-12)
        rows += len(got.h)
    assert rows > 50  # the configurations exercised the limit


def test_joint_box_equals_minks_range_and_velocity_limits(ik):
    model, configuration, config = ik.model, ik.configuration, ik.config
    velocities = {n: config.velocity_scale * model.actuator(n).ctrlrange[1] for n in IK_DOFS}
    gain = 0.9 / (config.torso_acceleration_time * config.rate_hz)
    limits = [mink.ConfigurationLimit(model, gain=gain), mink.VelocityLimit(model, velocities)]
    for q in random_configurations(model, 20, seed=1):
        configuration.update(q)
        rows = [limit.compute_qp_inequalities(configuration, 0.01) for limit in limits]
        G = np.vstack([r.G for r in rows])[:, ik.free_dofs]
        h = np.concatenate([r.h for r in rows])
        lb, ub = ik.joint_limits.bounds(q, 0.01)
        for j in range(len(IK_DOFS)):
            upper, lower = G[:, j] > 0, G[:, j] < 0
            assert ub[j] == pytest.approx(np.min(h[upper] / G[upper, j]), abs=1e-12)
            assert lb[j] == pytest.approx(np.max(h[lower] / G[lower, j]), abs=1e-12)


def reference_step(ik: WholeBodyIK, q: np.ndarray, targets, posture: np.ndarray, dt: float) -> np.ndarray:
    """The IK step as plain mink would assemble it: every limit as general rows (mink's range, velocity
    and collision limits, the COM limit, the acceleration rows), reduced to the free DoF, solved by daqp."""
    model, config, configuration = ik.model, ik.config, ik.configuration
    configuration.update(q)
    for arm, (position, rotation) in targets.items():
        ik.frame_tasks[arm].set_target(mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rotation), position))
    posture_cost = np.zeros(model.nv)
    posture_cost[ik.free_dofs] = np.sqrt(ik.posture_weight)
    posture_task = mink.PostureTask(model, cost=posture_cost)
    posture_task.set_target(posture)
    velocities = {n: config.velocity_scale * model.actuator(n).ctrlrange[1] for n in IK_DOFS}
    collision = dict(gain=config.collision_rate / config.rate_hz**2,
                     collision_detection_distance=config.collision_detection_distance)
    limits = [
        mink.ConfigurationLimit(model, gain=0.9 / (config.torso_acceleration_time * config.rate_hz)),
        mink.VelocityLimit(model, velocities),
        mink.CollisionAvoidanceLimit(model, self_collision_pairs(model),
                                     minimum_distance_from_collisions=config.collision_min_distance, **collision),
        mink.CollisionAvoidanceLimit(model, floor_pairs(model),
                                     minimum_distance_from_collisions=config.floor_min_distance, **collision),
        ik.com_limit,
    ]
    problem = mink.build_ik(configuration, [*ik.frame_tasks.values(), posture_task], dt, config.damping, limits)
    free = ik.free_dofs
    G, h = problem.G[:, free], problem.h
    keep = G.any(axis=1)
    acc_lb, acc_ub = ik.joint_limits.acceleration(dt)
    eye = np.eye(len(free))
    G, h = np.vstack([G[keep], eye, -eye]), np.concatenate([h[keep], acc_ub, -acc_lb])
    result = qpsolvers.solve_problem(qpsolvers.Problem(problem.P[np.ix_(free, free)], problem.q[free], G, h),
                                     solver="daqp")
    assert result.found
    return result.x


def test_ik_step_equals_the_plain_mink_qp():
    """Along a stream of random reachable and unreachable targets (limits active: joint ranges, velocity,
    acceleration, collisions, COM), each step equals the plain assembly's solution."""
    ik = WholeBodyIK(WholeBodyIKConfig())
    model = ik.model
    dt = 1.0 / ik.config.rate_hz
    rng = np.random.default_rng(2)
    q = model.key_qpos[model.key("ready").id].copy()
    posture = q.copy()
    compared = 0
    for step in range(300):
        if step % 20 == 0:
            targets = {arm: (rng.uniform([-0.1, -0.9, 0.0], [1.0, 0.9, 1.6]), pin.exp3(rng.normal(size=3)))
                       for arm in cv.ARMS}
        expected = reference_step(ik, q, targets, posture, dt)
        fallbacks, guard_backoffs = ik.braking_fallbacks, ik.collision_guard.backoffs
        velocity = ik.solve(q, targets, posture, dt)
        if ik.braking_fallbacks == fallbacks and ik.collision_guard.backoffs == guard_backoffs:
            np.testing.assert_allclose(velocity * dt, expected, atol=1e-6)  # daqp tolerances: 1 urad
            compared += 1
        q[ik.free_qpos] += velocity * dt
    assert compared > 250


def test_step_guard_checks_only_what_can_break_and_agrees_with_checking_every_pair(ik):
    """The guard's displacement bound skips pairs, never a verdict: the fraction it returns equals the
    rule evaluated on every pair's true distance."""
    model, guard, limit = ik.model, ik.collision_guard, ik.self_collision
    data = mujoco.MjData(model)
    rng = np.random.default_rng(3)
    shortened = 0
    for q in random_configurations(model, 60, seed=4):
        ik.configuration.update(q)
        limit.compute_qp_inequalities(ik.configuration, 0.01)
        before = [mujoco.mj_geomDistance(model, ik.configuration.data, int(a), int(b), 1.0, None)
                  for a, b in guard.pairs]
        dq = np.zeros(model.nv)
        dq[ik.free_dofs] = rng.normal(scale=0.05, size=len(ik.free_dofs))
        expected = 0.0
        for k in range(guard.max_halvings + 1):
            q_next = q.copy()
            mujoco.mj_integratePos(model, q_next, dq, 0.5**k)
            data.qpos[:] = q_next
            mujoco.mj_kinematics(model, data)
            after = [mujoco.mj_geomDistance(model, data, int(a), int(b), 1.0, None) for a, b in guard.pairs]
            if all(d1 >= min(floor, d0) - 1e-9 for d0, d1, floor in zip(before, after, guard.floor)):
                expected = 0.5**k
                break
        assert guard.step_fraction(ik.configuration.data, dq, limit.distances) == expected
        shortened += expected < 1.0
    assert shortened > 0


def test_direct_daqp_solves_what_qpsolvers_solves():
    """The IK's direct DAQP call (box as simple bounds, unbounded slack included) returns qpsolvers'
    DAQP solution, and None where the QP is infeasible."""
    from astribot_gym.wbc.whole_body_ik import _solve_daqp

    rng = np.random.default_rng(0)
    n, m = 12, 20
    for _ in range(50):
        a = rng.normal(size=(n, n))
        P, c = a @ a.T + 0.1 * np.eye(n), rng.normal(size=n)
        G, h = rng.normal(size=(m, n)), rng.uniform(-0.2, 1.0, m)
        lb, ub = -rng.uniform(0.1, 1.0, n), rng.uniform(0.1, 1.0, n)
        ub[: n // 3] = np.inf  # slack variables have no upper bound
        expected = qpsolvers.solve_qp(P, c, G, h, lb=lb, ub=ub, solver="daqp")
        got = _solve_daqp(P, c, G, h, lb, ub)
        if expected is None:
            assert got is None
        else:
            np.testing.assert_allclose(got, expected, atol=1e-9)
    h_infeasible = np.full(m, -1000.0)  # G_pos x >= -sum(G_pos) > -1000 for x in the box
    G_pos = np.abs(G) + 1.0
    assert _solve_daqp(P, c, G_pos, h_infeasible, -np.ones(n), np.ones(n)) is None
