"""RTG, the paper's real-time trajectory generation.

`RealTimeTrajectoryGenerator` blends timestamped chunks into one velocity-bounded C2 trajectory
(numpy + qpsolvers); `action_space` documents the blending space of each component of an Astribot
action; `processor_rtg` is RTG as a LeRobot processor step (the one module here that needs torch).
`execution.action_stream.RTGActionStream` runs RTG on actions of any representation.
"""

from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.generator import RealTimeTrajectoryGenerator, RTGUpdate

__all__ = ["RTGConfig", "RTGUpdate", "RealTimeTrajectoryGenerator"]
