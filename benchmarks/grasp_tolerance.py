"""How far off may StoreCatFood's pinch, insertion or door sweep be? The expert with those targets displaced.

A policy's hand targets are never exact. For each displacement (cm, base frame x forward, y left, z up) of
both hands' pinch targets (`StoreCatFoodExpert.pinch_error`; the hover above the seams is not moved), the
expert runs whole episodes on the demonstrations' seeds; printed per displacement: successes, tipped
episodes and the lowest required wheel load (`info["min_wheel_load"]`, N; below zero the motion needs a
wheel to pull on the floor). `--closure` closes the grippers with that command instead of 1 (a policy's
closing command falls a little short). `--target insert` displaces both hands' targets of the insertion
instead (`StoreCatFoodExpert.insert_error`: lowering the pouch in front of the cabinet, sliding it in,
setting it down and drawing the hands back), `--target door` the left hand's door-sweep targets
(`door_error`: the reach over the door's top edge, the way down beside its outer face and the sweep).
`--standoff S` stands the base S m from the cabinet's front (the expert's `CABINET_STANDOFF`: 0.62) to put
the pouch in and shut the door. Writes benchmarks/results/grasp_tolerance.json (with `_closure_<C>` for a
`--closure` below 1, `_<target>` for another `--target` and `_standoff_<S>` for another `--standoff`
before the `.json`).

    python benchmarks/grasp_tolerance.py [--error 0 0 -1 --error 1 0 0 ...] [--pinch-z 0.095] [--closure 0.97] [--seeds 4]
    python benchmarks/grasp_tolerance.py --target door --error 0 -4 0 --error 2 0 0
    python benchmarks/grasp_tolerance.py --target insert --standoff 0.56 --error 3 0 0
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter
from pathlib import Path

import numpy as np

from astribot_gym.bench.backends import ProcessBackend
from astribot_gym.bench.expert_runner import ExpertRunner
from astribot_gym.tasks.store_cat_food import StoreCatFoodExpert

RESULTS = Path(__file__).resolve().parent / "results" / "grasp_tolerance.json"
DEFAULT_ERRORS = ((0, 0, 0), (0, 0, -0.5), (0, 0, -1), (0, 0, -1.5), (0, 0, 1), (1, 0, 0), (-1, 0, 0), (0, 1, 0))
TARGETS = ("pinch", "insert", "door")


def run_episode(
    error_cm: tuple[float, float, float], seed: int, pinch_z: float, grip_seconds: float, closure: float,
    target: str = "pinch", standoff: float = StoreCatFoodExpert.CABINET_STANDOFF,
) -> dict:
    """One StoreCatFood expert episode, pinching `pinch_z` (m) above the pouch's centre with the closing
    command `closure`, standing `standoff` (m) from the cabinet's front to put the pouch in, its `target`
    ("pinch", "insert" or "door") targets displaced by `error_cm`."""

    def configure(expert: StoreCatFoodExpert) -> None:
        setattr(expert, f"{target}_error", np.asarray(error_cm) / 100)
        expert.PINCH_Z, expert.GRIP_SECONDS, expert.closure = pinch_z, grip_seconds, closure
        expert.CABINET_STANDOFF = standoff

    outcome = ExpertRunner(configure).run("StoreCatFood", seed)
    return {"success": outcome.success, "tipped": outcome.tipped, "failure": outcome.failure_reason,
            "min_wheel_load": outcome.extra["min_wheel_load"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--error", nargs=3, type=float, action="append", metavar=("DX", "DY", "DZ"),
                        help=f"a displacement (cm, base frame); repeat for several "
                             f"(default: {DEFAULT_ERRORS})")
    parser.add_argument("--target", choices=TARGETS, default="pinch",
                        help="what is displaced: both hands' pinch or insertion targets, or the left hand's "
                             "door sweep")
    parser.add_argument("--pinch-z", type=float, default=StoreCatFoodExpert.PINCH_Z,
                        help="where the jaws close, m above the pouch's centre (default: the expert's)")
    parser.add_argument("--grip-seconds", type=float, default=StoreCatFoodExpert.GRIP_SECONDS,
                        help="the jaws' closing time before the pinch is checked (default: the expert's)")
    parser.add_argument("--closure", type=float, default=1.0, help="the closing command (default: 1, closed)")
    parser.add_argument("--standoff", type=float, default=StoreCatFoodExpert.CABINET_STANDOFF,
                        help="where the base stands to put the pouch in and shut the door, m from the "
                             "cabinet's front (default: the expert's)")
    parser.add_argument("--seeds", type=int, default=4, help="demonstration seeds 0..N-1")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--output", type=Path, default=None, help=f"(default: {RESULTS})")
    args = parser.parse_args()
    if not 0.0 <= args.closure <= 1.0:
        parser.error(f"--closure must be within [0, 1] (0 open, 1 closed), got {args.closure}")
    if not 0.4 <= args.standoff <= 0.9:
        parser.error(f"--standoff must be within [0.4, 0.9] m (the arms' reach), got {args.standoff}")
    if args.output is None:
        suffix = ("" if args.closure == 1.0 else f"_closure_{args.closure:g}") + (
            "" if args.target == "pinch" else f"_{args.target}") + (
            "" if args.standoff == StoreCatFoodExpert.CABINET_STANDOFF else f"_standoff_{args.standoff:g}")
        args.output = RESULTS.with_name(f"{RESULTS.stem}{suffix}.json")
    errors = [tuple(e) for e in args.error] if args.error else [tuple(map(float, e)) for e in DEFAULT_ERRORS]
    start = time.perf_counter()
    jobs = [(error, seed, args.pinch_z, args.grip_seconds, args.closure, args.target, args.standoff)
            for error in errors for seed in range(args.seeds)]
    results: dict[tuple, list[dict]] = {error: [] for error in errors}
    for (error, *_), result in ProcessBackend(args.workers).run(run_episode, jobs):
        results[error].append(result)
    rows = []
    print(f"StoreCatFood expert, pinch {100 * args.pinch_z:.1f} cm above the pouch's centre, "
          f"jaws closing to {args.closure} for {args.grip_seconds} s, standing {args.standoff} m from the "
          f"cabinet, seeds 0-{args.seeds - 1}, the {args.target} targets displaced")
    print(f"{'displacement (cm)':<20}{'success':>9}{'tipped':>8}{'lowest wheel load (N)':>24}  failures")
    for error, episodes in results.items():
        row = {"error_cm": list(error), "episodes": len(episodes),
               "success": sum(e["success"] for e in episodes), "tipped": sum(e["tipped"] for e in episodes),
               "min_wheel_load": min(e["min_wheel_load"] for e in episodes),
               "failures": dict(Counter(e["failure"] for e in episodes if not e["success"]))}
        rows.append(row)
        print(f"{str(error):<20}{row['success']:>5}/{len(episodes):<3}{row['tipped']:>8}{row['min_wheel_load']:>24.0f}"
              f"  {row['failures'] or ''}")
    payload = {"target": args.target, "standoff_m": args.standoff, "pinch_z_m": args.pinch_z,
               "grip_seconds": args.grip_seconds, "closure": args.closure, "seeds": args.seeds,
               "run_seconds": round(time.perf_counter() - start, 1), "rows": rows}
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(payload, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
