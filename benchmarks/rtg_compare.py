"""The paper's "Effectiveness of RTG" experiment: five ways to execute one stream of action chunks.

Synchronous execution, naive asynchronous switching, asynchronous with ACT's temporal ensembling,
LeRobot's async aggregate blend and RTG execute the same chunk stream at 250 Hz
(`lerobot_policy_duocore.execution.chunk_execution`). The stream is the documented synthetic policy
(`chunk_sources.SyntheticChunkSource`: chunks of 32 at 20 Hz, per-chunk observation offsets,
intra-chunk jitter, two abrupt scene switches, 0.10-0.18 s latency at an intended 10 Hz, i.e.
~7 Hz effective as in the paper) or, with --chunks, a recording of a trained policy's rollout
(`astribot-async-run --record-chunks`).

Writes the paper's two figures (executed trajectory over the chunks; velocity, with RTG's limit)
and a table: max |velocity| (and whether it exceeds the limit), max jump at a chunk join (the
command's change over the 4 ms tick at which a chunk arrives), RMS jerk, mean deviation from the
latest predicted chunk, and time spent paused.

    python benchmarks/rtg_compare.py [--duration 10] [--seed 0] [--chunks rollout.npz] [--dim 0]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lerobot_policy_duocore.execution import chunk_execution as ce  # noqa: E402
from lerobot_policy_duocore.execution.action_stream import ActionStream, ActionStreamExecutor  # noqa: E402
from lerobot_policy_duocore.execution.chunk_sources import (  # noqa: E402
    RecordedChunkSource,
    SyntheticChunkSource,
)
from lerobot_policy_duocore.rtg.config import RTGConfig  # noqa: E402

RATE = 250.0
RESULTS = Path(__file__).resolve().parent / "results"


def executors(source) -> list[ce.ChunkExecutor]:
    """The five executors; on a recording of actions, each behind its own `ActionStream`."""
    config = RTGConfig(fps=source.fps, output_hz=RATE)
    made = [ce.make_executor(kind, source.velocity_limits, config) for kind in ce.EXECUTOR_KINDS]
    representation = getattr(source, "representation", "")
    if representation:
        return [ActionStreamExecutor(ActionStream(e, representation)) for e in made]
    return made


def metrics(trace: ce.ExecutionTrace, fps: float, limits: np.ndarray) -> dict:
    """The table's row for one trace (all dimensions; velocities per second)."""
    dt = trace.times[1] - trace.times[0]
    steps = np.diff(trace.commands, axis=0)
    velocity = steps / dt
    jerk = np.diff(trace.commands, n=3, axis=0) / dt**3
    arrivals = np.searchsorted(trace.times, [arrival - 1e-9 for _, arrival, _ in trace.chunks])
    joins = arrivals[(arrivals >= 1) & (arrivals < len(trace.times))]
    deviation, covered = np.zeros(len(trace.times)), np.zeros(len(trace.times), dtype=bool)
    for start, arrival, chunk in trace.chunks:  # later chunks overwrite: the latest prediction counts
        window = (trace.times >= max(start, arrival)) & (trace.times <= start + (len(chunk) - 1) / fps)
        if window.any():
            predicted = np.stack([ce.interpolate(chunk, start, fps, t) for t in trace.times[window]])
            deviation[window] = np.abs(trace.commands[window] - predicted).mean(axis=1)
            covered |= window
    max_velocity = np.abs(velocity).max(axis=0)
    return {
        "max_abs_velocity": float(max_velocity.max()),
        "exceeds_velocity_limit": bool(np.any(max_velocity > limits * (1 + 1e-6))),
        "max_jump_at_join": float(np.abs(steps[joins - 1]).max()) if len(joins) else 0.0,
        "rms_jerk": float(np.sqrt(np.mean(jerk**2))),
        "mean_deviation_from_chunks": float(deviation[covered].mean()) if covered.any() else float("nan"),
        "paused_s": float(trace.paused.sum() * dt),
        "chunks": len(trace.chunks),
    }


