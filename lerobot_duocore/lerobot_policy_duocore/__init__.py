"""lerobot_policy_duocore: Astribot Suite's DuoCore-WB policy and RTG trajectory generation for LeRobot.

LeRobot discovers this distribution by its name and imports this package before parsing CLI arguments;
importing it registers the `duocore` policy (`--policy.type=duocore`), the `rtg` processor step (so
saved postprocessors reload) and the `astribot` environment (`--env.type=astribot`).

Layout: the policy (LeRobot's `configuration_` / `modeling_` / `processor_duocore` trio and its parts)
at the top; `rtg/`, the trajectory generation and its processor step; `execution/`, chunk executors
and chunk sources; `data/`, the dataset writer. None of these imports MuJoCo: a trained policy has to
serve a real robot. `sim/` holds what drives the simulated suite (the env config, the async runner,
collect and replay).
"""

from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig
from lerobot_policy_duocore.rtg.processor_rtg import RTGProcessorStep
from lerobot_policy_duocore.sim.astribot_env_config import AstribotEnvConfig

__version__ = "0.1.0"

__all__ = ["AstribotEnvConfig", "DuoCoreConfig", "RTGProcessorStep"]
