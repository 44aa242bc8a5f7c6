"""Scripted-expert success on the suite's tasks, in the paper's table format.

For each task, runs the task's scripted expert on seeds 0..N-1 through the env's public EE action space
(no cameras rendered) and prints, like the paper's Table: overall successes and, per subtask, k/n where
n counts the trials that reached the subtask (an episode ends at its first subtask failure), and how
many episodes never tipped the robot (`TipMonitor`; a tip fails the episode) with the largest wheel lift. Writes JSON. Episodes run in parallel
worker processes.

    python benchmarks/expert_success.py [--tasks StoreCatFood ThrowToy] [--episodes 100] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import gymnasium as gym

import astribot_gym  # noqa: F401
from astribot_gym.tasks import TASKS, get_task


def run_episode(task: str, seed: int) -> dict:
    env = gym.make(f"Astribot/{task}-v0", cameras=())
    obs, info = env.reset(seed=seed)
    expert = env.unwrapped.task.expert()
    expert.reset(env, seed=seed)
    steps, lift = 0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(expert.act(obs))
        steps += 1
        lift = max(lift, info["wheel_lift"])
        if terminated or truncated:
            break
    env.close()
    return {"seed": seed, "subtasks": info["subtasks"], "is_success": bool(info["is_success"]), "steps": steps,
            "tipped": bool(info["tipped"]), "max_wheel_lift": lift}


def table(task: str, episodes: list[dict]) -> dict:
    names = [s.name for s in get_task(task).subtasks]
    rows = {}
    for name in names:
        reached = [e for e in episodes if e["subtasks"][name] != "pending"]
        rows[name] = {"k": sum(e["subtasks"][name] == "success" for e in reached), "n": len(reached)}
    return {"overall": {"k": sum(e["is_success"] for e in episodes), "n": len(episodes)}, "subtasks": rows,
            "failed_seeds": [e["seed"] for e in episodes if not e["is_success"]],
            "tip_free": {"k": sum(not e["tipped"] for e in episodes), "n": len(episodes)},
            "tipped_seeds": [e["seed"] for e in episodes if e["tipped"]],
            "max_wheel_lift_m": max(e["max_wheel_lift"] for e in episodes)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", nargs="+", default=sorted(TASKS))
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/expert_success.json"))
    args = parser.parse_args()
    for task in args.tasks:
        get_task(task)  # fail early on an unknown name

    results = {}
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        for task in args.tasks:
            episodes = list(pool.map(run_episode, [task] * args.episodes, range(args.episodes)))
            results[task] = table(task, episodes)
    print(f"{'task':<14} {'demos':>5} {'overall':>9} {'tip-free':>9}  subtasks")
    for task, r in results.items():
        subtasks = ", ".join(f"{name} {v['k']}/{v['n']}" for name, v in r["subtasks"].items())
        demos = get_task(task).protocol.demos
        tip_free = f"{r['tip_free']['k']}/{r['tip_free']['n']}"
        print(f"{task:<14} {demos:>5} {r['overall']['k']:>4}/{r['overall']['n']:<4} {tip_free:>9}  {subtasks}"
              f"  (largest wheel lift {100 * r['max_wheel_lift_m']:.1f} cm)")
    payload = {"episodes": args.episodes, "seconds": round(time.perf_counter() - start, 1), "tasks": results}
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(payload, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
