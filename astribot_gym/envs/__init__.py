"""Gymnasium environments of the suite."""

from astribot_gym.envs.astribot_env import AstribotEnv

__all__ = ["AstribotEnv"]
