"""RTG, the paper's real-time trajectory generation: numpy + qpsolvers, no MuJoCo, no torch.

`RealTimeTrajectoryGenerator` blends timestamped chunks into one velocity-bounded C2 trajectory;
`action_space` documents the blending space of each component of an Astribot action
(`lerobot_policy_duocore.action_stream.RTGActionStream` runs RTG on actions of any representation).
"""

from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator, RTGUpdate

__all__ = ["RTGConfig", "RTGUpdate", "RealTimeTrajectoryGenerator"]
