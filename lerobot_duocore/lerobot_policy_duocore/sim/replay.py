"""`astribot-replay`: re-execute recorded actions from each episode's seed and check the demonstrations.

For every episode it rebuilds the initial state from `episode_seed`, executes in one representation
(the EE mode for `ee_*`, the joint mode for `joint`) what was executed (`executed_action`: the labels
unless the recorder perturbed them, re-expressed in that representation; datasets recorded before it
existed: the representation's labels), holds still for up to 2 s for an event under way at the end (a
toy in flight), and reports task success, per-joint-group tracking error (commanded servo target vs
measured position, every step), and a PNG like the paper's tracking figure: commanded vs actual for 6
joints, with the error.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from lerobot.datasets.lerobot_dataset import LeRobotDataset  # noqa: E402
from tqdm import tqdm  # noqa: E402

import astribot_gym  # noqa: E402, F401
from astribot_gym import conventions as cv  # noqa: E402
from astribot_gym import pose_math as pm  # noqa: E402
from astribot_gym.recording import ACTION_COLUMNS, EXECUTED  # noqa: E402
from astribot_gym.tasks import TASKS, get_task  # noqa: E402

#: Joint groups for tracking statistics: name -> indices into DOF_NAMES.
GROUPS = {
    "base": [0, 1, 2],
    "torso": [3, 4, 5, 6],
    "head": [7, 8],
    "arm_left": list(range(9, 16)),
    "arm_right": list(range(16, 23)),
}


def task_of(instruction: str) -> str:
    """The suite task whose instruction is `instruction`."""
    for name in TASKS:
        if get_task(name).instruction == instruction:
            return name
    raise ValueError(f"no task of the suite has the instruction {instruction!r}")


def load_episodes(repo_id: str, root: Path, representation: str) -> tuple[str, dict[int, dict]]:
    """(task name, episode index -> {seed, actions, executed}) from a dataset, without decoding any video:
    the representation's recorded actions and the executed ones (`executed_action`, None where the
    dataset predates it)."""
    dataset = LeRobotDataset(repo_id, root=root)
    column = ACTION_COLUMNS[representation]
    columns = ["episode_index", "frame_index", "episode_seed", "task_index", column]
    recorded = EXECUTED in dataset.meta.features
    table = dataset.hf_dataset.select_columns(columns + [EXECUTED] * recorded)
    table = table.with_format("numpy")[:]
    tasks = {task_of(t) for t in dataset.meta.tasks.index}
    if len(tasks) != 1:
        raise ValueError(f"{root} mixes tasks {sorted(tasks)}; replay needs one task per dataset")
    episodes: dict[int, dict] = {}
    for index in np.unique(table["episode_index"]):
        rows = np.flatnonzero(table["episode_index"] == index)
        rows = rows[np.argsort(table["frame_index"][rows])]
        episodes[int(index)] = {"seed": int(table["episode_seed"][rows[0]]),
                                "actions": np.stack(table[column][rows]),
                                "executed": np.stack(table[EXECUTED][rows]) if recorded else None}
    return tasks.pop(), episodes


#: After the recorded actions, the robot holds still this long (s) for an event already under way (a
#: thrown toy still in the air: the replay's timing differs from the recording's by float32 rounding).
SETTLE_SECONDS = 2.0


def executed_as(executed: np.ndarray, ee_targets: dict, representation: str) -> np.ndarray:
    """The `executed_action` column (`ee_delta_ego`) in an EE `representation`: its arm blocks
    integrated from the hand targets `ee_targets` (arm -> (position, rotation)) at the episode's reset."""
    actions = executed.astype(np.float64)
    for arm in cv.ARMS:
        block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
        actions[:, block] = pm.convert_actions(actions[:, block], ee_targets[arm], "ee_delta_ego",
                                               representation)
    return actions


def replay_episode(
    task: str, seed: int, actions: np.ndarray, representation: str, executed: np.ndarray | None = None,
) -> dict:
    """Execute `actions` (`representation`) from the initial state of `seed`, then hold still until the
    task ends (at most `SETTLE_SECONDS`); record commanded and measured joint positions, and the task's
    measures at the end. `executed` (the `executed_action` column, `ee_delta_ego`) replaces what the
    recorder perturbed: the base velocity of joint actions; in the EE modes the whole action, its arm
    blocks re-expressed from the reset targets."""
    mode = "joint" if representation == "joint" else "ee"
    kwargs = {} if mode == "joint" else {"action_representation": representation}
    env = gym.make(f"Astribot/{task}-v0", cameras=(), action_mode=mode, **kwargs)
    u = env.unwrapped
    env.reset(seed=seed)
    if executed is not None and mode == "joint":
        actions = actions.copy()
        actions[:, cv.JOINT_ACTION_SLICES["base"]] = executed[:, cv.EE_ACTION_SLICES["base"]]
    elif executed is not None:
        actions = executed_as(executed, u.controller.ee_targets, representation)
    commanded, measured = [], []
    info: dict = {}
    settle = round(SETTLE_SECONDS * cv.CONTROL_HZ)
    for k in range(len(actions) + settle):
        _, _, terminated, truncated, info = env.step(actions[k] if k < len(actions) else u.hold_action())
        if k < len(actions):
            commanded.append(u.robot.servo_targets(u.data)[:23].copy())
            measured.append(u.data.qpos[u.robot.qpos_adr].copy())
        if terminated or truncated:
            break
    env.close()
    return {"success": bool(info.get("is_success", False)), "subtasks": info.get("subtasks", {}),
            "measures": dict(info.get("measures", {})),
            "commanded": np.array(commanded), "measured": np.array(measured)}


