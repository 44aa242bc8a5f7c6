"""The learning loop's pieces: the object state recorded with every demonstration and passed to
`lerobot-eval`, DuoCore's `state` preset (no cameras, two tokens), and `astribot-pipeline` end to end
at toy scale through the real CLIs (collect, lerobot-train, astribot-bench), resumed."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
import torch
from conftest import TINY_REPO, require

require("lerobot_policy_duocore")
from lerobot.configs import FeatureType, PolicyFeature  # noqa: E402
from lerobot.datasets.lerobot_dataset import LeRobotDataset, LeRobotDatasetMetadata  # noqa: E402
from lerobot.policies.factory import make_policy, make_pre_post_processors  # noqa: E402
from lerobot.utils.constants import OBS_ENV_STATE, OBS_STATE  # noqa: E402

import astribot_gym  # noqa: E402, F401
from astribot_gym import conventions as cv  # noqa: E402
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig  # noqa: E402
from lerobot_policy_duocore.modeling_duocore import DuoCorePolicy  # noqa: E402
from lerobot_policy_duocore.sim import pipeline  # noqa: E402
from test_policy import BIN, first_batch, run_cli  # noqa: E402


def test_demonstrations_record_the_object_state(tiny_dataset):
    dataset = LeRobotDataset(TINY_REPO, root=tiny_dataset)
    feature = dataset.meta.features[OBS_ENV_STATE]
    assert feature["names"][:3] == ["toy_x", "toy_y", "toy_z"] and tuple(feature["shape"]) == (9,)
    frame = dataset[0]
    env = gym.make("Astribot/ThrowToy-v0", cameras=(), environment_state=True)
    obs, _ = env.reset(seed=int(frame["episode_seed"]))
    np.testing.assert_allclose(frame[OBS_ENV_STATE].numpy(), obs["environment_state"], atol=1e-6)
    env.close()


def test_the_state_preset_does_not_see_the_base_velocity(tiny_dataset):
    """A policy copies the measured base velocity into its base command (a base at rest stays at rest):
    the state preset's chunks must not depend on it, and do on every other state entry it keeps."""
    meta = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset)
    torch.manual_seed(0)
    policy = make_policy(DuoCoreConfig(preset="state", device="cpu"), ds_meta=meta).eval()
    assert policy.config.state_exclude == list(cv.BASE_VELOCITY_NAMES)
    assert policy.model.encoder.vector_in[0].in_features == len(cv.STATE_NAMES) - 3
    batch = {OBS_STATE: torch.rand(2, len(cv.STATE_NAMES)), OBS_ENV_STATE: torch.rand(2, meta.shapes[OBS_ENV_STATE][0])}

    def chunk(**changes: float) -> torch.Tensor:
        changed = {k: v.clone() for k, v in batch.items()}
        for name, value in changes.items():
            changed[OBS_STATE][:, cv.STATE_NAMES.index(name)] = value
        torch.manual_seed(1)
        with torch.no_grad():
            return policy.predict_action_chunk(changed)

    torch.testing.assert_close(chunk(), chunk(base_vx=5.0, base_vy=-5.0, base_wz=5.0), rtol=0, atol=0)
    assert not torch.allclose(chunk(), chunk(torso_1=5.0))
    # the paper preset sees the whole state, as the paper's policy does ("including base motion")
    assert DuoCoreConfig(preset="paper", device="cpu").state_indices is None
    with pytest.raises(ValueError, match="not Astribot state entries"):
        make_policy(DuoCoreConfig(preset="state", state_exclude=["base_speed"], device="cpu"), ds_meta=meta)
    other_robot = DuoCoreConfig(preset="state", device="cpu", use_environment_state=False,
                                input_features={OBS_STATE: PolicyFeature(FeatureType.STATE, (6,))},
                                output_features={"action.ee_abs": PolicyFeature(FeatureType.ACTION, (29,))})
    with pytest.raises(ValueError, match="needs the Astribot state"):
        other_robot.validate_features()


