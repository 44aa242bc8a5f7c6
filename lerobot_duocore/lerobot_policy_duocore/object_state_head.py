"""An auxiliary training objective: the image tokens must locate the task's objects (`object_state_weight`).

A linear head reads the image tokens z of every camera (the backbone's, before the transformer encoder, so no
other input can supply the answer) and regresses the task's object state e (`observation.environment_state`,
which `astribot-collect` records and the image policy is not given), min-max normalized over the dataset:

    L = L_denoise + lambda * mean_i ((W z + b)_i - e_i)^2

Training only: a deployed policy never runs the head and needs only its cameras and the state. Levine, Finn,
Darrell and Abbeel ("End-to-end training of deep visuomotor policies", 2016) trained their vision layers to
predict object poses for the same reason: with few demonstrations a policy can fit its actions without
locating the objects, by telling the demonstrations apart.
"""

from __future__ import annotations

import numpy as np
import torch.nn.functional as F
from lerobot.configs import NormalizationMode
from torch import Tensor, nn

from lerobot_policy_duocore.relative_chunks import STAT_KEYS, scale_by_stats, stat_buffer

_NEEDS_STATS = ("object_state_weight needs the object state's dataset stats: build the policy with "
                "dataset_stats (lerobot-train does) or load a checkpoint trained with it")


class ObjectStateHead(nn.Module):
    """(B, N, dim) image tokens and the raw (B, E) object state -> the head's mean squared error.

    Args:
        n_tokens / dim: the image tokens per sample (every camera's) and their width.
        size: E, the object state's entries.
        mode: the object state's normalization mode (the config's "ENV").
        stats: its dataset stats; None when the buffers (saved with the weights) come from a checkpoint.
    """

    def __init__(self, n_tokens: int, dim: int, size: int, mode: NormalizationMode,
                 stats: dict[str, np.ndarray] | None = None):
        super().__init__()
        self.mode = mode
        self.head = nn.Linear(n_tokens * dim, size)
        for key in STAT_KEYS:
            value = None if stats is None or stats.get(key) is None else np.asarray(stats[key])
            self.register_buffer(f"env_{key}", stat_buffer(value, (size,)))

    def forward(self, image_tokens: Tensor, env_state: Tensor) -> Tensor:
        stats = {key: getattr(self, f"env_{key}") for key in STAT_KEYS}
        target = scale_by_stats(env_state, stats, self.mode, inverse=False, missing=_NEEDS_STATS)
        return F.mse_loss(self.head(image_tokens.flatten(1)), target)
