"""lerobot_policy_duocore: Astribot Suite's DuoCore-WB policy and RTG trajectory generation for LeRobot.

LeRobot discovers this distribution by its name and imports this package before parsing CLI arguments;
importing it registers the `duocore` policy (`--policy.type=duocore`), the `astribot` environment
(`--env.type=astribot`) and the `rtg` processor step (so saved postprocessors reload). Policy, RTG and processor code must not import MuJoCo: a trained policy has to
serve a real robot.
"""

from lerobot_policy_duocore.astribot_env_config import AstribotEnvConfig
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig
from lerobot_policy_duocore.processor_rtg import RTGProcessorStep

__version__ = "0.1.0"

__all__ = ["AstribotEnvConfig", "DuoCoreConfig", "RTGProcessorStep"]