def test_the_state_preset_sees_no_camera_and_two_tokens(tiny_dataset):
    meta = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset)
    config = DuoCoreConfig(preset="state", device="cpu")
    policy = make_policy(config, ds_meta=meta)
    assert not config.image_features and config.n_condition_tokens == 2
    # the recipe of the README's results: absolute EE targets, lr 5e-4 after 200 warm-up steps
    assert (config.action_representation, config.optimizer_lr, config.scheduler_warmup_steps) == ("ee_abs", 5e-4, 200)
    assert DuoCoreConfig(preset="state", device="cpu", optimizer_lr=1e-3).optimizer_lr == 1e-3  # explicit wins
    # executed 16 steps (0.8 s) of each chunk before the next observation, as its measured rows ran
    assert config.n_action_steps == DuoCoreConfig(preset="cpu").n_action_steps == 16
    assert set(config.input_features) == {OBS_STATE, OBS_ENV_STATE}
    assert not hasattr(policy.model.encoder, "tokenizer")
    with pytest.raises(ValueError, match="not in the dataset"):
        make_policy(DuoCoreConfig(preset="cpu", cameras=["nope"], device="cpu"), ds_meta=meta)
    from lerobot.datasets.factory import resolve_delta_timestamps

    batch = first_batch(LeRobotDataset(TINY_REPO, root=tiny_dataset,
                                       delta_timestamps=resolve_delta_timestamps(config, meta)))
    loss, _ = policy.forward({k: v for k, v in batch.items() if isinstance(v, torch.Tensor)})
    assert torch.isfinite(loss)


def test_relative_ee_learns_hand_targets_relative_to_the_observed_hands(tiny_dataset, tmp_path):
    """`relative_ee`: the denoiser's hand targets are offsets from the observed hands, each chunk step
    scaled by its own range over the dataset (centimetres at the first steps); the policy still outputs
    absolute targets, which move with the observed hands, and the ranges reload with the checkpoint.
    `hand_noise` displaces the observed hand positions, and nothing else, in training."""
    meta = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset)
    torch.manual_seed(0)
    assert not DuoCoreConfig(preset="state").relative_ee  # the measured recipe of the README's rows
    policy = make_policy(DuoCoreConfig(preset="state", relative_ee=True, device="cpu"), ds_meta=meta).eval()
    relative = policy.relative
    span = relative.relative_max - relative.relative_min  # (32, 18), metres for positions
    absolute_span = torch.as_tensor(meta.stats["action.ee_abs"]["max"] - meta.stats["action.ee_abs"]["min"])
    hand_positions = [0, 1, 2, 9, 10, 11]
    first, absolute = span[0, hand_positions].mean(), absolute_span[relative.action_entries][hand_positions].mean()
    assert first < absolute / 3 and first < span[-1, hand_positions].mean()
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=meta.stats)
    dataset = LeRobotDataset(TINY_REPO, root=tiny_dataset)
    frames = torch.arange(0, len(dataset), 7)
    state = pre({OBS_STATE: torch.stack([dataset[int(i)][OBS_STATE] for i in frames])})[OBS_STATE]
    target, _ = policy.targets(frames)
    encoded = relative.to_relative(target, state)
    assert encoded.abs().max() <= 1 + 1e-5  # the ranges cover every chunk of the dataset
    torch.testing.assert_close(relative.to_absolute(encoded, state), target, atol=1e-5, rtol=0)
    entries = relative.action_entries
    torch.testing.assert_close(encoded[..., [i for i in range(29) if i not in entries]],
                               target[..., [i for i in range(29) if i not in entries]], rtol=0, atol=0)
    # a chunk's hand targets follow the observed hands: 3 cm further forward, 3 cm further forward
    moved = state.clone()
    x_left = cv.STATE_NAMES.index("ee_left_x")
    scale = 2 / (meta.stats[OBS_STATE]["max"][x_left] - meta.stats[OBS_STATE]["min"][x_left])
    moved[:, x_left] += 0.03 * scale
    shift = relative._scale(relative.to_absolute(encoded, moved)[..., entries], "action", inverse=True) - \
        relative._scale(target[..., entries], "action", inverse=True)
    torch.testing.assert_close(shift[..., 0], torch.full_like(shift[..., 0], 0.03), atol=1e-5, rtol=0)
    assert shift[..., 1:].abs().max() < 1e-5
    # reloaded from its checkpoint (no dataset): the same ranges and chunks
    policy.save_pretrained(tmp_path)
    reloaded = DuoCorePolicy.from_pretrained(tmp_path).eval()
    torch.testing.assert_close(reloaded.relative.state_dict(), relative.state_dict(), rtol=0, atol=0)
    batch = {OBS_STATE: state[:2], OBS_ENV_STATE: torch.zeros(2, meta.shapes[OBS_ENV_STATE][0])}
    noise = torch.randn(2, 32, 29, generator=torch.Generator().manual_seed(1))
    torch.testing.assert_close(reloaded.predict_action_chunk(batch, noise), policy.predict_action_chunk(batch, noise),
                               rtol=0, atol=0)
    # hand_noise: training displaces the observed hand positions only, by the given standard deviation
    many = state[:1].repeat(4000, 1)
    torch.manual_seed(2)
    jittered = relative.jitter_observed(many, 0.02)
    moved_by = relative._observed(jittered) - relative._observed(many)
    positions = [0, 1, 2, 9, 10, 11]
    torch.testing.assert_close(moved_by[:, positions].std(0), torch.full((6,), 0.02), atol=1e-3, rtol=0)
    assert moved_by[:, [i for i in range(18) if i not in positions]].abs().max() < 1e-5
    kept = [i for i in range(43) if i not in relative.state_entries[positions].tolist()]
    torch.testing.assert_close(jittered[:, kept], many[:, kept], rtol=0, atol=0)
    with pytest.raises(ValueError, match="set relative_ee"):
        DuoCoreConfig(preset="state", hand_noise=0.02)  # the preset's relative_ee is off
    with pytest.raises(ValueError, match="hand_noise must be >= 0"):
        DuoCoreConfig(preset="state", relative_ee=True, hand_noise=-0.01)
    with pytest.raises(ValueError, match="relative_ee needs action_representation 'ee_abs'"):
        make_policy(DuoCoreConfig(preset="state", relative_ee=True, action_representation="joint", device="cpu"),
                    ds_meta=meta)
    untrained = DuoCorePolicy(DuoCoreConfig(preset="state", relative_ee=True, device="cpu",
                                            input_features=policy.config.input_features,
                                            output_features=policy.config.output_features)).eval()
    with pytest.raises(RuntimeError, match="relative_ee needs the dataset's stats"):
        untrained.predict_action_chunk(batch)


