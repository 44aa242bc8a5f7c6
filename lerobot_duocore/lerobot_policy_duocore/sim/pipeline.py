"""`astribot-pipeline`: demonstrations -> DuoCore-WB -> RTG -> the success table, for one task.

    astribot-pipeline --task ThrowToy --preset state [--episodes 74] [--steps 3000] [--time-budget 30]

Stages, each resumable (a rerun continues where the last one stopped):
1. **collect** the paper's number of demonstrations (or `--episodes`) with `astribot-collect` (with the
   task's `TASK_COLLECT_ARGS`, then `--collect-arg`) into
   OUT/<task>/dataset_<res>px (MP4 videos) or, for the `cpu` preset, dataset_<res>px_png (PNG images,
   which the loader decodes at a fraction of a video's cost), reusing a dataset that already has them
   (and adding to one that has fewer; one that has more is trained on its first `--episodes`). The
   `state` preset then derives a copy without the videos (LeRobot's `dataset_tools.remove_feature`), so
   training does not decode images it never uses.
2. **train** with the real `lerobot-train` CLI (offline, its progress shown), `--steps` steps, or
   until `--time-budget` minutes have passed (then the last checkpoint counts); a rerun resumes
   from the last checkpoint (`--resume=true`).
3. **evaluate** the checkpoint with `astribot-bench` (RTG execution, the paper's trial count, the
   evaluation seeds, which no demonstration used).
4. **report**: OUT/<task>/<preset or --name>/report.md and report.json: the dataset, the training curve
   (loss.png), the checkpoint, the success table beside the paper's.

Several GPUs (the `paper` preset): run stage 2 yourself through LeRobot's multi-GPU path,
`accelerate launch --multi_gpu --num_processes N $(which lerobot-train) <the arguments in
OUT/<task>/<preset>/train_command.txt>`, then rerun the pipeline: it finds the checkpoint and goes on.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from astribot_gym.tasks import TASKS, get_task


@dataclass(frozen=True)
class PipelinePreset:
    """What `--preset` sets beyond DuoCore's own preset (the policy's inputs, sizes, targets and
    learning rate): the recording resolution and storage and the training run (measured throughput on
    this 2-core CPU in the README). `use_videos=False` records PNG images: on this CPU the loader's video
    decoding took cores from the `cpu` preset's training (README: 40-47 samples/s from MP4, 74 from PNG)."""

    resolution: int
    steps: int
    batch_size: int
    device: str
    state_only: bool = False
    use_videos: bool = True

    def dataset_dir(self, task_dir: Path) -> Path:
        """Where this preset's recordings live (presets of one resolution and storage share them)."""
        return task_dir / f"dataset_{self.resolution}px{'' if self.use_videos else '_png'}"


#: `state`: 6000 steps take about 25 minutes here; `cpu`: 14000 steps about 1 h 20 min (README).
PIPELINE_PRESETS = {
    "state": PipelinePreset(resolution=64, steps=6000, batch_size=64, device="cpu", state_only=True),
    "cpu": PipelinePreset(resolution=64, steps=14000, batch_size=32, device="cpu", use_videos=False),
    "paper": PipelinePreset(resolution=224, steps=100000, batch_size=64, device="cuda"),
}

#: What a task's training adds to its preset's (`lerobot-train` arguments, before `--train-arg`, which
#: overrides them): the recipe of the README's best run of that task and preset.
TASK_TRAIN_ARGS: dict[tuple[str, str], tuple[str, ...]] = {
    # run state_v34's (10/20; 13/20 with the IK's cabinet limits, state_v39; 12/20 with the pouch set
    # down, state_v40); what each changed: the README's results table (runs state_v12 to state_v40)
    ("StoreCatFood", "state"): ("--policy.object_offsets=[cat_food]", "--policy.base_loss_weight=10",
                                "--policy.input_range_floor=0.2", "--policy.input_noise=0.03"),
    # run cpu_v7's (13/20 and 15/20 on the next 20 seeds, pick up 16/20 and 17/20; cpu_v6 without it, on
    # the demonstrations before the hands came down after the release and for 6500 steps: 5/20, pick up
    # 10/20): noise on the robot state, so that the images must say where the toy is (not yet isolated
    # from cpu_v7's newer demonstrations and longer schedule)
    ("ThrowToy", "cpu"): ("--policy.input_noise=0.05",),
    # run state_v10_nodrop's (19/20 and 20/20 on the next 20 seeds, pick up 40/40; the preset's dropout
    # of 0.1, run state_v6: 16/20 and 18/20, pick up 36/40): dropout shrank the grasp target toward where
    # the toy usually lies, 0.74 cm of it for each cm of the toy's x on the policy's own training frames
    # (benchmarks/grasp_fit.py), 0.98 without; the toy's position relative to the hands: 37/40 without it
    # (state_v11_nodrop_nooff). StoreCatFood keeps the preset's dropout: on the same 50 demonstrations
    # 15/20 and 17/20 on the next 20 seeds with it (state_v46, 32/40), 14/20 (2 tipped) and 13/20 without
    # (state_v46_nodrop, 27/40)
    ("ThrowToy", "state"): ("--policy.object_offsets=[toy]", "--policy.dropout=0.0"),
}

