"""`astribot-collect`: record scripted-expert demonstrations of a task into a LeRobotDataset v3.

Episodes are simulated by worker processes (each renders the three cameras) while the main process
encodes and writes them; only successful episodes are kept unless --keep-failures. Each kept episode
is final on disk as soon as it is written, so killing the collector loses at most the episodes in
flight; --resume continues an existing dataset to the requested count with fresh seeds.

Expert diversity: every episode has its own seed, which randomizes the scene and the robot's start
(see each task's docstring) and the expert's controlled noise (grasp points, timings; --noise scales
it, 0 disables it). DART: while the expert's base command is a feedback law, the executed base velocity
is perturbed by a smooth random signal (--dart, default the task expert's `DART_SIGMA`), and while its hands
head for a goal, both hands' targets are shifted by another (--dart-hands, default `DART_HAND_SIGMA`); the
frames are labelled with the expert's own command, so the demonstrations show it correcting from off its
path. --fumble P: in that fraction of episodes an expert that can (ThrowToy's) misses its first grasp on
purpose, labelled with the grasp it meant, and grasps again: demonstrations of a retry.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
from collections import deque
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

from tqdm import tqdm

from astribot_gym.bench.seeds import EVALUATION_SEED_START, check_collection_seeds
from astribot_gym.recording import record_episode
from astribot_gym.tasks import TASKS, get_task
from astribot_gym.tasks.environment_state import state_names
from lerobot_policy_duocore.data.episode_writer import EpisodeWriter


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="astribot-collect", description=__doc__.splitlines()[0])
    parser.add_argument("--task", required=True, choices=sorted(TASKS), help="task to demonstrate")
    parser.add_argument("--episodes", type=int, default=None,
                        help="successful episodes to record (default: the paper's count for the task)")
    parser.add_argument("--root", type=Path, default=None, help="dataset folder (default: outputs/datasets/<task>)")
    parser.add_argument("--repo-id", default=None, help="dataset repo id (default: astribot/<task>)")
    parser.add_argument("--resolution", type=int, default=224, help="camera image size (square)")
    storage = parser.add_mutually_exclusive_group()
    storage.add_argument("--video", dest="use_videos", action="store_true", default=True, help="store MP4 videos")
    storage.add_argument("--images", dest="use_videos", action="store_false", help="store PNG images")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1), help="simulation processes")
    parser.add_argument("--seed", type=int, default=0,
                        help=f"seed of the first episode (demonstration seeds lie below {EVALUATION_SEED_START}, "
                             "the first evaluation seed of astribot-bench)")
    parser.add_argument("--noise", type=float, default=1.0, help="scale of the expert's controlled noise")
    parser.add_argument("--dart", type=float, nargs=3, default=None, metavar=("VX", "VY", "WZ"),
                        help="std of the perturbation of the executed base velocity (m/s, m/s, rad/s; 0 0 0 "
                             "disables it; default: the task expert's DART_SIGMA)")
    parser.add_argument("--dart-hands", type=float, nargs=3, default=None, metavar=("VX", "VY", "VZ"),
                        help="std of the base-frame velocity that shifts both hands' targets (m/s; 0 0 0 "
                             "disables it; default: the task expert's DART_HAND_SIGMA)")
    parser.add_argument("--fumble", type=float, default=0.0, metavar="P",
                        help="fraction of episodes whose first grasp the expert misses on purpose and retries "
                             "(experts that can: " + ", ".join(n for n in sorted(TASKS) if get_task(n).expert.FUMBLES)
                             + ")")
    parser.add_argument("--resume", action="store_true", help="add to an existing dataset up to --episodes")
    parser.add_argument("--keep-failures", action="store_true", help="keep unsuccessful episodes too")
    args = parser.parse_args(argv)
    if args.episodes is None:
        args.episodes = get_task(args.task).protocol.demos
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    if args.resolution < 16:
        parser.error("--resolution must be at least 16")
    if args.workers < 1:
        parser.error("--workers must be at least 1")
    for flag, sigma in (("--dart", args.dart), ("--dart-hands", args.dart_hands)):
        if sigma is not None and not all(math.isfinite(x) and x >= 0 for x in sigma):
            parser.error(f"{flag} takes three finite non-negative standard deviations, got {sigma}")
    try:
        get_task(args.task).expert.check_fumble(args.fumble)
    except ValueError as error:
        parser.error(f"--fumble: {error}")
    try:
        check_collection_seeds(args.seed, args.episodes)
    except ValueError as error:
        parser.error(str(error))
    args.root = args.root or Path("outputs/datasets") / args.task
    args.repo_id = args.repo_id or f"astribot/{args.task}"
    return args


def collect(args: argparse.Namespace) -> dict[str, int]:
    size = (args.resolution, args.resolution)
    names = state_names(get_task(args.task).environment_state)
    writer = EpisodeWriter(args.repo_id, args.root, size, args.use_videos, resume=args.resume,
                           environment_state_names=names)
    done = writer.num_episodes
    seeds = writer.recorded_seeds()
    next_seed = max(seeds[-1] + 1, args.seed) if seeds else args.seed
    kept = discarded = 0
    progress = tqdm(total=args.episodes, initial=min(done, args.episodes), desc=f"astribot-collect {args.task}",
                    unit="episode")
    pending: deque[Future] = deque()
    # forkserver: the main process runs LeRobot's threads, and forking a threaded process is unsafe
    pool = ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("forkserver"))
    try:
        while done + kept < args.episodes:
            # never more episodes in flight than are still needed (if they all succeed)
            while len(pending) < min(2 * args.workers, args.episodes - done - kept):
                check_collection_seeds(next_seed, 1)  # (failed episodes use up seeds too)
                pending.append(pool.submit(record_episode, args.task, next_seed, size, noise=args.noise,
                                           dart=args.dart, dart_hands=args.dart_hands, fumble=args.fumble))
                next_seed += 1
            record = pending.popleft().result()
            if record.success or args.keep_failures:
                writer.write(record)
                kept += 1
                progress.update(1)
            else:
                discarded += 1
                progress.set_postfix(discarded=discarded)
    finally:
        pool.shutdown(cancel_futures=True)
    progress.close()
    writer.close()
    return {"kept": kept, "discarded": discarded, "total": done + kept}


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    counts = collect(args)
    print(
        f"{args.root.resolve()}: {counts['total']} episodes ({counts['kept']} recorded now, "
        f"{counts['discarded']} unsuccessful discarded)"
    )


if __name__ == "__main__":
    main()