def test_object_offsets_give_the_objects_relative_to_the_observed_hands(tiny_dataset, tmp_path):
    """`object_offsets`: one more token, p_o - p_h for each listed body and hand (base frame), min-max
    normalized over the dataset; moving the object or a hand moves it by exactly that much; the chunks
    depend on it; it reloads with the checkpoint; a body the object state lacks is named."""
    meta = LeRobotDatasetMetadata(TINY_REPO, root=tiny_dataset)
    torch.manual_seed(0)
    config = DuoCoreConfig(preset="state", object_offsets=["toy"], device="cpu")
    policy = make_policy(config, ds_meta=meta).eval()
    assert config.n_condition_tokens == 3 and policy.model.encoder.vector_in[2].in_features == 6
    pre, _ = make_pre_post_processors(policy.config, dataset_stats=meta.stats)
    dataset = LeRobotDataset(TINY_REPO, root=tiny_dataset)
    frames = [dataset[i] for i in range(0, len(dataset), 7)]
    keys = (OBS_STATE, OBS_ENV_STATE)
    batch = pre({key: torch.stack([f[key] for f in frames]) for key in keys})
    batch = {key: batch[key] for key in keys}
    d = policy.offsets(batch[OBS_STATE], batch[OBS_ENV_STATE])
    assert d.shape == (len(frames), 6) and d.abs().max() <= 1 + 1e-5  # the range covers the dataset
    raw = {key: torch.stack([f[key] for f in frames]) for key in keys}
    expected = raw[OBS_ENV_STATE][:, None, :3] - raw[OBS_STATE][:, [cv.STATE_NAMES.index(f"ee_{arm}_{c}")
                                                                    for arm in cv.ARMS for c in "xyz"]].view(-1, 2, 3)
    span = policy.offsets.offset_max - policy.offsets.offset_min
    torch.testing.assert_close((d + 1) / 2 * span + policy.offsets.offset_min, expected.flatten(1), atol=1e-5, rtol=0)
    # the toy 2 cm further along x: both hands' x offsets grow by 2 cm, nothing else moves
    moved = {k: v.clone() for k, v in batch.items()}
    scale = 2 / (meta.stats[OBS_ENV_STATE]["max"][0] - meta.stats[OBS_ENV_STATE]["min"][0])
    moved[OBS_ENV_STATE][:, 0] += 0.02 * scale
    change = (policy.offsets(moved[OBS_STATE], moved[OBS_ENV_STATE]) - d) / 2 * span
    torch.testing.assert_close(change[:, [0, 3]], torch.full((len(frames), 2), 0.02), atol=1e-5, rtol=0)
    assert change[:, [1, 2, 4, 5]].abs().max() < 1e-5
    noise = torch.randn(2, 32, 29, generator=torch.Generator().manual_seed(1))
    two = {k: v[:2] for k, v in batch.items()}
    before, kept = policy.predict_action_chunk(two, noise), policy.offsets.offset_min.clone()
    policy.offsets.offset_min[0] -= 0.5  # the token reaches the chunk
    assert not torch.allclose(policy.predict_action_chunk(two, noise), before)
    policy.offsets.offset_min.copy_(kept)
    policy.save_pretrained(tmp_path)
    reloaded = DuoCorePolicy.from_pretrained(tmp_path).eval()
    torch.testing.assert_close(reloaded.offsets.state_dict(), policy.offsets.state_dict(), rtol=0, atol=0)
    torch.testing.assert_close(reloaded.predict_action_chunk(two, noise), policy.predict_action_chunk(two, noise),
                               rtol=0, atol=0)
    untrained = DuoCorePolicy(DuoCoreConfig(preset="state", object_offsets=["toy"], device="cpu",
                                            input_features=policy.config.input_features,
                                            output_features=policy.config.output_features)).eval()
    with pytest.raises(RuntimeError, match="object_offsets needs the dataset's stats"):
        untrained.predict_action_chunk(two)
    with pytest.raises(ValueError, match=r"object_offsets names \['pouch'\].*its bodies: \['toy'\]"):
        make_policy(DuoCoreConfig(preset="state", object_offsets=["pouch"], device="cpu"), ds_meta=meta)
    with pytest.raises(ValueError, match="object_offsets needs"):
        make_policy(DuoCoreConfig(preset="state", object_offsets=["toy"], use_environment_state=False, device="cpu"),
                    ds_meta=meta)


