"""`astribot-bench --policy.path`: trials of a LeRobot checkpoint in the paper's deployment loop.

The checkpoint runs with its own processors, cameras, image size and action representation
(`LeRobotChunkPolicy`); its chunks are executed by RTG (the checkpoint's settings) or a baseline
executor at 250 Hz (`AsyncRunner`), with the measured or an injected latency.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

from astribot_gym.bench.episode_video import EpisodeVideo
from astribot_gym.bench.outcome import EpisodeOutcome, outcome_from_info
from lerobot_policy_duocore.execution.action_stream import ActionStream
from lerobot_policy_duocore.execution.chunk_execution import EXECUTOR_KINDS, make_executor
from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy
from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


class PolicyRunner:
    """Loads the checkpoint once; each trial gets a fresh task env and action stream."""

    def __init__(self, path: str | Path, execution: str = "rtg", latency: float | None = None, device: str = "cpu"):
        if execution not in EXECUTOR_KINDS:
            raise ValueError(f"unknown execution {execution!r}; expected one of {EXECUTOR_KINDS}")
        self.policy = LeRobotChunkPolicy.from_pretrained(path, device=device)
        self.execution, self.latency = execution, latency

    def _stream(self) -> ActionStream:
        stream = self.policy.rtg_stream()
        if self.execution == "rtg":
            return stream
        executor = make_executor(self.execution, stream.rtg.velocity_limits, stream.config)
        return ActionStream(executor, self.policy.representation)

    def run(self, task: str, seed: int, video: Path | None = None) -> EpisodeOutcome:
        wall = time.perf_counter()
        env = make_runner_env(task, self.policy.representation, self.policy.cameras, self.policy.image_size,
                              self.policy.environment_state)
        recorder = EpisodeVideo(env.model, video) if video is not None else None
        try:
            self.policy.task = env.task_description
            runner = AsyncRunner(env, self.policy, self._stream(), latency=self.latency)
            lift = [0.0]

            def evaluated(info: dict) -> None:
                lift[0] = max(lift[0], info["wheel_lift"])
                if recorder is not None:
                    recorder.add(env.data, task, seed, info)

            result = runner.run_episode(seed, on_evaluate=evaluated)
            extra = {"chunks": result.chunks, "latency_mean": _finite(result.latency_mean),
                     "latency_max": _finite(result.latency_max), "paused_seconds": result.paused_seconds,
                     "dropped_chunks": result.dropped_chunks, "solver_fallbacks": result.solver_fallbacks,
                     "max_velocity": _finite(result.max_velocity), "rms_jerk": _finite(result.rms_jerk)}
            return outcome_from_info(task, seed, result.info, result.sim_seconds, time.perf_counter() - wall, lift[0],
                                     extra)
        finally:
            if recorder is not None:
                recorder.close()
            env.close()
