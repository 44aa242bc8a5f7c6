"""Open-loop input sensitivity of a trained chunk policy: how far its hand targets move when one input moves.

On one recorded frame (`--episode`, `--time`), each named entry of `observation.state` or
`observation.environment_state` is shifted by `--shift` (metres for positions) and the predicted chunk is
sampled again from the same noise; printed: how far each hand's target moves at the chunk's first step and
at step `--step` (cm), and how the base command (vx, vy, wz) changes at the first step (m/s, rad/s). A policy
that reaches for the objects moves its hand targets with the object's pose; one that only continues its
hands' own motion moves them with the observed hands (causal confusion). A base that servos to a spot in the
scene changes its command with that spot's distance: the StoreCatFood expert by 1.5 /s times the shift
(`Skills.approach`). Writes benchmarks/results/policy_sensitivity.json (one entry per checkpoint and frame).

    python benchmarks/policy_sensitivity.py --policy.path outputs/pipeline/StoreCatFood/state_v10/train/checkpoints/last/pretrained_model \
        --dataset outputs/pipeline/StoreCatFood/dataset_64px_state --time 4.0 --entries cat_food_x cat_food_y ee_left_y
    python benchmarks/policy_sensitivity.py --policy.path <checkpoint> --dataset <its dataset> --time 14.5 \
        --entries cabinet_x --shift -0.04
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from astribot_gym import conventions as cv
from lerobot_policy_duocore.action_targets import read_columns
from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy
from results_file import merge_entry  # benchmarks/results_file.py, beside this script

RESULTS = Path(__file__).resolve().parent / "results" / "policy_sensitivity.json"
INPUTS = {"observation.state": "agent_pos", "observation.environment_state": "environment_state"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy.path", dest="policy_path", type=Path, required=True)
    parser.add_argument("--dataset", type=Path, required=True, help="a LeRobotDataset folder with the policy's inputs")
    parser.add_argument("--episode", type=int, default=0)
    parser.add_argument("--time", type=float, default=4.0, help="the frame's time in the episode (s)")
    parser.add_argument("--entries", nargs="+", required=True, help="state / environment-state entry names")
    parser.add_argument("--shift", type=float, default=0.02)
    parser.add_argument("--step", type=int, default=16, help="the later chunk step reported")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()

    info = json.loads((args.dataset / "meta" / "info.json").read_text())["features"]
    keys = [k for k in INPUTS if k in info]
    names = {k: list(info[k]["names"]) for k in keys}
    unknown = [e for e in args.entries if not any(e in n for n in names.values())]
    if unknown:
        raise SystemExit(f"entries {unknown} are in neither input of {args.dataset} (names: {names})")
    data = read_columns(args.dataset, [*keys, "episode_index"])
    frames = np.flatnonzero(data["episode_index"] == args.episode)
    if len(frames) == 0:
        raise SystemExit(f"{args.dataset} has no episode {args.episode}")
    frame = frames[min(int(round(args.time * cv.CONTROL_HZ)), len(frames) - 1)]
    observation = {INPUTS[k]: data[k][frame][None].astype(np.float32) for k in keys}
    policy = LeRobotChunkPolicy.from_pretrained(args.policy_path, device="cpu")
    hands = {arm: cv.EE_ACTION_SLICES[f"ee_{arm}"] for arm in cv.ARMS}
    base = cv.EE_ACTION_SLICES["base"]

    def chunk(obs: dict[str, np.ndarray]) -> np.ndarray:
        torch.manual_seed(0)  # the same initial noise for every sample
        return policy(obs)

    reference = chunk(observation)
    rows = []
    print(f"{args.policy_path}, episode {args.episode} at {args.time} s, each entry {args.shift:+}:")
    print(f"{'entry':<16} " + " ".join(f"{arm} k=0 / k={args.step} (cm)".ljust(26) for arm in cv.ARMS)
          + " base change k=0 (vx, vy, wz)")
    for entry in args.entries:
        key = next(k for k in keys if entry in names[k])
        shifted = {k: v.copy() for k, v in observation.items()}
        shifted[INPUTS[key]][0, names[key].index(entry)] += args.shift
        moved = chunk(shifted)
        row = {"entry": entry}
        for arm, block in hands.items():
            change = np.linalg.norm(moved[:, block][:, :3] - reference[:, block][:, :3], axis=1) * 100
            row[arm] = [round(float(change[0]), 3), round(float(change[args.step]), 3)]
        row["base"] = [round(float(v), 4) for v in moved[0, base] - reference[0, base]]
        rows.append(row)
        print(f"{entry:<16} " + " ".join(f"{row[arm][0]:.2f} / {row[arm][1]:.2f}".ljust(26) for arm in cv.ARMS)
              + " " + ", ".join(f"{v:+.3f}" for v in row["base"]))
    merge_entry(args.output, f"{args.policy_path}@{args.episode}:{args.time}",
                {"shift": args.shift, "step": args.step, "rows": rows})
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