#: What a task's collection adds to `astribot-collect`'s defaults (before `--collect-arg`, which overrides
#: them). ThrowToy: half the demonstrations miss the first grasp on purpose and retry it (`--fumble`):
#: the `state` preset's 15/20 against 11/20 without (runs state_f1 and state_v4, the README).
TASK_COLLECT_ARGS: dict[str, tuple[str, ...]] = {"ThrowToy": ("--fumble", "0.5")}

_LOG_LINE = re.compile(r"step:(\d+(?:\.\d+)?[KMB]?) .*?loss:([0-9.eE+-]+)")
_PROGRESS = re.compile(r"\| (\d+)/\d+ \[")


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="astribot-pipeline", description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n".join(__doc__.splitlines()[2:]))
    parser.add_argument("--task", required=True, choices=sorted(TASKS))
    parser.add_argument("--preset", default="state", choices=sorted(PIPELINE_PRESETS))
    parser.add_argument("--episodes", type=int, default=None, help="demonstrations (default: the paper's count)")
    parser.add_argument("--steps", type=int, default=None, help="training steps (default: the preset's)")
    parser.add_argument("--time-budget", type=float, default=None, metavar="MINUTES",
                        help="stop training after this long and use the last checkpoint")
    parser.add_argument("--batch-size", type=int, default=None)
    parser.add_argument("--save-freq", type=int, default=500, help="checkpoint every this many steps")
    parser.add_argument("--trials", type=int, default=None, help="evaluation trials (default: the paper's)")
    parser.add_argument("--device", default=None, help="torch device (default: the preset's)")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                        help="processes for collection and evaluation")
    parser.add_argument("--out", type=Path, default=Path("outputs/pipeline"))
    parser.add_argument("--name", default=None,
                        help="run folder under OUT/<task>/ (default: the preset; the dataset is shared)")
    parser.add_argument("--collect-arg", action="append", default=[], metavar="ARG",
                        help="extra astribot-collect argument, e.g. --collect-arg=--fumble=0")
    parser.add_argument("--train-arg", action="append", default=[], metavar="ARG",
                        help="extra lerobot-train argument, e.g. --train-arg=--policy.optimizer_lr=3e-4")
    args = parser.parse_args(argv)
    preset = PIPELINE_PRESETS[args.preset]
    args.episodes = args.episodes or get_task(args.task).protocol.demos
    args.steps = args.steps or preset.steps
    args.batch_size = args.batch_size or preset.batch_size
    args.device = args.device or preset.device
    for name in ("episodes", "steps", "batch_size", "save_freq", "workers"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be at least 1")
    if args.trials is not None and args.trials < 1:
        parser.error("--trials must be at least 1")
    if args.time_budget is not None and not args.time_budget > 0:
        parser.error("--time-budget must be a positive number of minutes")
    return args


def collect_stage(args: argparse.Namespace, root: Path) -> dict[str, Any]:
    """The dataset at `root` with at least `args.episodes` demonstrations."""
    from lerobot_policy_duocore.sim import collect

    preset = PIPELINE_PRESETS[args.preset]
    have = _episodes(root)
    if have < args.episodes:
        print(f"[collect] {root}: {have} of {args.episodes} demonstrations; recording the rest", flush=True)
        collect.main(["--task", args.task, "--episodes", str(args.episodes), "--root", str(root), "--resolution",
                      str(preset.resolution), "--video" if preset.use_videos else "--images",
                      "--workers", str(args.workers), "--repo-id", f"astribot/{args.task}",
                      *(["--resume"] if have else []), *TASK_COLLECT_ARGS.get(args.task, ()), *args.collect_arg])
    else:
        print(f"[collect] {root}: {have} demonstrations, reused", flush=True)
    info = json.loads((root / "meta" / "info.json").read_text())
    return {"root": str(root), "episodes": info["total_episodes"], "frames": info["total_frames"]}


def state_only_dataset(source: Path, target: Path, repo_id: str) -> Path:
    """A copy of `source` without its videos (rebuilt when the source has more episodes)."""
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.dataset_tools import remove_feature

    if _episodes(target) == _episodes(source):
        return target
    shutil.rmtree(target, ignore_errors=True)
    dataset = LeRobotDataset(repo_id, root=source)
    print(f"[collect] {target}: the dataset without its {len(dataset.meta.video_keys)} videos", flush=True)
    remove_feature(dataset, list(dataset.meta.video_keys), output_dir=target, repo_id=f"{repo_id}-state")
    return target


def train_command(args: argparse.Namespace, dataset: Path, repo_id: str, out: Path) -> list[str]:
    """The `lerobot-train` arguments of a fresh run: on the first `args.episodes` demonstrations of
    `dataset` (all of them when it has no more), with the task's `TASK_TRAIN_ARGS` and then `--train-arg`."""
    subset = [f"--dataset.episodes=[{','.join(map(str, range(args.episodes)))}]"] \
        if _episodes(dataset) > args.episodes else []
    return ["--policy.type=duocore", f"--policy.preset={args.preset}", f"--dataset.repo_id={repo_id}",
            f"--dataset.root={dataset}", *subset, f"--output_dir={out}", f"--steps={args.steps}",
            f"--batch_size={args.batch_size}", f"--save_freq={args.save_freq}", "--log_freq=50",
            f"--policy.device={args.device}", "--policy.push_to_hub=false", "--wandb.enable=false",
            "--num_workers=1", *TASK_TRAIN_ARGS.get((args.task, args.preset), ()), *args.train_arg]


def last_step(train_dir: Path) -> int:
    """The training step of the last checkpoint (0 without one)."""
    state = train_dir / "checkpoints" / "last" / "training_state" / "training_step.json"
    return json.loads(state.read_text())["step"] if state.exists() else 0


def train_stage(args: argparse.Namespace, dataset: Path, repo_id: str, run_dir: Path) -> dict[str, Any]:
    """Train (or resume) with lerobot-train; returns where the checkpoint is and what the run did."""
    out = run_dir / "train"
    log = run_dir / "train.log"
    command = train_command(args, dataset, repo_id, out)
    (run_dir / "train_command.txt").write_text(" ".join(command) + "\n")
    start_step = last_step(out)
    seconds = 0.0
    if start_step >= args.steps:
        print(f"[train] {out}: already trained {start_step} steps", flush=True)
    else:
        if start_step:
            config = out / "checkpoints" / "last" / "pretrained_model" / "train_config.json"
            command = [f"--config_path={config}", "--resume=true", f"--steps={args.steps}"]
            print(f"[train] resuming {out} at step {start_step}", flush=True)
        elif out.exists():
            shutil.rmtree(out)  # a run that never reached its first checkpoint
        exe = Path(sys.executable).with_name("lerobot-train")
        env = {**os.environ, "HF_HUB_OFFLINE": "1"}
        started = time.perf_counter()
        with open(log, "a") as sink:
            process = subprocess.Popen([str(exe), *command], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                       text=True, env=env, bufsize=1)
            assert process.stdout is not None
            for line in process.stdout:
                sink.write(line)
                if _LOG_LINE.search(line) or "Checkpoint" in line or "Error" in line:
                    print(f"[train] {line.strip()}", flush=True)
                if args.time_budget is not None and time.perf_counter() - started > 60 * args.time_budget:
                    print(f"[train] time budget of {args.time_budget} min reached; using the last checkpoint",
                          flush=True)
                    process.terminate()
                    break
            process.wait()
        seconds = time.perf_counter() - started
        if process.returncode not in (0, -15) or last_step(out) == 0:
            raise RuntimeError(f"lerobot-train failed (exit {process.returncode}); see {log}")
    curve = loss_curve(log)
    return {"output_dir": str(out), "checkpoint": str(out / "checkpoints" / "last" / "pretrained_model"),
            "steps": last_step(out), "seconds_this_run": round(seconds, 1), "loss_curve": curve}


def _loss(value: float | None) -> str:
    """A logged loss at lerobot-train's precision (it logs 3 decimals): 0.0004 logs as 0.000, not 0.0."""
    return "unknown" if value is None else f"{value:.3f}"


def loss_curve(log: Path) -> list[tuple[float, float]]:
    """(step, loss) from lerobot-train's log lines ("step:1K ... loss:0.123"); the step is taken from
    the progress bar's exact count before the line where there is one (the log rounds it to "1K")."""
    scale = {"K": 1e3, "M": 1e6, "B": 1e9}
    text = log.read_text() if log.exists() else ""
    counts = [(m.end(), int(m.group(1))) for m in _PROGRESS.finditer(text)]
    points = []
    for match in _LOG_LINE.finditer(text):
        step = match.group(1)
        value = float(step[:-1]) * scale[step[-1]] if step[-1] in scale else float(step)
        line_start = text.rfind("\n", 0, match.start())
        before = [count for end, count in counts if line_start < end <= match.start()]
        if before:
            value = float(before[-1])
        points.append((value, float(match.group(2))))
    return points


def plot_loss(curve: list[tuple[float, float]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    if curve:
        ax.plot(*zip(*curve))
    ax.set_xlabel("training step")
    ax.set_ylabel("loss (denoising MSE)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(args: argparse.Namespace) -> dict[str, Any]:
    from astribot_gym.bench import cli as bench

    preset = PIPELINE_PRESETS[args.preset]
    task_dir = args.out / args.task
    run_dir = task_dir / (args.name or args.preset)
    run_dir.mkdir(parents=True, exist_ok=True)
    repo_id = f"astribot/{args.task}"
    source = preset.dataset_dir(task_dir)
    dataset = collect_stage(args, source)
    train_data = state_only_dataset(source, task_dir / f"dataset_{preset.resolution}px_state", repo_id) \
        if preset.state_only else source
    training = train_stage(args, train_data, f"{repo_id}-state" if preset.state_only else repo_id, run_dir)
    bench_args = ["--policy.path", training["checkpoint"], "--tasks", args.task, "--execution", "rtg",
                  "--policy.device", args.device, "--workers", str(args.workers), "--out", str(run_dir / "bench")]
    if args.trials:
        bench_args += ["--trials", str(args.trials)]
    print(f"[evaluate] astribot-bench {' '.join(bench_args)}", flush=True)
    results = bench.run(bench.parse_args(bench_args))
    plot_loss(training["loss_curve"], run_dir / "loss.png")
    report = {"task": args.task, "preset": args.preset, "dataset": dataset, "training_dataset": str(train_data),
              "training_episodes": min(args.episodes, dataset["episodes"]),
              "training": {k: v for k, v in training.items() if k != "loss_curve"},
              "final_loss": training["loss_curve"][-1][1] if training["loss_curve"] else None,
              "results": results["tasks"][0], "bench": str(run_dir / "bench")}
    (run_dir / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    (run_dir / "report.md").write_text(_markdown(report, (run_dir / "bench" / "results.md").read_text()))
    print(f"wrote {run_dir / 'report.md'}")
    return report


def _markdown(report: dict[str, Any], table: str) -> str:
    t, d = report["training"], report["dataset"]
    overall = report["results"]["overall"]
    return (f"# {report['task']}, preset {report['preset']}\n\n"
            f"- dataset: {d['root']} ({d['episodes']} demonstrations, {d['frames']} frames); trained on the first "
            f"{report['training_episodes']} of them, {report['training_dataset']}\n"
            f"- training: {t['steps']} steps ({t['seconds_this_run']} s in the last run), final loss "
            f"{_loss(report['final_loss'])}; curve: loss.png\n- checkpoint: {t['checkpoint']}\n"
            f"- success: {overall['k']}/{overall['n']} end to end\n\n"
            + table.split("\n\n", 2)[-1])


def _episodes(root: Path) -> int:
    info = root / "meta" / "info.json"
    return json.loads(info.read_text())["total_episodes"] if info.exists() else 0


def main(argv: list[str] | None = None) -> None:
    run(parse_args(argv))


if __name__ == "__main__":
    main()
