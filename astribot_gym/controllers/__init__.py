"""Controllers turn a 20 Hz env action into servo rates over the 50 ms control step."""

from astribot_gym.controllers.action_validation import validate_action
from astribot_gym.controllers.ee_controller import EEController
from astribot_gym.controllers.joint_controller import JointController

__all__ = ["EEController", "JointController", "validate_action"]
