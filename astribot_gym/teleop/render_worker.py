"""Rendering off the control thread: the operator's view as JPEG, and the dataset cameras of recorded frames."""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from fractions import Fraction

import av
import mujoco
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.rendering import CameraRenderer
from astribot_gym.teleop.session import Frame

#: The two views: first person (the head camera) and third person (behind the robot, turning with it).
VIEWS = ("head", "behind")


class JpegEncoder:
    """RGB uint8 images to JPEG bytes (PyAV's MJPEG encoder)."""

    def __init__(self, height: int, width: int, quality: int = 5):
        self._codec = av.CodecContext.create("mjpeg", "w")
        self._codec.width, self._codec.height = width, height
        self._codec.pix_fmt = "yuvj420p"
        self._codec.time_base = Fraction(1, cv.CONTROL_HZ)
        self._codec.qmin = self._codec.qmax = quality  # MJPEG quantizer: 2 (best) .. 31

    def encode(self, image: np.ndarray) -> bytes:
        frame = av.VideoFrame.from_ndarray(image, format="rgb24").reformat(format="yuvj420p")
        return b"".join(bytes(packet) for packet in self._codec.encode(frame))


class RenderWorker(threading.Thread):
    """Renders each submitted `Frame` in its own thread (own MjData and GL contexts): the current view
    into `latest_jpeg`, and, for frames submitted with a callback, the dataset cameras, handing the
    frame's dataset values with its images to the callback. Frames are rendered in submission order;
    frames for the view alone are skipped while others wait (the view never delays a recording)."""

    def __init__(self, model: mujoco.MjModel, view_size: tuple[int, int] = (360, 480),
                 cameras: tuple[str, ...] = cv.CAMERAS, image_size: tuple[int, int] = (224, 224)):
        super().__init__(daemon=True, name="teleop-render")
        self.model = model
        self.view = VIEWS[0]
        self.latest_jpeg: bytes | None = None
        self.jpeg_count = 0
        self._sizes = (view_size, cameras, image_size)
        self._queue: queue.Queue = queue.Queue()
        self.error: BaseException | None = None

    def toggle_view(self) -> None:
        self.view = VIEWS[(VIEWS.index(self.view) + 1) % len(VIEWS)]

    def submit(self, frame: Frame, recorded: Callable[[dict[str, np.ndarray]], None] | None = None) -> None:
        if recorded is None and not self._queue.empty():
            return
        self._queue.put((frame, recorded))

    def stop(self) -> None:
        """Finish the frames submitted so far, free the GL contexts and end the thread."""
        if self.is_alive():
            self._queue.put(None)
            self.join(timeout=30.0)

    def drain(self) -> None:
        """Wait until every submitted frame is rendered."""
        if not self.is_alive():
            raise RuntimeError("the render worker is not running (start() it first)")
        self._queue.join()
        if self.error is not None:
            raise RuntimeError("teleoperation rendering failed") from self.error

    def run(self) -> None:
        (view_h, view_w), cameras, (h, w) = self._sizes
        data = mujoco.MjData(self.model)
        views = {name: CameraRenderer(self.model, (name,), view_h, view_w) for name in VIEWS}
        dataset = CameraRenderer(self.model, cameras, h, w) if cameras else None
        encoder = JpegEncoder(view_h, view_w)
        try:
            while (item := self._queue.get()) is not None:
                self._render(data, views, dataset, encoder, *item)
            self._queue.task_done()
        finally:
            for renderer in (*views.values(), dataset):
                if renderer is not None:
                    renderer.close()

    def _render(self, data: mujoco.MjData, views: dict[str, CameraRenderer], dataset: CameraRenderer | None,
                encoder: JpegEncoder, frame: Frame, recorded: Callable | None) -> None:
        try:
            data.qpos[:] = frame.qpos
            mujoco.mj_forward(self.model, data)
            if recorded is not None:
                images = dataset.render(data) if dataset is not None else {}
                recorded({**frame.values, **{f"observation.images.{c}": images[c] for c in images}})
            view = self.view
            self.latest_jpeg = encoder.encode(views[view].render(data)[view])
            self.jpeg_count += 1
        except Exception as error:  # surfaced by drain(); the control loop keeps running
            self.error = error
        finally:
            self._queue.task_done()
