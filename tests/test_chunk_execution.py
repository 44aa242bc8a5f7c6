"""The chunk-execution baselines behave as their papers describe, on the documented synthetic stream;
the comparison and speed benchmarks run end to end."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import require

require("lerobot_policy_duocore")
from lerobot.async_inference.configs import AGGREGATE_FUNCTIONS  # noqa: E402

from lerobot_policy_duocore.execution import chunk_execution as ce  # noqa: E402
from lerobot_policy_duocore.execution.chunk_sources import (  # noqa: E402
    RecordedChunkSource,
    SyntheticChunkSource,
)

ROOT = Path(__file__).resolve().parents[1]
DT = 1 / 250


@pytest.fixture(scope="module")
def source() -> SyntheticChunkSource:
    return SyntheticChunkSource(duration=6.0, seed=3)


def test_synthetic_source_is_deterministic_and_documented(source):
    again = SyntheticChunkSource(duration=6.0, seed=3)
    np.testing.assert_array_equal(source.predict(5, 1.2), again.predict(5, 1.2))
    assert source.latency(5) == again.latency(5)
    assert 0.10 <= source.latency(5) <= 0.18
    chunk = source.predict(0, 0.0)
    assert chunk.shape == (32, 3)
    np.testing.assert_allclose(chunk[0], source.initial_position(), atol=5 * source.shift + 5 * source.jitter)


def test_rtg_stays_within_limits_and_continuous_where_the_baselines_jump(source):
    traces = {e.name: ce.execute(e, source, source.duration) for e in (
        ce.NaiveAsyncExecutor(), ce.RTGExecutor(source.velocity_limits))}
    rtg, naive = traces["RTG"], traces["naive async"]
    assert np.all(np.isfinite(rtg.commands))
    assert np.abs(np.diff(rtg.commands, axis=0)).max() <= source.velocity_limit * DT * (1 + 1e-6)
    assert np.abs(np.diff(naive.commands, axis=0)).max() > 10 * source.velocity_limit * DT
    first = rtg.chunks[0][1]
    assert not rtg.paused[rtg.times > first + 0.1].any()  # inference keeps up: RTG never holds


def test_synchronous_execution_pauses_for_every_inference(source):
    trace = ce.execute(ce.SynchronousExecutor(), source, source.duration)
    assert len(trace.chunks) >= 3
    # It executes each chunk from its arrival: the command equals the chunk's steps there.
    start, arrival, chunk = trace.chunks[1]
    assert start == arrival
    at = np.searchsorted(trace.times, arrival + 0.5 - 1e-9)
    np.testing.assert_allclose(trace.commands[at], chunk[10], atol=1e-12)
    paused = trace.paused.sum() * DT
    latencies = sum(source.latency(k) for k in range(len(trace.chunks)))
    assert paused == pytest.approx(latencies, abs=len(trace.chunks) * 2 * DT)


def test_temporal_ensembling_averages_overlapping_chunks_with_act_weights():
    executor = ce.TemporalEnsembleExecutor(fps=20.0, m=0.5)
    executor.reset(np.zeros(1), 0.0)
    executor.add_chunk(np.zeros((32, 1)), 0.0, 0.1)
    executor.add_chunk(np.ones((32, 1)), 0.5, 0.6)
    w = np.exp(-0.5 * np.arange(2))
    assert executor.command(0.7)[0] == pytest.approx(w[1] / w.sum())  # oldest chunk weighs most
    assert executor.command(0.3)[0] == 0.0  # only the first chunk covers t


def test_aggregate_merges_queued_steps_with_lerobots_function():
    executor = ce.AggregateExecutor(fps=20.0)
    executor.reset(np.zeros(1), 0.0)
    executor.add_chunk(np.zeros((32, 1)), 0.0, 0.0)
    executor.add_chunk(np.ones((32, 1)), 0.5, 0.5)
    expected = AGGREGATE_FUNCTIONS["weighted_average"](np.zeros(1), np.ones(1))
    assert executor.command(1.0)[0] == pytest.approx(expected[0])  # both chunks planned step 20
    assert executor.command(1.7)[0] == pytest.approx(1.0)  # only the new chunk reaches step 34


def test_recorded_stream_round_trips_and_replays(tmp_path, source):
    trace = ce.execute(ce.RTGExecutor(source.velocity_limits), source, 2.0)
    recorded = RecordedChunkSource(
        np.stack([c for _, _, c in trace.chunks]), np.array([s for s, _, _ in trace.chunks]),
        np.array([a for _, a, _ in trace.chunks]), source.velocity_limits, source.initial_position(), source.fps,
        source.period)
    recorded.save(tmp_path / "stream.npz")
    loaded = RecordedChunkSource.load(tmp_path / "stream.npz")
    replay = ce.execute(ce.RTGExecutor(loaded.velocity_limits), loaded, 2.0)
    # Same chunks at the same times; only RTG's measured processing time t2 (wall clock) differs.
    np.testing.assert_allclose(replay.commands, trace.commands, atol=1e-3)
    assert [a for _, a, _ in replay.chunks] == [a for _, a, _ in trace.chunks]
    np.savez(tmp_path / "bad.npz", chunks=np.zeros((2, 32, 3)))
    with pytest.raises(ValueError, match="missing"):
        RecordedChunkSource.load(tmp_path / "bad.npz")


def test_rtg_compare_benchmark_writes_table_and_figures(tmp_path):
    cmd = [sys.executable, str(ROOT / "benchmarks" / "rtg_compare.py"), "--duration", "3", "--output-dir",
           str(tmp_path)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    results = json.loads((tmp_path / "rtg_compare.json").read_text())["methods"]
    assert set(results) == {"synchronous", "naive async", "temporal ensembling", "lerobot aggregate", "RTG"}
    assert not results["RTG"]["exceeds_velocity_limit"]
    assert results["RTG"]["max_jump_at_join"] < results["naive async"]["max_jump_at_join"]
    assert results["synchronous"]["paused_s"] > results["RTG"]["paused_s"]
    assert (tmp_path / "rtg_trajectories.png").stat().st_size > 10_000
    assert (tmp_path / "rtg_velocities.png").stat().st_size > 10_000


def test_rtg_speed_benchmark_writes_json(tmp_path):
    out = tmp_path / "rtg_speed.json"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "rtg_speed.py"), "--seconds", "2", "--warmup", "2",
           "--output", str(out)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    results = json.loads(out.read_text())
    assert set(results["update"]) == {"fast", "clarabel"}
    assert results["qp_max_abs_difference"] < 1e-3
    assert all(r["median_ms"] > 0 for r in results["update"].values())
