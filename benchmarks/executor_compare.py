"""Closed-loop chunk execution compared: one checkpoint, the same evaluation seeds, each executor.

Runs `astribot-bench` on `--policy.path` once per execution (RTG, synchronous, naive asynchronous,
ACT's temporal ensembling, LeRobot's aggregate) at the measured inference latency, and tabulates
success, the largest command velocity and the RMS jerk of the issued 250 Hz targets (the blending
space's units; `benchmarks/rtg_compare.py` measures the same open loop). Writes
benchmarks/results/executor_compare.json.

    python benchmarks/executor_compare.py --policy.path outputs/pipeline/ThrowToy/state/train/checkpoints/last/pretrained_model
        [--task ThrowToy] [--trials 20]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from astribot_gym.bench import cli as bench
from astribot_gym.bench.trial import EXECUTIONS

RESULTS = Path(__file__).resolve().parent / "results"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy.path", dest="policy_path", type=Path, required=True)
    parser.add_argument("--task", default="ThrowToy")
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("outputs/executor_compare"))
    args = parser.parse_args()
    rows = {}
    for execution in EXECUTIONS:
        payload = bench.run(bench.parse_args([
            "--policy.path", str(args.policy_path), "--tasks", args.task, "--trials", str(args.trials),
            "--execution", execution, "--workers", str(args.workers), "--out", str(args.out / execution)]))
        extra = [e["extra"] for e in payload["episodes"]]
        rows[execution] = {
            "success": payload["tasks"][0]["overall"],
            "max_velocity": max(e["max_velocity"] or 0.0 for e in extra),
            "mean_rms_jerk": float(np.mean([e["rms_jerk"] for e in extra if e["rms_jerk"] is not None])),
            "latency_mean_s": float(np.mean([e["latency_mean"] for e in extra if e["latency_mean"] is not None])),
            "paused_s": float(np.mean([e["paused_seconds"] for e in extra])),
        }
    print(f"{'execution':<10} {'success':>8} {'max |v|':>9} {'RMS jerk':>12} {'latency':>9} {'paused':>8}")
    for name, r in rows.items():
        print(f"{name:<10} {r['success']['k']:>4}/{r['success']['n']:<3} {r['max_velocity']:9.3f} "
              f"{r['mean_rms_jerk']:12.1f} {1e3 * r['latency_mean_s']:7.1f}ms {r['paused_s']:7.2f}s")
    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / "executor_compare.json"
    out.write_text(json.dumps({"policy": str(args.policy_path), "task": args.task, "trials": args.trials,
                               "executions": rows}, indent=2) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
