"""Does a trained policy's base command follow the demonstrations' feedback law on its own training frames?

DART demonstrations (`astribot-collect`, `executed_action`) label each perturbed frame with the
expert's correction, for StoreCatFood 1.5 /s times the cabinet's offset from the spot the base keeps
(`Skills.approach(hold=True)`). On every perturbed frame of the first `--episodes` episodes whose
environment-state entry `--entry` lies within `--window` of `--setpoint`, the policy's chunk is sampled
(fixed noise) and both its first base command and the label (`--axis`: 0 vx, 1 vy, 2 wz) are fitted by
least squares as gain * (entry - setpoint) + bias. A policy that fits its demonstrations has their gain;
a smaller one is a weak pull to the spot, which closed loop lets the base creep past it. Writes
benchmarks/results/base_feedback_fit.json (one entry per checkpoint).

    python benchmarks/base_feedback_fit.py --policy.path outputs/pipeline/StoreCatFood/state_v22/train/checkpoints/last/pretrained_model \
        --dataset outputs/pipeline/StoreCatFood/dataset_64px_state --entry cabinet_x --setpoint 0.62
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from astribot_gym import conventions as cv
from astribot_gym.recording import EXECUTED
from lerobot_policy_duocore.action_targets import read_columns
from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy
from results_file import merge_entry  # benchmarks/results_file.py, beside this script

RESULTS = Path(__file__).resolve().parent / "results" / "base_feedback_fit.json"
STATE, ENV = "observation.state", "observation.environment_state"


def fit(offset: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """(gain, bias) of the least-squares line values = gain * offset + bias."""
    gain, bias = np.polyfit(offset, values, 1)
    return float(gain), float(bias)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy.path", dest="policy_path", type=Path, required=True)
    parser.add_argument("--dataset", type=Path, required=True, help="the policy's DART training dataset")
    parser.add_argument("--entry", required=True, help="an observation.environment_state entry, e.g. cabinet_x")
    parser.add_argument("--setpoint", type=float, required=True, help="where the base holds that entry")
    parser.add_argument("--window", type=float, default=0.06, help="frames within this of the setpoint")
    parser.add_argument("--axis", type=int, choices=(0, 1, 2), default=0, help="base command: 0 vx, 1 vy, 2 wz")
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--stride", type=int, default=6, help="every n-th selected frame")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()

    features = json.loads((args.dataset / "meta" / "info.json").read_text())["features"]
    if EXECUTED not in features:
        raise SystemExit(f"{args.dataset} records no {EXECUTED}: it predates that column")
    names = features.get(ENV, {}).get("names") or []
    if args.entry not in names:
        raise SystemExit(f"{args.entry!r} is not an entry of {args.dataset}'s {ENV} (names: {names})")
    data = read_columns(args.dataset, [STATE, ENV, "episode_index", "action", EXECUTED])
    entry = data[ENV][:, names.index(args.entry)] - args.setpoint
    base = cv.EE_ACTION_SLICES["base"]
    perturbed = np.abs(data[EXECUTED][:, base] - data["action"][:, base]).max(axis=1) > 1e-6
    chosen = (data["episode_index"] < args.episodes) & perturbed & (np.abs(entry) < args.window)
    frames = np.flatnonzero(chosen)[:: args.stride]
    if len(frames) < 3:
        raise SystemExit(f"{args.dataset}: only {len(frames)} perturbed frames within {args.window} of "
                         f"{args.entry} = {args.setpoint} in its first {args.episodes} episodes")
    policy = LeRobotChunkPolicy.from_pretrained(args.policy_path, device="cpu")
    predicted = []
    for i in frames:
        torch.manual_seed(0)
        observation = {"agent_pos": data[STATE][i][None].astype(np.float32),
                       "environment_state": data[ENV][i][None].astype(np.float32)}
        predicted.append(policy(observation)[0, args.axis])
    predicted, label = np.array(predicted), data["action"][frames, args.axis]
    result = {
        "frames": len(frames), "entry": args.entry, "setpoint": args.setpoint, "axis": args.axis,
        "label": dict(zip(("gain", "bias"), fit(entry[frames], label))),
        "policy": dict(zip(("gain", "bias"), fit(entry[frames], predicted))),
        "rms_error": float(np.sqrt(np.mean((predicted - label) ** 2))), "label_std": float(label.std()),
    }
    print(f"{args.policy_path}: {len(frames)} perturbed frames, {args.entry} within {args.window} of {args.setpoint}")
    for who in ("label", "policy"):
        print(f"  {who:<7} gain {result[who]['gain']:+.2f} /s  bias {result[who]['bias']:+.4f}")
    print(f"  rms(policy - label) {result['rms_error']:.4f}, label std {result['label_std']:.4f}")
    merge_entry(args.output, str(args.policy_path), result)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
