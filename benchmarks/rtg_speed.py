"""RTG speed: one update (T=32 chunk, D=25) with the fast path vs the generic sparse QP, same run.

A 25-D synthetic chunk stream at the paper's deployment rate (a chunk every 50 ms, 40-50 ms
latency; `chunk_sources.SyntheticChunkSource`) runs through RTG at 250 Hz, once per solver. Timed:
(1) whole `RealTimeTrajectoryGenerator.update` calls (discard, resample, weights, QP, splice) with
solver "fast" and with "clarabel" (the generic formulation with the tight tolerances RTG uses when
it falls back to it); (2) the QP alone on the same recorded problems: `solve_fast` vs
`solve_sparse(..., "clarabel")` at clarabel's default settings (the straightforward formulation),
plus the largest difference between the two solutions; (3) one 250 Hz command sample. The first
`--warmup` updates are not counted.

    python benchmarks/rtg_speed.py [--seconds 30] [--warmup 20]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from lerobot_policy_duocore.execution import chunk_execution as ce
from lerobot_policy_duocore.execution.chunk_sources import SyntheticChunkSource
from lerobot_policy_duocore.rtg.blend_qp import BlendProblem, solve_fast, solve_sparse
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator

RESULTS = Path(__file__).resolve().parent / "results"
DIM, CHUNK = 25, 32


class RecordingRTG(RealTimeTrajectoryGenerator):
    """RTG that keeps every blending problem it solves."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.problems: list[BlendProblem] = []

    def _solve(self, problem):
        self.problems.append(problem)
        return super()._solve(problem)


def summary(seconds: list[float]) -> dict:
    ms = np.asarray(seconds) * 1e3
    return {"median_ms": float(np.median(ms)), "p99_ms": float(np.percentile(ms, 99)), "max_ms": float(ms.max()),
            "count": len(ms)}


def time_calls(fn, items) -> list[float]:
    out = []
    for item in items:
        start = time.perf_counter()
        fn(item)
        out.append(time.perf_counter() - start)
    return out


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=30.0, help="length of the chunk stream")
    parser.add_argument("--warmup", type=int, default=20, help="updates not counted")
    parser.add_argument("--output", type=Path, default=RESULTS / "rtg_speed.json")
    args = parser.parse_args(argv)
    source = SyntheticChunkSource(dim=DIM, chunk_size=CHUNK, duration=args.seconds, period=0.05,
                                  latency_range=(0.04, 0.05), velocity_limit=1.0, seed=1)

    updates, generators = {}, {}
    for solver in ("fast", "clarabel"):
        executor = ce.RTGExecutor(source.velocity_limits, RTGConfig(solver=solver))
        executor.rtg = generators[solver] = RecordingRTG(executor.rtg.config, source.velocity_limits)
        ce.execute(executor, source, source.duration)
        reports = executor.rtg.updates[args.warmup:]
        if any(r.fallback for r in reports):
            raise RuntimeError(f"{solver}: {sum(bool(r.fallback) for r in reports)} updates fell back")
        updates[solver] = summary([r.processing for r in reports])

    problems = generators["fast"].problems[args.warmup:]
    qp_fast = time_calls(solve_fast, problems)
    qp_sparse = time_calls(lambda p: solve_sparse(p, "clarabel"), problems)
    difference = max(float(np.abs(solve_fast(p) - solve_sparse(p, "clarabel")).max()) for p in problems)
    rtg = generators["fast"]
    times = np.linspace(rtg.trajectory.origin, rtg.trajectory.grid_time(rtg.trajectory.last), 2000)
    sample = time_calls(rtg.position, times)

    results = {
        "dim": DIM,
        "chunk_size": CHUNK,
        "free_points_median": float(np.median([len(p.reference) for p in problems])),
        "update": updates,
        "update_speedup_median": updates["clarabel"]["median_ms"] / updates["fast"]["median_ms"],
        "qp": {"fast": summary(qp_fast), "sparse clarabel (default settings)": summary(qp_sparse)},
        "qp_speedup_median": float(np.median(qp_sparse) / np.median(qp_fast)),
        "qp_max_abs_difference": difference,
        "command_sample_us_median": float(np.median(sample) * 1e6),
    }
    print(f"RTG update, T={CHUNK}, D={DIM}, {results['free_points_median']:.0f} free control points, "
          f"{updates['fast']['count']} updates per solver")
    for name, r in [*((f"update {k}", v) for k, v in updates.items()),
                    *((f"QP {k}", v) for k, v in results["qp"].items())]:
        print(f"  {name:40s} median {r['median_ms']:7.3f} ms   p99 {r['p99_ms']:7.3f} ms   max {r['max_ms']:7.3f} ms")
    print(f"  update speed-up {results['update_speedup_median']:.1f}x, QP speed-up {results['qp_speedup_median']:.1f}x "
          f"(max |difference| {difference:.1e}); one 250 Hz command sample "
          f"{results['command_sample_us_median']:.1f} us")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2))
    print(f"wrote {args.output}")
    return results


if __name__ == "__main__":
    main()
