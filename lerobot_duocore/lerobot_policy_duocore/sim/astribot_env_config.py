"""`--env.type=astribot`: the suite's tasks for `lerobot-eval` (and training-time evaluation)."""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import gymnasium as gym
from lerobot.configs import FeatureType, PolicyFeature
from lerobot.envs.configs import EnvConfig
from lerobot.utils.constants import ACTION, OBS_ENV_STATE, OBS_IMAGES, OBS_STATE

from astribot_gym import conventions as cv
from astribot_gym.tasks import TASKS, get_task
from astribot_gym.tasks.environment_state import state_names


def make_task_env(gym_id: str, kwargs: dict) -> gym.Env:
    """Builds one env; a module-level function, so async workers import it (and with it the suite)."""
    import astribot_gym  # noqa: F401  (registers the Astribot/* ids in this process)

    return gym.make(gym_id, **kwargs)


@EnvConfig.register_subclass("astribot")
@dataclass
class AstribotEnvConfig(EnvConfig):
    """One task of the suite, observed as LeRobot expects: `pixels` (camera -> H x W x 3 uint8) ->
    `observation.images.<camera>`, `agent_pos` -> `observation.state`, `environment_state` (the task's
    object state; `environment_state=False` leaves it out) -> `observation.environment_state`, and the action of
    `action_representation` ("joint" drives the joint-space action mode, the rest the EE mode).

    Episodes last `episode_length` control steps (None: the task's time limit); `is_success` comes
    from the task's subtasks.
    """

    task: str | None = "StoreCatFood"
    fps: int = cv.CONTROL_HZ
    cameras: tuple[str, ...] = cv.CAMERAS
    image_size: int = 224
    action_representation: str = "ee_delta_ego"
    episode_length: int | None = None
    render_mode: str = "rgb_array"
    environment_state: bool = True
    features: dict[str, PolicyFeature] = field(default_factory=dict)
    features_map: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.task not in TASKS:
            raise ValueError(f"unknown task {self.task!r}; expected one of {sorted(TASKS)}")
        if self.action_representation not in cv.ACTION_REPRESENTATIONS:
            raise ValueError(
                f"unknown action_representation {self.action_representation!r}; expected one of "
                f"{cv.ACTION_REPRESENTATIONS}"
            )
        unknown = set(self.cameras) - set(cv.CAMERAS + cv.OPTIONAL_CAMERAS)
        if unknown:
            raise ValueError(f"cameras must be a subset of {cv.CAMERAS + cv.OPTIONAL_CAMERAS} (empty for a "
                             f"state-based policy), got unknown {sorted(unknown)}")
        if self.episode_length is None:
            self.episode_length = round(get_task(self.task).episode_seconds * cv.CONTROL_HZ)
        if self.episode_length < 1:
            raise ValueError(f"episode_length must be positive, got {self.episode_length}")
        joint = self.action_representation == "joint"
        action_dim = len(cv.JOINT_ACTION_NAMES if joint else cv.EE_ACTION_NAMES)
        self.features = {
            ACTION: PolicyFeature(type=FeatureType.ACTION, shape=(action_dim,)),
            "agent_pos": PolicyFeature(type=FeatureType.STATE, shape=(len(cv.STATE_NAMES),)),
            **({"environment_state": PolicyFeature(type=FeatureType.ENV, shape=(len(state_names(
                get_task(self.task).environment_state)),))} if self.environment_state else {}),
            **{
                f"pixels/{camera}": PolicyFeature(
                    type=FeatureType.VISUAL, shape=(self.image_size, self.image_size, 3)
                )
                for camera in self.cameras
            },
        }
        self.features_map = {
            ACTION: ACTION,
            "agent_pos": OBS_STATE,
            **({"environment_state": OBS_ENV_STATE} if self.environment_state else {}),
            **{f"pixels/{camera}": f"{OBS_IMAGES}.{camera}" for camera in self.cameras},
        }

    @property
    def package_name(self) -> str:
        return "astribot_gym"

    @property
    def gym_id(self) -> str:
        return f"Astribot/{self.task}-v0"

    @property
    def gym_kwargs(self) -> dict:
        joint = self.action_representation == "joint"
        kwargs = {
            "cameras": tuple(self.cameras),
            "image_size": self.image_size,
            "render_mode": self.render_mode,
            "action_mode": "joint" if joint else "ee",
            "max_episode_steps": self.episode_length,
            "environment_state": self.environment_state,
        }
        if not joint:
            kwargs["action_representation"] = self.action_representation
        return kwargs

    def create_envs(
        self, n_envs: int, use_async_envs: bool = False
    ) -> dict[str, dict[int, gym.vector.VectorEnv]]:
        """{"astribot": {0: VectorEnv}}; async workers (forkserver) build their env with `make_task_env`."""
        make_one = functools.partial(
            make_task_env, self.gym_id, {**self.gym_kwargs, "disable_env_checker": True}
        )
        fns = [make_one] * n_envs
        if use_async_envs and n_envs > 1:
            vector = gym.vector.AsyncVectorEnv(
                fns, context="forkserver", autoreset_mode=gym.vector.AutoresetMode.SAME_STEP
            )
        else:
            vector = gym.vector.SyncVectorEnv(fns, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)
        return {self.type: {0: vector}}
