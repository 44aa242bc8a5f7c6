"""Pose math: 6-D rotations and the action representations round-trip exactly."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from astribot_gym import pose_math as pm


def _random_poses(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        rot = pin.exp3(rng.normal(size=3) * 1.5)
        out.append(pm.pose_to_vector(rng.uniform(-1, 1, 3), rot))
    return np.array(out)


def test_rot6d_round_trip():
    poses = _random_poses(200, 0)
    _, rots = pm.vector_to_pose(poses)
    np.testing.assert_allclose(pm.rot6d_to_matrix(pm.matrix_to_rot6d(rots)), rots, atol=1e-12)


def test_rot6d_gram_schmidt_projects_noisy_columns_onto_so3():
    rng = np.random.default_rng(1)
    r = pm.rot6d_to_matrix(rng.normal(size=(50, 6)))
    np.testing.assert_allclose(r @ np.swapaxes(r, -1, -2), np.broadcast_to(np.eye(3), r.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)


@pytest.mark.parametrize("bad", [np.zeros(6), np.array([1.0, 0, 0, 2.0, 0, 0])])
def test_degenerate_rot6d_raises(bad):
    with pytest.raises(ValueError, match="6-D rotation"):
        pm.rot6d_to_matrix(bad)


@pytest.mark.parametrize("representation", pm.EE_REPRESENTATIONS)
def test_delta_then_apply_round_trips(representation):
    a, b = _random_poses(100, 2), _random_poses(100, 3)
    for start, end in zip(a, b):
        action = pm.delta(start, end, representation)
        np.testing.assert_allclose(pm.apply(start, action, representation), end, atol=1e-9)


def test_ego_delta_is_expressed_in_the_end_effector_frame():
    start = pm.pose_to_vector(np.zeros(3), pin.utils.rotate("z", np.pi / 2))
    end = pm.pose_to_vector(np.array([0.0, 0.1, 0.0]), pin.utils.rotate("z", np.pi / 2))
    # the end effector's +x axis points along base +y: a base +y motion is an ego +x motion
    ego = pm.delta(start, end, "ee_delta_ego")
    np.testing.assert_allclose(ego[:3], [0.1, 0.0, 0.0], atol=1e-12)
    base = pm.delta(start, end, "ee_delta_base")
    np.testing.assert_allclose(base[:3], [0.0, 0.1, 0.0], atol=1e-12)


@pytest.mark.parametrize("source", pm.EE_REPRESENTATIONS)
@pytest.mark.parametrize("target", pm.EE_REPRESENTATIONS)
def test_chunk_conversion_between_representations(source, target):
    poses = _random_poses(33, 4)
    actions = pm.trajectory_to_actions(poses, source)
    np.testing.assert_allclose(pm.compose_chunk(poses[0], actions, source), poses[1:], atol=1e-9)
    converted = pm.convert_actions(actions, poses[0], source, target)
    np.testing.assert_allclose(pm.compose_chunk(poses[0], converted, target), poses[1:], atol=1e-9)


def test_interpolation_ends_and_midpoint():
    a, b = _random_poses(2, 5)
    np.testing.assert_allclose(pm.interpolate(a, b, 0.0), a, atol=1e-12)
    np.testing.assert_allclose(pm.interpolate(a, b, 1.0), b, atol=1e-9)
    mid = pm.interpolate(a, b, 0.5)
    da, ra = pm.pose_error(a, mid)
    db, rb = pm.pose_error(mid, b)
    assert da == pytest.approx(db, abs=1e-9) and ra == pytest.approx(rb, abs=1e-9)
