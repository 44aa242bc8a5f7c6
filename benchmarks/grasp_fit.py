"""Does a trained policy's grasp target follow the object on its own training frames?

A policy that grasps where the object usually lies rather than where it lies now reaches short of an
object at the edge of the randomization, however low its loss. For each of the first `--episodes`
episodes of the training dataset: the frame `--lead` steps before the `--arm` gripper's command last
rises above half closed (the grasp that held; a retried one's first closing is before it), the
checkpoint's own chunk there (the saved preprocessor, `predict_action_chunk` with seeded noise, the
saved unnormalizer: `sampled_chunks.py`), its hand target at chunk step `--lead` (the grasp it means)
and the label's, each minus the object's position at that frame (`--object`'s `_x`, `_y` entries of
`observation.environment_state`, base frame). Each error e (cm) is fitted by least squares over the
episodes as

    e = G (p - mean p) + b,        p the object's (x, y) at the frame (cm),

so a target that follows the object has G = 0 (the labels' G is their jitter's), and G_xx = -0.35 is a
target that moves 0.65 cm for each centimetre of the object's x: short of a far object, beyond a near
one. The observed hand minus the label is reported beside them (how far the hand already is). Writes
benchmarks/results/grasp_fit.json (one entry per checkpoint).

    python benchmarks/grasp_fit.py --policy.path benchmarks/checkpoints/ThrowToy-state \
        --dataset outputs/pipeline/ThrowToy/dataset_64px_state --object toy --arm right --episodes 74
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from lerobot_policy_duocore.action_targets import episode_bounds, read_columns
from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy
from results_file import merge_entry  # benchmarks/results_file.py, beside this script
# benchmarks/sampled_chunks.py, beside this script
from sampled_chunks import add_sampling_arguments, require_episodes, sample_chunks

RESULTS = Path(__file__).resolve().parent / "results" / "grasp_fit.json"
STATE, ENV = "observation.state", "observation.environment_state"


def grasp_frames(gripper: np.ndarray, bounds: list[tuple[int, int]], lead: int) -> np.ndarray:
    """Per episode (first, end), the frame `lead` before the gripper command's last rise above 0.5."""
    frames = []
    for first, end in bounds:
        closed = gripper[first:end] > 0.5
        rises = np.flatnonzero(closed[1:] & ~closed[:-1]) + 1
        if len(rises) == 0 or rises[-1] < lead:
            raise SystemExit(f"the episode of frames {first}-{end - 1} never closes its gripper "
                             f"{lead} frames or more after its start")
        frames.append(first + rises[-1] - lead)
    return np.array(frames)


def fit(position: np.ndarray, error: np.ndarray) -> dict:
    """Least squares error = G (position - mean) + b over the rows; G (2, 2) as [[xx, xy], [yx, yy]]."""
    design = np.column_stack([position - position.mean(axis=0), np.ones(len(position))])
    solution = np.linalg.lstsq(design, error, rcond=None)[0]  # (3, 2)
    return {"G": solution[:2].T.round(3).tolist(), "b_cm": solution[2].round(2).tolist(),
            "median_error_cm": round(float(np.median(np.linalg.norm(error, axis=1))), 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_sampling_arguments(parser, RESULTS)
    parser.add_argument("--object", required=True, help="a body of the object state, e.g. toy")
    parser.add_argument("--arm", choices=cv.ARMS, default="right", help="the grasping hand")
    parser.add_argument("--episodes", type=int, default=20, help="the first N episodes")
    parser.add_argument("--lead", type=int, default=8, help="frames before the gripper closes")
    args = parser.parse_args()
    if args.episodes < 3 or args.lead < 0:
        parser.error("--episodes must be at least 3 (a fit of two position axes) and --lead >= 0")

    policy = LeRobotChunkPolicy.from_pretrained(args.policy_path, device="cpu")
    config = policy.policy.config
    if config.action_representation != "ee_abs":
        raise SystemExit(f"the policy predicts {config.action_representation} actions; grasp targets are "
                         "read from absolute hand targets (ee_abs)")
    if args.lead >= config.chunk_size:
        parser.error(f"--lead must be below the policy's chunk size ({config.chunk_size})")
    column = config.action_column
    info = json.loads((args.dataset / "meta" / "info.json").read_text())["features"]
    names = list(info.get(ENV, {}).get("names") or [])
    entries = [f"{args.object}_{axis}" for axis in "xy"]
    if column not in info or any(e not in names for e in entries):
        raise SystemExit(f"{args.dataset} needs {column!r} and {ENV} entries {entries} (its object state: {names})")
    data = read_columns(args.dataset, [column, STATE, ENV, "episode_index"])
    require_episodes(args.dataset, data["episode_index"], args.episodes)
    bounds = episode_bounds(data["episode_index"])[: args.episodes]
    arm = cv.ARMS.index(args.arm)
    frames = grasp_frames(data[column][:, cv.EE_ACTION_SLICES["gripper"].start + arm], bounds, args.lead)
    hand = slice(cv.EE_ACTION_SLICES[f"ee_{args.arm}"].start, cv.EE_ACTION_SLICES[f"ee_{args.arm}"].start + 2)

    chunks = sample_chunks(policy, args.dataset, args.episodes, data["index"][frames], args.batch_size, args.seed)
    predicted = chunks[:, args.lead, hand] * 100
    obj = data[ENV][frames][:, [names.index(e) for e in entries]] * 100
    label = data[column][frames + args.lead][:, hand] * 100
    observed = data[STATE][frames][:, cv.STATE_SLICES[f"ee_{args.arm}"]][:, :2] * 100

    report = {"dataset": str(args.dataset), "object": args.object, "arm": args.arm, "episodes": args.episodes,
              "lead": args.lead, "policy": fit(obj, predicted - obj), "label": fit(obj, label - obj),
              "observed_hand_minus_label": fit(obj, observed - label),
              "policy_minus_label_median_cm": round(float(np.median(np.linalg.norm(predicted - label, axis=1))), 2)}
    print(f"{args.policy_path}: the {args.arm} hand's grasp target {args.lead} frames ahead, minus the {args.object}, "
          f"on {args.episodes} episodes; e = G (p - mean p) + b (cm)")
    for who in ("policy", "label", "observed_hand_minus_label"):
        r = report[who]
        print(f"  {who:<26} G [[{r['G'][0][0]:+.2f} {r['G'][0][1]:+.2f}] [{r['G'][1][0]:+.2f} {r['G'][1][1]:+.2f}]]"
              f"  b {r['b_cm'][0]:+.1f} {r['b_cm'][1]:+.1f}  median |e| {r['median_error_cm']:.1f}")
    print(f"  median |policy - label| {report['policy_minus_label_median_cm']:.1f} cm")
    merge_entry(args.output, str(args.policy_path), report)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
