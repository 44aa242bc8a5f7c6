"""RTG, the paper's real-time trajectory generation: numpy + qpsolvers, no MuJoCo, no torch.

`RealTimeTrajectoryGenerator` blends timestamped chunks into one velocity-bounded C2 trajectory;
`RTGActionStream` runs it on Astribot actions of any representation (`action_space` documents the
blending space of each component).
"""

from lerobot_policy_duocore.rtg.action_stream import RTGActionStream
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator, RTGUpdate

__all__ = ["RTGActionStream", "RTGConfig", "RTGUpdate", "RealTimeTrajectoryGenerator"]
