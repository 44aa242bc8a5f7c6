"""Recording demonstrations: the dataset schema and the episode recorder (no LeRobot import here; the
LeRobotDataset writer lives in the plugin, `lerobot_policy_duocore.data`)."""

from astribot_gym.recording.perturbation import Perturbation, perturbed
from astribot_gym.recording.episode_recorder import EpisodeRecord, actions_of_step, record_episode
from astribot_gym.recording.schema import ACTION_COLUMNS, EXECUTED, dataset_features

__all__ = ["ACTION_COLUMNS", "EXECUTED", "EpisodeRecord", "Perturbation", "actions_of_step",
           "dataset_features", "perturbed", "record_episode"]
