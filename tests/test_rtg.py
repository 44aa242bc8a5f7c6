"""RTG: velocity limits, continuity and safety over random chunk streams; both QP paths agree."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import require

require("lerobot_policy_duocore")
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from astribot_gym import conventions as cv  # noqa: E402
from astribot_gym import pose_math as pm  # noqa: E402
from lerobot_policy_duocore.rtg import generator as generator_module  # noqa: E402
from lerobot_policy_duocore.rtg.action_space import ActionSpace  # noqa: E402
from lerobot_policy_duocore.rtg.blend_qp import TIGHT, BlendProblem, solve_fast, solve_sparse  # noqa: E402
from lerobot_policy_duocore.rtg.box_qp import BoxQPError  # noqa: E402
from lerobot_policy_duocore.rtg.config import RTGConfig  # noqa: E402
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator  # noqa: E402

H = 0.05  # chunk step (20 Hz)
SERVO_DT = 0.004  # 250 Hz


def chunk_stream(seed: int, dims: int, n_chunks: int, jump: float, latency: tuple[float, float]):
    """Chunks of a random smooth path with observation shifts (jumps) and random latencies.

    Yields (observation_time, arrival_time, chunk (32, dims)); observations every 1-4 steps.
    """
    rng = np.random.default_rng(seed)
    freq, phase, amp = rng.uniform(0.3, 2.0, dims), rng.uniform(0, 6, dims), rng.uniform(0.05, 1.0, dims)
    t = 0.0
    for _ in range(n_chunks):
        steps = t + np.arange(32) * H
        chunk = amp * np.sin(np.outer(steps, freq) + phase) + rng.normal(0, jump, dims)
        chunk += rng.normal(0, 0.01 * amp, chunk.shape)  # intra-chunk jitter
        yield t, t + rng.uniform(*latency), chunk
        t += H * rng.integers(1, 5)


def run_stream(rtg: RealTimeTrajectoryGenerator, stream) -> np.ndarray:
    """Feed the stream, recording the 250 Hz commands between updates; returns (N, D) commands."""
    rtg.reset(np.zeros(rtg.dim), time=-H)
    commands, clock = [], 0.0
    for observed, arrival, chunk in stream:
        while clock < arrival:  # the servo loop runs until the chunk arrives
            commands.append(rtg.position(clock))
            clock += SERVO_DT
        rtg.update(chunk, observed, now=max(arrival, clock))
    for _ in range(200):
        commands.append(rtg.position(clock))
        clock += SERVO_DT
    return np.array(commands)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    dims=st.integers(1, 6),
    jump=st.floats(0.0, 1.0),
    max_latency=st.floats(0.0, 2.5),  # up to longer than a 1.6 s chunk
    smoothing=st.floats(0.0, 20.0),
)
def test_random_streams_stay_within_limits_continuous_and_finite(seed, dims, jump, max_latency, smoothing):
    limits = np.random.default_rng(seed + 1).uniform(0.2, 3.0, dims)
    rtg = RealTimeTrajectoryGenerator(RTGConfig(smoothing=smoothing), limits)
    commands = run_stream(rtg, chunk_stream(seed, dims, 12, jump, (0.0, max_latency)))
    assert len(rtg.updates) == 12
    assert np.all(np.isfinite(commands))
    speed = np.abs(np.diff(commands, axis=0)) / SERVO_DT
    assert np.all(speed <= limits * (1 + 1e-6) + 1e-9)  # never faster than the limit, joins included
    ts = np.linspace(rtg.trajectory.grid_time(rtg.trajectory.first), rtg.trajectory.grid_time(rtg.trajectory.last), 997)
    assert np.all(np.abs(rtg.velocity(ts)) <= limits * (1 + 1e-6) + 1e-9)  # the continuous curve too


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), latency=st.floats(0.0, 0.3))
def test_an_update_never_changes_the_past_or_the_current_span(seed, latency):
    rng = np.random.default_rng(seed)
    rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(3, 1.0))
    rtg.reset(np.zeros(3), time=0.0)
    rtg.update(rng.normal(size=(32, 3)) * 0.2, 0.0, now=0.0)
    observed = 0.35
    now = observed + latency
    before = rtg.position(np.linspace(now - 0.1, now, 50))
    report = rtg.update(rng.normal(size=(32, 3)), observed, now=now)
    np.testing.assert_allclose(rtg.position(np.linspace(now - 0.1, now, 50)), before, atol=1e-12)
    assert report.takeover >= now - H - 1e-9


@pytest.mark.parametrize("fixed", [None, 0.001])
def test_a_fixed_processing_time_makes_updates_independent_of_the_measured_one(monkeypatch, fixed):
    """t2 moves the takeover and the blend weights: measured, it makes two identical streams differ
    when one machine is slower; fixed (a simulated clock), they agree bit for bit."""
    paths = []
    for update_seconds in (0.001, 0.003):  # what an update measures on a fast and on a loaded machine
        clock = iter(np.arange(10_000) * update_seconds)  # read twice per update
        monkeypatch.setattr(generator_module.time, "perf_counter", lambda: float(next(clock)))
        rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(3, 1.0))
        rtg.fixed_processing_time = fixed
        paths.append(run_stream(rtg, chunk_stream(7, 3, 8, 0.3, (0.05, 0.15))))
    assert np.array_equal(paths[0], paths[1]) == (fixed is not None)


def test_latency_longer_than_the_chunk_drops_it_and_keeps_the_trajectory():
    rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(2, 1.0))
    rtg.reset(np.zeros(2), time=0.0)
    rtg.update(np.full((32, 2), 0.5), 0.0, now=0.0)
    probe = np.linspace(1.0, 4.0, 30)
    before = rtg.position(probe)
    report = rtg.update(np.full((32, 2), -3.0), 0.2, now=0.2 + 2.0)  # arrives 2 s late
    assert report.dropped and report.discarded == 32
    np.testing.assert_array_equal(rtg.position(probe), before)


def test_first_chunk_starts_from_rest_and_follows_the_chunk():
    """S1 + S3 + C1 from the reset pose: a reachable chunk is followed closely after the start."""
    rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(1, 2.0))
    rtg.reset(np.zeros(1), time=-H)
    chunk = (0.2 * np.sin(np.arange(32) * H * 2.0))[:, None]
    rtg.update(chunk, 0.0, now=0.0)
    assert rtg.velocity(-H + 1e-6)[0] == pytest.approx(0.0, abs=1e-9)
    times = np.arange(8, 28) * H
    error = np.abs(rtg.position(times)[:, 0] - chunk[8:28, 0])
    assert error.max() < 0.02  # 10% of the amplitude, with the spline's smoothing


def test_constant_chunk_at_the_hold_pose_keeps_it():
    rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(4, 1.0))
    rtg.reset(np.arange(4.0), time=0.0)
    rtg.update(np.tile(np.arange(4.0), (32, 1)), 0.0, now=0.01)
    np.testing.assert_allclose(rtg.position(np.linspace(0, 3, 40)), np.tile(np.arange(4.0), (40, 1)), atol=1e-12)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000), smoothing=st.floats(0.0, 10.0), tight=st.booleans())
def test_fast_path_equals_the_sparse_clarabel_formulation(seed, smoothing, tight):
    """The generic formulation solved by an exact active-set solver (daqp) gives the same control points
    to 1e-8; clarabel (interior point, tight tolerances) to 2e-4."""
    rng = np.random.default_rng(seed)
    K, D = 28, 25
    max_step = rng.uniform(0.005, 0.05 if tight else 0.5, D)
    problem = BlendProblem(
        anchor=rng.normal(size=D) * 0.1,
        anchor_step=rng.uniform(-1, 1, D) * max_step,
        reference=rng.normal(size=(K, D)).cumsum(axis=0) * 0.05 + rng.normal(size=D),
        max_step=max_step,
        smoothing=smoothing,
    )
    fast = solve_fast(problem)
    np.testing.assert_allclose(fast, solve_sparse(problem, "daqp"), atol=1e-8, rtol=0)
    generic = solve_sparse(problem, "clarabel", **TIGHT["clarabel"])
    np.testing.assert_allclose(fast, generic, atol=2e-4, rtol=0)
    steps = np.diff(np.vstack([problem.anchor, fast]), axis=0)
    assert np.all(np.abs(steps) <= max_step * (1 + 1e-9))


def test_bad_chunks_raise_clear_errors():
    rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(3, 1.0))
    with pytest.raises(RuntimeError, match="reset"):
        rtg.update(np.zeros((32, 3)), 0.0, now=0.0)
    rtg.reset(np.zeros(3), time=0.0)
    with pytest.raises(ValueError, match="NaN"):
        rtg.update(np.full((32, 3), np.nan), 0.0, now=0.0)
    with pytest.raises(ValueError, match="shape"):
        rtg.update(np.zeros((32, 4)), 0.0, now=0.0)
    with pytest.raises(ValueError, match="shape"):
        rtg.update(np.zeros((1, 3)), 0.0, now=0.0)
    with pytest.raises(ValueError, match="finite"):
        rtg.update(np.zeros((32, 3)), float("inf"), now=0.0)
    with pytest.raises(ValueError, match="velocity_limits"):
        RealTimeTrajectoryGenerator(RTGConfig(), [1.0, -1.0])
    with pytest.raises(ValueError, match="solver"):
        RTGConfig(solver="no-such-solver")


def test_solver_failures_fall_back_safely(monkeypatch):
    """Fast path fails -> clarabel; every solver fails -> the executing trajectory is kept."""
    rtg = RealTimeTrajectoryGenerator(RTGConfig(), np.full(2, 1.0))
    rtg.reset(np.zeros(2), time=0.0)
    rtg.update(np.full((32, 2), 0.3), 0.0, now=0.0)

    def broken_fast(problem):
        raise BoxQPError([0])

    monkeypatch.setattr(generator_module, "solve_fast", broken_fast)
    report = rtg.update(np.full((32, 2), 0.6), 0.2, now=0.2)
    assert report.fallback == "solved with clarabel"
    probe = np.linspace(0.5, 3.0, 20)
    kept = rtg.position(probe)

    def broken_sparse(problem, solver, **options):
        raise RuntimeError("no solution")

    monkeypatch.setattr(generator_module, "solve_sparse", broken_sparse)
    report = rtg.update(np.full((32, 2), -5.0), 0.4, now=0.4)
    assert report.fallback.startswith("kept the executing trajectory")
    np.testing.assert_array_equal(rtg.position(probe), kept)
    assert np.all(np.isfinite(rtg.position(probe)))


@pytest.mark.parametrize("representation", cv.ACTION_REPRESENTATIONS)
def test_blending_space_round_trip(representation):
    """Actions -> issued targets -> actions is the identity (the robot gets exactly the blended path)."""
    rng = np.random.default_rng(0)
    space = ActionSpace(representation)
    chunk = rng.normal(size=(10, space.dim)) * 0.05
    if space.ee:
        for arm in (cv.EE_ACTION_SLICES["ee_left"], cv.EE_ACTION_SLICES["ee_right"]):
            for i in range(len(chunk)):
                p, r = rng.normal(size=3) * 0.02, pin.exp3(rng.normal(size=3) * 0.05)
                if representation == "ee_abs":
                    p, r = p + [0.5, 0.2, 1.0], r @ pin.exp3(np.array([0.3, 0.2, 0.1]))
                chunk[i, arm] = pm.pose_to_vector(p, r)
    start = space.neutral_start()
    blended = space.to_blend(chunk, start)
    previous = np.vstack([space.initial(blended, start), blended[:-1]])
    back = np.stack([space.from_blend(a, b) for a, b in zip(previous, blended, strict=True)])
    np.testing.assert_allclose(back, chunk, atol=1e-9)


def test_the_hands_speed_limit_changes_only_the_hand_position_limits():
    """`ee_position_speed` bounds the six hand position axes and leaves torso, head and gripper limits
    (2 rad/s for some, the default hand speed too) as they are."""
    from lerobot_policy_duocore.rtg.action_space import default_velocity_limits

    default = np.array(default_velocity_limits("ee_abs"))
    fast = np.array(default_velocity_limits("ee_abs", ee_position_speed=10.0))
    names = np.array(cv.EE_ACTION_NAMES)
    hands = np.array([n.startswith("ee_") and n[-2:] in ("_x", "_y", "_z") for n in names])
    assert (fast[hands] == 10.0).all() and (fast[~hands] == default[~hands]).all(), names[fast != default]
