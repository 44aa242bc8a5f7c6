"""Controllers turn a 20 Hz env action into servo targets written at 250 Hz."""

from astribot_gym.controllers.action_validation import validate_action
from astribot_gym.controllers.joint_controller import JointController

__all__ = ["JointController", "validate_action"]
