"""Teleoperated episodes: start, discard and save with the operator's buttons."""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor

from astribot_gym.recording import EpisodeRecord
from astribot_gym.teleop.render_worker import RenderWorker
from astribot_gym.teleop.session import Frame, TeleopSession


class TeleopRecorder:
    """Turns a session's frames into `EpisodeRecord`s (the dataset schema of `astribot-collect`).

    `record` resets the task to the next seed and records from its first frame; `save` hands the
    episode, with the task's verdict, to `save_episode` (which writes it, e.g. the plugin's journaled
    `EpisodeWriter`, on a thread of its own so the control loop goes on) and resets to the next seed; `discard` drops it and resets. With no
    `save_episode` the buttons only reset the task. Seeds count up from `seed`, one per episode
    started, so replay rebuilds each episode's initial state.
    """

    def __init__(self, session: TeleopSession, renderer: RenderWorker,
                 save_episode: Callable[[EpisodeRecord], None] | None = None, seed: int = 0):
        self.session, self.renderer, self.save_episode = session, renderer, save_episode
        self.next_seed = seed
        self.episode: EpisodeRecord | None = None
        self.saved = 0
        self.discarded = 0
        self._writer = ThreadPoolExecutor(1, thread_name_prefix="teleop-save")
        self._writes: list[Future] = []
        session.frame_listeners.append(self._on_frame)

    @property
    def recording(self) -> bool:
        return self.episode is not None

    def handle(self, event: str) -> None:
        """A button: "record", "discard", "save" (others are ignored here)."""
        if event == "record" and not self.recording:
            self._reset()
            self.episode = EpisodeRecord(task=self.session.task, seed=self.session.seed,
                                         instruction=self.session.u.task.instruction)
        elif event == "discard" and self.recording:
            self.renderer.drain()
            self.episode = None
            self.discarded += 1
            self._reset()
        elif event == "save" and self.recording:
            self.renderer.drain()
            episode, self.episode = self.episode, None
            info = self.session.info
            episode.success, episode.subtasks = bool(info["is_success"]), dict(info["subtasks"])
            if self.save_episode is not None and episode.frames:
                self._writes.append(self._writer.submit(self.save_episode, episode))
                self.saved += 1
            self._reset()

    def close(self) -> None:
        """Wait for the episodes being written (an episode still recording is not saved)."""
        self._writer.shutdown(wait=True)
        for write in self._writes:
            write.result()  # raises what a failed write raised

    def _reset(self) -> None:
        self.session.reset(self.next_seed)
        self.next_seed += 1

    def _on_frame(self, frame: Frame) -> None:
        episode = self.episode
        self.renderer.submit(frame, episode.frames.append if episode is not None else None)
