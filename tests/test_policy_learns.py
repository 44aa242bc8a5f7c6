"""A trained policy works, not only a falling loss: DuoCore's `state` preset, fitted to two
demonstrations, solves one of those demonstrations' own seeds in closed loop through RTG. This catches
sign, frame and normalization bugs between the dataset, the policy and the env that no loss shows."""

from __future__ import annotations

import pytest
import torch
from conftest import TINY_REPO, require

require("lerobot_policy_duocore")
from lerobot.datasets.factory import resolve_delta_timestamps  # noqa: E402
from lerobot.datasets.lerobot_dataset import LeRobotDataset, LeRobotDatasetMetadata  # noqa: E402
from lerobot.policies.factory import make_policy, make_pre_post_processors  # noqa: E402

from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig  # noqa: E402
from lerobot_policy_duocore.sim import pipeline  # noqa: E402
from lerobot_policy_duocore.sim.bench_runner import PolicyRunner  # noqa: E402

STEPS = 1500


@pytest.mark.slow
def test_a_state_policy_fitted_to_two_demos_solves_their_seed(tiny_dataset, tmp_path):
    root = pipeline.state_only_dataset(tiny_dataset, tmp_path / "state", TINY_REPO)
    repo = f"{TINY_REPO}-state"
    meta = LeRobotDatasetMetadata(repo, root=root)
    config = DuoCoreConfig(preset="state", device="cpu")
    torch.manual_seed(0)
    policy = make_policy(config, ds_meta=meta)
    pre, post = make_pre_post_processors(config, dataset_stats=meta.stats)
    dataset = LeRobotDataset(repo, root=root, delta_timestamps=resolve_delta_timestamps(config, meta))
    frames = [pre(b) for b in torch.utils.data.DataLoader(dataset, batch_size=len(dataset))][0]
    frames = {k: v for k, v in frames.items() if isinstance(v, torch.Tensor)}
    optimizer = torch.optim.AdamW(policy.parameters(), lr=config.optimizer_lr, weight_decay=config.optimizer_weight_decay)
    policy.train()
    for _ in range(STEPS):
        index = torch.randint(0, len(frames["index"]), (64,))
        loss, _ = policy.forward({k: v[index] for k, v in frames.items()})
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    checkpoint = tmp_path / "pretrained_model"
    for part in (policy, pre, post):
        part.save_pretrained(checkpoint)
    seed = int(dataset[0]["episode_seed"])
    outcome = PolicyRunner(checkpoint, execution="rtg", latency=0.05).run("ThrowToy", seed)
    assert outcome.success, outcome
