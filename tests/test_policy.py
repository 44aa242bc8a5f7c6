"""DuoCore-WB as a LeRobot policy: architecture, training, save/reload, the CLI and evaluation."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from conftest import TINY_REPO, require

require("lerobot_policy_duocore")
from lerobot.configs import FeatureType, PolicyFeature  # noqa: E402
from lerobot.datasets.factory import resolve_delta_timestamps  # noqa: E402
from lerobot.datasets.lerobot_dataset import LeRobotDataset, LeRobotDatasetMetadata  # noqa: E402
from lerobot.policies.factory import make_policy, make_pre_post_processors  # noqa: E402
from lerobot.processor import TransitionKey, create_transition  # noqa: E402

from astribot_gym import conventions as cv  # noqa: E402
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig  # noqa: E402
from lerobot_policy_duocore.fourier_features import fourier_features, fourier_width  # noqa: E402
from lerobot_policy_duocore.modeling_duocore import DuoCorePolicy  # noqa: E402
from lerobot_policy_duocore.rtg.config import RTGConfig  # noqa: E402
from lerobot_policy_duocore.rtg.processor_rtg import RTGProcessorStep  # noqa: E402

BIN = Path(sys.executable).parent
TORSO = cv.EE_ACTION_SLICES["torso"]
#: A small model on 32x32 views: the same architecture, fast enough for CPU tests; it learns the `action`
#: column (ego deltas), which LeRobot's loader chunks into the tests' batches.
SMALL = dict(
    preset="cpu",
    device="cpu",
    action_representation="ee_delta_ego",
    image_size=32,
    dim_model=128,
    n_heads=4,
    dim_feedforward=512,
    n_encoder_layers=1,
    n_decoder_layers=2,
    dropout=0.0,
)


def paper_features(cameras=cv.CAMERAS, size=224) -> dict[str, PolicyFeature]:
    features = {
        f"observation.images.{c}": PolicyFeature(FeatureType.VISUAL, (3, size, size)) for c in cameras
    }
    features["observation.state"] = PolicyFeature(FeatureType.STATE, (len(cv.STATE_NAMES),))
    return features


def random_batch(features: dict[str, PolicyFeature], batch_size: int) -> dict[str, torch.Tensor]:
    generator = torch.Generator().manual_seed(0)
    return {k: torch.randn(batch_size, *f.shape, generator=generator) for k, f in features.items()}


def from_dataset(root: Path, **overrides):
    """An untrained policy (weights initialised from seed 0) and its processors for the dataset at `root`."""
    torch.manual_seed(0)
    meta = LeRobotDatasetMetadata(TINY_REPO, root=root)
    config = DuoCoreConfig(**{**SMALL, **overrides})
    policy = make_policy(config, ds_meta=meta)
    preprocessor, postprocessor = make_pre_post_processors(config, dataset_stats=meta.stats)
    dataset = LeRobotDataset(TINY_REPO, root=root, delta_timestamps=resolve_delta_timestamps(config, meta))
    return policy, preprocessor, postprocessor, dataset


def first_batch(dataset, batch_size: int = 4) -> dict:
    loader = torch.utils.data.DataLoader(
        dataset, batch_size=batch_size, shuffle=True, generator=torch.Generator().manual_seed(0)
    )
    return next(iter(loader))


def test_the_backbone_is_resnet18_at_width_64_and_a_narrower_copy_below():
    """`backbone_width` 64 is torchvision's ResNet-18 (without pooling and classifier) layer for layer:
    the same weight names and shapes, the same output for the same weights; 32 halves every stage's
    channels (a quarter of the weights) and keeps the stride, so the token grid stays."""
    import torchvision

    from lerobot_policy_duocore.image_tokenizer import ImageTokenizer, resnet_small

    net = torchvision.models.resnet18(weights=None)
    reference = torch.nn.Sequential(*list(net.children())[:-2]).eval()
    ours = resnet_small(use_group_norm=False, width=64).eval()
    assert {k: v.shape for k, v in ours.state_dict().items()} == \
        {k: v.shape for k, v in reference.state_dict().items()}
    reference.load_state_dict(ours.state_dict())
    images = torch.randn(2, 3, 64, 64)
    with torch.no_grad():
        torch.testing.assert_close(ours(images), reference(images))
        narrow = resnet_small(use_group_norm=True, width=32).eval()
        assert narrow(images).shape == (2, 256, 2, 2)
        tokens = ImageTokenizer(128, 64, use_group_norm=False, width=32)(torch.randn(2, 3, 96, 96))
    weights = [sum(p.numel() for p in m.parameters()) for m in (ours, narrow)]
    assert 0.24 < weights[1] / weights[0] < 0.26
    assert tokens.shape == (2, 4, 128)  # resized to 64x64 first: 2x2 cells
    with pytest.raises(ValueError, match="backbone_width"):
        DuoCoreConfig(device="cpu", use_group_norm=True, backbone_width=40)


def test_random_shift_translates_each_image_and_only_in_training():
    """`random_shift`: every image is its own replicate-padded copy cropped at an offset in [-pad, pad]^2
    (offsets differ across the batch); the tokenizer shifts only in training, so inference is as without."""
    import torch.nn.functional as F

    from lerobot_policy_duocore.image_tokenizer import ImageTokenizer
    from lerobot_policy_duocore.random_shift import random_shift

    images = torch.arange(16 * 3 * 8 * 8, dtype=torch.float32).view(16, 3, 8, 8)
    shifted = random_shift(images, 2, torch.Generator().manual_seed(0))
    padded = F.pad(images, (2, 2, 2, 2), mode="replicate")
    offsets = []
    for n in range(16):
        matches = [(dx, dy) for dx in range(5) for dy in range(5)
                   if torch.equal(shifted[n], padded[n, :, dy : dy + 8, dx : dx + 8])]
        assert len(matches) == 1, n
        offsets.append(matches[0])
    assert len(set(offsets)) > 5
    assert random_shift(images, 0) is images
    with pytest.raises(ValueError, match="pad"):
        random_shift(images, -1)
    tokenizer = ImageTokenizer(32, 64, use_group_norm=True, width=16, shift=4)
    plain = ImageTokenizer(32, 64, use_group_norm=True, width=16)
    plain.load_state_dict(tokenizer.state_dict())
    torch.manual_seed(0)
    batch = torch.randn(2, 3, 64, 64)
    with torch.no_grad():
        torch.testing.assert_close(tokenizer.eval()(batch), plain.eval()(batch))
        assert not torch.allclose(tokenizer.train()(batch), plain.train()(batch))
    assert DuoCoreConfig(preset="cpu").image_shift == 4 and DuoCoreConfig().image_shift == 0
    with pytest.raises(ValueError, match="image_shift"):
        DuoCoreConfig(device="cpu", image_shift=-1)


def test_three_224_views_give_148_condition_tokens():
    config = DuoCoreConfig(
        device="cpu",
        input_features=paper_features(),
        output_features={"action": PolicyFeature(FeatureType.ACTION, (29,))},
    )
    assert config.n_condition_tokens == 3 * 49 + 1 == 148
    policy = DuoCorePolicy(config).eval()
    batch = random_batch(paper_features(), 2)
    with torch.no_grad():
        tokens = policy.model.encoder.tokens(batch)
        encoded = policy.model.encoder(batch)
        chunk = policy.predict_action_chunk(batch)
    assert tokens.shape == encoded.shape == (2, 148, 384)
    assert chunk.shape == (2, 32, 29)
    assert torch.isfinite(chunk).all()


def test_camera_embeddings_mark_the_source_view():
    """The same image seen by two cameras gives different tokens (per-camera positional tables)."""
    config = DuoCoreConfig(
        **SMALL,
        input_features=paper_features(size=32),
        output_features={"action": PolicyFeature(FeatureType.ACTION, (29,))},
    )
    policy = DuoCorePolicy(config).eval()
    batch = random_batch(paper_features(size=32), 1)
    batch["observation.images.left_wrist"] = batch["observation.images.head"].clone()
    tokens = policy.model.encoder.tokens(batch)  # 1 token per 32x32 view, then the state token
    assert tokens.shape == (1, 4, 128)
    assert not torch.allclose(tokens[:, 0], tokens[:, 1])


def test_config_rejects_bad_values():
    with pytest.raises(ValueError, match="action_representation"):
        DuoCoreConfig(device="cpu", action_representation="quaternion")
    with pytest.raises(ValueError, match="preset"):
        DuoCoreConfig(device="cpu", preset="tpu")
    with pytest.raises(ValueError, match="n_action_steps"):
        DuoCoreConfig(device="cpu", n_action_steps=40)
    with pytest.raises(ValueError, match="inference_scheduler"):
        DuoCoreConfig(device="cpu", inference_scheduler="Euler")
    with pytest.raises(ValueError, match="prediction_type"):
        DuoCoreConfig(device="cpu", prediction_type="v_prediction")
    with pytest.raises(ValueError, match="input_frequencies"):
        DuoCoreConfig(device="cpu", input_frequencies=-1)
    config = DuoCoreConfig(device="cpu", input_features={}, output_features={})
    with pytest.raises(ValueError, match="camera"):
        config.validate_features()


def test_every_module_outside_sim_imports_without_mujoco():
    """Policy, RTG, execution and data code must serve a real robot: importing any module of the
    plugin outside `sim/` loads neither MuJoCo nor the suite's envs (checked after each import, in a
    fresh interpreter, so the first module that pulls them in is named)."""
    code = """
