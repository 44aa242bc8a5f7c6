"""Demonstration recording speed and dataset size, video vs images.

Records the same scripted-expert episodes (ThrowToy by default) with `astribot-collect` at 224x224,
three cameras, once as MP4 videos and once as PNG images, and reports recorded frames per second
(simulation, rendering, encoding and writing, end to end) and dataset size per minute of
demonstration. Prints a table and writes JSON.

    python benchmarks/dataset_speed.py [--task ThrowToy] [--episodes 4] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from lerobot.datasets.lerobot_dataset import LeRobotDataset

from astribot_gym import conventions as cv
from lerobot_policy_duocore.sim import collect


def folder_bytes(root: Path) -> int:
    return sum(f.stat().st_size for f in root.rglob("*") if f.is_file())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="ThrowToy")
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--resolution", type=int, default=224)
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/dataset_speed.json"))
    args = parser.parse_args()
    results = {}
    scratch = Path(tempfile.mkdtemp(prefix="astribot_dataset_speed_"))
    try:
        for storage in ("video", "images"):
            root = scratch / storage
            argv = ["--task", args.task, "--episodes", str(args.episodes), "--resolution", str(args.resolution),
                    "--root", str(root), "--workers", str(args.workers), f"--{storage}"]
            start = time.perf_counter()
            collect.main(argv)
            seconds = time.perf_counter() - start
            frames = LeRobotDataset(f"astribot/{args.task}", root=root).num_frames
            minutes = frames / cv.CONTROL_HZ / 60.0
            results[storage] = {
                "frames": frames, "seconds": seconds, "frames_per_second": frames / seconds,
                "megabytes": folder_bytes(root) / 1e6, "megabytes_per_minute": folder_bytes(root) / 1e6 / minutes,
            }
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"{args.task}, {args.episodes} episodes, 3 cameras at {args.resolution}x{args.resolution}, "
          f"{args.workers} workers")
    for storage, r in results.items():
        print(f"  {storage:<7} {r['frames_per_second']:6.1f} frames/s   {r['megabytes_per_minute']:7.1f} MB per minute "
              f"of demonstration ({r['frames']} frames, {r['megabytes']:.1f} MB)")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({"task": args.task, "episodes": args.episodes, "results": results}, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
