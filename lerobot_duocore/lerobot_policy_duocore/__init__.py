"""lerobot_policy_duocore: Astribot Suite's DuoCore-WB policy and RTG trajectory generation for LeRobot.

LeRobot discovers this distribution by its name and imports this package before parsing CLI arguments;
importing it registers the `duocore` policy (`--policy.type=duocore`) and the `astribot` environment
(`--env.type=astribot`). Policy, RTG and processor code must not import MuJoCo: a trained policy has to
serve a real robot.
"""

from lerobot_policy_duocore.astribot_env_config import AstribotEnvConfig
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig

__version__ = "0.1.0"

__all__ = ["AstribotEnvConfig", "DuoCoreConfig"]
