"""Teleoperation latency: from an input message to the servo command computed from it.

Starts `astribot-teleop`'s server on a task (view streaming on, and recording the three dataset cameras
unless --no-record, without writing a dataset), connects a real WebSocket client in the same process
that streams a scripted two-hand motion at --rate Hz for --seconds, stamping each message with
`time.perf_counter()`, and reports per message the control loop used: send -> servo command (what the
paper's 20 ms bounds) and receive -> servo command, median and p99, plus the control loop's tick rate.

    python benchmarks/teleop_latency.py [--task ThrowToy] [--seconds 20] [--output benchmarks/results/teleop_latency.json]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import math
import platform
import time
from pathlib import Path

import numpy as np
from websockets.asyncio.client import connect

from astribot_gym import conventions as cv
from astribot_gym.tasks import TASKS
from astribot_gym.teleop import RenderWorker, TeleopRecorder, TeleopServer, TeleopSession

GOAL_MS = 20.0


def scripted(t: float, seq: int) -> dict:
    """Both hands in follow mode drawing 5 cm circles, the base creeping forward."""
    hands = {side: {"position": [0.05 * math.cos(t) - 0.05, sign * 0.05 * math.sin(t), 0.0],
                    "quaternion": [1.0, 0.0, 0.0, 0.0], "grip": True, "trigger": 0.0}
             for side, sign in (("left", 1.0), ("right", -1.0))}
    return {"type": "input", "device": "script", "seq": seq, "sent_ms": 1e3 * time.perf_counter(), "hands": hands,
            "sticks": {"left": [0.0, 0.2], "right": [0.0, 0.0]}}


async def stream(port: int, seconds: float, rate: float) -> int:
    async with connect(f"ws://127.0.0.1:{port}/ws") as ws:
        async def drain():
            async for _ in ws:  # the view and status the client would show
                pass
        reader = asyncio.create_task(drain())
        start, seq = time.perf_counter(), 0
        while (now := time.perf_counter()) - start < seconds:
            await ws.send(json.dumps(scripted(now - start, seq)))
            seq += 1
            await asyncio.sleep(max(0.0, start + seq / rate - time.perf_counter()))
        reader.cancel()
        return seq


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="ThrowToy", choices=sorted(TASKS))
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--rate", type=float, default=90.0, help="input messages per second (a Quest's 90 Hz)")
    parser.add_argument("--no-record", dest="record", action="store_false", help="view only, no dataset cameras")
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/teleop_latency.json"))
    args = parser.parse_args()

    session = TeleopSession(args.task, seed=0)
    renderer = RenderWorker(session.model, cameras=cv.CAMERAS if args.record else ())
    server = TeleopServer(session, renderer, TeleopRecorder(session, renderer), port=0)
    server.start()
    while renderer.jpeg_count == 0:
        time.sleep(0.05)
    if args.record:
        server.recorder.handle("record")
    ticks = server.ticks
    sent = asyncio.run(stream(server.port, args.seconds, args.rate))
    ticks, overruns = server.ticks - ticks, server.overruns
    server.stop()
    session.close()

    timings = np.array(list(server.timings)[5:])  # (sent_ms, received_s, commanded_s); skip the warm-up
    end_to_end = 1e3 * timings[:, 2] - timings[:, 0]
    receive = 1e3 * (timings[:, 2] - timings[:, 1])
    results = {
        "send_to_command_ms": {"median": float(np.median(end_to_end)), "p99": float(np.percentile(end_to_end, 99)),
                               "max": float(end_to_end.max())},
        "receive_to_command_ms": {"median": float(np.median(receive)), "p99": float(np.percentile(receive, 99))},
        "messages_sent": sent, "messages_used": len(timings), "tick_hz": ticks / args.seconds,
        "tick_overruns": overruns, "goal_ms": GOAL_MS,
        "setup": {"task": args.task, "seconds": args.seconds, "rate_hz": args.rate, "record_cameras": args.record,
                  "cpu": platform.processor() or platform.machine()},
    }
    e, r = results["send_to_command_ms"], results["receive_to_command_ms"]
    print(f"send -> servo command     median {e['median']:.1f} ms  p99 {e['p99']:.1f} ms  (goal <= {GOAL_MS:.0f} ms)")
    print(f"receive -> servo command  median {r['median']:.1f} ms  p99 {r['p99']:.1f} ms")
    print(f"control loop {results['tick_hz']:.1f} Hz ({overruns} late ticks), {sent} messages sent, "
          f"{len(timings)} used")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
