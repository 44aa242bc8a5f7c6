"""MP4 writing through PyAV (H.264 when the bundled FFmpeg has it, else MPEG-4 Part 2)."""

from __future__ import annotations

from pathlib import Path
from types import TracebackType

import av
import numpy as np


class Mp4Writer:
    """Streams uint8 RGB frames (H x W x 3, H and W even) into an MP4 file.

    Use as a context manager; the file is complete once the writer is closed.
    """

    def __init__(self, path: str | Path, fps: int):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fps = fps
        self._container = av.open(str(self.path), mode="w")
        self._stream = None
        self.frames = 0

    def add(self, frame: np.ndarray) -> None:
        frame = np.asarray(frame)
        if frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
            raise ValueError(f"frames must be uint8 H x W x 3, got {frame.dtype} {frame.shape}")
        if frame.shape[0] % 2 or frame.shape[1] % 2:
            raise ValueError(f"frame height and width must be even for yuv420p, got {frame.shape[:2]}")
        if self._stream is None:
            codec = "libx264" if "libx264" in av.codecs_available else "mpeg4"
            self._stream = self._container.add_stream(codec, rate=self._fps)
            self._stream.height, self._stream.width = frame.shape[:2]
            self._stream.pix_fmt = "yuv420p"
            if codec == "libx264":
                self._stream.options = {"crf": "23", "preset": "veryfast"}
        elif frame.shape[:2] != (self._stream.height, self._stream.width):
            raise ValueError(f"frame size changed from {(self._stream.height, self._stream.width)} to {frame.shape[:2]}")
        for packet in self._stream.encode(av.VideoFrame.from_ndarray(frame, format="rgb24")):
            self._container.mux(packet)
        self.frames += 1

    def close(self) -> None:
        if self._container is None:
            return
        if self._stream is not None:
            for packet in self._stream.encode():
                self._container.mux(packet)
        self._container.close()
        self._container = None

    def __enter__(self) -> "Mp4Writer":
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