def test_the_pipeline_collects_trains_evaluates_and_resumes(tmp_path, capsys):
    args = ["--task", "ThrowToy", "--preset", "state", "--episodes", "2", "--steps", "4", "--save-freq", "2",
            "--batch-size", "8", "--trials", "1", "--out", str(tmp_path)]
    report = pipeline.run(pipeline.parse_args(args))
    run_dir = tmp_path / "ThrowToy" / "state"
    assert report["dataset"]["episodes"] == 2 and report["training"]["steps"] == 4
    assert report["results"]["overall"]["n"] == 1 and (run_dir / "loss.png").stat().st_size > 5_000
    assert "throw the toy far away" in (run_dir / "report.md").read_text()
    state_only = LeRobotDatasetMetadata("astribot/ThrowToy-state", root=tmp_path / "ThrowToy" / "dataset_64px_state")
    assert not state_only.video_keys and OBS_ENV_STATE in state_only.features
    capsys.readouterr()

    again = pipeline.run(pipeline.parse_args([*args[:7], "6", *args[8:]]))  # two more steps
    out = capsys.readouterr().out
    assert "2 demonstrations, reused" in out and "resuming" in out and again["training"]["steps"] == 6
    # a dataset with more demonstrations than asked for is trained on the first ones
    state_root = tmp_path / "ThrowToy" / "dataset_64px_state"
    fewer = pipeline.train_command(pipeline.parse_args([*args[:5], "1", *args[6:]]), state_root, "r", tmp_path / "x")
    assert "--dataset.episodes=[0]" in fewer
    assert not any(a.startswith("--dataset.episodes") for a in pipeline.train_command(
        pipeline.parse_args(args), state_root, "r", tmp_path / "x"))

    # lerobot-eval passes the object state to the policy (a state-only checkpoint needs nothing else)
    evaluation = tmp_path / "eval"
    run_cli([str(BIN / "lerobot-eval"), f"--policy.path={again['training']['checkpoint']}", "--env.type=astribot",
             "--env.task=ThrowToy", "--env.cameras=[]", "--env.episode_length=8", "--eval.n_episodes=1",
             "--eval.batch_size=1", "--policy.device=cpu", f"--output_dir={evaluation}"])
    assert json.loads((evaluation / "eval_info.json").read_text())["overall"]["n_episodes"] == 1


