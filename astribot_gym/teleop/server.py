"""The teleoperation server: the browser client over HTTP, input and video over one WebSocket, and the
100 Hz control loop on its own thread."""

from __future__ import annotations

import asyncio
import json
import mimetypes
import threading
import time
from collections import deque
from dataclasses import replace
from http import HTTPStatus
from pathlib import Path

import numpy as np
from websockets.asyncio.server import ServerConnection, serve
from websockets.datastructures import Headers
from websockets.exceptions import ConnectionClosed
from websockets.http11 import Request, Response

from astribot_gym.teleop.messages import TeleopInput, parse_input
from astribot_gym.teleop.recorder import TeleopRecorder
from astribot_gym.teleop.render_worker import RenderWorker
from astribot_gym.teleop.session import TICK_DT, TeleopSession

WEB = Path(__file__).resolve().parent / "web"
#: Input older than this (s) is not followed: the robot holds still (grips released, sticks centred).
STALE_INPUT = 0.25
#: The client's view and status refresh period (s): the dataset's frame rate.
STREAM_PERIOD = 0.05


class TeleopServer:
    """Serves `web/` and the WebSocket endpoint `/ws`, and runs the session's control loop.

    WebSocket protocol: the client sends input messages (JSON text, `messages.parse_input`); a malformed
    one is answered with `{"type": "error", "message": ...}` and ignored. The server sends, every 50 ms,
    the current view as a JPEG (binary message) and a status (JSON text: task, seed, subtasks, recording,
    view, the hands in follow mode, the input-to-servo-command latency). The control loop ticks every
    10 ms on the latest input; input older than `STALE_INPUT` (no client, a silent or disconnected one)
    is not followed: grips released, sticks centred, so the robot holds still.
    """

    def __init__(self, session: TeleopSession, renderer: RenderWorker, recorder: TeleopRecorder,
                 host: str = "127.0.0.1", port: int = 8765):
        self.session, self.renderer, self.recorder = session, renderer, recorder
        self.host, self.port = host, port
        self._lock = threading.Lock()
        self._latest = TeleopInput()
        self._received_at: float | None = None
        self._stop = threading.Event()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._started = threading.Event()
        self.messages = 0
        self.ticks = 0
        self.overruns = 0
        #: Per message the control loop used, the last 10 minutes' worth: (its sent_ms, received at,
        #: first servo command from it at), the last two by `time.perf_counter()` (s).
        self.timings: deque[tuple[float, float, float]] = deque(maxlen=60_000)
        #: What stopped the control loop, if anything.
        self.error: str | None = None

    # ------------------------------------------------------------------------------ control loop
    def submit(self, message: TeleopInput, received_at: float) -> None:
        with self._lock:
            self._latest, self._received_at = message, received_at
            self.messages += 1

    def _control_loop(self) -> None:
        next_tick = time.perf_counter()
        last_input = -float("inf")
        while not self._stop.is_set():
            with self._lock:
                message, received_at, self._received_at = self._latest, self._received_at, None
            if received_at is not None:
                last_input = received_at
            elif time.perf_counter() - last_input > STALE_INPUT:
                message = _neutral(message)
            try:
                events = self.session.tick(message, received_at)
                if received_at is not None:
                    self.timings.append((message.sent_ms, received_at, self.session.commanded_at))
                for event in events:
                    if event == "view":
                        self.renderer.toggle_view()
                    else:
                        self.recorder.handle(event)
            except Exception as error:  # reported in the status; the robot is left where it is
                self.error = f"{type(error).__name__}: {error}"
                return
            self.ticks += 1
            next_tick += TICK_DT
            delay = next_tick - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
            else:
                self.overruns += 1
                if delay < -0.1:  # far behind (a save, a slow machine): start counting again from now
                    next_tick = time.perf_counter()

    # ------------------------------------------------------------------------------------ network
    def status(self) -> dict:
        session, info = self.session, self.session.info
        return {
            "type": "status", "task": session.task, "seed": session.seed, "subtasks": info["subtasks"],
            "subtask_index": info["subtask_index"], "is_success": bool(info["is_success"]),
            "done": session.done, "recording": self.recorder.recording, "saved": self.recorder.saved,
            "view": self.renderer.view, "engaged": {a: session.mapping.engaged(a) for a in ("left", "right")},
            "latency_ms": None if session.command_latency is None else 1e3 * session.command_latency,
            "error": self.error,
        }

    def _http(self, connection: ServerConnection, request: Request) -> Response | None:
        path = request.path.split("?", 1)[0]
        if path == "/ws":
            return None
        file = (WEB / ("index.html" if path == "/" else path.lstrip("/"))).resolve()
        if WEB not in file.parents or not file.is_file():
            return connection.respond(HTTPStatus.NOT_FOUND, f"no such file: {path}\n")
        kind = mimetypes.guess_type(file.name)[0] or "application/octet-stream"
        return Response(200, "OK", Headers({"Content-Type": kind, "Cache-Control": "no-store"}), file.read_bytes())

    async def _handler(self, connection: ServerConnection) -> None:
        sender = asyncio.create_task(self._stream(connection))
        try:
            async for raw in connection:
                received_at = time.perf_counter()
                try:
                    message = parse_input(json.loads(raw))
                except (ValueError, json.JSONDecodeError) as error:
                    await connection.send(json.dumps({"type": "error", "message": str(error)}))
                    continue
                self.submit(message, received_at)
        except ConnectionClosed:
            pass
        finally:
            sender.cancel()

    async def _stream(self, connection: ServerConnection) -> None:
        sent = -1
        while True:
            if self.renderer.jpeg_count != sent and self.renderer.latest_jpeg is not None:
                sent = self.renderer.jpeg_count
                await connection.send(self.renderer.latest_jpeg)
            await connection.send(json.dumps(self.status()))
            await asyncio.sleep(STREAM_PERIOD)

    async def _serve(self) -> None:
        self._loop = asyncio.get_running_loop()
        stop = self._loop.create_future()
        self._stop_future = stop
        async with serve(self._handler, self.host, self.port, process_request=self._http,
                         compression=None) as server:
            self.port = server.sockets[0].getsockname()[1]  # port 0: the one the system chose
            self._started.set()
            await stop

    # ---------------------------------------------------------------------------------- lifecycle
    def start(self) -> None:
        """Start the renderer, the control loop and the server threads; returns once it listens."""
        if not self.renderer.is_alive():
            self.renderer.start()
        self._control = threading.Thread(target=self._control_loop, daemon=True, name="teleop-control")
        self._control.start()
        threading.Thread(target=lambda: asyncio.run(self._serve()), daemon=True, name="teleop-server").start()
        if not self._started.wait(10.0):
            raise RuntimeError(f"the teleoperation server did not start on {self.host}:{self.port}")

    def stop(self) -> None:
        """Stop serving and the control loop, then the renderer (frames submitted so far are rendered)."""
        self._stop.set()
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self._stop_future.set_result, None)
        self._control.join(timeout=5.0)
        self.renderer.stop()


def _neutral(message: TeleopInput) -> TeleopInput:
    """`message` with its grips released, sticks centred and buttons up (triggers kept: the grippers
    hold what they hold)."""
    hands = {side: replace(hand, grip=False) for side, hand in message.hands.items()}
    return replace(message, hands=hands, sticks={side: np.zeros(2) for side in message.sticks},
                   buttons={button: False for button in message.buttons})
