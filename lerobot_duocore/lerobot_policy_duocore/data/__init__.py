"""Demonstrations as LeRobotDatasets: the crash-safe episode writer and its write journal.

MuJoCo-free; `lerobot_policy_duocore.sim.collect` records episodes in the sim and writes them here.
"""
