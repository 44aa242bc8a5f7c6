"""The execution path's ceiling: demonstrations replayed as chunks through the async runner and RTG.

A trained policy runs through `AsyncRunner`: chunks of 32 absolute targets observed at t, arriving a
latency later, blended by RTG at 250 Hz. This serves each demonstration's executed actions
(`executed_action`, as `astribot-replay` executes them) the same way: the chunk observed at sim time
t holds frames k = round(t * fps) to k + 31 of the recording (then its last targets, the base and
torso still), so a policy that reproduced its demonstrations exactly would score this. A failure here is the
execution path's (timing, RTG's limits, the 250 Hz IK), not the learning's. Writes
benchmarks/results/runner_replay.json.

    python benchmarks/runner_replay.py --root outputs/pipeline/StoreCatFood/dataset_64px_state
        [--episodes 10] [--latency 0.1 0.3]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from tqdm import tqdm

from astribot_gym import conventions as cv
from lerobot_policy_duocore.execution.action_stream import RTGActionStream
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.sim import replay
from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env

RESULTS = Path(__file__).resolve().parent / "results"
CHUNK = 32


class TimedEnv:
    """The runner's env, stamping each observation with the sim time it was taken at."""

    def __init__(self, env) -> None:
        self.env = env

    def __getattr__(self, name: str):
        return getattr(self.env, name)

    def observe(self) -> dict:
        return {**self.env.observe(), "time": self.env.data.time}


class RecordedChunks:
    """A chunk policy that serves one recorded episode: frames k..k+31 for an observation at k / fps."""

    representation = "ee_abs"

    def __init__(self, env, executed: np.ndarray) -> None:
        self.env, self.executed = env, executed
        self.actions = np.empty((0, executed.shape[1]))

    def reset(self, seed: int | None = None) -> None:
        """Integrate the executed actions from this reset's hand targets; afterwards hold the last
        absolute targets (hands, head, grippers), the base and torso still."""
        actions = replay.executed_as(self.executed, self.env.controller.ee_targets, self.representation)
        tail = np.repeat(self.env.hold_action()[None], CHUNK, axis=0)
        held = cv.EE_ACTION_SLICES["torso"].stop
        tail[:, held:] = actions[-1, held:]
        self.actions = np.concatenate([actions, tail])

    def __call__(self, observation: dict) -> np.ndarray:
        k = round(observation["time"] * cv.CONTROL_HZ)
        return self.actions[np.minimum(np.arange(k, k + CHUNK), len(self.actions) - 1)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, required=True,
                        help="a LeRobotDataset recorded by astribot-collect")
    parser.add_argument("--repo-id", default="astribot/demos")
    parser.add_argument("--episodes", type=int, default=10, help="the first N episodes")
    parser.add_argument("--latency", type=float, nargs="+", default=[0.1, 0.3], help="injected latencies (s)")
    parser.add_argument("--output", type=Path, default=RESULTS / "runner_replay.json")
    args = parser.parse_args()
    task, episodes = replay.load_episodes(args.repo_id, args.root, "ee_abs")
    chosen = sorted(episodes)[: args.episodes]
    if any(episodes[e]["executed"] is None for e in chosen):
        raise SystemExit(f"{args.root} predates the executed_action column; "
                         "re-record it with astribot-collect")
    env = make_runner_env(task, "ee_abs", (), 0)
    rows = {}
    try:
        for latency in args.latency:
            trials = []
            for e in tqdm(chosen, desc=f"{task} at {latency * 1000:.0f} ms"):
                episode = episodes[e]
                policy = RecordedChunks(env, episode["executed"])
                stream = RTGActionStream(RTGConfig(), "ee_abs")
                runner = AsyncRunner(TimedEnv(env), policy, stream, latency=latency)
                recorded = len(episode["executed"]) / cv.CONTROL_HZ
                result = runner.run_episode(seed=episode["seed"], max_seconds=recorded + replay.SETTLE_SECONDS)
                trials.append({"episode": e, "seed": episode["seed"], "success": result.success,
                               "sim_seconds": result.sim_seconds, "recorded_seconds": recorded})
            rows[f"{latency:g}"] = {"success": sum(t["success"] for t in trials), "trials": trials}
            print(f"{task}, latency {latency * 1000:.0f} ms: {sum(t['success'] for t in trials)}/{len(trials)} "
                  "demonstrations succeed replayed through the async runner and RTG")
    finally:
        env.close()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({"task": task, "root": str(args.root), "latency": rows}, indent=2))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
