"""Executing chunks of delta actions: the actions issued at any rate compose exactly into the blended
target path, follow the chunk's own composed path, and restart cleanly after a reset."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import require

require("lerobot_policy_duocore")
from astribot_gym import conventions as cv  # noqa: E402
from astribot_gym import pose_math as pm  # noqa: E402
from lerobot_policy_duocore.execution.action_stream import ActionStream, RTGActionStream  # noqa: E402
from lerobot_policy_duocore.execution.chunk_execution import make_executor  # noqa: E402
from lerobot_policy_duocore.rtg.action_space import default_velocity_limits  # noqa: E402
from lerobot_policy_duocore.rtg.config import RTGConfig  # noqa: E402

H, TICK = 0.05, 0.004
LEFT, RIGHT = cv.EE_ACTION_SLICES["ee_left"], cv.EE_ACTION_SLICES["ee_right"]


def pose(k: int) -> np.ndarray:
    """The left hand's path at step k (pose(0) = identity: where a first chunk starts)."""
    s = k * H
    return pm.pose_to_vector([0.3 * np.sin(s), 0.1 * s, 0.05 * s * s], pin.utils.rpyToMatrix(0.2 * s, 0, 0.4 * s))


def left_hand_chunk(first_step: int, representation: str) -> np.ndarray:
    """(32, 29) actions moving the left hand along `pose`, from step `first_step`."""
    chunk = np.zeros((32, 29))
    chunk[:, RIGHT] = pm.IDENTITY
    poses = np.stack([pose(first_step + i) for i in range(33)])
    chunk[:, LEFT] = pm.trajectory_to_actions(poses, representation)
    return chunk


@pytest.mark.parametrize("representation", ["ee_delta_ego", "ee_delta_base"])
def test_tick_actions_compose_into_the_blended_path(representation):
    stream = RTGActionStream(RTGConfig(), representation)
    composed = pm.IDENTITY.copy()
    t = 0.0
    for k, observed in enumerate([0.0, 0.4, 0.8]):
        while t < observed + 0.1:  # 0.1 s latency; the servo loop runs meanwhile
            if stream.started:
                composed = pm.apply(composed, stream.action(t)[LEFT], representation)
            t += TICK
        stream.add_chunk(left_hand_chunk(int(round(observed / H)), representation), observed, t)
    for _ in range(300):
        composed = pm.apply(composed, stream.action(t)[LEFT], representation)
        target = stream.target(t)[LEFT]
        position, angle = pm.pose_error(composed, target)
        assert position < 1e-9 and angle < 1e-9
        t += TICK
    # ...and the blended path follows the chunks' path (step i, at observation + i H, reaches pose(i + 1))
    # once it has caught up with the first chunk's latency; deltas carry the catch-up error along.
    for when in (0.7, 1.2, 1.5):
        position, angle = pm.pose_error(stream.target(when)[LEFT], pose(round(when / H) + 1))
        assert position < 0.01 and angle < 0.02


def test_reset_starts_the_next_episode_from_rest():
    stream = RTGActionStream(RTGConfig(), "ee_delta_ego")
    stream.add_chunk(left_hand_chunk(0, "ee_delta_ego"), 0.0, 0.0)
    stream.actions(np.arange(1, 20) * H)
    stream.reset()
    assert not stream.started
    with pytest.raises(RuntimeError, match="no chunk"):
        stream.action(1.0)
    stream.add_chunk(left_hand_chunk(0, "ee_delta_ego"), 5.0, 5.0)
    np.testing.assert_allclose(stream.initial, stream.space.neutral_start())


def test_baseline_executors_run_on_actions_too():
    stream = ActionStream(make_executor("naive", default_velocity_limits("ee_delta_ego")), "ee_delta_ego")
    stream.add_chunk(left_hand_chunk(0, "ee_delta_ego"), 0.0, 0.1)
    actions = stream.actions(np.arange(1, 100) * TICK + 0.1)
    assert np.all(np.isfinite(actions))
    with pytest.raises(ValueError, match=r"\(T, 29\)"):
        stream.add_chunk(np.zeros((32, 25)), 0.5, 0.6)
