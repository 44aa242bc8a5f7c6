"""The chunk steps of a DART demonstration that its first frame cannot tell (`--policy.perturbation_tolerance`).

The recorder (`astribot_gym.recording.perturbation`) executes a_expert + g n and labels each frame with the
expert's own command, so one frame's label is the expert's correction from where the perturbation has put
the robot. A chunk's later labels, frames k+1 .. k+T-1, also carry what was perturbed after frame k: the
hand targets are shifted by the hands' perturbation integrated since k, and the base's labels answer the
base's displacement by its perturbation since k. That is noise frame k cannot predict, which a diffusion
policy models as part of the chunk's distribution (on StoreCatFood's DART demonstrations it moves the hand
targets by 3.5 / 5.7 / 7.6 cm at the 90th percentile 8 / 16 / 31 steps into a chunk, up to 17 cm). Such
entries are left out of the loss: the hands' blocks of every chunk step j whose hands the perturbation has
moved by more than the tolerance since the chunk's first frame, and the base command's where it has moved
the base so.

Read back per frame f of an episode from the recorded columns (no extra column, so every dataset
recorded so far works; both are zero without DART):
  hands: s_f = p(target before step f+1) - p(label target of f) = (abs_{f+1} - base_{f+1}) - abs_f, with
         abs = `action.ee_abs` and base = `action.ee_delta_base` positions (both arms are shifted alike),
         H_f = sum_{i<f} s_i;
  base:  b_f = (executed - label)(vx, vy) of f times one control step, B_f = sum_{i<f} b_i (base frame);
  entry (k, j) is dropped where |H_{k+j} - H_k| (hands) or |B_{k+j} - B_k| (base) exceeds the tolerance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch import Tensor, nn

from astribot_gym.conventions import ARMS, CONTROL_DT, EE_ACTION_NAMES, EE_ACTION_SLICES
from astribot_gym.recording.schema import ACTION_COLUMNS, EXECUTED
from lerobot_policy_duocore.action_targets import chunk_frames, episode_bounds, read_columns

ABS, DELTA_BASE = ACTION_COLUMNS["ee_abs"], ACTION_COLUMNS["ee_delta_base"]


def perturbation_paths(root: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per frame (ordered by global index): the hands' accumulated perturbation H (F, 3) and the base's B
    (F, 2), in m, zero at each episode's first frame; and the episode index (F,)."""
    data = read_columns(root, [ABS, DELTA_BASE, EXECUTED, "episode_index"])
    arm = EE_ACTION_SLICES[f"ee_{ARMS[0]}"]
    position = slice(arm.start, arm.start + 3)
    labelled = data[ABS][:, position]
    before = labelled - data[DELTA_BASE][:, position]  # the target each step started from
    base = (data[EXECUTED][:, :2] - data[ABS][:, :2]) * CONTROL_DT
    hands, moved = np.zeros_like(labelled), np.zeros_like(base)
    for first, end in episode_bounds(data["episode_index"]):
        shifts = before[first + 1 : end] - labelled[first : end - 1]  # s_f, f = first .. end - 2
        hands[first + 1 : end] = np.cumsum(shifts, axis=0)
        moved[first + 1 : end] = np.cumsum(base[first : end - 1], axis=0)
    return hands, moved, data["episode_index"]


#: Per EE action entry, which accumulated perturbation drops it: 0 the hands', 1 the base's, 2 neither.
SOURCES = np.full(len(EE_ACTION_NAMES), 2)
SOURCES[EE_ACTION_SLICES["base"]] = 1
for _arm in ARMS:
    SOURCES[EE_ACTION_SLICES[f"ee_{_arm}"]] = 0


class PerturbationMask(nn.Module):
    """(B,) global frame indices -> (B, chunk_size, 29): true for the entries of each frame's EE action
    chunk that the perturbation since the chunk's first frame has moved by more than `tolerance` (m).
    `fraction`: the share of the dataset's chunk entries dropped."""

    def __init__(self, root: Path, features: dict, chunk_size: int, tolerance: float):
        super().__init__()
        missing = sorted({ABS, DELTA_BASE, EXECUTED} - set(features))
        if missing:
            raise ValueError(f"perturbation_tolerance reads the recorder's columns {missing}, which the dataset "
                             f"at {root} lacks (datasets recorded by astribot-collect have them)")
        hands, base, episode = perturbation_paths(root)
        frames = chunk_frames(episode, np.arange(len(episode)), chunk_size)
        drift = np.stack([np.linalg.norm(path[frames] - path[:, None], axis=-1) > tolerance
                          for path in (hands, base)], axis=-1)
        drift = np.concatenate([drift, np.zeros_like(drift[..., :1])], axis=-1)  # (F, T, 3): source 2 never
        # Not saved with the policy: training data, rebuilt from the dataset.
        self.register_buffer("drift", torch.as_tensor(drift), persistent=False)
        self.register_buffer("sources", torch.as_tensor(SOURCES), persistent=False)
        self.fraction = float(drift[..., SOURCES].mean())

    def forward(self, index: Tensor) -> Tensor:
        return self.drift[index.to(self.drift.device).long().reshape(-1)][..., self.sources]
