"""The execution path's ceiling: demonstrations replayed as chunks through the async runner and RTG.

A trained policy runs through `AsyncRunner`: chunks of 32 absolute targets observed at t, arriving a
latency later, blended by RTG at 250 Hz. This serves each demonstration's executed actions
(`executed_action`, as `astribot-replay` executes them) the same way (`sim/recorded_chunks.py`): the
chunk observed at sim time t holds frames k = round(t * fps) to k + 31 of the recording, so a
policy that reproduced its demonstrations exactly would score this. A failure here is the execution
path's (timing, RTG's limits, the 250 Hz IK), not the learning's. Writes
benchmarks/results/runner_replay.json.

    python benchmarks/runner_replay.py --root outputs/pipeline/StoreCatFood/dataset_64px_state
        [--episodes 10] [--latency 0.1 0.3]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tqdm import tqdm

from astribot_gym import conventions as cv
from lerobot_policy_duocore.execution.action_stream import RTGActionStream
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.sim import replay
from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env
from lerobot_policy_duocore.sim.recorded_chunks import RecordedChunks, TimedEnv

RESULTS = Path(__file__).resolve().parent / "results"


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
                result = runner.run_episode(seed=episode["seed"],
                                            max_seconds=recorded + replay.SETTLE_SECONDS)
                trials.append({"episode": e, "seed": episode["seed"], "success": result.success,
                               "sim_seconds": result.sim_seconds, "recorded_seconds": recorded})
            success = sum(t["success"] for t in trials)
            rows[f"{latency:g}"] = {"success": success, "trials": trials}
            print(f"{task}, latency {latency * 1000:.0f} ms: {success}/{len(trials)} demonstrations "
                  "succeed replayed through the async runner and RTG")
    finally:
        env.close()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({"task": task, "root": str(args.root), "latency": rows}, indent=2))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
