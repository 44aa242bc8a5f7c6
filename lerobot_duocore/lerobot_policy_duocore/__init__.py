"""lerobot_policy_duocore: Astribot Suite's DuoCore-WB policy and RTG trajectory generation for LeRobot.

LeRobot discovers this distribution by its name and imports this package before parsing CLI arguments.
Policy, RTG and processor code must not import MuJoCo: a trained policy has to serve a real robot.
"""

__version__ = "0.1.0"