import importlib, importlib.util, json, sys
from pathlib import Path
root = Path(importlib.util.find_spec("lerobot_policy_duocore").origin).parent
parts = [f.relative_to(root).with_suffix("").parts for f in sorted(root.rglob("*.py"))]
names = [".".join(("lerobot_policy_duocore", *p)).removesuffix(".__init__") for p in parts if p[0] != "sim"]
first = None
for name in names:
    importlib.import_module(name)
    if first is None and any(m in sys.modules for m in ("mujoco", "astribot_gym.envs")):
        first = name
print(json.dumps({"modules": names, "first_to_load_mujoco": first}))
"""
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    report = json.loads(out.splitlines()[-1])
    assert report["first_to_load_mujoco"] is None
    expected = {"modeling_duocore", "rtg.processor_rtg", "execution.chunk_policy", "data.episode_writer"}
    assert {f"lerobot_policy_duocore.{m}" for m in expected} <= set(report["modules"])


def test_select_action_and_chunk_contract(tiny_dataset):
    policy, pre, post, dataset = from_dataset(tiny_dataset, n_action_steps=4)
    policy.eval()
    batch = pre(first_batch(dataset, batch_size=2))
    chunk = policy.predict_action_chunk(batch)
    assert chunk.shape == (2, 32, 29)
    samples = []
    sample = policy.model.sample
    policy.model.sample = lambda *args, **kwargs: samples.append(1) or sample(*args, **kwargs)
    actions = [policy.select_action(batch) for _ in range(9)]
    assert all(a.shape == (2, 29) for a in actions)
    assert len(samples) == 3  # a chunk every n_action_steps = 4 calls
    policy.reset()
    policy.select_action(batch)
    assert len(samples) == 4  # reset drops the queued actions
    assert post(actions[0]).shape == (2, 29)  # unnormalized to the action's units


def test_episode_noise_starts_every_chunk_of_an_episode_from_the_same_noise(tiny_dataset):
    """With `episode_noise` (DDIM) one observation gives one chunk all episode long, and another after
    `reset`; with fresh noise per chunk (the default) two calls differ."""
    policy, pre, _, dataset = from_dataset(tiny_dataset, episode_noise=True)
    policy.eval()
    batch = pre(first_batch(dataset, batch_size=2))
    first = policy.predict_action_chunk(batch)
    torch.testing.assert_close(policy.predict_action_chunk(batch), first, rtol=0, atol=0)
    policy.reset()
    assert not torch.allclose(policy.predict_action_chunk(batch), first)
    policy.config.episode_noise = False
    assert not torch.allclose(policy.predict_action_chunk(batch), policy.predict_action_chunk(batch))


@pytest.mark.parametrize("prediction_type", ["epsilon", "sample"])
def test_training_overfits_a_tiny_batch(tiny_dataset, prediction_type):
    """The denoising loss on a fixed batch (same noise and diffusion steps before and after) falls
    more than 10x in 600 AdamW steps. With sample prediction (the CPU presets') the sampled chunks
    then reproduce the batch's targets; epsilon prediction needs far longer for that (measured: mean
    error 0.43 here after these steps, against 0.009)."""
    torch.manual_seed(0)
    policy, pre, _, dataset = from_dataset(tiny_dataset, prediction_type=prediction_type)
    batch = pre(first_batch(dataset))

    def fixed_loss() -> float:
        state = torch.get_rng_state()
        torch.manual_seed(123)
        with torch.no_grad():
            value = sum(policy.forward(batch)[0].item() for _ in range(8)) / 8
        torch.set_rng_state(state)
        return value

    policy.eval()
    before = fixed_loss()
    optimizer = torch.optim.AdamW(policy.parameters(), lr=1e-3)
    policy.train()
    for _ in range(600):
        loss, _ = policy.forward(batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    policy.eval()
    assert fixed_loss() < before / 10
    if prediction_type == "sample":
        error = (policy.predict_action_chunk(batch) - batch["action"]).abs()[~batch["action_is_pad"]]
        assert error.mean() < 0.05  # normalized units: actions span [-1, 1]


def test_base_loss_weight_weighs_the_base_commands_error(tiny_dataset):
    """With `base_loss_weight` w the loss is the mean of each entry's squared error times its weight (w for
    vx, vy, wz, 1 for the other entries, scaled to average 1): the same noise and diffusion steps give the
    unweighted loss when w is 1, and the base's error counts w times as much as an arm's."""
    weighted, pre, _, dataset = from_dataset(tiny_dataset, base_loss_weight=10.0)
    plain, _, _, _ = from_dataset(tiny_dataset)
    plain.load_state_dict(weighted.state_dict())
    batch = pre(first_batch(dataset))
    errors = {}
    for name, policy in (("weighted", weighted), ("plain", plain)):
        policy.eval()
        captured = {}
        original = policy.model.denoiser.forward

        def denoise(*args, _original=original, _captured=captured):
            _captured["prediction"] = _original(*args)
            return _captured["prediction"]

        policy.model.denoiser.forward = denoise
        torch.manual_seed(7)
        with torch.no_grad():
            errors[name] = (policy.forward(batch)[0].item(), captured["prediction"])
    prediction = errors["plain"][1]
    target = batch["action"]  # (the "sample" prediction of the cpu preset: the clean chunk is the goal)
    keep = ~batch["action_is_pad"]
    squared = ((prediction - target) ** 2)[keep]  # (N, 29)
    weights = torch.ones(29)
    weights[:3] = 10.0
    weights = weights / weights.mean()
    assert errors["plain"][0] == pytest.approx(squared.mean().item(), rel=1e-5)
    assert errors["weighted"][0] == pytest.approx((squared * weights).mean().item(), rel=1e-5)
    with pytest.raises(ValueError, match="base_loss_weight"):
        DuoCoreConfig(device="cpu", base_loss_weight=0.0)


def test_perturbation_tolerance_leaves_the_entries_it_drops_out_of_the_loss(tiny_dataset):
    """With `perturbation_tolerance` the loss is the mean squared error over the chunk entries that are
    neither padding nor dropped by the perturbation mask (`perturbation_mask.py`; its reading of DART
    datasets: tests/test_dart.py). The tiny dataset is unperturbed, so its mask is set here: the hands'
    entries of every step from the fifth on."""
    policy, pre, _, dataset = from_dataset(tiny_dataset, action_representation="ee_abs", perturbation_tolerance=0.01)
    assert policy.perturbation.fraction == 0.0  # (recorded without DART)
    policy.perturbation.drift[:, 4:, 0] = True  # source 0: the hands
    batch = pre(first_batch(_dataset_for(policy.config, tiny_dataset)))
    captured = {}
    original = policy.model.denoiser.forward

    def denoise(*args):
        captured["prediction"] = original(*args)
        return captured["prediction"]

    policy.model.denoiser.forward = denoise
    policy.eval()
    torch.manual_seed(7)
    with torch.no_grad():
        loss = policy.forward(batch)[0].item()
    target, is_pad = policy.targets(batch["index"])
    keep = ~is_pad[..., None].expand_as(target).clone()
    hands = torch.zeros(29, dtype=torch.bool)
    hands[cv.EE_ACTION_SLICES["ee_left"]] = hands[cv.EE_ACTION_SLICES["ee_right"]] = True
    keep[:, 4:, hands] = False
    assert loss == pytest.approx(((captured["prediction"] - target) ** 2)[keep].mean().item(), rel=1e-5)
    with pytest.raises(ValueError, match="perturbation_tolerance"):
        DuoCoreConfig(device="cpu", perturbation_tolerance=-0.01)
    with pytest.raises(ValueError, match="perturbation_tolerance"):
        DuoCoreConfig(device="cpu", action_representation="joint", perturbation_tolerance=0.01)


def test_input_noise_shows_the_policy_noisy_inputs_in_training_only(tiny_dataset):
    """`input_noise`: in training the encoder sees the normalized state and object state plus Gaussian noise
    of that standard deviation (the targets unchanged); in eval the inputs as they are."""
    policy, pre, _, dataset = from_dataset(tiny_dataset, input_noise=0.05, use_environment_state=True)
    batch = pre(first_batch(_dataset_for(policy.config, tiny_dataset), batch_size=16))
    seen = {}
    original = policy.model.encoder.tokens

    def encode(inputs):
        seen.update({k: inputs[k].clone() for k in ("observation.state", "observation.environment_state")
                     if k in inputs})
        return original(inputs)

    policy.model.encoder.tokens = encode
    policy.train()
    policy.forward(batch)
    assert set(seen) == {"observation.state", "observation.environment_state"}
    for key, value in seen.items():
        assert (value - batch[key]).std().item() == pytest.approx(0.05, rel=0.15)
    policy.eval()
    policy.forward(batch)
    for key, value in seen.items():
        torch.testing.assert_close(value, batch[key])
    with pytest.raises(ValueError, match="input_noise"):
        DuoCoreConfig(device="cpu", input_noise=-0.1)


def test_fourier_features_are_the_entries_then_their_sines_and_cosines_at_octaves():
    x = torch.tensor([[0.25, -0.5]])
    angles = torch.pi * torch.tensor([0.25, 0.5, -0.5, -1.0])  # entry-major: x_0 at k = 0, 1, then x_1
    expected = torch.cat([x, angles.sin()[None], angles.cos()[None]], dim=-1)
    torch.testing.assert_close(fourier_features(x, 2), expected)
    assert fourier_features(x, 0) is x
    assert fourier_features(x, 2).shape[-1] == fourier_width(2, 2) == 10


def test_object_state_head_makes_the_images_locate_the_objects_in_training_only(tiny_dataset, tmp_path):
    """`object_state_weight`: in training, loss = denoising + lambda x the MSE of a linear head that reads
    only the image tokens against the dataset's min-max normalized object state (which the policy is not
    given); its gradient reaches the backbone; a deployed policy needs no object state, and a checkpoint
    reloads with the head."""
    policy, pre, post, dataset = from_dataset(tiny_dataset, object_state_weight=2.0)
    meta = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset)
    env = meta.stats["observation.environment_state"]
    assert policy.config.object_state_size == len(env["min"]) == 9  # ThrowToy: the toy's pose
    assert "observation.environment_state" not in policy.config.input_features
    raw = first_batch(dataset)
    batch = pre(raw)
    torch.testing.assert_close(batch["observation.environment_state"], raw["observation.environment_state"])

    policy.train()
    torch.manual_seed(3)
    loss, parts = policy.forward(batch)
    assert loss.item() == pytest.approx(parts["denoise_loss"] + 2.0 * parts["object_state_loss"], rel=1e-5)
    low, high = (torch.as_tensor(env[k], dtype=torch.float32) for k in ("min", "max"))
    target = 2 * (batch["observation.environment_state"] - low) / (high - low) - 1
    head = policy.model.object_state.head

    def image_tokens(inputs):
        return policy.model.encoder.tokens(inputs)[:, : policy.model.encoder.n_image_tokens]

    policy.eval()  # the same image tokens (no random shift) for the two reads below
    tokens = image_tokens(batch)
    expected = torch.nn.functional.mse_loss(head(tokens.flatten(1)), target)
    got = policy.model.object_state(tokens, batch["observation.environment_state"])
    torch.testing.assert_close(got, expected)
    moved_state = {**batch, "observation.state": batch["observation.state"] + 0.5}
    torch.testing.assert_close(image_tokens(moved_state), tokens)  # the head sees the images alone

    policy.train()
    policy.zero_grad()
    policy.model.object_state(image_tokens(batch), batch["observation.environment_state"]).backward()
    assert policy.model.encoder.tokenizer.backbone[0].weight.grad.abs().sum() > 0

    policy.eval()
    deployed = {k: v for k, v in batch.items() if k != "observation.environment_state"}
    noise = torch.randn(4, 32, 29, generator=torch.Generator().manual_seed(1))
    expected_chunk = policy.predict_action_chunk(deployed, noise=noise)
    policy.save_pretrained(tmp_path)
    reloaded = DuoCorePolicy.from_pretrained(tmp_path).eval()
    assert reloaded.config.object_state_size == 9
    got = reloaded.predict_action_chunk(deployed, noise=noise)
    torch.testing.assert_close(got, expected_chunk, rtol=0, atol=0)
    torch.testing.assert_close(reloaded.model.object_state.env_max, high)

    with pytest.raises(ValueError, match="use_environment_state"):
        from_dataset(tiny_dataset, object_state_weight=1.0, use_environment_state=True)
    with pytest.raises(ValueError, match="camera"):
        from_dataset(tiny_dataset, object_state_weight=1.0, cameras=[])
    with pytest.raises(ValueError, match="object_state_weight"):
        DuoCoreConfig(device="cpu", object_state_weight=-1.0)
    no_env = DuoCoreConfig(**SMALL, object_state_weight=1.0, input_features=paper_features(size=32),
                           output_features={"action": PolicyFeature(FeatureType.ACTION, (29,))})
    with pytest.raises(ValueError, match="observation.environment_state"):
        no_env.validate_features()


def test_input_range_floor_widens_nearly_constant_inputs_for_preprocessor_and_policy(tiny_dataset):
    """Every state and object-state entry is normalized with a range of at least the floor, about its
    centre, by the preprocessor and by the policy's own object offsets alike; wider entries and the
    actions keep the dataset's ranges. A state 0.1 beyond an entry's recorded maximum stays within
    2 x 0.1 / floor of 1 in normalized units."""
    floor = 0.5

    def as_array(value) -> np.ndarray:
        return np.asarray(torch.as_tensor(value).cpu(), dtype=np.float64)

    policy, pre, _, dataset = from_dataset(tiny_dataset, use_environment_state=True, object_offsets=["toy"],
                                           input_range_floor=floor)
    raw = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset).stats
    (normalize,) = [s for s in pre.steps if type(s).__name__ == "NormalizerProcessorStep"]
    for key in ("observation.state", "observation.environment_state"):
        low, high = (as_array(raw[key][k]) for k in ("min", "max"))
        got_low, got_high = (as_array(normalize.stats[key][k]) for k in ("min", "max"))
        np.testing.assert_allclose(got_high - got_low, np.maximum(high - low, floor), atol=1e-6)
        np.testing.assert_allclose(got_high + got_low, high + low, atol=1e-6)
        if key == "observation.state":  # both kinds of entry are tested
            assert (high - low < floor).any() and (high - low > floor).any()
    hands = cv.STATE_SLICES["ee_left"].start + np.arange(3)
    np.testing.assert_allclose(as_array(policy.offsets.state_min[:3]),
                               as_array(normalize.stats["observation.state"]["min"])[hands], atol=1e-6)
    np.testing.assert_allclose(as_array(normalize.stats["action"]["min"]), as_array(raw["action"]["min"]), atol=1e-6)
    state = torch.as_tensor(np.asarray(raw["observation.state"]["max"]) + 0.1, dtype=torch.float32)[None]
    batch = pre({**first_batch(dataset, batch_size=1), "observation.state": state})
    assert batch["observation.state"].abs().max() <= 1 + 2 * 0.1 / floor + 1e-4
    with pytest.raises(ValueError, match="input_range_floor"):
        DuoCoreConfig(device="cpu", input_range_floor=-0.1)


@pytest.mark.parametrize("overrides", [{}, {"input_frequencies": 3}], ids=["linear", "fourier"])
def test_checkpoint_reloads_to_identical_outputs(tiny_dataset, tmp_path, overrides):
    policy, pre, post, dataset = from_dataset(tiny_dataset, **overrides)
    policy.eval()
    batch = pre(first_batch(dataset, batch_size=2))
    noise = torch.randn(2, 32, 29, generator=torch.Generator().manual_seed(1))
    expected = post(policy.predict_action_chunk(batch, noise=noise))
    policy.save_pretrained(tmp_path)
    pre.save_pretrained(tmp_path)
    post.save_pretrained(tmp_path)
    assert (tmp_path / "model.safetensors").is_file()
    reloaded = DuoCorePolicy.from_pretrained(tmp_path).eval()
    pre2, post2 = make_pre_post_processors(reloaded.config, pretrained_path=str(tmp_path))
    got = post2(reloaded.predict_action_chunk(pre2(first_batch(dataset, batch_size=2)), noise=noise))
    torch.testing.assert_close(got, expected, rtol=0, atol=0)


def test_rtg_step_reloads_with_the_postprocessor_and_blends_identically(tiny_dataset, tmp_path):
    limits = [1.0] * 29
    policy, pre, post, _ = from_dataset(tiny_dataset, rtg=RTGConfig(smoothing=5.0, blend_decay=0.1),
                                        rtg_velocity_limits=limits)
    pre.save_pretrained(tmp_path)
    post.save_pretrained(tmp_path)
    _, reloaded = make_pre_post_processors(policy.config, pretrained_path=str(tmp_path))
    (step,) = [s for s in reloaded.steps if isinstance(s, RTGProcessorStep)]
    assert step.rtg["smoothing"] == 5.0 and step.rtg["blend_decay"] == 0.1 and step.velocity_limits == limits
    chunks = torch.randn(3, 2, 32, 29, generator=torch.Generator().manual_seed(0)) * 0.1
    outputs = []
    for pipeline in (post, reloaded):
        got = []
        for k, chunk in enumerate(chunks):  # a chunk every 0.4 s, arriving 0.1 s after its observation
            transition = create_transition(action=chunk, complementary_data={"observation_time": 0.4 * k,
                                                                             "now": 0.4 * k + 0.1})
            got.append(pipeline._forward(transition)[TransitionKey.ACTION])
        outputs.append(torch.stack(got))
    assert outputs[0].shape == (3, 2, 32, 29) and torch.isfinite(outputs[0]).all()
    torch.testing.assert_close(outputs[0], outputs[1], atol=1e-3, rtol=0)  # t2 is measured: tiny differences
    single = torch.randn(2, 29)
    torch.testing.assert_close(step(create_transition(action=single))[TransitionKey.ACTION], single)  # passes
    step.reset()
    assert step.streams() == []


def test_select_action_executes_chunks_through_rtg_within_its_limits(tiny_dataset):
    """The policy's action queue issues RTG's targets: consecutive torso targets (summed deltas) never
    move faster than the limits, even when each new chunk disagrees with the last."""
    limits = [5.0] * 29
    limits[TORSO] = [0.2] * 4  # torso: 0.2 rad/s
    policy, pre, post, dataset = from_dataset(tiny_dataset, n_action_steps=4, rtg_velocity_limits=limits)
    policy.eval()
    batch = pre(first_batch(dataset, batch_size=1))
    actions = torch.stack([post(policy.select_action(batch)) for _ in range(40)])[:, 0]
    torso_speed = actions[:, TORSO].abs() * 20  # deltas per 50 ms step -> rad/s
    assert torch.isfinite(actions).all() and torso_speed.max() <= 0.2 * (1 + 1e-4)
    policy.reset()
    assert policy._streams == []


@pytest.mark.parametrize("representation", ["joint", "ee_abs"])
def test_other_representations_train_on_their_dataset_column(tiny_dataset, representation):
    """The targets are the chunks of the chosen column and their padding, exactly as LeRobot's loader
    would chunk it; the loader itself then chunks nothing."""
    policy, pre, post, _ = from_dataset(tiny_dataset, action_representation=representation)
    column = policy.config.action_column
    dims = len(cv.JOINT_ACTION_NAMES if representation == "joint" else cv.EE_ACTION_NAMES)
    assert policy.config.output_features["action"].shape == (dims,)
    meta = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset)
    reference = LeRobotDataset(
        TINY_REPO, root=tiny_dataset, delta_timestamps={column: [i / 20 for i in range(32)]}
    )
    frames = [0, 50, len(reference) - 3]  # one chunk padded past the episode's end
    items = [reference[i] for i in frames]
    got, is_pad = policy.targets(torch.tensor([item["index"] for item in items]))
    torch.testing.assert_close(is_pad, torch.stack([item[f"{column}_is_pad"] for item in items]))
    assert is_pad[-1].any() and not is_pad[0].any()
    assert resolve_delta_timestamps(policy.config, meta) is None
    raw = torch.stack([item[column] for item in items])
    low, high = (torch.as_tensor(meta.stats[column][k], dtype=torch.float32) for k in ("min", "max"))
    expected = (raw - low) / (high - low + 1e-8) * 2 - 1  # LeRobot's MIN_MAX normalization
    torch.testing.assert_close(got, expected, atol=1e-5, rtol=0)
    batch = pre(first_batch(_dataset_for(policy.config, tiny_dataset)))
    loss, _ = policy.forward(batch)
    assert torch.isfinite(loss)
    policy.eval()
    assert post(policy.select_action(batch)).shape == (4, dims)


def _dataset_for(config: DuoCoreConfig, root: Path) -> LeRobotDataset:
    meta = LeRobotDatasetMetadata(TINY_REPO, root=root)
    return LeRobotDataset(TINY_REPO, root=root, delta_timestamps=resolve_delta_timestamps(config, meta))


def run_cli(args: list[str]) -> None:
    result = subprocess.run(args, capture_output=True, text=True)
    assert result.returncode == 0, f"{args[0]} failed:\n{result.stderr[-4000:]}"


def test_lerobot_train_and_eval_run_duocore_offline(tiny_dataset, tmp_path):
    """`lerobot-train --policy.type=duocore` (5 steps) writes a safetensors checkpoint that
    `lerobot-eval --env.type=astribot` runs, with async env workers."""
    out = tmp_path / "train"
    run_cli(
        [
            str(BIN / "lerobot-train"),
            "--policy.type=duocore",
            "--policy.preset=cpu",
            "--policy.image_size=32",
            f"--dataset.repo_id={TINY_REPO}",
            f"--dataset.root={tiny_dataset}",
            "--policy.push_to_hub=false",
            "--policy.device=cpu",
            "--steps=5",
            "--batch_size=2",
            "--num_workers=0",
            "--save_freq=5",
            f"--output_dir={out}",
            "--wandb.enable=false",
        ]
    )
    checkpoint = out / "checkpoints" / "last" / "pretrained_model"
    assert (checkpoint / "model.safetensors").is_file()
    assert json.loads((checkpoint / "config.json").read_text())["type"] == "duocore"
    evaluation = tmp_path / "eval"
    run_cli(
        [
            str(BIN / "lerobot-eval"),
            f"--policy.path={checkpoint}",
            "--env.type=astribot",
            "--env.task=ThrowToy",
            "--env.image_size=48",
            "--env.episode_length=12",
            "--eval.n_episodes=2",
            "--eval.batch_size=2",
            "--eval.use_async_envs=true",
            "--policy.device=cpu",
            f"--output_dir={evaluation}",
        ]
    )
    (info,) = evaluation.glob("eval_info.json")
    metrics = json.loads(info.read_text())["overall"]
    assert metrics["n_episodes"] == 2
    assert np.isfinite(metrics["avg_sum_reward"])
