"""`astribot-async-run`: the paper's deployment loop in the sim. Policy inference on its own thread
at the checkpoint's rate (20 Hz / its `n_action_steps`: the paper's 20 Hz at 1), RTG turning its
chunks into 250 Hz servo commands, the cameras rendered only when the policy takes an observation.

Clock: simulated time. A chunk observed at t arrives at t + latency, where latency is the
inference's measured wall time (default) or an injected constant (`--latency`). When the sim runs
faster than real time it is paced to the inference's wall clock meanwhile, so the policy's latency
is the same in sim time as in wall time; with an injected latency the sim waits for an inference
that takes longer, and RTG plans with its configured processing time t2 instead of the measured
one: no wall-clock time enters, so runs with the same seeds repeat bit for bit. Meanwhile the servo
loop keeps executing the RTG trajectory, as on the robot. Per 250 Hz tick (two physics steps) the env
executes the action between consecutive RTG targets (`AstribotEnv.actuate`); the task is judged
every 50 ms (`AstribotEnv.evaluate`).

Timing of a chunk's steps: a recorded action is the target its 50 ms step reaches at the step's end
(`env.step` moves toward it over the step), so the action of the frame observed at t is reached at
t + 1 / fps. The executors place a chunk's step i at its stamp + i / fps; the runner stamps a chunk
observed at t with t + 1 / fps, so that step i is reached at t + (i + 1) / fps, as in the
demonstrations (stamped t, the hands ran a step ahead of the base at every chunk, and a closed loop
that observes them ahead gains a step each time).

    astribot-async-run --policy outputs/train/.../pretrained_model --task ThrowToy --episodes 5
        [--latency 0.12] [--executor rtg] [--record-chunks stream.npz] [--output results.json]

`--executor` swaps RTG for a baseline (synchronous, naive, ensemble, aggregate; see
`execution.chunk_execution`) on the same loop. `--record-chunks` saves the first episode's chunk
stream (the policy's actions with their observation and arrival times) for
`benchmarks/rtg_compare.py --chunks`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor, wait
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import astribot_gym  # noqa: F401  (registers Astribot/* ids)
from astribot_gym import conventions as cv
from astribot_gym.bench.outcome import failure_reason
from astribot_gym.tasks import TASKS
from astribot_gym.wbc import WholeBodyIKConfig
from lerobot_policy_duocore.execution.action_stream import ActionStream
from lerobot_policy_duocore.execution.chunk_execution import EXECUTOR_KINDS, RTGExecutor, make_executor
from lerobot_policy_duocore.execution.chunk_policy import ChunkPolicy, LeRobotChunkPolicy
from lerobot_policy_duocore.execution.chunk_sources import RecordedChunkSource
from lerobot_policy_duocore.rtg.action_space import default_velocity_limits

TICK_STEPS = cv.PHYSICS_STEPS_PER_SERVO
TICK_DT = TICK_STEPS * cv.PHYSICS_DT


def make_runner_env(task: str, representation: str, cameras: tuple[str, ...], image_size: int,
                    environment_state: bool = False) -> Any:
    """The task env for 250 Hz servo ticks (the EE modes' IK solves once per tick), observing
    `cameras` at `image_size` and, if asked, the task's object state."""
    if task not in TASKS:
        raise ValueError(f"unknown task {task!r}; expected one of {sorted(TASKS)}")
    kwargs: dict[str, Any] = {"cameras": cameras, "environment_state": environment_state}
    if cameras:
        kwargs["image_size"] = image_size
    if representation == "joint":
        kwargs["action_mode"] = "joint"
    else:
        kwargs.update(action_mode="ee", action_representation=representation,
                      ik_config=WholeBodyIKConfig(rate_hz=cv.SERVO_HZ))
    return gym.make(f"Astribot/{task}-v0", disable_env_checker=True, **kwargs).unwrapped


@dataclass
class EpisodeResult:
    """One rollout. Times in simulated seconds; `latency_*` from observation to chunk arrival."""

    seed: int
    success: bool
    sim_seconds: float
    wall_seconds: float
    chunks: int
    observations: int
    latency_mean: float
    latency_max: float
    paused_seconds: float
    dropped_chunks: int
    solver_fallbacks: int
    max_velocity: float  # largest |command velocity| over the issued 250 Hz targets (blending space)
    rms_jerk: float  # RMS third difference of the issued targets / tick^3
    recording: RecordedChunkSource | None = field(default=None, repr=False)
    info: dict = field(default_factory=dict, repr=False)  # the env's info at the last evaluation

    @property
    def failure(self) -> str | None:
        """Why the episode failed, as `astribot-bench` says it ("store: timed out (not met: ...)"); None on
        success or without the env's info."""
        if self.success or "subtasks" not in self.info:
            return None
        failed, reason = failure_reason(dict(self.info["subtasks"]), self.info["conditions"])
        return f"{failed}: {reason}" if failed else reason

    def summary(self) -> dict:
        fields = {k: v for k, v in asdict(self).items() if k not in ("recording", "info")}
        return {**fields, "failure": self.failure}


@dataclass
class _Inference:
    observation_time: float
    future: Future
    submitted: float  # wall clock


class AsyncRunner:
    """Closed-loop rollouts of `policy` on `env` (an unwrapped `AstribotEnv`), executed through `stream`.

    Args:
        env: the env, built for servo ticks (`make_runner_env`).
        policy: observation -> (T, A) chunk (`ChunkPolicy`).
        stream: executes the chunks (of the policy's representation): `RTGActionStream`, or an
            `ActionStream` over a baseline executor (`execution.chunk_execution.make_executor`); a
            synchronous executor is only observed once its chunk is done.
        latency: injected inference latency (s) instead of the measured one; RTG's processing time t2
            is then injected too (`RTGConfig.processing_time`).
        inference_hz: the most observations per second; inference is sequential, so a slower policy
            is observed as soon as its last chunk is in. None: the policy's own rate, 20 Hz /
            `policy.n_action_steps` (a DuoCore checkpoint's config; the paper's 20 Hz for a policy
            that declares none).
    """

    def __init__(self, env: Any, policy: ChunkPolicy, stream: ActionStream, latency: float | None = None,
                 inference_hz: float | None = None):
        if stream.space.representation != policy.representation:
            raise ValueError(f"the action stream blends {stream.space.representation} actions, the policy "
                             f"predicts {policy.representation}")
        if latency is not None and not (math.isfinite(latency) and latency >= 0):
            raise ValueError(f"latency must be a finite number >= 0, got {latency}")
        if inference_hz is None:
            steps = getattr(policy, "n_action_steps", 1)
            if not (isinstance(steps, int) and steps >= 1):
                raise ValueError(f"the policy's n_action_steps must be a positive integer, got {steps!r}")
            inference_hz = cv.CONTROL_HZ / steps
        if not inference_hz > 0:
            raise ValueError(f"inference_hz must be positive, got {inference_hz}")
        self.env, self.policy, self.stream = env, policy, stream
        self.latency = latency
        self.period = 1.0 / inference_hz

    def _infer(self, observation: dict) -> tuple[np.ndarray, float]:
        start = time.perf_counter()
        chunk = self.policy(observation)
        return chunk, time.perf_counter() - start if self.latency is None else self.latency

    def run_episode(self, seed: int, max_seconds: float | None = None, record: bool = False,
                    on_evaluate: Callable[[dict], None] | None = None) -> EpisodeResult:
        """One episode until the task ends (success, failure, its time limit) or `max_seconds`; `seed`
        seeds the env and the policy. `on_evaluate(info)` is called after each 50 ms evaluation."""
        env, stream = self.env, self.stream
        wall = time.perf_counter()
        env.reset(seed=seed)
        self.policy.reset(seed)
        stream.reset()
        hold = env.hold_action()
        issued: list[np.ndarray] = []
        executor = stream.executor
        step = 1.0 / stream.fps  # a chunk's step i is reached at observation + (i + 1) * step (docstring)
        rtg = executor.rtg if isinstance(executor, RTGExecutor) else None
        if rtg is not None:
            rtg.fixed_processing_time = None if self.latency is None else rtg.config.processing_time
        chunks, observed_at, arrived_at, latencies = [], [], [], []
        pending: _Inference | None = None
        last_request, t, physics, judged, observations, paused = -math.inf, 0.0, 0, 0, 0, 0
        done, success, info = False, False, {}
        with ThreadPoolExecutor(max_workers=1, thread_name_prefix="policy") as worker:
            while not done and (max_seconds is None or t < max_seconds - 1e-9):
                if pending is not None:
                    elapsed = t - pending.observation_time
                    if self.latency is None and not pending.future.done():
                        # Measured latency: the sim may not run ahead of the inference's wall clock.
                        ahead = elapsed - (time.perf_counter() - pending.submitted)
                        if ahead > 0:
                            wait([pending.future], timeout=ahead)
                    if pending.future.done() or (self.latency is not None and elapsed >= self.latency - 1e-9):
                        chunk, latency = pending.future.result()  # an injected latency waits for a slow policy
                        if elapsed >= latency - 1e-9:
                            stream.add_chunk(chunk, pending.observation_time + step, t)
                            if record:
                                chunks.append(np.asarray(chunk, dtype=np.float64))
                                observed_at.append(pending.observation_time)
                                arrived_at.append(t)
                            latencies.append(elapsed)
                            pending = None
                if (pending is None and t >= last_request + self.period - 1e-9
                        and (not stream.started or executor.wants_observation(t))):
                    observation = env.observe()
                    observations += 1
                    pending = _Inference(t, worker.submit(self._infer, observation), time.perf_counter())
                    last_request = t
                action = stream.action(t + TICK_DT) if stream.started else hold
                if stream.started:
                    issued.append(stream.issued)
                paused += not stream.started or executor.paused(t)
                env.actuate(action, TICK_STEPS)
                physics += TICK_STEPS
                t = physics * cv.PHYSICS_DT
                while physics >= (judged + 1) * cv.PHYSICS_STEPS_PER_CONTROL and not done:
                    judged += 1
                    _, terminated, truncated, info = env.evaluate()
                    success = bool(info.get("is_success", False))
                    done = terminated or truncated
                    if on_evaluate is not None:
                        on_evaluate(info)
            if pending is not None:
                pending.future.result()  # let the last inference finish before the thread goes
        updates = rtg.updates if rtg is not None else []
        recording = None
        if record and chunks:
            limits = rtg.velocity_limits if rtg is not None else default_velocity_limits(stream.space.representation)
            recording = RecordedChunkSource(np.stack(chunks), np.array(observed_at), np.array(arrived_at),
                                            np.array(limits, dtype=np.float64), stream.initial, stream.fps,
                                            self.period, stream.space.representation)
        velocity, jerk = motion_statistics(np.array(issued), TICK_DT)
        return EpisodeResult(
            seed=seed, success=success, sim_seconds=t, wall_seconds=time.perf_counter() - wall,
            chunks=len(latencies), observations=observations,
            latency_mean=float(np.mean(latencies)) if latencies else math.nan,
            latency_max=float(np.max(latencies)) if latencies else math.nan,
            paused_seconds=float(paused * TICK_DT),
            dropped_chunks=sum(u.dropped for u in updates), solver_fallbacks=sum(bool(u.fallback) for u in updates),
            max_velocity=velocity, rms_jerk=jerk, recording=recording, info=info,
        )


def motion_statistics(commands: np.ndarray, dt: float) -> tuple[float, float]:
    """(max |velocity|, RMS jerk) of a (N, D) command stream sampled every `dt` (all dimensions, their
    own units per second; as `benchmarks/rtg_compare.py` measures open loop); NaN when too short."""
    if len(commands) < 4:
        return math.nan, math.nan
    velocity = np.abs(np.diff(commands, axis=0)).max() / dt
    jerk = np.diff(commands, n=3, axis=0) / dt**3
    return float(velocity), float(np.sqrt(np.mean(jerk**2)))


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="astribot-async-run", description=__doc__.splitlines()[0])
    parser.add_argument("--policy", type=Path, required=True, help="a LeRobot pretrained_model folder")
    parser.add_argument("--task", default="StoreCatFood", choices=sorted(TASKS))
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--seed", type=int, default=1000, help="seed of the first episode")
    parser.add_argument("--latency", type=float, default=None, help="inject this inference latency (s)")
    parser.add_argument("--inference-hz", type=float, default=None,
                        help="observations per second (default: the checkpoint's, 20 Hz / n_action_steps)")
    parser.add_argument("--executor", default="rtg", choices=EXECUTOR_KINDS,
                        help="how chunks are executed: RTG (the checkpoint's settings) or a baseline")
    parser.add_argument("--max-seconds", type=float, default=None, help="cut episodes after this sim time")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--record-chunks", type=Path, default=None, help="save episode 1's chunk stream (npz)")
    parser.add_argument("--output", type=Path, default=None, help="write per-episode results (json)")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    if args.latency is not None and not args.latency >= 0:
        parser.error("--latency must be >= 0 (seconds)")
    if (args.inference_hz is not None and not args.inference_hz > 0
            or args.max_seconds is not None and not args.max_seconds > 0):
        parser.error("--inference-hz and --max-seconds must be positive")
    if not (args.policy / "config.json").is_file():
        parser.error(f"--policy {args.policy} is not a LeRobot pretrained_model folder (no config.json)")
    return args


