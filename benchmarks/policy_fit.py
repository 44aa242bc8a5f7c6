"""Open-loop fit: how closely a trained chunk policy reproduces its own training chunks.

A policy that cannot replay the demonstrations it was trained on will not solve their seeds in closed
loop, whatever else is right. On every `--stride`-th frame of the first `--episodes` episodes of its
training dataset, the checkpoint's own pipeline (the saved preprocessor, `predict_action_chunk` with
seeded noise, the saved unnormalizer) samples a chunk a_{k..k+T-1}, compared with the label chunk of the
policy's action column (`action.ee_abs` for `ee_abs`, ...), gathered as training gathers it: frames k to
k + T - 1, the episode's last frame repeated past its end. Printed per chunk step (`--steps`): each
hand's position error |a - label| (cm; the first three entries of its pose block), the grippers' and
the base command's largest entry error, as median and 90th percentile over the frames. For absolute
targets (`ee_abs`) the same is printed for holding still, each step's hand target the observed hand
position: the scale of how far the labels move from where the hands are. Writes
benchmarks/results/policy_fit.json (one entry per checkpoint).

    python benchmarks/policy_fit.py --policy.path outputs/pipeline/StoreCatFood/overfit5/train/checkpoints/last/pretrained_model \
        --dataset outputs/pipeline/StoreCatFood/dataset_64px_state --episodes 5
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from lerobot_policy_duocore.action_targets import chunk_frames, read_columns
from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy
from results_file import merge_entry  # benchmarks/results_file.py, beside this script
# benchmarks/sampled_chunks.py, beside this script
from sampled_chunks import add_sampling_arguments, require_episodes, sample_chunks

RESULTS = Path(__file__).resolve().parent / "results" / "policy_fit.json"


def groups(action_dim: int) -> dict[str, tuple[slice, str]]:
    """The action groups reported, (entries, kind): hand positions as a norm (cm), the rest as their
    largest entry."""
    if action_dim == len(cv.EE_ACTION_NAMES):
        slices = cv.EE_ACTION_SLICES
        hands = {f"{arm} hand (cm)": (slice(slices[f"ee_{arm}"].start, slices[f"ee_{arm}"].start + 3), "norm")
                 for arm in cv.ARMS}
    elif action_dim == len(cv.JOINT_ACTION_NAMES):
        slices = cv.JOINT_ACTION_SLICES
        hands = {f"{arm} arm (rad)": (slices[f"arm_{arm}"], "max") for arm in cv.ARMS}
    else:
        raise SystemExit(f"the policy's actions have {action_dim} entries: not an Astribot action "
                         f"({len(cv.EE_ACTION_NAMES)} or {len(cv.JOINT_ACTION_NAMES)})")
    return {**hands, "grippers": (slices["gripper"], "max"), "base": (slices["base"], "max")}


def errors(predicted: np.ndarray, label: np.ndarray, entries: slice, kind: str) -> np.ndarray:
    """(F, T) error of one group: the position norm in cm, or the largest absolute entry error."""
    difference = predicted[..., entries] - label[..., entries]
    if kind == "norm":
        return np.linalg.norm(difference, axis=-1) * 100
    return np.abs(difference).max(axis=-1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_sampling_arguments(parser, RESULTS)
    parser.add_argument("--episodes", type=int, default=2, help="the first N episodes")
    parser.add_argument("--stride", type=int, default=10, help="every n-th frame")
    parser.add_argument("--steps", type=int, nargs="+", default=[0, 8, 16, 31], help="chunk steps reported")
    args = parser.parse_args()
    if args.episodes < 1 or args.stride < 1:
        parser.error("--episodes and --stride must be at least 1")

    policy = LeRobotChunkPolicy.from_pretrained(args.policy_path, device="cpu")
    config = policy.policy.config
    horizon = config.chunk_size
    if any(not 0 <= s < horizon for s in args.steps):
        parser.error(f"--steps must lie in [0, {horizon - 1}] (the policy's chunk size is {horizon})")
    column = config.action_column
    features = json.loads((args.dataset / "meta" / "info.json").read_text())["features"]
    if column not in features:
        raise SystemExit(f"{args.dataset} has no {column!r} column (the {config.action_representation} "
                         f"policy's labels); its columns: {sorted(features)}")
    data = read_columns(args.dataset, [column, "episode_index", "observation.state"])
    require_episodes(args.dataset, data["episode_index"], args.episodes)
    frames = np.flatnonzero(data["episode_index"] < args.episodes)[:: args.stride]
    labels = data[column][chunk_frames(data["episode_index"], frames, horizon)]

    predicted = sample_chunks(policy, args.dataset, args.episodes, frames, args.batch_size, args.seed)

    report = {"dataset": str(args.dataset), "column": column, "episodes": args.episodes,
              "frames": len(frames), "steps": args.steps, "groups": {}}
    print(f"{args.policy_path}: {len(frames)} frames of episodes 0-{args.episodes - 1}, {column}, "
          "median / 90th percentile of |policy - label| at chunk steps " + ", ".join(map(str, args.steps)))
    rows = {name: errors(predicted, labels, entries, kind)
            for name, (entries, kind) in groups(predicted.shape[-1]).items()}
    if config.action_representation == "ee_abs":
        held = np.repeat(labels[:, :1], horizon, axis=1)  # everything else as labelled
        for arm in cv.ARMS:
            block = cv.EE_ACTION_SLICES[f"ee_{arm}"]
            observed = data["observation.state"][frames][:, cv.STATE_SLICES[f"ee_{arm}"]][:, :3]
            held[:, :, block.start : block.start + 3] = observed[:, None]
            rows[f"{arm} hand held (cm)"] = errors(held, labels, slice(block.start, block.start + 3), "norm")
    for name, error in rows.items():
        error = error[:, args.steps]
        median, p90 = np.median(error, axis=0), np.percentile(error, 90, axis=0)
        report["groups"][name] = {"median": median.round(4).tolist(), "p90": p90.round(4).tolist()}
        print(f"  {name:<20} " + "  ".join(f"{m:7.3f} / {p:7.3f}" for m, p in zip(median, p90, strict=True)))
    merge_entry(args.output, str(args.policy_path), report)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
