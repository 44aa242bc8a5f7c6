"""A trained LeRobot policy as a chunk predictor: one env observation in, one chunk of actions out.

What the async runner (and a real robot's inference process) needs from a policy; no MuJoCo here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

import numpy as np
import torch
from lerobot.configs.policies import PreTrainedConfig
from lerobot.envs.utils import preprocess_observation
from lerobot.policies.factory import get_policy_class, make_pre_post_processors
from lerobot.processor import PolicyProcessorPipeline
from lerobot.utils.constants import OBS_ENV_STATE, OBS_IMAGES

from lerobot_policy_duocore.execution.action_stream import RTGActionStream
from lerobot_policy_duocore.rtg.config import RTGConfig
from lerobot_policy_duocore.rtg.processor_rtg import RTGProcessorStep


class ChunkPolicy(Protocol):
    """observation (the env's dict: `pixels`, `agent_pos`) -> (T, A) actions of `representation`;
    `reset(seed)` starts an episode (a seed makes the policy's sampling repeat). A policy may also
    declare `n_action_steps`, the control steps it executes of each chunk before its next observation
    (LeRobot's meaning; the runner then observes it every n_action_steps / 20 Hz)."""

    representation: str

    def reset(self, seed: int | None = None) -> None: ...
    def __call__(self, observation: dict[str, Any]) -> np.ndarray: ...


class LeRobotChunkPolicy:
    """Any LeRobot policy checkpoint with `predict_action_chunk` (DuoCore, ACT, diffusion, ...).

    A call runs the checkpoint's own pipeline: LeRobot's `preprocess_observation`, the saved
    preprocessor, `predict_action_chunk`, and the saved postprocessor's steps before its `rtg` step
    (unnormalize); the caller executes the chunk (through `rtg_stream()`). Cameras and image size
    come from the policy's input features (`cameras`, `image_size`; none: 0), as does whether it
    observes the task's object state (`environment_state`), the action representation from
    its config (`action_representation`, else the dataset default "ee_delta_ego") and the steps it
    executes of each chunk (`n_action_steps`, LeRobot's field; else 1: a chunk per control step).
    """

    def __init__(self, policy: Any, preprocessor: PolicyProcessorPipeline, postprocessor: PolicyProcessorPipeline,
                 task: str = ""):
        self.policy = policy.eval()
        self.preprocessor = preprocessor
        steps = list(postprocessor.steps)
        cut = next((i for i, s in enumerate(steps) if isinstance(s, RTGProcessorStep)), len(steps))
        self.unnormalize = PolicyProcessorPipeline(steps=steps[:cut], to_transition=postprocessor.to_transition,
                                                   to_output=postprocessor.to_output)
        self.rtg_step: RTGProcessorStep | None = steps[cut] if cut < len(steps) else None
        self.representation = getattr(policy.config, "action_representation", "ee_delta_ego")
        self.n_action_steps = int(getattr(policy.config, "n_action_steps", 1))
        self.task = task
        images = {k: v for k, v in policy.config.input_features.items() if k.startswith(f"{OBS_IMAGES}.")}
        self.cameras = tuple(k.removeprefix(f"{OBS_IMAGES}.") for k in images)
        shapes = {tuple(v.shape[-2:]) for v in images.values()}
        if len(shapes) > 1 or any(h != w for h, w in shapes):
            raise ValueError(f"the policy's cameras must share one square image size, got {shapes}")
        self.image_size = next(iter(shapes))[0] if shapes else 0
        self.environment_state = OBS_ENV_STATE in policy.config.input_features

    @classmethod
    def from_pretrained(cls, path: str | Path, device: str = "cpu", task: str = "") -> LeRobotChunkPolicy:
        """Load a `pretrained_model` folder (what `lerobot-train` writes)."""
        path = Path(path)
        if not (path / "config.json").is_file():
            raise FileNotFoundError(f"{path} is not a LeRobot policy checkpoint (no config.json)")
        config = PreTrainedConfig.from_pretrained(path)
        config.device = device
        policy = get_policy_class(config.type).from_pretrained(path, config=config)
        pre, post = make_pre_post_processors(
            config, pretrained_path=str(path),
            preprocessor_overrides={"device_processor": {"device": device}},
        )
        return cls(policy.to(device), pre, post, task)

    def reset(self, seed: int | None = None) -> None:
        """Reset the policy; `seed` seeds torch's RNG (the sampling noise), as `lerobot-eval` does."""
        self.policy.reset()
        if seed is not None:
            torch.manual_seed(seed)

    @torch.no_grad()
    def __call__(self, observation: dict[str, Any]) -> np.ndarray:
        batch = preprocess_observation(observation)
        batch["task"] = [self.task]
        chunk = self.policy.predict_action_chunk(self.preprocessor(batch))
        return self.unnormalize(chunk)[0].double().cpu().numpy()

    def rtg_stream(self) -> RTGActionStream:
        """The RTG the checkpoint was saved with (its `rtg` postprocessor step), else RTG's defaults."""
        if self.rtg_step is not None:
            step = self.rtg_step
            return RTGActionStream(RTGConfig(**step.rtg), step.representation, step.velocity_limits)
        return RTGActionStream(RTGConfig(), self.representation)
