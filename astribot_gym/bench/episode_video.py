"""An evaluation episode as an MP4: the third-person `follow` view with the subtask status drawn on
it, beside the robot's head camera, one frame per env step (20 Hz)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.rendering import CameraRenderer
from astribot_gym.video import Mp4Writer

VIEWS = ("follow", "head")


def status_text(task: str, seed: int, time: float, info: dict[str, Any]) -> tuple[str, str]:
    """The overlay's two columns: labels, and each subtask's status with its time."""
    labels, values = [task, "time"], [f"seed {seed}", f"{time:5.1f} s"]
    active = info.get("subtask_index", 0)
    for i, (name, status) in enumerate(info["subtasks"].items()):
        seconds = info["subtask_seconds"].get(name)
        if status == "pending" and i == active:
            status = "running"
        labels.append(name)
        values.append(status + (f" ({seconds:.1f} s)" if seconds is not None else ""))
    if info.get("tipped"):
        labels.append("robot")
        values.append("TIPPED")
    return "\n".join(labels), "\n".join(values)


class EpisodeVideo:
    """Writes `path`: per `add` one frame of the views side by side (each `height` x `width`)."""

    def __init__(self, model: mujoco.MjModel, path: str | Path, height: int = 360, width: int = 480):
        self.path = Path(path)
        self._renderer = CameraRenderer(model, VIEWS, height, width)
        self._writer = Mp4Writer(self.path, fps=cv.CONTROL_HZ)

    def add(self, data: mujoco.MjData, task: str, seed: int, info: dict[str, Any]) -> None:
        images = self._renderer.render(data, overlays={"follow": status_text(task, seed, data.time, info)})
        self._writer.add(np.concatenate([images[v] for v in VIEWS], axis=1))

    def close(self) -> None:
        self._writer.close()
        self._renderer.close()
