"""Whole-body teleoperation in the sim: a browser client (WebXR, gamepad, keyboard) over a WebSocket, the
paper's mapping (clutching per hand, triggers, sticks) and a 100 Hz control loop through the whole-body
controller. Recording into a LeRobotDataset is the plugin's `astribot-teleop --record`."""

from astribot_gym.teleop.mapping import MappingConfig, TeleopMapping
from astribot_gym.teleop.messages import HandInput, TeleopInput, parse_input
from astribot_gym.teleop.recorder import TeleopRecorder
from astribot_gym.teleop.render_worker import RenderWorker
from astribot_gym.teleop.server import TeleopServer
from astribot_gym.teleop.session import TeleopSession

__all__ = ["HandInput", "MappingConfig", "RenderWorker", "TeleopInput", "TeleopMapping", "TeleopRecorder",
           "TeleopServer", "TeleopSession", "parse_input"]
