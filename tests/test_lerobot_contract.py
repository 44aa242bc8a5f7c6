"""DuoCore keeps the contract LeRobot's own policy tests check for its policies (LeRobot v0.6.1
`tests/policies/test_policies.py`): lookup by name, a policy from the config's defaults, save/load to
identical outputs, and `forward` / `select_action` on LeRobot's small dummy features (one 84x84
camera, 6-D state and action: another robot's, not an Astribot)."""

from __future__ import annotations

import inspect
from copy import deepcopy

import pytest
import torch
from conftest import require

require("lerobot_policy_duocore")
from lerobot.configs import FeatureType  # noqa: E402
from lerobot.policies import factory  # noqa: E402
from lerobot.utils.constants import ACTION, OBS_IMAGES, OBS_STATE  # noqa: E402
from lerobot.utils.feature_utils import dataset_to_policy_features  # noqa: E402
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig  # noqa: E402
from lerobot_policy_duocore.modeling_duocore import DuoCorePolicy  # noqa: E402

MOTORS = ["shoulder_pan", "shoulder_lift", "elbow_flex", "wrist_flex", "wrist_roll", "gripper"]
#: LeRobot's `dummy_dataset_metadata` features.
DUMMY_FEATURES = {
    f"{OBS_IMAGES}.laptop": {
        "dtype": "video", "shape": (84, 84, 3), "names": ["height", "width", "channels"]
    },
    ACTION: {"dtype": "float32", "shape": (6,), "names": MOTORS},
    OBS_STATE: {"dtype": "float32", "shape": (6,), "names": MOTORS},
}
#: Action stats, as `make_policy` passes a dataset's (RTG executes actions in their units).
STATS = {ACTION: {"min": -torch.ones(6), "max": torch.ones(6), "mean": torch.zeros(6), "std": torch.ones(6)}}


def dummy_config(**overrides) -> DuoCoreConfig:
    """The default config with the dummy features, as LeRobot's tests set them."""
    config = factory.make_policy_config("duocore", device="cpu", **overrides)
    features = dataset_to_policy_features(DUMMY_FEATURES)
    config.output_features = {k: f for k, f in features.items() if f.type is FeatureType.ACTION}
    config.input_features = {k: f for k, f in features.items() if k not in config.output_features}
    return config


def dummy_batch(batch_size: int = 2, chunk_size: int = 32) -> dict[str, torch.Tensor]:
    generator = torch.Generator().manual_seed(0)
    return {
        f"{OBS_IMAGES}.laptop": torch.rand(batch_size, 3, 84, 84, generator=generator),
        OBS_STATE: torch.randn(batch_size, 6, generator=generator),
        ACTION: torch.rand(batch_size, chunk_size, 6, generator=generator) * 2 - 1,
        f"{ACTION}_is_pad": torch.zeros(batch_size, chunk_size, dtype=torch.bool),
    }


def test_policy_and_config_are_found_by_name():
    policy_cls = factory.get_policy_class("duocore")
    config = factory.make_policy_config("duocore")
    assert policy_cls is DuoCorePolicy and policy_cls.name == "duocore" and type(config) is DuoCoreConfig
    assert inspect.signature(policy_cls.__init__).parameters["config"].annotation is DuoCoreConfig
    assert policy_cls.config_class is DuoCoreConfig
    pre, post = factory.make_pre_post_processors(dummy_config())  # `processor_duocore`, found by LeRobot
    assert pre.steps and post.steps


def test_defaults_build_the_paper_model_on_other_features():
    config = dummy_config()
    assert config.preset == "paper" and config.use_rtg
    assert (config.chunk_size, config.n_action_steps) == (32, 1)  # a new chunk every 50 ms, the paper's 20 Hz
    assert config.n_condition_tokens == 3 * 3 + 1  # 84x84 -> 3x3 cells, plus the state token
    policy = DuoCorePolicy(config)
    assert policy.config.action_feature.shape == (6,)
    assert sum(p.numel() for p in policy.parameters()) > 10_000_000


def test_save_and_load_give_identical_parameters_and_outputs(tmp_path):
    torch.manual_seed(0)
    policy = DuoCorePolicy(dummy_config(), dataset_stats=STATS).eval()
    policy.save_pretrained(tmp_path)
    loaded = DuoCorePolicy.from_pretrained(tmp_path).eval()
    assert type(loaded.config) is DuoCoreConfig and loaded.config.use_rtg
    torch.testing.assert_close(list(loaded.parameters()), list(policy.parameters()), rtol=0, atol=0)
    torch.testing.assert_close(dict(loaded.named_buffers()), dict(policy.named_buffers()), rtol=0, atol=0)
    batch = dummy_batch()
    noise = torch.randn(2, 32, 6, generator=torch.Generator().manual_seed(1))
    expected = policy.predict_action_chunk(batch, noise)
    torch.testing.assert_close(loaded.predict_action_chunk(batch, noise), expected, rtol=0, atol=0)
    actions = []
    for model in (policy, loaded):  # RTG included: the same stream of actions, bit for bit
        model.reset()
        torch.manual_seed(2)
        actions.append(torch.stack([model.select_action(batch) for _ in range(20)]))
    torch.testing.assert_close(actions[1], actions[0], rtol=0, atol=0)


@pytest.mark.parametrize("use_rtg", [True, False])
def test_forward_and_select_action_on_dummy_features(use_rtg):
    """As LeRobot's `test_policy`: a training loss, then actions for a (B, A) step, and neither call
    changes its batch. The `cpu` preset's Astribot defaults (`ee_abs` targets, the base velocity left out
    of the state) give way to the dataset's `action` column and whole state on this other robot."""
    torch.manual_seed(0)
    config = dummy_config(preset="cpu", action_representation="ee_delta_ego", state_exclude=[],
                          use_rtg=use_rtg)
    policy = DuoCorePolicy(config, dataset_stats=STATS)
    batch = dummy_batch()
    before = deepcopy(batch)
    loss, info = policy.forward(batch)
    assert loss.ndim == 0 and torch.isfinite(loss) and info["loss"] == pytest.approx(loss.item())
    loss.backward()
    policy.reset()
    policy.eval()
    observation = {k: v for k, v in batch.items() if k.startswith("observation.")}
    with torch.inference_mode():
        actions = torch.stack([policy.select_action(observation) for _ in range(17)])
    assert actions.shape == (17, 2, 6) and torch.isfinite(actions).all()
    assert set(batch) == set(before) and all(torch.equal(batch[k], before[k]) for k in batch)