def plot(traces: list[ce.ExecutionTrace], limits: np.ndarray, fps: float, dim: int, out: Path) -> list[Path]:
    """The paper's two figures for one dimension: trajectories over the chunks, and velocities."""
    colors = plt.get_cmap("tab10")
    paths = []
    for kind in ("trajectories", "velocities"):
        fig, axes = plt.subplots(len(traces), 1, figsize=(11, 2.1 * len(traces)), sharex=True)
        for ax, trace in zip(axes, traces):
            if kind == "trajectories":
                for k, (start, _, chunk) in enumerate(trace.chunks):
                    ax.plot(start + np.arange(len(chunk)) / fps, chunk[:, dim], color=colors(k % 10), lw=0.8, alpha=0.7)
                ax.plot(trace.times, trace.commands[:, dim], color="red", lw=1.6)  # executed
                ax.set_ylabel("action")
            else:
                velocity = np.diff(trace.commands[:, dim]) * RATE
                ax.plot(trace.times[1:], velocity, color="red", lw=1.0)
                for sign in (-1, 1):  # RTG's velocity limit
                    ax.axhline(sign * limits[dim], color="k", ls="--", lw=0.8)
                ax.set_ylabel("velocity (/s)")
            ax.set_title(trace.name, fontsize=10, loc="left")
        axes[-1].set_xlabel("time (s)")
        fig.tight_layout()
        path = out / f"rtg_{kind}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=10.0, help="seconds of synthetic stream")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--chunks", type=Path, help="replay a recorded chunk stream (npz) instead")
    parser.add_argument("--dim", type=int, default=None,
                        help="dimension to plot (default: 0, or the one RTG moves most in a recording)")
    parser.add_argument("--output-dir", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    if args.chunks:
        source = RecordedChunkSource.load(args.chunks)
        described = f"recorded: {args.chunks}"
    else:
        source = SyntheticChunkSource(duration=args.duration, seed=args.seed)
        described = f"synthetic: {source}"
    if args.dim is not None and not 0 <= args.dim < source.dim:
        parser.error(f"--dim must be in [0, {source.dim})")
    limits = np.asarray(source.velocity_limits, dtype=np.float64)
    traces = [ce.execute(e, source, source.duration, RATE) for e in executors(source)]
    if args.dim is None:  # a recording: the dimension RTG moved most, relative to its limit
        args.dim = int(np.argmax(np.ptp(traces[-1].commands, axis=0) / limits)) if args.chunks else 0
    rows = {trace.name: metrics(trace, source.fps, limits) for trace in traces}
    args.output_dir.mkdir(parents=True, exist_ok=True)
    figures = plot(traces, limits, source.fps, args.dim, args.output_dir)

    header = (f"{'method':22s} {'max|v|':>8s} {'>limit':>7s} {'max join':>9s} {'RMS jerk':>10s} "
              f"{'mean dev':>9s} {'paused s':>9s}")
    print(f"chunk stream: {described}\nplotted dimension {args.dim}, its velocity limit {limits[args.dim]:g} /s, "
          f"command rate {RATE:g} Hz\n{header}")
    for name, r in rows.items():
        print(f"{name:22s} {r['max_abs_velocity']:8.3f} {str(r['exceeds_velocity_limit']):>7s} "
              f"{r['max_jump_at_join']:9.4f} {r['rms_jerk']:10.1f} {r['mean_deviation_from_chunks']:9.4f} "
              f"{r['paused_s']:9.2f}")
    results = {"source": described, "rate_hz": RATE, "velocity_limits": limits.tolist(), "plotted_dim": args.dim,
               "methods": rows,
               "figures": [p.name for p in figures]}
    path = args.output_dir / "rtg_compare.json"
    path.write_text(json.dumps(results, indent=2))
    print(f"wrote {path} and {', '.join(str(p) for p in figures)}")
    return results


if __name__ == "__main__":
    main()
