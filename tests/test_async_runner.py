"""The async runner: chunks arrive after the policy's latency in sim time, RTG's 250 Hz ticks execute
them (their deltas add up to the chunk's), injected-latency runs repeat bit for bit, a trained
checkpoint runs end to end through the CLI, and its recorded chunk stream feeds the RTG comparison."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import require

require("lerobot_policy_duocore")
from astribot_gym import conventions as cv  # noqa: E402
from astribot_gym import pose_math as pm  # noqa: E402
from lerobot_policy_duocore.execution.action_stream import ActionStream, RTGActionStream  # noqa: E402
from lerobot_policy_duocore.execution.chunk_execution import make_executor  # noqa: E402
from lerobot_policy_duocore.execution.chunk_sources import RecordedChunkSource  # noqa: E402
from lerobot_policy_duocore.rtg.action_space import default_velocity_limits  # noqa: E402
from lerobot_policy_duocore.rtg.config import RTGConfig  # noqa: E402
from lerobot_policy_duocore.sim import async_runner  # noqa: E402
from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env  # noqa: E402
from lerobot_policy_duocore.sim.recorded_chunks import TimedEnv  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STEP = 0.004  # m per 50 ms step along the left hand's own z axis (forward)
LEFT, RIGHT = cv.EE_ACTION_SLICES["ee_left"], cv.EE_ACTION_SLICES["ee_right"]


class ForwardPolicy:
    """Every chunk: move the left hand forward STEP per step, hold everything else."""

    representation = "ee_delta_ego"

    def __init__(self, sleep: float = 0.0):
        self.sleep, self.calls = sleep, 0

    def reset(self, seed: int | None = None) -> None:
        self.calls = 0

    def __call__(self, observation: dict) -> np.ndarray:
        assert observation["pixels"]["head"].shape == (32, 32, 3)
        time.sleep(self.sleep)
        self.calls += 1
        chunk = np.zeros((32, 29))
        chunk[:, LEFT] = chunk[:, RIGHT] = pm.IDENTITY
        chunk[:, LEFT.start + 2] = STEP  # the position's z
        return chunk


class WanderingPolicy(ForwardPolicy):
    """ForwardPolicy plus seeded noise on the hands' motion, fed back on the measured state: any
    difference in what RTG executes changes every later chunk."""

    def reset(self, seed: int | None = None) -> None:
        super().reset(seed)
        self.rng = np.random.default_rng(seed)

    def __call__(self, observation: dict) -> np.ndarray:
        chunk = super().__call__(observation)
        state = observation["agent_pos"]
        for arm in cv.ARMS:
            drift = self.rng.normal(0.0, 0.002, 3) - 0.01 * state[cv.STATE_SLICES[f"ee_{arm}"]][:3]
            block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
            chunk[:, block.start : block.start + 3] += drift
        return chunk


class TickLog:
    """The runner's env, logging each servo tick's action and the physics state after it."""

    def __init__(self, env):
        self.env, self.ticks = env, []

    def __getattr__(self, name: str):
        return getattr(self.env, name)

    def actuate(self, action: np.ndarray, physics_steps: int) -> np.ndarray:
        applied = self.env.actuate(action, physics_steps)
        self.ticks.append(np.concatenate([action, self.env.data.qpos, self.env.data.qvel]))
        return applied


@pytest.fixture(scope="module")
def env():
    env = make_runner_env("ThrowToy", "ee_delta_ego", ("head",), 32)
    yield env
    env.close()


def test_injected_latency_runs_repeat_bit_for_bit(env):
    """RTG's takeover depends on its processing time t2: with an injected latency the runner injects
    t2 too, so no wall-clock time enters and the same seeds give the same trajectory, bit for bit."""
    runs = []
    for _ in range(2):
        log = TickLog(env)
        stream = RTGActionStream(RTGConfig(), "ee_delta_ego")
        runner = AsyncRunner(log, WanderingPolicy(), stream, latency=0.08)
        result = runner.run_episode(seed=3, max_seconds=1.0)
        assert result.chunks >= 8 and stream.rtg.fixed_processing_time == RTGConfig().processing_time
        runs.append(np.stack(log.ticks))
    assert runs[0].shape == (250, 29 + env.model.nq + env.model.nv)
    assert np.array_equal(runs[0], runs[1])


def test_injected_latency_and_the_tick_deltas_add_up(env):
    policy = ForwardPolicy()
    runner = AsyncRunner(env, policy, RTGActionStream(RTGConfig(), "ee_delta_ego"), latency=0.12)
    env.reset(seed=0)
    start = env.controller.commanded_ee_poses(env.data)["left"][:3]
    result = runner.run_episode(seed=0, max_seconds=2.0, record=True)
    rec = result.recording
    np.testing.assert_allclose(rec.arrival_time - rec.observation_time, 0.12, atol=1e-9)
    assert result.chunks == len(rec.chunks) == policy.calls - (result.observations - result.chunks)
    assert result.observations == pytest.approx(2.0 / 0.12, abs=1.5)  # only when the policy needs one
    assert result.dropped_chunks == result.solver_fallbacks == 0
    moved = np.linalg.norm(env.controller.ee_targets["left"][:3] - start)
    # 20 steps/s of STEP from the first chunk's observation (t = 0) on; RTG starts from rest.
    assert moved == pytest.approx(STEP * 20 * 2.0, rel=0.1)


class RampPolicy:
    """Absolute hand targets along a ramp in time: frame k's action moves the left hand to
    x0 + SPEED * k / fps (a recorded trajectory, indexed by the frame it was commanded at)."""

    representation = "ee_abs"
    SPEED = 0.06

    def __init__(self, hold: np.ndarray):
        self.hold = hold

    def reset(self, seed: int | None = None) -> None:
        pass

    def frame_action(self, k: float) -> np.ndarray:
        action = self.hold.copy()
        action[LEFT.start] += self.SPEED * k / cv.CONTROL_HZ
        return action

    def __call__(self, observation: dict) -> np.ndarray:
        k = observation["time"] * cv.CONTROL_HZ
        return np.stack([self.frame_action(k + i) for i in range(32)])


def test_a_chunk_step_is_reached_when_env_step_reaches_its_recorded_action():
    """`env.step(a_k)` reaches frame k's action at the step's end, (k + 1) / fps; the runner reaches a
    chunk's step i, observed at t, at t + (i + 1) / fps, so the hand targets follow the demonstration's
    clock, not a step ahead of it (3 mm at this speed)."""
    env = make_runner_env("ThrowToy", "ee_abs", (), 0)
    try:
        env.reset(seed=0)
        policy = RampPolicy(env.hold_action())
        for k in range(30):
            env.step(policy.frame_action(k))
        stepped = env.controller.ee_targets["left"][0]
        runner = AsyncRunner(TimedEnv(env), policy, RTGActionStream(RTGConfig(), "ee_abs"), latency=0.1)
        runner.run_episode(seed=0, max_seconds=30 / cv.CONTROL_HZ)
        ran = env.controller.ee_targets["left"][0]
    finally:
        env.close()
    assert stepped == pytest.approx(policy.hold[LEFT.start] + RampPolicy.SPEED * 29 / cv.CONTROL_HZ, abs=1e-6)
    assert ran == pytest.approx(stepped, abs=5e-4)


def test_measured_latency_is_the_inference_wall_time(env):
    runner = AsyncRunner(env, ForwardPolicy(sleep=0.06), RTGActionStream(RTGConfig(), "ee_delta_ego"))
    result = runner.run_episode(seed=1, max_seconds=0.8)
    assert 0.06 <= result.latency_mean and result.latency_max < 0.2
    assert result.chunks >= 4


def test_a_synchronous_executor_pauses_for_each_inference(env):
    stream = ActionStream(make_executor("synchronous", default_velocity_limits("ee_delta_ego")), "ee_delta_ego")
    result = AsyncRunner(env, ForwardPolicy(), stream, latency=0.1).run_episode(seed=0, max_seconds=3.5)
    # Observed at 0, when chunk 1 is done (0.1 + 1.55 s) and when chunk 2 is (3.3 s): 0.1 s waits.
    assert result.observations == result.chunks == 3
    assert result.paused_seconds == pytest.approx(0.3, abs=0.02)


def test_the_runner_observes_at_the_policy_s_own_rate(env):
    """A policy that executes n_action_steps of each chunk is observed every n_action_steps / 20 Hz
    (RTG blends each new chunk in at its arrival); an explicit rate wins; one that declares none is
    observed at the paper's 20 Hz."""
    stream = RTGActionStream(RTGConfig(), "ee_delta_ego")
    policy = ForwardPolicy()
    policy.n_action_steps = 8  # observed at 0, 0.4, ..., 1.6 s
    result = AsyncRunner(env, policy, stream, latency=0.05).run_episode(seed=0, max_seconds=2.0)
    assert result.observations == 5
    assert AsyncRunner(env, policy, stream, latency=0.05, inference_hz=5.0).run_episode(
        seed=0, max_seconds=2.0).observations == 10
    # A policy without n_action_steps: a new observation as soon as the last chunk is in (0.05 s each).
    assert AsyncRunner(env, ForwardPolicy(), stream, latency=0.05).run_episode(
        seed=0, max_seconds=1.0).observations == 20
    policy.n_action_steps = 0
    with pytest.raises(ValueError, match="n_action_steps"):
        AsyncRunner(env, policy, stream)


