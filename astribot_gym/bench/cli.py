"""`astribot-bench`: the paper's success-rate table from your own runs.

For every registered task (or `--tasks`), N trials (default: the paper's count) on evaluation seeds
disjoint from every collection seed (`astribot_gym.bench.seeds`). Each episode ends at its first
subtask failure; each subtask is reported as k / the trials that reached it, beside the paper's
numbers. With no arguments the scripted experts are evaluated; `--policy.path` evaluates a LeRobot
checkpoint through the DuoCore plugin's 250 Hz deployment loop (`--execution`, `--latency`).

The record (`DIR/trials.jsonl`) is written as trials finish: rerun the same command to continue a
killed run. Writes DIR/results.json (every episode, the table, software versions), DIR/results.md
(the table beside the paper's) and, with `--videos K`, DIR/videos/<task>_<seed>.mp4.

    astribot-bench [--tasks ThrowToy] [--trials 20] [--seed-offset 0] [--workers 2]
                   [--policy.path outputs/train/.../pretrained_model --execution rtg --latency 0.05]
                   [--videos 2] [--out outputs/bench/experts] [--ray auto]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import math
import os
import platform
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from tqdm import tqdm

from astribot_gym.bench.backends import ProcessBackend, RayBackend
from astribot_gym.bench.outcome import EpisodeOutcome
from astribot_gym.bench.record import TrialRecord
from astribot_gym.bench.seeds import EVALUATION_SEED_START, evaluation_seeds
from astribot_gym.bench.table import format_markdown, format_measures, format_table, summarize
from astribot_gym.bench.trial import EXECUTIONS, AgentSpec, run_trial
from astribot_gym.tasks import TASKS, get_task

PACKAGES = ("astribot-gym", "mujoco", "mink", "gymnasium", "numpy", "qpsolvers", "lerobot_policy_duocore",
            "lerobot", "torch", "ray")


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="astribot-bench", description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n".join(__doc__.splitlines()[2:]))
    parser.add_argument("--tasks", nargs="+", default=sorted(TASKS), metavar="TASK",
                        help=f"tasks to evaluate (default: all registered: {', '.join(sorted(TASKS))})")
    parser.add_argument("--trials", type=int, default=None, help="trials per task (default: the paper's count)")
    parser.add_argument("--seed-offset", type=int, default=0,
                        help=f"trial i runs on seed {EVALUATION_SEED_START} + offset + i; a new offset, fresh seeds")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="worker processes (default: one per core)")
    parser.add_argument("--policy.path", dest="policy_path", type=Path, default=None,
                        help="a LeRobot pretrained_model folder (default: the tasks' scripted experts)")
    parser.add_argument("--policy.device", dest="device", default="cpu", help="torch device of the policy")
    parser.add_argument("--execution", default="rtg", choices=sorted(EXECUTIONS),
                        help="how a policy's action chunks are executed (default: RTG)")
    parser.add_argument("--latency", type=float, default=None,
                        help="inject this policy latency in seconds (default: the measured inference time)")
    parser.add_argument("--videos", type=int, default=0, metavar="K", help="save MP4s of the first K trials per task")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: outputs/bench/<agent>)")
    parser.add_argument("--ray", default=None, metavar="ADDRESS",
                        help="run trials as Ray tasks on this cluster ('auto', 'ray://host:10001', or 'local')")
    args = parser.parse_args(argv)
    args.command = " ".join(["astribot-bench", *(sys.argv[1:] if argv is None else argv)])
    unknown = [t for t in args.tasks if t not in TASKS]
    if unknown:
        parser.error(f"unknown task(s) {unknown}; registered: {sorted(TASKS)}")
    if args.trials is not None and args.trials < 1:
        parser.error("--trials must be at least 1")
    if args.seed_offset < 0:
        parser.error("--seed-offset must be >= 0")
    if args.workers < 1:
        parser.error("--workers must be at least 1")
    if args.videos < 0:
        parser.error("--videos must be >= 0")
    if args.latency is not None and not (math.isfinite(args.latency) and args.latency >= 0):
        parser.error("--latency must be a number of seconds >= 0")
    if args.policy_path is None and (args.latency is not None or args.execution != "rtg"):
        parser.error("--execution and --latency apply to a policy (--policy.path)")
    if args.policy_path is not None and not (args.policy_path / "config.json").is_file():
        parser.error(f"--policy.path {args.policy_path} is not a LeRobot pretrained_model folder (no config.json)")
    return args


def checkpoint_demos(path: Path) -> int | None:
    """The number of episodes the checkpoint was trained on: its `dataset.episodes`, else all of its
    dataset's, if that dataset is here."""
    try:
        dataset = json.loads((path / "train_config.json").read_text())["dataset"]
        if dataset.get("episodes"):
            return len(dataset["episodes"])
        root = Path(dataset["root"]) if dataset.get("root") else None
        info = json.loads((root / "meta" / "info.json").read_text()) if root else None
        return int(info["total_episodes"]) if info else None
    except (OSError, KeyError, TypeError, ValueError):
        return None


