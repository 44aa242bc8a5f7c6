"""`astribot-teleop`: teleoperate a task from a browser, recording LeRobotDataset episodes with --record.

The client runs in a browser (a VR headset through WebXR, a gamepad, or keyboard and mouse); --record
saves the episodes into a LeRobotDataset v3 like `astribot-collect`'s.

Open the printed address in a browser on this machine. A Quest: WebXR needs a secure origin, so connect
it over USB with `adb reverse tcp:8765 tcp:8765` (the page is then localhost), or put an https proxy
in front of `--host 0.0.0.0`. Record starts an
episode from the next seed, Save writes it (final on disk at once: a killed session loses at most the
episode being recorded), Discard drops it.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from astribot_gym import conventions as cv
from astribot_gym.bench.seeds import EVALUATION_SEED_START, check_collection_seeds
from astribot_gym.tasks import TASKS, get_task
from astribot_gym.tasks.environment_state import state_names
from astribot_gym.teleop import RenderWorker, TeleopRecorder, TeleopServer, TeleopSession

if TYPE_CHECKING:
    from lerobot_policy_duocore.data.episode_writer import EpisodeWriter


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="astribot-teleop", description=__doc__.splitlines()[0])
    parser.add_argument("--task", required=True, choices=sorted(TASKS))
    parser.add_argument("--record", action="store_true", help="save episodes (Save button) into --root")
    parser.add_argument("--root", type=Path, default=None, help="dataset folder (default: outputs/teleop/<task>)")
    parser.add_argument("--repo-id", default=None, help="dataset repo id (default: astribot/<task>_teleop)")
    parser.add_argument("--resolution", type=int, default=224, help="recorded camera image size (square)")
    parser.add_argument("--seed", type=int, default=500_000,
                        help=f"seed of the first episode (below {EVALUATION_SEED_START}, the first evaluation seed)")
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--port", type=int, default=8765)
    args = parser.parse_args(argv)
    if args.resolution < 16:
        parser.error("--resolution must be at least 16")
    try:
        check_collection_seeds(args.seed, 1)
    except ValueError as error:
        parser.error(str(error))
    args.root = args.root or Path("outputs/teleop") / args.task
    args.repo_id = args.repo_id or f"astribot/{args.task}_teleop"
    return args


def build(args: argparse.Namespace) -> tuple[TeleopServer, EpisodeWriter | None]:
    """The server (not started) and the dataset writer (None without --record: LeRobot is then not
    imported)."""
    size = (args.resolution, args.resolution)
    writer, seed = None, args.seed
    if args.record:
        from lerobot_policy_duocore.data.episode_writer import EpisodeWriter

        names = state_names(get_task(args.task).environment_state)
        writer = EpisodeWriter(args.repo_id, args.root, size, resume=(args.root / "meta" / "info.json").exists(),
                               environment_state_names=names)
        seeds = writer.recorded_seeds()
        seed = max(seeds[-1] + 1, args.seed) if seeds else args.seed
    session = TeleopSession(args.task, seed=seed)
    renderer = RenderWorker(session.model, image_size=size, cameras=cv.CAMERAS if args.record else ())
    recorder = TeleopRecorder(session, renderer, writer.write if writer else None, seed=seed)
    return TeleopServer(session, renderer, recorder, args.host, args.port), writer


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))  # a polite kill ends the session as Ctrl-C does
    server, writer = build(args)
    server.start()
    print(f"astribot-teleop {args.task}: open http://{args.host}:{server.port}/ "
          f"({'recording into ' + str(args.root.resolve()) if writer else 'not recording'}); Ctrl-C to stop")
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
        server.recorder.close()
        if writer is not None:
            writer.close()
            print(f"{args.root.resolve()}: {writer.num_episodes} episodes")
        server.session.close()


if __name__ == "__main__":
    main()
