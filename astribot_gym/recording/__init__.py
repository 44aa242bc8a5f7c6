"""Recording demonstrations: the dataset schema and the episode recorder (no LeRobot import here; the
LeRobotDataset writer lives in the plugin, `lerobot_policy_duocore.data`)."""

from astribot_gym.recording.base_perturbation import BasePerturbation
from astribot_gym.recording.episode_recorder import EpisodeRecord, actions_of_step, record_episode
from astribot_gym.recording.schema import ACTION_COLUMNS, EXECUTED_BASE, dataset_features

__all__ = ["ACTION_COLUMNS", "BasePerturbation", "EXECUTED_BASE", "EpisodeRecord", "actions_of_step",
           "dataset_features", "record_episode"]
