"""Executing streams of timestamped action chunks (MuJoCo-free, as on a robot).

`chunk_execution`: the executors compared with RTG (synchronous, naive async, temporal ensembling,
LeRobot's aggregation, RTG) and `execute` on a simulated clock; `chunk_sources`: synthetic and recorded
chunk streams; `action_stream`: an executor on actions of one representation; `chunk_policy`: a LeRobot
checkpoint as a chunk predictor.
"""
