"""Whole-body control: differential IK on mink with the S1's safety limits."""

from astribot_gym.wbc.com_tipping_limit import ComTippingLimit
from astribot_gym.wbc.config import WholeBodyIKConfig
from astribot_gym.wbc.self_collision import self_collision_pairs
from astribot_gym.wbc.whole_body_ik import WholeBodyIK

__all__ = ["ComTippingLimit", "WholeBodyIK", "WholeBodyIKConfig", "self_collision_pairs"]
