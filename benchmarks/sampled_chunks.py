"""Chunks a checkpoint samples on frames of a LeRobotDataset, gathered as training gathers them."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from torch.utils.data import DataLoader, Subset

from lerobot_policy_duocore.execution.chunk_policy import LeRobotChunkPolicy


def add_sampling_arguments(parser: argparse.ArgumentParser, results: Path) -> None:
    """The arguments every chunk-sampling benchmark takes: the checkpoint, the dataset it trained on,
    the batch size, the sampling noise's seed and the results file (default `results`)."""
    parser.add_argument("--policy.path", dest="policy_path", type=Path, required=True)
    parser.add_argument("--dataset", type=Path, required=True, help="the LeRobotDataset folder it trained on")
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--seed", type=int, default=0, help="seeds the sampling noise")
    parser.add_argument("--output", type=Path, default=results)


def require_episodes(root: Path, episode_index: np.ndarray, episodes: int) -> None:
    """Exit naming the dataset when its `episode_index` column holds fewer than `episodes` episodes."""
    available = int(episode_index.max()) + 1
    if episodes > available:
        raise SystemExit(f"{root} has {available} episodes, not {episodes}")


def sample_chunks(policy: LeRobotChunkPolicy, root: Path, episodes: int, frames: np.ndarray, batch_size: int,
                  seed: int) -> np.ndarray:
    """(F, T, A) unnormalized chunks at the global frame indices `frames` (of the first `episodes`
    episodes at `root`): the checkpoint's saved preprocessor, `predict_action_chunk` with noise seeded
    by `seed`, its saved unnormalizer."""
    dataset = LeRobotDataset("astribot/sampled-chunks", root=root, episodes=list(range(episodes)))
    position = {int(i): n for n, i in enumerate(dataset.hf_dataset["index"])}  # global frame -> item
    loader = DataLoader(Subset(dataset, [position[int(f)] for f in frames]), batch_size=batch_size)
    torch.manual_seed(seed)
    predicted = []
    with torch.no_grad():
        for batch in loader:
            chunk = policy.policy.predict_action_chunk(policy.preprocessor(batch))
            predicted.append(policy.unnormalize(chunk).double().cpu().numpy())
    return np.concatenate(predicted)
