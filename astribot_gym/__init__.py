"""astribot-gym: the Astribot S1 and the Astribot Suite tasks on MuJoCo, as Gymnasium environments.

    import gymnasium as gym
    import astribot_gym
    gym.register_envs(astribot_gym)
    env = gym.make("Astribot/S1Empty-v0")

Importing is cheap: environments are registered by name, and nothing is compiled until `gym.make`.
Offscreen rendering defaults to EGL (headless); set MUJOCO_GL before importing to choose another backend.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from gymnasium.envs.registration import register  # noqa: E402

__version__ = "0.1.0"

register(
    id="Astribot/S1Empty-v0",
    entry_point="astribot_gym.envs.astribot_env:AstribotEnv",
    max_episode_steps=400,
)

from astribot_gym.tasks import TASKS  # noqa: E402  (a name table; no MuJoCo import)

for _name in TASKS:
    # Tasks truncate at their own time limit (TaskSpec.episode_seconds).
    register(id=f"Astribot/{_name}-v0", entry_point="astribot_gym.tasks.task_env:TaskEnv", kwargs={"task": _name})