def test_runner_rejects_bad_settings(env):
    stream = RTGActionStream(RTGConfig(), "ee_delta_ego")
    with pytest.raises(ValueError, match="latency"):
        AsyncRunner(env, ForwardPolicy(), stream, latency=-0.1)
    with pytest.raises(ValueError, match="blends joint actions"):
        AsyncRunner(env, ForwardPolicy(), RTGActionStream(RTGConfig(), "joint"))
    with pytest.raises(ValueError, match="physics_steps"):
        env.actuate(env.hold_action(), 0)


def test_checkpoint_runs_through_the_cli_and_its_stream_feeds_rtg_compare(tiny_dataset, tmp_path):
    from test_policy import from_dataset

    policy, pre, post, _ = from_dataset(tiny_dataset)
    checkpoint = tmp_path / "pretrained_model"
    for part in (policy, pre, post):
        part.save_pretrained(checkpoint)
    stream, out = tmp_path / "stream.npz", tmp_path / "run.json"
    # re-planned at 20 Hz (`--inference-hz`; the preset's own rate is a chunk every 0.8 s)
    async_runner.main(["--policy", str(checkpoint), "--task", "ThrowToy", "--max-seconds", "1.0",
                       "--latency", "0.1", "--inference-hz", "20", "--record-chunks", str(stream),
                       "--output", str(out)])
    episode = json.loads(out.read_text())["episodes"][0]
    assert episode["chunks"] >= 8 and episode["latency_max"] == pytest.approx(0.1, abs=1e-9)
    recorded = RecordedChunkSource.load(stream)
    again = tmp_path / "again.npz"  # the same seed and latency: the same rollout, bit for bit
    async_runner.main(["--policy", str(checkpoint), "--task", "ThrowToy", "--max-seconds", "1.0",
                       "--latency", "0.1", "--inference-hz", "20", "--record-chunks", str(again)])
    with np.load(stream) as first, np.load(again) as second:
        assert all(np.array_equal(first[k], second[k]) for k in first.files)
    assert recorded.chunks.shape[1:] == (32, 29) and np.all(np.isfinite(recorded.chunks))
    cmd = [sys.executable, str(ROOT / "benchmarks" / "rtg_compare.py"), "--chunks", str(stream), "--dim", "9",
           "--output-dir", str(tmp_path)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    results = json.loads((tmp_path / "rtg_compare.json").read_text())["methods"]
    assert not results["RTG"]["exceeds_velocity_limit"]
    async_runner.main(["--policy", str(checkpoint), "--task", "ThrowToy", "--max-seconds", "0.5", "--latency", "0.1",
                       "--inference-hz", "20", "--executor", "ensemble", "--output", str(out)])
    baseline = json.loads(out.read_text())
    assert baseline["executor"] == "ensemble" and baseline["episodes"][0]["chunks"] >= 3, baseline["episodes"][0]


def test_an_episode_result_says_why_it_failed_as_the_bench_does():
    fields = dict(seed=0, sim_seconds=40.0, wall_seconds=1.0, chunks=1, observations=1, latency_mean=0.1,
                  latency_max=0.1, paused_seconds=0.0, dropped_chunks=0, solver_fallbacks=0, max_velocity=0.0,
                  rms_jerk=0.0)
    info = {"subtasks": {"store": "failed", "close_door": "pending"},
            "conditions": {"store": {"inside": False, "released": True, "timed_out": True}}}
    failed = async_runner.EpisodeResult(success=False, info=info, **fields)
    assert failed.failure == "store: timed out (not met: inside)"
    assert failed.summary()["failure"] == "store: timed out (not met: inside)"
    assert async_runner.EpisodeResult(success=True, info=info, **fields).failure is None
