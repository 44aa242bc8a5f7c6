"""What drives the MuJoCo suite (astribot_gym): `--env.type=astribot` (`astribot_env_config`), the
async deployment loop (`astribot-async-run`), `astribot-collect` and `astribot-replay`, and a
recorded episode served as a chunk policy (`recorded_chunks`).

The package's other modules never import these (except the env config, registered with LeRobot; it
builds envs only when asked).
"""
