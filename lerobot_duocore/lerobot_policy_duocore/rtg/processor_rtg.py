"""The `rtg` processor step: RTG as a LeRobot (post-)processor step on action chunks."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field

import numpy as np
import torch
from lerobot.configs import PipelineFeatureType, PolicyFeature
from lerobot.processor import EnvTransition, ProcessorStep, ProcessorStepRegistry, TransitionKey

from lerobot_policy_duocore.execution.action_stream import RTGActionStream
from lerobot_policy_duocore.rtg.config import RTGConfig

#: Complementary-data keys the step reads: the chunk's observation time and the arrival time (s).
OBSERVATION_TIME = "observation_time"
NOW = "now"


@ProcessorStepRegistry.register("rtg")
@dataclass
class RTGProcessorStep(ProcessorStep):
    """Blends each incoming (B, T, A) action chunk into one RTG trajectory per batch row and returns
    the chunk as it will be executed: the actions between the blended targets at the chunk's own
    steps (observation_time + i / fps). (B, A) single actions pass through unchanged: in
    `lerobot-eval` the policy's action queue runs RTG itself (see `DuoCorePolicy`).

    Times come from the transition's complementary data (`observation_time`, `now`, seconds on one
    clock); without them the step uses its clock for both (a delay of zero). Saved with the
    postprocessor through `get_config` (representation, limits, RTG settings); stateful, so `reset`
    (called between episodes; the step also restarts on a batch-size change).

    Attributes:
        representation: the actions' representation (`ee_delta_ego`, ..., `joint`; chunks of another
            size are another robot's targets, see `rtg.action_space.ActionSpace`).
        rtg: `RTGConfig` fields as a dict.
        velocity_limits: blending-space limits (None: `rtg.action_space.default_velocity_limits`).
    """

    representation: str = "ee_delta_ego"
    rtg: dict = field(default_factory=lambda: asdict(RTGConfig()))
    velocity_limits: list[float] | None = None

    def __post_init__(self) -> None:
        self._config = RTGConfig(**self.rtg)
        dim = None if self.velocity_limits is None else len(self.velocity_limits)
        RTGActionStream(self._config, self.representation, self.velocity_limits, dim)  # validates
        self._streams: list[RTGActionStream] = []

    def __call__(self, transition: EnvTransition) -> EnvTransition:
        action = transition.get(TransitionKey.ACTION)
        if not isinstance(action, torch.Tensor) or action.ndim != 3:
            return transition
        extra = transition.get(TransitionKey.COMPLEMENTARY_DATA) or {}
        now = float(extra.get(NOW, time.monotonic()))
        observed = float(extra.get(OBSERVATION_TIME, now))
        if len(self._streams) != action.shape[0]:
            dim = action.shape[2]
            self._streams = [RTGActionStream(self._config, self.representation, self.velocity_limits, dim)
                             for _ in range(action.shape[0])]
        chunks = action.detach().cpu().double().numpy()
        times = observed + np.arange(action.shape[1]) / self._config.fps
        executed = []
        for stream, chunk in zip(self._streams, chunks, strict=True):
            stream.add_chunk(chunk, observed, now)
            executed.append(stream.actions(times))
        out = dict(transition)
        out[TransitionKey.ACTION] = torch.as_tensor(np.stack(executed), dtype=action.dtype, device=action.device)
        return out

    def streams(self) -> list[RTGActionStream]:
        """The per-row RTG streams (for callers that sample the trajectory themselves, e.g. at 250 Hz)."""
        return self._streams

    def reset(self) -> None:
        self._streams = []

    def get_config(self) -> dict:
        return {"representation": self.representation, "rtg": dict(self.rtg), "velocity_limits": self.velocity_limits}

    def transform_features(
        self, features: dict[PipelineFeatureType, dict[str, PolicyFeature]]
    ) -> dict[PipelineFeatureType, dict[str, PolicyFeature]]:
        return features
