"""A policy's closed-loop rollout on a demonstration's seed beside the demonstration itself, every 50 ms.

Both run through the async runner and RTG at `--latency`: the checkpoint, and the demonstration's
executed actions served as chunks (`RecordedChunks`, as `benchmarks/runner_replay.py` replays them).
At each 50 ms evaluation it logs the task body's (`--body`) height, how many finger pads of each hand
touch it, each gripper's closure, the distance between the two hands and how far each hand is from
where the demonstration's was at that time; for the policy also each chunk's first hand targets against
the hands observed when it was asked (a policy whose first target does not start at its hands replays
another phase of the task). Prints both every `--every` seconds and the outcome with its reason; writes
the log (`--output`, JSON) and a figure of it (the same name, .png).

    python benchmarks/rollout_vs_demo.py --policy.path <checkpoint> \
        --dataset outputs/pipeline/StoreCatFood/dataset_64px_state --episode 2 --body cat_food
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

from astribot_gym import conventions as cv  # noqa: E402
from lerobot_policy_duocore.execution.action_stream import RTGActionStream  # noqa: E402
from lerobot_policy_duocore.execution.chunk_policy import ChunkPolicy, LeRobotChunkPolicy  # noqa: E402
from lerobot_policy_duocore.rtg.config import RTGConfig  # noqa: E402
from lerobot_policy_duocore.sim import replay  # noqa: E402
from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env  # noqa: E402
from lerobot_policy_duocore.sim.recorded_chunks import RecordedChunks, TimedEnv  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results" / "rollout_vs_demo.json"


class FirstTargets:
    """A chunk policy that also logs, per chunk, the sim time it was asked at, its first hand targets and
    the hands' observed positions then (base frame, from the env's controller state)."""

    def __init__(self, policy: ChunkPolicy, env: Any):
        self.policy, self.env, self.log = policy, env, []
        self.representation = policy.representation

    def reset(self, seed: int | None = None) -> None:
        self.policy.reset(seed)
        self.log = []

    def __call__(self, observation: dict) -> np.ndarray:
        chunk = np.asarray(self.policy(observation))
        state = observation["agent_pos"].reshape(-1)
        entry = {"t": round(float(self.env.data.time), 3)}
        for arm in cv.ARMS:
            entry[f"target_{arm}"] = chunk[0, cv.EE_ACTION_SLICES[f"ee_{arm}"]][:3].round(4).tolist()
            entry[f"observed_{arm}"] = state[cv.STATE_SLICES[f"ee_{arm}"]][:3].round(4).tolist()
        self.log.append(entry)
        return chunk


def rollout(env: Any, policy: ChunkPolicy, stream: RTGActionStream, seed: int, seconds: float,
            body: str, latency: float) -> dict:
    """Run one episode and log the body and the hands at every 50 ms evaluation."""
    ctx, rows = env.ctx, []

    def log(info: dict) -> None:
        hands = {arm: ctx.ee_position(arm) for arm in cv.ARMS}
        rows.append({"t": round(float(env.data.time), 3), "height": round(float(ctx.position(body)[2]), 4),
                     **{f"pads_{arm}": ctx.pads_touching(body, arm) for arm in cv.ARMS},
                     "closure": env.robot.gripper_closure(env.data).round(4).tolist(),
                     "hands": {arm: p.round(4).tolist() for arm, p in hands.items()},
                     "hand_distance": round(float(np.linalg.norm(hands["left"] - hands["right"])), 5)})

    result = AsyncRunner(env, policy, stream, latency=latency).run_episode(seed, seconds, on_evaluate=log)
    return {"success": result.success, "failure": result.failure, "sim_seconds": result.sim_seconds,
            "rows": rows}


def first_grip(rows: list[dict]) -> float | None:
    """The first time both hands hold the body between both pads."""
    return next((r["t"] for r in rows if all(r[f"pads_{arm}"] == 2 for arm in cv.ARMS)), None)


def plot(log: dict, path: Path, body: str) -> None:
    demo, run = log["demonstration"]["rows"], log["policy"]["rows"]
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for rows, name, style in ((demo, "demonstration", "--"), (run, "policy", "-")):
        t = [r["t"] for r in rows]
        axes[0].plot(t, [r["height"] for r in rows], style, label=name)
        for arm in cv.ARMS:
            axes[1].plot(t, [r[f"pads_{arm}"] for r in rows], style, label=f"{name}, {arm}")
        axes[2].plot(t, [r["hand_distance"] for r in rows], style, label=name)
    chunks = log["policy"]["chunks"]
    for arm in cv.ARMS:
        lead = [c[f"target_{arm}"][2] - c[f"observed_{arm}"][2] for c in chunks]
        axes[3].plot([c["t"] for c in chunks], lead, label=arm)
    axes[0].set_ylabel(f"{body} height (m)")
    axes[1].set_ylabel("pads touching")
    axes[2].set_ylabel("hands' distance (m)")
    axes[3].set_ylabel("first target z - hand z (m)")
    axes[3].set_xlabel("sim time (s)")
    for ax in axes:
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy.path", dest="policy_path", type=Path, required=True)
    parser.add_argument("--dataset", type=Path, required=True,
                        help="a LeRobotDataset recorded by astribot-collect")
    parser.add_argument("--episode", type=int, default=0)
    parser.add_argument("--body", required=True, help="the task body to follow, e.g. cat_food")
    parser.add_argument("--latency", type=float, default=0.1, help="injected inference latency (s)")
    parser.add_argument("--every", type=float, default=0.5, help="print every this many seconds")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()
    if not args.latency >= 0 or not args.every > 0:
        parser.error("--latency must be >= 0 and --every positive")

    task, episodes = replay.load_episodes("astribot/demos", args.dataset, "ee_abs")
    if args.episode not in episodes:
        raise SystemExit(f"{args.dataset} has no episode {args.episode} (it has {len(episodes)})")
    episode = episodes[args.episode]
    if episode["executed"] is None:
        raise SystemExit(f"{args.dataset} predates the executed_action column; "
                         "re-record it with astribot-collect")
    torch.set_num_threads(1)
    policy = LeRobotChunkPolicy.from_pretrained(args.policy_path, device="cpu")
    if policy.representation != "ee_abs":
        raise SystemExit(f"the policy predicts {policy.representation}; this compares ee_abs hand targets")
    env = make_runner_env(task, "ee_abs", policy.cameras, policy.image_size, policy.environment_state)
    policy.task = env.task_description
    try:
        if args.body not in [env.model.body(i).name for i in range(env.model.nbody)]:
            raise SystemExit(f"{task} has no body {args.body!r}")
        seconds = len(episode["executed"]) / cv.CONTROL_HZ + replay.SETTLE_SECONDS
        recorded = RecordedChunks(env, episode["executed"])
        log = {"task": task, "episode": args.episode, "seed": episode["seed"], "latency": args.latency,
               "body": args.body, "policy_path": str(args.policy_path)}
        log["demonstration"] = rollout(TimedEnv(env), recorded, RTGActionStream(RTGConfig(), "ee_abs"),
                                       episode["seed"], seconds, args.body, args.latency)
        logged = FirstTargets(policy, env)
        log["policy"] = rollout(env, logged, policy.rtg_stream(), episode["seed"], seconds, args.body,
                                args.latency)
        log["policy"]["chunks"] = logged.log
    finally:
        env.close()

    demo, run = log["demonstration"]["rows"], log["policy"]["rows"]
    print(f"{task} episode {args.episode} (seed {episode['seed']}), latency {args.latency * 1e3:.0f} ms; "
          f"{args.body} height (m), pads left/right, hands' distance (m), each hand from the "
          "demonstration's (cm)")
    print(f"{'t (s)':>6}  {'demonstration':<24} {'policy':<24} from demo")
    stride = max(1, round(args.every * cv.CONTROL_HZ))
    for i in range(0, len(run), stride):
        r = run[i]
        d = demo[min(i, len(demo) - 1)]
        apart = [np.linalg.norm(np.subtract(r["hands"][a], d["hands"][a])) * 100 for a in cv.ARMS]
        cells = [f"{x['height']:.3f} {x['pads_left']}/{x['pads_right']} {x['hand_distance']:.4f}"
                 for x in (d, r)]
        print(f"{r['t']:6.2f}  {cells[0]:<24} {cells[1]:<24} {apart[0]:5.1f} {apart[1]:5.1f}")
    for name in ("demonstration", "policy"):
        part = log[name]
        outcome = "success" if part["success"] else f"failure ({part['failure']})"
        grip = first_grip(part["rows"])
        print(f"{name}: {outcome} at {part['sim_seconds']:.1f} s; both hands first grip "
              + ("never" if grip is None else f"at {grip:.2f} s"))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(log) + "\n")
    plot(log, args.output.with_suffix(".png"), args.body)
    print(f"wrote {args.output} and {args.output.with_suffix('.png')}")


if __name__ == "__main__":
    main()
