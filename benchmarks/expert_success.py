"""Scripted-expert success on the suite's tasks over many collection seeds, in the paper's table format.

For each task, runs the task's scripted expert on seeds 0..N-1 (the demonstrations' seed range, so it
measures what `astribot-collect` will keep; `astribot-bench` evaluates on the disjoint evaluation
seeds) through the same trial runner and table as `astribot-bench`, and adds how many episodes never
tipped the robot (a tip fails the episode) with the largest wheel lift. Writes JSON: one entry per
task, each with its episode count and the wall time of the run that measured it; a run on some tasks
(`--tasks`) updates theirs in an existing file and keeps the others'.

    python benchmarks/expert_success.py [--tasks StoreCatFood ThrowToy] [--episodes 100] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from astribot_gym.bench.backends import ProcessBackend
from astribot_gym.bench.outcome import EpisodeOutcome
from astribot_gym.bench.table import format_table, summarize
from astribot_gym.bench.trial import AgentSpec, run_trial
from astribot_gym.tasks import TASKS, get_task


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", nargs="+", default=sorted(TASKS))
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/expert_success.json"))
    args = parser.parse_args()
    for task in args.tasks:
        get_task(task)  # fail early on an unknown name

    start = time.perf_counter()
    jobs = [(AgentSpec(), task, seed) for task in args.tasks for seed in range(args.episodes)]
    outcomes: dict[str, list[EpisodeOutcome]] = {task: [] for task in args.tasks}
    for (_, task, _), result in ProcessBackend(args.workers).run(run_trial, jobs):
        outcomes[task].append(EpisodeOutcome.from_json(result))
    results = {}
    for task, episodes in outcomes.items():
        summary = summarize(task, episodes, demos=None)
        summary["tip_free"] = {"k": sum(not e.tipped for e in episodes), "n": len(episodes)}
        summary["tipped_seeds"] = sorted(e.seed for e in episodes if e.tipped)
        summary["max_wheel_lift_m"] = max(e.max_wheel_lift for e in episodes)
        results[task] = summary
    print(format_table(list(results.values())))
    for task, r in results.items():
        print(f"{task}: never tipped {r['tip_free']['k']}/{r['tip_free']['n']} (largest wheel lift "
              f"{100 * r['max_wheel_lift_m']:.1f} cm); failures: {r['failure_reasons'] or 'none'}")
    seconds = round(time.perf_counter() - start, 1)
    for r in results.values():
        r.update(episodes=args.episodes, run_seconds=seconds, run_tasks=args.tasks, workers=args.workers)
    payload = {"tasks": {}}
    if args.output.exists():
        payload = json.loads(args.output.read_text())
        payload = {"tasks": payload.get("tasks", {})}
    payload["tasks"].update(results)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(payload, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
