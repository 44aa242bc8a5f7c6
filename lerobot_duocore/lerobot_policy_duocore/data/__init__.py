"""Demonstrations as LeRobotDatasets: the crash-safe writer, `astribot-collect` and `astribot-replay`.

These tools drive the MuJoCo suite (astribot_gym); the policy and RTG modules of this package never
import them.
"""