def tracking_statistics(results: list[dict]) -> dict[str, dict[str, float]]:
    """RMS and max |commanded - measured| per joint group over all replayed steps (m for base x/y)."""
    error = np.concatenate([r["commanded"] - r["measured"] for r in results])
    return {g: {"rms": float(np.sqrt(np.mean(error[:, idx] ** 2))), "max": float(np.max(np.abs(error[:, idx])))}
            for g, idx in GROUPS.items()}


def plot_tracking(result: dict, path: Path, seed: int = 0) -> None:
    """Commanded vs actual position of 6 randomly chosen joints of one episode, with the error."""
    rng = np.random.default_rng(seed)
    joints = sorted(rng.choice(np.arange(3, 23), size=6, replace=False))
    t = np.arange(len(result["commanded"])) / cv.CONTROL_HZ
    fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
    for ax, j in zip(axes.ravel(), joints):
        ax.plot(t, result["commanded"][:, j], color="tab:blue", label="commanded")
        ax.plot(t, result["measured"][:, j], color="tab:red", label="actual", linewidth=1)
        ax.set_title(cv.DOF_NAMES[j])
        ax.set_ylabel("position (rad)")
        err = ax.twinx()
        err.plot(t, result["commanded"][:, j] - result["measured"][:, j], color="tab:green", linestyle=":",
                 label="error")
        err.set_ylabel("error (rad)", color="tab:green")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    handles = [axes[0, 0].lines[0], axes[0, 0].lines[1], plt.Line2D([], [], color="tab:green", linestyle=":")]
    fig.legend(handles, ["commanded", "actual", "error"], loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="astribot-replay", description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, required=True, help="dataset folder")
    parser.add_argument("--repo-id", default=None, help="dataset repo id (default: from the folder's name)")
    parser.add_argument("--representation", default="ee_delta_ego", choices=sorted(ACTION_COLUMNS))
    parser.add_argument("--episodes", type=int, nargs="*", default=None, help="episode indices (default: all)")
    parser.add_argument("--output", type=Path, default=None, help="JSON summary (default: <root>/replay.json)")
    parser.add_argument("--plot", type=Path, default=None, help="tracking PNG (default: <root>/replay_tracking.png)")
    args = parser.parse_args(argv)
    if not (args.root / "meta" / "info.json").exists():
        parser.error(f"{args.root} is not a LeRobot dataset (no meta/info.json)")
    args.repo_id = args.repo_id or f"astribot/{args.root.name}"
    args.output = args.output or args.root / "replay.json"
    args.plot = args.plot or args.root / "replay_tracking.png"
    return args


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    task, episodes = load_episodes(args.repo_id, args.root, args.representation)
    selected = args.episodes if args.episodes else sorted(episodes)
    unknown = sorted(set(selected) - set(episodes))
    if unknown:
        raise SystemExit(f"astribot-replay: episodes {unknown} are not in {args.root}")
    results = [replay_episode(task, episodes[i]["seed"], episodes[i]["actions"], args.representation,
                              episodes[i]["executed"])
               for i in tqdm(selected, desc=f"astribot-replay {task}", unit="episode")]
    successes = sum(r["success"] for r in results)
    stats = tracking_statistics(results)
    plot_tracking(results[0], args.plot)
    summary = {
        "task": task, "representation": args.representation, "episodes": len(results), "successes": successes,
        "success_rate": successes / len(results), "tracking_error_rad": stats,
        "failed_episodes": [i for i, r in zip(selected, results) if not r["success"]],
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(summary, indent=2) + "\n")
    print(f"{task}: replay success {successes}/{len(results)} ({args.representation})")
    for group, s in stats.items():
        print(f"  {group:<10} tracking error rms {s['rms']:.4f}  max {s['max']:.4f}")
    print(f"wrote {args.output} and {args.plot}")


if __name__ == "__main__":
    main()
