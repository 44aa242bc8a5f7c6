"""Object positions relative to the observed hands: one more condition token (`object_offsets`).

For each listed body o of `observation.environment_state` (its `<o>_x, <o>_y, <o>_z` entries, base frame)
and each hand h (its observed position in `observation.state`, base frame):

    d_{o,h} = p_o - p_h        (metres; 6 values per body: left hand, then right)

each entry min-max normalized to [-1, 1] over the dataset's frames. With `relative_ee` the training target
of a hand is r_k = a_{t+k} - p_h, and a reach to a point fixed on the object is r_k = (a_{t+k} - p_o) + d_{o,h}:
linear in this input. Computed from the hands the policy is given, so under `hand_noise` the displacement
of the observed hand shows up in d exactly as in the target (a policy must read the object to undo it).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from lerobot.configs import NormalizationMode
from lerobot.utils.constants import OBS_ENV_STATE, OBS_STATE
from torch import Tensor, nn

from astribot_gym.conventions import ARMS, STATE_SLICES
from lerobot_policy_duocore.action_targets import read_columns
from lerobot_policy_duocore.relative_chunks import STAT_KEYS, scale_by_stats, stat_buffer

#: The batch key of the offsets (computed by the policy, not a dataset column).
OBS_OBJECT_OFFSETS = "observation.object_offsets"
#: The observed hand positions (x, y, z of the left hand, then the right) among the 43 state entries.
STATE_HAND_POSITIONS = np.concatenate([np.arange(43)[STATE_SLICES[f"ee_{arm}"]][:3] for arm in ARMS])
_NEEDS_STATS = ("object_offsets needs the dataset's stats and names: build the policy with dataset_stats and "
                "dataset_meta (lerobot-train does) or load a checkpoint trained with object_offsets")


def position_entries(names: list[str], bodies: list[str]) -> np.ndarray:
    """(len(bodies), 3) indices of each body's x, y, z among the environment state's `names`; ValueError
    naming the bodies the state has if one is missing."""
    index = {name: i for i, name in enumerate(names)}
    missing = [b for b in bodies if any(f"{b}_{c}" not in index for c in "xyz")]
    if missing:
        present = sorted({n[:-2] for n in names if n.endswith("_x") and n[:-2] + "_z" in index})
        raise ValueError(f"object_offsets names {missing}, whose x, y, z are not in '{OBS_ENV_STATE}' "
                         f"(its bodies: {present})")
    return np.array([[index[f"{b}_{c}"] for c in "xyz"] for b in bodies])


def offsets(hands: np.ndarray | Tensor, objects: np.ndarray | Tensor) -> np.ndarray | Tensor:
    """(B, 6) hand positions and (B, n, 3) object positions -> (B, 6 n): d_{o,h} for each body, each hand."""
    return (objects[:, :, None, :] - hands.reshape(-1, 1, 2, 3)).reshape(len(hands), -1)


def offset_range(root: Path, entries: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Min and max of every offset entry over the frames of the dataset at `root`."""
    data = read_columns(root, [OBS_STATE, OBS_ENV_STATE])
    d = offsets(data[OBS_STATE][:, STATE_HAND_POSITIONS], data[OBS_ENV_STATE][:, entries])
    return d.min(axis=0), d.max(axis=0)


class ObjectOffsets(nn.Module):
    """Normalized state and object state -> the normalized offsets d (B, 6 n).

    Buffers (saved with the weights): the bodies' entry indices, the offsets' range, and the dataset stats
    of the hand positions and of the bodies' positions.

    Args:
        n_bodies: how many bodies (sizes the buffers, so a checkpoint loads without the dataset).
        state_mode / env_mode: the normalization modes of the state and of the object state.
        entries: `position_entries` of the bodies; None when the buffers come from a checkpoint.
        state_stats / env_stats: the dataset stats of the state (43) and of the object state.
        offset_range: `offset_range` over the dataset.
    """

    def __init__(
        self,
        n_bodies: int,
        state_mode: NormalizationMode,
        env_mode: NormalizationMode,
        entries: np.ndarray | None = None,
        state_stats: dict | None = None,
        env_stats: dict | None = None,
        offset_range: tuple[np.ndarray, np.ndarray] | None = None,
    ):
        super().__init__()
        self.modes = {"state": state_mode, "env": env_mode}
        self.register_buffer("entries", torch.full((n_bodies, 3), -1, dtype=torch.long) if entries is None
                             else torch.as_tensor(entries, dtype=torch.long))
        self.register_buffer("hand_entries", torch.as_tensor(STATE_HAND_POSITIONS), persistent=False)
        flat = None if entries is None else np.asarray(entries).reshape(-1)
        for name, stats, picked, size in (("state", state_stats, STATE_HAND_POSITIONS, 6),
                                          ("env", env_stats, flat, 3 * n_bodies)):
            for key in STAT_KEYS:
                missing = stats is None or picked is None or stats.get(key) is None
                value = None if missing else np.asarray(stats[key])[picked]
                self.register_buffer(f"{name}_{key}", stat_buffer(value, (size,)))
        low, high = offset_range if offset_range is not None else (None, None)
        self.register_buffer("offset_min", stat_buffer(low, (6 * n_bodies,)))
        self.register_buffer("offset_max", stat_buffer(high, (6 * n_bodies,)))

    def forward(self, state: Tensor, env_state: Tensor) -> Tensor:
        if (self.entries < 0).any() or torch.isnan(self.offset_min).any():
            raise RuntimeError(_NEEDS_STATS)
        hands = self._unscale(state[:, self.hand_entries], "state")
        objects = self._unscale(env_state[:, self.entries.reshape(-1)], "env").reshape(len(state), -1, 3)
        span = (self.offset_max - self.offset_min).clamp_min(1e-8)
        return 2 * (offsets(hands, objects) - self.offset_min) / span - 1

    def _unscale(self, values: Tensor, name: str) -> Tensor:
        stats = {key: getattr(self, f"{name}_{key}") for key in STAT_KEYS}
        return scale_by_stats(values, stats, self.modes[name], inverse=True, missing=_NEEDS_STATS)

