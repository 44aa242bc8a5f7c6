"""Appends recorded episodes to a LeRobotDataset v3 so that every saved episode survives a crash."""

from __future__ import annotations

from pathlib import Path

from lerobot.datasets.lerobot_dataset import LeRobotDataset

from astribot_gym import conventions as cv
from astribot_gym.recording import EpisodeRecord, dataset_features
from lerobot_policy_duocore.data import write_journal


class EpisodeWriter:
    """Writes whole episodes; after each one the dataset is finalized on disk and reopened.

    LeRobot v3 streams episodes into shared parquet / mp4 files that are only valid once `finalize()`
    closes them, so a killed recorder would lose everything since the last finalize. Finalizing after
    every episode (and `LeRobotDataset.resume` to continue, which starts new files) bounds a crash's loss
    to the episode being recorded, and `write_journal` makes each write all-or-nothing: a crash in the
    middle of one is undone when the dataset is opened again (`resume=True` does it; so does
    `write_journal.recover(root)`).

    `environment_state_names` (the task's, `astribot_gym.tasks.environment_state.state_names`) add
    the `observation.environment_state` feature the recorder's frames carry.
    """

    def __init__(
        self,
        repo_id: str,
        root: str | Path,
        image_size: tuple[int, int],
        use_videos: bool = True,
        resume: bool = False,
        cameras: tuple[str, ...] = cv.CAMERAS,
        environment_state_names: tuple[str, ...] = (),
    ):
        self.repo_id = repo_id
        self.root = Path(root)
        exists = (self.root / "meta" / "info.json").exists()
        if exists and not resume:
            raise FileExistsError(f"{self.root} already holds a dataset; pass --resume to add to it")
        if exists:
            write_journal.recover(self.root)
            self.dataset = LeRobotDataset.resume(repo_id, root=self.root)
            expected = dataset_features(cameras, image_size, use_videos, environment_state_names)
            missing = set(expected) - set(self.dataset.meta.features)
            if missing:
                raise ValueError(f"{self.root} was recorded with other features (missing {sorted(missing)})")
        else:
            if self.root.exists() and any(self.root.iterdir()):
                raise FileExistsError(f"{self.root} exists and is not a dataset; choose another --root")
            self.dataset = LeRobotDataset.create(
                repo_id, fps=cv.CONTROL_HZ,
                features=dataset_features(cameras, image_size, use_videos, environment_state_names),
                root=self.root, robot_type="astribot_s1", use_videos=use_videos,
            )

    @property
    def num_episodes(self) -> int:
        return self.dataset.meta.total_episodes

    def recorded_seeds(self) -> list[int]:
        """The `episode_seed` of every episode on disk (to continue without repeating seeds)."""
        if self.num_episodes == 0:
            return []
        reader = LeRobotDataset(self.repo_id, root=self.root)
        seeds = reader.hf_dataset.select_columns(["episode_seed"]).unique("episode_seed")
        return sorted(int(s) for s in seeds)

    def write(self, record: EpisodeRecord) -> None:
        write_journal.begin(self.root)
        for frame in record.frames:
            self.dataset.add_frame({**frame, "task": record.instruction})
        self.dataset.save_episode()
        self.dataset.finalize()
        write_journal.commit(self.root)
        self.dataset = LeRobotDataset.resume(self.repo_id, root=self.root)

    def close(self) -> None:
        self.dataset.finalize()
