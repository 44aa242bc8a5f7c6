"""Training targets from any action column of a dataset (the action-representation ablations).

LeRobot's data loader chunks only the `action` column (`resolve_delta_timestamps` asks the policy's
`action_delta_indices` for that key alone), while one Astribot dataset stores every representation
(`action` plus `action.ee_delta_base`, `action.ee_abs`, `action.joint`). For another representation
the policy therefore reads the column itself: this table holds it for every frame, normalized
exactly as LeRobot's processors normalize `action`, and gathers the chunk for each sample's global
frame `index`, clamped at the episode's last frame like LeRobot's own padding, with the same
`is_pad` mask. The loader then chunks nothing (`DuoCoreConfig.action_delta_indices` is None): its
per-sample cost fell from 9 ms to 1.4 ms on ThrowToy's state dataset, where it had bounded training.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import torch
from lerobot.configs import FeatureType, NormalizationMode, PolicyFeature
from lerobot.processor import NormalizerProcessorStep, TransitionKey
from lerobot.processor.converters import create_transition
from lerobot.utils.constants import ACTION
from torch import Tensor, nn


def _to_numpy(column: pa.ChunkedArray) -> np.ndarray:
    """A parquet column as an array: (N,) for scalars, (N, D) for fixed-length lists."""
    array = column.combine_chunks()
    if (
        pa.types.is_list(array.type)
        or pa.types.is_large_list(array.type)
        or pa.types.is_fixed_size_list(array.type)
    ):
        return np.asarray(array.flatten()).reshape(len(array), -1)
    return array.to_numpy()


def read_columns(root: Path, columns: list[str]) -> dict[str, np.ndarray]:
    """Columns of every frame of a LeRobotDataset v3 folder, ordered by the global frame `index`."""
    files = sorted((Path(root) / "data").glob("*/*.parquet"))
    if not files:
        raise FileNotFoundError(f"no data files under {Path(root) / 'data'}")
    tables = [pq.read_table(f, columns=["index", *columns]) for f in files]
    index = np.concatenate([_to_numpy(t.column("index")) for t in tables])
    order = np.argsort(index)
    return {
        name: np.concatenate([_to_numpy(t.column(name)) for t in tables])[order]
        for name in ["index", *columns]
    }


def episode_bounds(episode_index: np.ndarray) -> list[tuple[int, int]]:
    """(first, end) frame ranges of the episodes (frames in global index order, each episode's contiguous)."""
    starts = np.flatnonzero(np.r_[True, episode_index[1:] != episode_index[:-1]])
    return list(zip(starts.tolist(), np.r_[starts[1:], len(episode_index)].tolist(), strict=True))


def episode_last_frames(episode_index: np.ndarray) -> np.ndarray:
    """For every frame (ordered by global index), its episode's last frame."""
    bounds = episode_bounds(episode_index)
    return np.repeat([end - 1 for _, end in bounds], [end - first for first, end in bounds])


def chunk_frames(episode_index: np.ndarray, frames: np.ndarray, chunk_size: int) -> np.ndarray:
    """(F, chunk_size) global frames of each of `frames`' chunks: frame k's chunk holds k..k+chunk_size-1,
    clamped at its episode's last frame (LeRobot's padding)."""
    last = episode_last_frames(episode_index)[frames]
    return np.minimum(frames[:, None] + np.arange(chunk_size)[None], last[:, None])


class ActionTargets(nn.Module):
    """Normalized chunks of one action column, looked up by global frame index.

    Args:
        root: the dataset folder.
        column: the action column (e.g. "action.joint").
        stats: the dataset's stats for that column (LeRobot `meta.stats[column]`).
        mode: the normalization mode of actions.
        chunk_size: steps per chunk.
    """

    def __init__(self, root: Path, column: str, stats: dict, mode: NormalizationMode, chunk_size: int):
        super().__init__()
        data = read_columns(root, [column, "episode_index"])
        if np.any(np.diff(data["index"]) != 1) or data["index"][0] != 0:
            raise ValueError(
                f"dataset at {root} has gaps in its frame index; cannot gather {column!r} chunks"
            )
        values = torch.as_tensor(data[column], dtype=torch.float32)
        normalizer = NormalizerProcessorStep(
            features={ACTION: PolicyFeature(type=FeatureType.ACTION, shape=(values.shape[-1],))},
            norm_map={FeatureType.ACTION: mode},
            stats={ACTION: stats},
        )
        normalized = normalizer(create_transition(action=values))[TransitionKey.ACTION]
        last = episode_last_frames(data["episode_index"])
        self.column = column
        self.chunk_size = chunk_size
        # Not saved with the policy: training data, rebuilt from the dataset.
        self.register_buffer("values", normalized, persistent=False)
        self.register_buffer("episode_last", torch.as_tensor(last), persistent=False)
        self.register_buffer("steps", torch.arange(chunk_size), persistent=False)

    def forward(self, index: Tensor) -> tuple[Tensor, Tensor]:
        """(B,) global frame indices -> (B, chunk_size, D) normalized target chunks and their (B, chunk_size)
        padding mask: true for the steps past the episode's last frame (copies of it)."""
        index = index.to(self.values.device).long().reshape(-1)
        if index.min() < 0 or index.max() >= len(self.values):
            raise IndexError(f"frame index outside the dataset's {len(self.values)} frames")
        wanted = index[:, None] + self.steps
        last = self.episode_last[index][:, None]
        return self.values[torch.minimum(wanted, last)], wanted > last