def run(args: argparse.Namespace) -> list[EpisodeResult]:
    """Run the episodes `args` asks for; prints a line per episode and writes `--output`."""
    import torch

    # One core stays with the sim and servo loop: torch's default (a thread per core) contends with it
    # and measured 380 ms per state-preset inference on 2 cores, against about 140 ms in one thread.
    torch.set_num_threads(max(1, (os.cpu_count() or 1) - 1))
    policy = LeRobotChunkPolicy.from_pretrained(args.policy, device=args.device)
    env = make_runner_env(args.task, policy.representation, policy.cameras, policy.image_size,
                          policy.environment_state)
    policy.task = env.task_description
    stream = policy.rtg_stream()
    if args.executor != "rtg":
        stream = ActionStream(make_executor(args.executor, stream.rtg.velocity_limits, stream.config),
                              policy.representation)
    runner = AsyncRunner(env, policy, stream, latency=args.latency, inference_hz=args.inference_hz)
    results = []
    try:
        for i in range(args.episodes):
            record = args.record_chunks is not None and i == 0
            result = runner.run_episode(args.seed + i, args.max_seconds, record=record)
            results.append(result)
            outcome = "success" if result.success else f"failure ({result.failure})"
            print(f"episode {i} (seed {result.seed}): {outcome}, "
                  f"{result.sim_seconds:.1f} s sim in {result.wall_seconds:.1f} s, {result.chunks} chunks, "
                  f"latency {result.latency_mean * 1e3:.0f} ms mean / {result.latency_max * 1e3:.0f} ms max, "
                  f"{result.observations} observations rendered, paused {result.paused_seconds:.2f} s",
                  flush=True)
            if result.recording is not None:
                args.record_chunks.parent.mkdir(parents=True, exist_ok=True)
                result.recording.save(args.record_chunks)
                print(f"wrote {args.record_chunks}")
    finally:
        env.close()
    rate = sum(r.success for r in results) / len(results)
    print(f"success rate {rate:.0%} over {len(results)} episodes")
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(json.dumps({"task": args.task, "executor": args.executor, "success_rate": rate,
                                           "episodes": [r.summary() for r in results]}, indent=2))
    return results


def main(argv: list[str] | None = None) -> None:
    run(parse_args(argv))


if __name__ == "__main__":
    main()
