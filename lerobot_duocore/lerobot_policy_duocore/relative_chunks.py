"""End-effector targets learned relative to the observed end-effector poses (`relative_ee`, for `ee_abs`).

An absolute chunk of hand targets a_{t+k} (k = 0..T-1, base frame) spans the workspace, so a small error in
normalized units is centimetres: on StoreCatFood's 100 demos a hand's x, y, z span 0.33-0.84 m. Relative to
the hand's observed pose s_t at the chunk's observation, r_k = a_{t+k} - s_t (the 9-D pose vector entry by
entry: position and 6-D rotation, base frame) spans 4-12 cm at k = 0, 14-43 cm at k = 8 and 35-85 cm at
k = 31 there. Each (k, entry) is min-max normalized to [-1, 1] over the dataset's chunks (as LeRobot's
MIN_MAX normalizes a column), so every step of the chunk gets the resolution of its own range:

    train:     x_k = 2 (r_k - lo_k) / (hi_k - lo_k) - 1
    inference: a_{t+k} = s_t + lo_k + (x_k + 1) / 2 (hi_k - lo_k)       (exact inverse)

Everything else in the chunk (base, torso, head, grippers) is left as it is. The policy's inputs and
outputs stay LeRobot's: the normalized state in, the normalized absolute `ee_abs` chunk out.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from lerobot.configs import FeatureType, NormalizationMode, PolicyFeature
from lerobot.processor import NormalizerProcessorStep, TransitionKey, UnnormalizerProcessorStep
from lerobot.processor.converters import create_transition
from lerobot.utils.constants import ACTION, OBS_STATE
from torch import Tensor, nn

from astribot_gym.conventions import ARMS, EE_ACTION_SLICES, STATE_SLICES
from lerobot_policy_duocore.action_targets import episode_last_frames, read_columns

#: The hand-pose entries of the end-effector action (29) and of the Astribot state (43).
ACTION_EE = np.concatenate([np.arange(29)[EE_ACTION_SLICES[f"ee_{arm}"]] for arm in ARMS])
STATE_EE = np.concatenate([np.arange(43)[STATE_SLICES[f"ee_{arm}"]] for arm in ARMS])
#: The dataset stats kept as buffers for LeRobot's normalization modes.
STAT_KEYS = ("min", "max", "mean", "std")
_NEEDS_STATS = ("relative_ee needs the dataset's stats: build the policy with dataset_stats and dataset_meta "
                "(lerobot-train does) or load a checkpoint trained with relative_ee")
#: The position entries (x, y, z of each hand) among the 18 hand entries.
_POSITIONS = [0, 1, 2, 9, 10, 11]


def relative_range(root: Path, action_column: str, chunk_size: int) -> tuple[np.ndarray, np.ndarray]:
    """(chunk_size, 18) min and max of r_k = a_{t+k} - s_t over every frame t of the dataset at `root`, the
    chunk clamped at the episode's last frame like LeRobot's padding."""
    data = read_columns(root, [action_column, OBS_STATE, "episode_index"])
    action = data[action_column][:, ACTION_EE]
    state = data[OBS_STATE][:, STATE_EE]
    last = episode_last_frames(data["episode_index"])
    frames = np.arange(len(action))
    low = np.empty((chunk_size, len(ACTION_EE)))
    high = np.empty_like(low)
    for k in range(chunk_size):
        relative = action[np.minimum(frames + k, last[frames])] - state[frames]
        low[k], high[k] = relative.min(axis=0), relative.max(axis=0)
    return low, high


class RelativeEEChunks(nn.Module):
    """Maps the hand entries of normalized `ee_abs` chunks to and from the relative form above.

    Buffers (saved with the weights): the relative range `relative_min` / `relative_max` (chunk_size, 18),
    in metres and 6-D rotation units, and the action's and the state's dataset stats of the hand entries.

    Args:
        chunk_size: steps per chunk.
        action_mode / state_mode: the normalization modes of the action and of the state.
        action_stats / state_stats: the dataset stats of the action column (29) and of the state (43);
            None when the buffers come from a checkpoint.
        relative: the (low, high) range from `relative_range`, with the stats.
    """

    def __init__(
        self,
        chunk_size: int,
        action_mode: NormalizationMode,
        state_mode: NormalizationMode,
        action_stats: dict | None = None,
        state_stats: dict | None = None,
        relative: tuple[np.ndarray, np.ndarray] | None = None,
    ):
        super().__init__()
        self.modes = {"action": action_mode, "state": state_mode}
        size = len(ACTION_EE)
        for name, stats, entries in (("action", action_stats, ACTION_EE), ("state", state_stats, STATE_EE)):
            for key in STAT_KEYS:
                value = None if stats is None or stats.get(key) is None else np.asarray(stats[key])[entries]
                self.register_buffer(f"{name}_{key}", stat_buffer(value, (size,)))
        low, high = relative if relative is not None else (None, None)
        self.register_buffer("relative_min", stat_buffer(low, (chunk_size, size)))
        self.register_buffer("relative_max", stat_buffer(high, (chunk_size, size)))
        self.register_buffer("action_entries", torch.as_tensor(ACTION_EE), persistent=False)
        self.register_buffer("state_entries", torch.as_tensor(STATE_EE), persistent=False)

    def to_relative(self, chunk: Tensor, state: Tensor) -> Tensor:
        """(B, T, 29) normalized absolute chunk and (B, 43) normalized state -> the chunk with its hand
        entries relative and range-normalized (the denoiser's target)."""
        absolute = self._scale(chunk[..., self.action_entries], "action", inverse=True)
        relative = absolute - self._observed(state)[:, None]
        span = (self.relative_max - self.relative_min).clamp_min(1e-8)
        out = chunk.clone()
        out[..., self.action_entries] = 2 * (relative - self.relative_min) / span - 1
        return out

    def to_absolute(self, chunk: Tensor, state: Tensor) -> Tensor:
        """Inverse of `to_relative`: the denoised chunk -> the normalized absolute `ee_abs` chunk."""
        span = (self.relative_max - self.relative_min).clamp_min(1e-8)
        relative = self.relative_min + (chunk[..., self.action_entries] + 1) / 2 * span
        absolute = relative + self._observed(state)[:, None]
        out = chunk.clone()
        out[..., self.action_entries] = self._scale(absolute, "action", inverse=False)
        return out

    def jitter_observed(self, state: Tensor, std: float) -> Tensor:
        """The (B, 43) normalized state with the hands' observed positions moved by N(0, std^2) metres per
        axis (training augmentation, `hand_noise`): anchored on a displaced hand, the relative target
        a_{t+k} - s~_t can only be met by knowing where the hand should go, not where it is."""
        entries = self.state_entries[_POSITIONS]
        positions = self._scale(state[:, entries], "state", inverse=True, subset=_POSITIONS)
        out = state.clone()
        out[:, entries] = self._scale(positions + std * torch.randn_like(positions), "state", inverse=False,
                                      subset=_POSITIONS)
        return out

    def _observed(self, state: Tensor) -> Tensor:
        """(B, 18) observed hand poses in physical units from the (B, 43) normalized state."""
        return self._scale(state[:, self.state_entries], "state", inverse=True)

    def _scale(self, values: Tensor, name: str, inverse: bool, subset: list[int] | slice = slice(None)) -> Tensor:
        """Normalize (or unnormalize) hand entries (`subset` of the 18) with `name`'s ("action" or "state")
        stats, exactly as LeRobot's processors do."""
        if torch.isnan(self.relative_min).any():
            raise RuntimeError(_NEEDS_STATS)
        stats = {key: getattr(self, f"{name}_{key}")[subset] for key in STAT_KEYS}
        return scale_by_stats(values, stats, self.modes[name], inverse, _NEEDS_STATS)


def scale_by_stats(values: Tensor, stats: dict[str, Tensor], mode: NormalizationMode, inverse: bool,
                   missing: str) -> Tensor:
    """Normalize (or unnormalize, `inverse`) the last axis of `values` with per-entry `stats`, exactly as
    LeRobot's processors do; raises RuntimeError(`missing`) if the stats the mode needs are unset (NaN)."""
    needed = {"MIN_MAX": ("min", "max"), "MEAN_STD": ("mean", "std")}.get(str(mode.value), ())
    if any(torch.isnan(stats[k]).any() for k in needed):
        raise RuntimeError(missing)
    feature = PolicyFeature(type=FeatureType.ACTION, shape=(values.shape[-1],))
    step_type = UnnormalizerProcessorStep if inverse else NormalizerProcessorStep
    step = step_type(features={ACTION: feature}, norm_map={FeatureType.ACTION: mode},
                     stats={ACTION: {k: v.cpu() for k, v in stats.items()}}, device=values.device)
    return step(create_transition(action=values))[TransitionKey.ACTION]


def stat_buffer(value: np.ndarray | None, shape: tuple[int, ...]) -> Tensor:
    """A float32 buffer of `value` (reshaped to `shape`), or NaNs of `shape` to be filled from a checkpoint."""
    if value is None:
        return torch.full(shape, float("nan"))
    return torch.as_tensor(value, dtype=torch.float32).reshape(shape)
