"""Whole-body IK solve time with every task and limit, per QP solver.

Runs the EE action mode on a seeded stream of random (often unreachable) hand targets and random
torso / head / base commands, and times every `WholeBodyIK.solve` call (frame tasks, posture, damping;
joint range, velocity, acceleration, self-collision, floor and COM limits). Prints median and p99 per
solver and writes JSON.

    python benchmarks/ik_speed.py [--steps 300] [--solvers daqp clarabel] [--output benchmarks/results/ik_speed.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pinocchio as pin
import qpsolvers

import astribot_gym  # noqa: F401
from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.wbc import WholeBodyIKConfig

#: Goals: a 250 Hz IK on < 15 % of a core (median), and no solve above 1 ms but rare outliers (p99).
GOAL_MEDIAN_MS = 0.5
GOAL_P99_MS = 1.0


def random_action(controller, data, rng: np.random.Generator) -> np.ndarray:
    a = controller.hold_action(data)
    low, high, at = controller.action_space.low, controller.action_space.high, cv.EE_ACTION_SLICES
    a[at["base"]] = rng.uniform(-0.3, 0.3, 3)
    a[at["torso"]] = rng.uniform(low[at["torso"]], high[at["torso"]])
    for arm in cv.ARMS:
        position = rng.uniform([-0.2, -0.9, -0.2], [1.1, 0.9, 1.8])
        a[at[f"ee_{arm}"]] = pm.pose_to_vector(position, pin.exp3(rng.normal(size=3)))
    a[at["head"]] = rng.uniform(low[at["head"]], high[at["head"]])
    a[at["gripper"]] = rng.uniform(low[at["gripper"]], high[at["gripper"]])
    return a


def time_solver(solver: str, steps: int, hold_steps: int, seed: int) -> np.ndarray:
    env = gym.make(
        "Astribot/S1Empty-v0", cameras=(), action_mode="ee", action_representation="ee_abs",
        ik_config=WholeBodyIKConfig(solver=solver),
    )
    env.reset(seed=seed)
    u = env.unwrapped
    ik = u.controller.ik
    solve, times = ik.solve, []

    def timed(*args, **kwargs):
        start = time.perf_counter()
        out = solve(*args, **kwargs)
        times.append(time.perf_counter() - start)
        return out

    ik.solve = timed
    rng = np.random.default_rng(seed)
    action = u.controller.hold_action(u.data)
    for step in range(steps):
        if step % hold_steps == 0:
            action = random_action(u.controller, u.data, rng)
        env.step(action)
    env.close()
    return np.array(times[5:])  # skip the first step's warm-up


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300, help="env steps (5 solves each)")
    parser.add_argument("--hold", type=int, default=4, help="env steps each random target is held")
    parser.add_argument("--solvers", nargs="+", default=["daqp", "clarabel"])
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/ik_speed.json"))
    args = parser.parse_args()
    missing = [s for s in args.solvers if s not in qpsolvers.available_solvers]
    if missing:
        parser.error(f"solvers not installed: {missing}; available: {qpsolvers.available_solvers}")

    results = {}
    for solver in args.solvers:
        ms = 1e3 * time_solver(solver, args.steps, args.hold, seed=0)
        results[solver] = {"median_ms": float(np.median(ms)), "p99_ms": float(np.percentile(ms, 99)),
                           "mean_ms": float(ms.mean()), "solves": int(len(ms))}
    print(f"{'solver':<10} {'median ms':>10} {'p99 ms':>8}   goal: median <= {GOAL_MEDIAN_MS} ms, p99 <= {GOAL_P99_MS} ms")
    for solver, r in results.items():
        print(f"{solver:<10} {r['median_ms']:>10.3f} {r['p99_ms']:>8.3f}")
    payload = {"solvers": results, "goal_median_ms": GOAL_MEDIAN_MS, "goal_p99_ms": GOAL_P99_MS,
               "setup": {"steps": args.steps, "hold": args.hold, "cpu": platform.processor() or platform.machine()}}
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(payload, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