def test_the_cpu_preset_records_png_images_the_loader_decodes_cheaply(tmp_path):
    """The image preset trains from PNG frames, not MP4 (the loader's video decoding cost 35-50 % of its
    training throughput here), in a dataset of its own beside the video one."""
    args = pipeline.parse_args(["--task", "ThrowToy", "--preset", "cpu", "--episodes", "1", "--workers", "1"])
    root = pipeline.PIPELINE_PRESETS["cpu"].dataset_dir(tmp_path)
    assert root != pipeline.PIPELINE_PRESETS["state"].dataset_dir(tmp_path)
    assert pipeline.collect_stage(args, root)["episodes"] == 1
    dataset = LeRobotDataset("astribot/ThrowToy", root=root)
    assert not dataset.meta.video_keys
    assert sorted(dataset.meta.image_keys) == sorted(f"observation.images.{c}" for c in cv.CAMERAS)
    assert dataset[0]["observation.images.head"].shape == (3, 64, 64)


def test_a_tasks_training_arguments_reach_lerobot_train_and_a_train_arg_overrides_them(tmp_path):
    import draccus

    def policy(argv: list[str]) -> DuoCoreConfig:
        command = pipeline.train_command(pipeline.parse_args(argv), tmp_path, "r", tmp_path / "x")
        fields = [a.replace("--policy.", "--", 1) for a in command
                  if a.startswith("--policy.") and not a.startswith("--policy.type")]
        return draccus.parse(DuoCoreConfig, args=fields)

    cat_food = policy(["--task", "StoreCatFood", "--train-arg=--policy.input_noise=0"])
    assert cat_food.object_offsets == ["cat_food"] and cat_food.base_loss_weight == 10
    assert cat_food.input_range_floor == 0.2 and cat_food.input_noise == 0.0
    toy = policy(["--task", "ThrowToy"])
    assert toy.object_offsets == ["toy"] and toy.dropout == 0.0
    assert toy.base_loss_weight == 1.0 and toy.input_noise == 0.0
    assert policy(["--task", "StoreCatFood"]).dropout == 0.1
    assert not policy(["--task", "StoreCatFood", "--preset", "cpu"]).object_offsets
    assert policy(["--task", "ThrowToy", "--preset", "cpu"]).input_noise == 0.05


def test_duocore_trains_under_ddp_with_two_accelerate_processes(tiny_dataset, tmp_path):
    """LeRobot's multi-GPU path (`accelerate launch`), here 2 CPU processes (gloo) for 3 steps."""
    out = tmp_path / "ddp"
    run_cli([str(BIN / "accelerate"), "launch", "--cpu", "--num_processes=2", "--num_machines=1",
             "--mixed_precision=no", "--dynamo_backend=no", str(BIN / "lerobot-train"), "--policy.type=duocore",
             "--policy.preset=state", f"--dataset.repo_id={TINY_REPO}", f"--dataset.root={tiny_dataset}",
             "--policy.push_to_hub=false", "--policy.device=cpu", "--steps=3", "--batch_size=4", "--num_workers=0",
             "--save_freq=3", f"--output_dir={out}", "--wandb.enable=false"])
    checkpoint = out / "checkpoints" / "last" / "pretrained_model"
    assert json.loads((checkpoint / "config.json").read_text())["preset"] == "state"
    assert json.loads((out / "checkpoints" / "last" / "training_state" / "training_step.json").read_text())["step"] == 3


@pytest.mark.parametrize("representation", ["ee_delta_ego", "ee_abs"])
def test_a_demos_own_chunks_through_rtg_reproduce_its_success(tiny_dataset, representation):
    """The deployment path alone, with a perfect policy: at each observation the demonstration's own
    next 32 actions, arriving 50 ms late, executed by RTG at 250 Hz from the demo's seed. What a trained
    policy fails beyond this is learning, not execution."""
    from lerobot_policy_duocore.execution.action_stream import RTGActionStream
    from lerobot_policy_duocore.rtg.config import RTGConfig
    from lerobot_policy_duocore.sim import replay
    from lerobot_policy_duocore.sim.async_runner import AsyncRunner, make_runner_env

    _, episodes = replay.load_episodes(TINY_REPO, tiny_dataset, representation)
    episode = episodes[0]
    env = make_runner_env("ThrowToy", representation, (), 0)

    class DemoChunks:
        def __init__(self):
            self.representation = representation

        def reset(self, seed=None):
            pass

        def __call__(self, observation):
            start = min(int(round(env.data.time * 20)), len(episode["actions"]) - 1)
            chunk = episode["actions"][start : start + 32]
            return np.concatenate([chunk, np.repeat(chunk[-1:], 32 - len(chunk), axis=0)]).astype(np.float64)

    result = AsyncRunner(env, DemoChunks(), RTGActionStream(RTGConfig(), representation), latency=0.05).run_episode(
        episode["seed"])
    env.close()
    assert result.success, result.info["conditions"]
