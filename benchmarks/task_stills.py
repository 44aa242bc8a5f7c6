"""Still images of each task for the README: the scene at reset and the moment each subtask succeeds.

Runs each task's scripted expert on one seed with the env's `follow` camera and writes one strip per
task, `docs/tasks/<Task>.png` (the reset, then a frame per subtask, labelled).

    python benchmarks/task_stills.py [--tasks OrganizeShoes] [--seed 0] [--size 240 320]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
from PIL import Image, ImageDraw

import astribot_gym
from astribot_gym.tasks import TASKS, get_task


def stills(task: str, seed: int, size: tuple[int, int]) -> list[tuple[str, np.ndarray]]:
    """(label, frame) at reset and at each subtask's first success."""
    env = gym.make(f"Astribot/{task}-v0", cameras=(), render_mode="rgb_array", render_size=size)
    obs, info = env.reset(seed=seed)
    expert = env.unwrapped.task.expert()
    expert.reset(env, seed=seed)
    frames = [("start", env.render())]
    done = set()
    while True:
        obs, _, terminated, truncated, info = env.step(expert.act(obs))
        for name, status in info["subtasks"].items():
            if status == "success" and name not in done:
                done.add(name)
                frames.append((name, env.render()))
        if terminated or truncated:
            break
    env.close()
    return frames


def strip(frames: list[tuple[str, np.ndarray]]) -> Image.Image:
    """The frames side by side, each labelled at its top left."""
    image = Image.fromarray(np.concatenate([frame for _, frame in frames], axis=1))
    draw = ImageDraw.Draw(image)
    width = frames[0][1].shape[1]
    for i, (label, _) in enumerate(frames):
        draw.text((i * width + 6, 4), label, fill=(255, 255, 255))
    return image


def main() -> None:
    gym.register_envs(astribot_gym)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", nargs="+", default=sorted(TASKS))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--size", type=int, nargs=2, default=(240, 320), metavar=("HEIGHT", "WIDTH"))
    parser.add_argument("--out", type=Path, default=Path("docs/tasks"))
    args = parser.parse_args()
    for task in args.tasks:
        get_task(task)  # fail early on an unknown name
    args.out.mkdir(parents=True, exist_ok=True)
    for task in args.tasks:
        path = args.out / f"{task}.png"
        strip(stills(task, args.seed, tuple(args.size))).save(path, optimize=True)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
