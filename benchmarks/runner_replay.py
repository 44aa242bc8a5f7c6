"""The execution path's ceiling: demonstrations replayed as chunks through the async runner and RTG.

A trained policy runs through `AsyncRunner`: chunks of 32 absolute targets observed at t, arriving a
latency later, blended by RTG at 250 Hz. This serves each demonstration's executed actions
(`executed_action`, as `astribot-replay` executes them) the same way (`sim/recorded_chunks.py`): the
chunk observed at sim time t holds frames k = round(t * fps) to k + 31 of the recording, so a
policy that reproduced its demonstrations exactly would score this. A failure here is the execution
path's (timing, RTG's limits, the 250 Hz IK), not the learning's. The task's measures (ThrowToy's
`landing_distance`) are reported beside those of the same actions stepped directly by the env at
20 Hz (`astribot-replay`'s path), so that what the execution path costs a dynamic motion shows.
`--inference-hz 1.25` observes as the CPU presets do (a new chunk every 16 steps); `--smoothing` and
`--ee-speed` set RTG's S1 weight and its hands' speed limit (m/s per axis). Writes
benchmarks/results/runner_replay.json (one entry per dataset and setting).

    python benchmarks/runner_replay.py --root outputs/pipeline/StoreCatFood/dataset_64px_state
        [--episodes 10] [--latency 0.1 0.3] [--inference-hz 1.25] [--smoothing 0.2] [--ee-speed 10]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from results_file import merge_entry
from tqdm import tqdm

from astribot_gym import conventions as cv
from lerobot_policy_duocore.execution.action_stream import RTGActionStream
from lerobot_policy_duocore.rtg.action_space import EE_POSITION_SPEED, default_velocity_limits
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.sim import replay
from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env
from lerobot_policy_duocore.sim.recorded_chunks import RecordedChunks, TimedEnv

RESULTS = Path(__file__).resolve().parent / "results"


def median_measures(trials: list[dict], key: str) -> dict[str, float | None]:
    """Each measure's median over the trials where it is defined (None where it never is)."""
    names = sorted({name for t in trials for name in t[key]})
    values = {name: [t[key][name] for t in trials if t[key].get(name) is not None] for name in names}
    return {name: float(np.median(v)) if v else None for name, v in values.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, required=True,
                        help="a LeRobotDataset recorded by astribot-collect")
    parser.add_argument("--repo-id", default="astribot/demos")
    parser.add_argument("--episodes", type=int, default=10, help="the first N episodes")
    parser.add_argument("--latency", type=float, nargs="+", default=[0.1, 0.3], help="injected latencies (s)")
    parser.add_argument("--inference-hz", type=float, default=cv.CONTROL_HZ,
                        help="observations per second (default: the paper's 20 Hz)")
    parser.add_argument("--smoothing", type=float, default=RTGConfig.smoothing, help="RTG's S1 weight")
    parser.add_argument("--ee-speed", type=float, default=EE_POSITION_SPEED,
                        help="RTG's limit on each hand position axis (m/s)")
    parser.add_argument("--output", type=Path, default=RESULTS / "runner_replay.json")
    args = parser.parse_args()
    if not (args.inference_hz > 0 and args.ee_speed > 0 and args.smoothing >= 0):
        parser.error("--inference-hz and --ee-speed must be positive, --smoothing >= 0")
    task, episodes = replay.load_episodes(args.repo_id, args.root, "ee_abs")
    chosen = sorted(episodes)[: args.episodes]
    if any(episodes[e]["executed"] is None for e in chosen):
        raise SystemExit(f"{args.root} predates the executed_action column; "
                         "re-record it with astribot-collect")
    limits = default_velocity_limits("ee_abs", ee_position_speed=args.ee_speed)
    direct = [replay.replay_episode(task, episodes[e]["seed"], episodes[e]["actions"], "ee_abs",
                                    executed=episodes[e]["executed"])["measures"]
              for e in tqdm(chosen, desc=f"{task} stepped directly")]
    env = make_runner_env(task, "ee_abs", (), 0)
    rows = {}
    try:
        for latency in args.latency:
            trials = []
            for e, direct_measures in zip(tqdm(chosen, desc=f"{task} at {latency * 1000:.0f} ms"), direct):
                episode = episodes[e]
                policy = RecordedChunks(env, episode["executed"])
                stream = RTGActionStream(RTGConfig(smoothing=args.smoothing), "ee_abs", limits)
                runner = AsyncRunner(TimedEnv(env), policy, stream, latency=latency, inference_hz=args.inference_hz)
                recorded = len(episode["executed"]) / cv.CONTROL_HZ
                result = runner.run_episode(seed=episode["seed"],
                                            max_seconds=recorded + replay.SETTLE_SECONDS)
                trials.append({"episode": e, "seed": episode["seed"], "success": result.success,
                               "sim_seconds": result.sim_seconds, "recorded_seconds": recorded,
                               "measures": dict(result.info.get("measures", {})), "direct_measures": direct_measures})
            success = sum(t["success"] for t in trials)
            rows[f"{latency:g}"] = {"success": success, "trials": trials,
                                    "median_measures": median_measures(trials, "measures"),
                                    "median_direct_measures": median_measures(trials, "direct_measures")}
            print(f"{task}, latency {latency * 1000:.0f} ms: {success}/{len(trials)} demonstrations "
                  "succeed replayed through the async runner and RTG")
            for name, value in rows[f"{latency:g}"]["median_measures"].items():
                print(f"  {name}: median {value} through RTG, "
                      f"{rows[f'{latency:g}']['median_direct_measures'][name]} stepped directly")
    finally:
        env.close()
    key = f"{args.root} at {args.inference_hz:g} Hz, smoothing {args.smoothing:g}, hands {args.ee_speed:g} m/s"
    merge_entry(args.output, key, {"task": task, "root": str(args.root), "inference_hz": args.inference_hz,
                                   "smoothing": args.smoothing, "ee_speed": args.ee_speed, "latency": rows})
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