def software_versions() -> dict[str, str]:
    versions = {"python": platform.python_version(), "platform": platform.platform()}
    for package in PACKAGES:
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            pass
    return versions


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Run the missing trials, then write and print the table; returns the results payload."""
    agent = AgentSpec(None if args.policy_path is None else str(args.policy_path), args.execution, args.latency,
                      args.device)
    out = args.out or Path("outputs/bench") / agent.name
    record = TrialRecord(out / "trials.jsonl", agent.key())
    plan = {task: evaluation_seeds(args.trials or get_task(task).protocol.trials, args.seed_offset)
            for task in args.tasks}
    jobs = []
    for task, seeds in plan.items():
        for i, seed in enumerate(seeds):
            video = out / "videos" / f"{task}_{seed}.mp4" if i < args.videos else None
            if (task, seed) in record.finished and (video is None or video.exists()):
                continue
            jobs.append((agent, task, seed, None if video is None else str(video)))
    backend = RayBackend(args.ray) if args.ray else ProcessBackend(args.workers)
    total = sum(len(s) for s in plan.values())
    print(f"astribot-bench: {agent.name}, {total} trials ({total - len(jobs)} already recorded in "
          f"{record.path}), {backend.describe()}", flush=True)
    start = time.perf_counter()
    if jobs:
        tally: dict[str, list[int]] = defaultdict(lambda: [0, 0])
        progress = tqdm(total=len(jobs), desc="astribot-bench", unit="trial", file=sys.stdout)
        try:
            for (_, task, _, _), result in backend.run(run_trial, jobs):
                outcome = EpisodeOutcome.from_json(result)
                record.add(outcome)
                tally[task][0] += outcome.success
                tally[task][1] += 1
                progress.set_postfix_str(", ".join(f"{t} {k}/{n}" for t, (k, n) in tally.items()))
                progress.update(1)
        except KeyboardInterrupt:
            progress.close()
            print(f"interrupted: {len(record.finished)} trials are recorded in {record.path}; "
                  "rerun the same command to continue")
            raise
        progress.close()
    demos = checkpoint_demos(args.policy_path) if args.policy_path is not None else None
    outcomes = {task: [record.finished[(task, seed)] for seed in seeds] for task, seeds in plan.items()}
    policy = args.policy_path is not None
    summaries = [summarize(task, outcomes[task], demos, policy) for task in args.tasks]
    payload = {
        "agent": {"name": agent.name, **{k: v for k, v in vars(agent).items()}},
        "command": args.command, "seed_offset": args.seed_offset, "seeds": plan, "backend": backend.describe(),
        "wall_seconds_this_run": round(time.perf_counter() - start, 1),
        "date": time.strftime("%Y-%m-%d"), "versions": software_versions(),
        "tasks": summaries,
        "episodes": [o.to_json() for task in args.tasks for o in outcomes[task]],
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps(payload, indent=2) + "\n")
    measures = format_measures(summaries)
    markdown = format_markdown(summaries)
    if measures:
        markdown += "\n\n" + "\n".join(f"- {line}" for line in measures)
    (out / "results.md").write_text(
        f"# astribot-bench: {agent.name}\n\n{payload['date']}, `{args.command}`; seeds {EVALUATION_SEED_START} + {args.seed_offset} + i. Paper: DuoCore-WB on the real S1.\n\n"
        + markdown + "\n")
    print(format_table(summaries))
    for line in measures:
        print(f"  {line}")
    for s in summaries:
        for reason, count in s["failure_reasons"].items():
            print(f"  {s['task']} failures: {count} x {reason}")
    print(f"wrote {out / 'results.json'} and {out / 'results.md'}")
    return payload


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    try:
        run(args)
    except KeyboardInterrupt:
        sys.exit(130)


if __name__ == "__main__":
    main()
