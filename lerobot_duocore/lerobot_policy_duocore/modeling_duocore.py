"""DuoCore-WB: the Astribot Suite's whole-body visuomotor diffusion-transformer policy, for LeRobot.

No `from __future__ import annotations` here: LeRobot reads `DuoCorePolicy.__init__`'s `config`
annotation as the config class (`inspect.signature`), which postponed annotations would turn into a string.
"""

from collections import deque

import numpy as np
import torch
import torch.nn.functional as F
from diffusers.schedulers.scheduling_ddim import DDIMScheduler
from diffusers.schedulers.scheduling_ddpm import DDPMScheduler
from lerobot.datasets import LeRobotDatasetMetadata
from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import ACTION, OBS_ENV_STATE, OBS_STATE
from torch import Tensor, nn

from astribot_gym.conventions import (
    EE_ACTION_NAMES, EE_ACTION_SLICES, JOINT_ACTION_NAMES, JOINT_ACTION_SLICES,
)

from lerobot_policy_duocore.action_targets import ActionTargets
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig
from lerobot_policy_duocore.denoiser import ActionDenoiser
from lerobot_policy_duocore.execution.action_stream import RTGActionStream
from lerobot_policy_duocore.fourier_features import fourier_features, fourier_width
from lerobot_policy_duocore.image_tokenizer import ImageTokenizer
from lerobot_policy_duocore.input_ranges import floor_ranges
from lerobot_policy_duocore.object_offsets import OBS_OBJECT_OFFSETS, ObjectOffsets, offset_range, position_entries
from lerobot_policy_duocore.object_state_head import ObjectStateHead
from lerobot_policy_duocore.perturbation_mask import PerturbationMask
from lerobot_policy_duocore.relative_chunks import STAT_KEYS, RelativeEEChunks, relative_range, scale_by_stats


class ConditionEncoder(nn.Module):
    """Camera images, state, object state and object offsets (whichever the config uses) -> condition
    tokens (B, N, dim).

    tokens = [ImageTokenizer(image_c) + P_c for each camera c] + [W_s phi(s) + m_s] + [W_e phi(e) + m_e]
             + [W_d phi(d) + m_d],
    where P_c is camera c's learnable (cells x dim) positional table, m_s, m_e and m_d the state's, the object
    state's and the offsets' modality embeddings, s the state without its `state_exclude` entries, d the
    objects' positions relative to the hands (`object_offsets`, in the batch as `observation.object_offsets`),
    phi the identity or, with `input_frequencies`, the entries' Fourier features (`fourier_features`);
    then a pre-norm transformer encoder and a final LayerNorm.
    """

    def __init__(self, config: DuoCoreConfig):
        super().__init__()
        dim = config.dim_model
        self.cameras = list(config.image_features)
        self.n_image_tokens = 0
        if self.cameras:
            image_shape = next(iter(config.image_features.values())).shape
            self.tokenizer = ImageTokenizer(
                dim, config.image_size, config.use_group_norm, config.backbone_width, config.image_shift
            )
            cells = config.tokens_per_camera(image_shape)
            self.n_image_tokens = len(self.cameras) * cells
            self.camera_embedding = nn.Parameter(torch.randn(len(self.cameras), cells, dim) * 0.02)
        # one token per vector input (batch key), each with its linear layer and modality embedding
        sizes = {OBS_STATE: config.robot_state_feature, OBS_ENV_STATE: config.env_state_feature}
        sizes = {key: feature.shape[0] for key, feature in sizes.items() if feature is not None}
        if config.object_offsets:
            sizes[OBS_OBJECT_OFFSETS] = 6 * len(config.object_offsets)
        self.vectors = list(sizes)
        kept = config.state_indices if OBS_STATE in sizes else None
        # derived from the config: moves with the module, not saved with it (None: the whole state)
        self.register_buffer("state_indices", None if kept is None else torch.tensor(kept), persistent=False)
        if kept is not None:
            sizes[OBS_STATE] = len(kept)
        self.frequencies = config.input_frequencies
        self.vector_in = nn.ModuleList(
            nn.Linear(fourier_width(sizes[key], self.frequencies), dim) for key in self.vectors
        )
        self.vector_embedding = nn.Parameter(torch.randn(len(self.vectors), dim) * 0.02)
        layer = nn.TransformerEncoderLayer(
            dim,
            config.n_heads,
            config.dim_feedforward,
            config.dropout,
            activation="gelu",
            batch_first=True,
            norm_first=True,
        )
        self.encoder = nn.TransformerEncoder(
            layer, config.n_encoder_layers, norm=nn.LayerNorm(dim), enable_nested_tensor=False
        )

    def tokens(self, batch: dict[str, Tensor]) -> Tensor:
        """The condition tokens before the encoder (B, N, dim): the `n_image_tokens` image tokens first."""
        tokens = []
        if self.cameras:
            batch_size = batch[self.cameras[0]].shape[0]
            images = torch.cat([batch[camera] for camera in self.cameras])  # one backbone pass for all views
            image_tokens = self.tokenizer(images).unflatten(0, (len(self.cameras), batch_size))
            tokens.append((image_tokens + self.camera_embedding[:, None]).transpose(0, 1).flatten(1, 2))
        for i, (key, linear) in enumerate(zip(self.vectors, self.vector_in, strict=True)):
            vector = batch[key]
            if key == OBS_STATE and self.state_indices is not None:
                vector = vector.index_select(1, self.state_indices)
            token = linear(fourier_features(vector, self.frequencies)) + self.vector_embedding[i]
            tokens.append(token[:, None])
        return torch.cat(tokens, dim=1)

    def forward(self, batch: dict[str, Tensor]) -> Tensor:
        return self.encoder(self.tokens(batch))


class DuoCoreModel(nn.Module):
    """Condition encoder + action denoiser + the DDPM schedule (training) and the sampler (inference),
    and with `object_state_weight` the auxiliary object-state head (training only), whose normalization
    takes `env_stats`, the object state's dataset stats (None: from a checkpoint)."""

    def __init__(self, config: DuoCoreConfig, env_stats: dict | None = None):
        super().__init__()
        self.config = config
        self.action_dim = config.action_feature.shape[0]
        self.encoder = ConditionEncoder(config)
        self.object_state: ObjectStateHead | None = None
        if config.object_state_weight:
            self.object_state = ObjectStateHead(self.encoder.n_image_tokens, config.dim_model,
                                                config.object_state_size,
                                                config.normalization_mapping["ENV"], env_stats)
        self.denoiser = ActionDenoiser(
            self.action_dim,
            config.chunk_size,
            config.dim_model,
            config.n_heads,
            config.dim_feedforward,
            config.n_decoder_layers,
            config.dropout,
        )
        schedule = dict(
            num_train_timesteps=config.num_train_timesteps,
            beta_schedule=config.beta_schedule,
            beta_start=config.beta_start,
            beta_end=config.beta_end,
            clip_sample=config.clip_sample,
            clip_sample_range=config.clip_sample_range,
            prediction_type=config.prediction_type,
        )
        self.train_scheduler = DDPMScheduler(**schedule)
        self.sampler = (DDIMScheduler if config.inference_scheduler == "DDIM" else DDPMScheduler)(**schedule)
        weights = torch.ones(self.action_dim)
        if config.base_loss_weight != 1.0:
            if self.action_dim not in (len(EE_ACTION_NAMES), len(JOINT_ACTION_NAMES)):
                raise ValueError(f"base_loss_weight weighs the Astribot base command; this action has "
                                 f"{self.action_dim} entries, not {len(EE_ACTION_NAMES)} or {len(JOINT_ACTION_NAMES)}")
            slices = EE_ACTION_SLICES if self.action_dim == len(EE_ACTION_NAMES) else JOINT_ACTION_SLICES
            weights[slices["base"]] = config.base_loss_weight
        self.register_buffer("loss_weights", weights / weights.mean(), persistent=False)

    def loss(self, batch: dict[str, Tensor], target: Tensor, drop: Tensor | None) -> dict[str, Tensor]:
        """The training loss, {"loss"}, with the object-state head also its parts, "denoise_loss" and
        "object_state_loss".

        Denoising: the MSE on a (B, T, A) normalized target chunk against the added noise
        (`prediction_type="epsilon"`) or the clean chunk ("sample"), each action entry's squared error
        weighted by `loss_weights` (`base_loss_weight`), averaged over the entries `drop` ((B, T) per step
        or (B, T, A) per entry) leaves in. With the object-state head, loss = denoising +
        `object_state_weight` x its MSE on the batch's raw `observation.environment_state`."""
        tokens = self.encoder.tokens(batch)
        denoise = self._denoising_loss(self.encoder.encoder(tokens), target, drop)
        if self.object_state is None:
            return {"loss": denoise}
        if OBS_ENV_STATE not in batch:
            raise KeyError(f"object_state_weight trains on the batch's '{OBS_ENV_STATE}', which it lacks")
        aux = self.object_state(tokens[:, : self.encoder.n_image_tokens], batch[OBS_ENV_STATE])
        return {"loss": denoise + self.config.object_state_weight * aux, "denoise_loss": denoise,
                "object_state_loss": aux}

    def _denoising_loss(self, condition: Tensor, target: Tensor, drop: Tensor | None) -> Tensor:
        """The denoising MSE (`loss`) given the encoded condition tokens."""
        memory = self.denoiser.memory(condition)
        noise = torch.randn_like(target)
        steps = torch.randint(0, self.config.num_train_timesteps, (target.shape[0],), device=target.device)
        noisy = self.train_scheduler.add_noise(target, noise, steps)
        goal = noise if self.config.prediction_type == "epsilon" else target
        error = F.mse_loss(self.denoiser(noisy, steps, memory), goal, reduction="none") * self.loss_weights
        if drop is None:
            return error.mean()
        keep = ~(drop if drop.dim() == error.dim() else drop[..., None]).expand_as(error)
        return error[keep].mean()

    @torch.no_grad()
    def sample(self, batch: dict[str, Tensor], noise: Tensor | None = None) -> Tensor:
        """A (B, chunk_size, A) normalized action chunk by reverse diffusion from `noise` (or fresh noise)."""
        condition = self.encoder(batch)
        memory = self.denoiser.memory(condition)  # computed once, reused by every denoising step
        shape = (condition.shape[0], self.config.chunk_size, self.action_dim)
        sample = (
            noise if noise is not None else torch.randn(shape, device=condition.device, dtype=condition.dtype)
        )
        if sample.shape != shape:
            raise ValueError(f"noise must have shape {shape}, got {tuple(sample.shape)}")
        self.sampler.set_timesteps(self.config.num_inference_steps)
        for step in self.sampler.timesteps:
            steps = torch.full((shape[0],), int(step), device=condition.device, dtype=torch.long)
            sample = self.sampler.step(self.denoiser(sample, steps, memory), step, sample).prev_sample
        return sample


class DuoCorePolicy(PreTrainedPolicy):
    """DuoCore-WB (`--policy.type=duocore`). Inputs: `observation.images.<camera>` (normalized, (B, 3, H, W))
    and `observation.state`; output: chunks of the configured action representation, normalized (the
    postprocessor unnormalizes).

    For a representation other than the dataset's `action` column, training targets and their padding
    mask come from that column through `ActionTargets` (built from `dataset_meta`, which `lerobot-train`
    passes); the loader then chunks nothing.

    With `use_rtg`, `select_action` executes chunks through RTG (one `RTGActionStream` per batch row,
    on the control clock: step k is at k / fps): a chunk is predicted every `n_action_steps` steps
    and blended in; each step issues the blended target. RTG works in physical units, so the policy
    keeps its action column's dataset stats as buffers (saved with the weights) to unnormalize the
    chunk and renormalize the action it returns (the postprocessor unnormalizes it as usual).
    """

    config_class = DuoCoreConfig
    name = "duocore"

    def __init__(
        self,
        config: DuoCoreConfig,
        dataset_stats: dict[str, dict[str, Tensor]] | None = None,
        dataset_meta: LeRobotDatasetMetadata | None = None,
        **kwargs,
    ):
        super().__init__(config)
        config.validate_features()
        self.config = config
        if dataset_stats is not None:  # normalized as the preprocessor normalizes (`input_ranges.py`)
            dataset_stats = floor_ranges(dataset_stats, (OBS_STATE, OBS_ENV_STATE), config.input_range_floor)
        self.model = DuoCoreModel(config, (dataset_stats or {}).get(OBS_ENV_STATE))
        action_stats = (dataset_stats or {}).get(config.action_column, {})
        for key in STAT_KEYS:
            value = action_stats.get(key)
            default = torch.full(config.action_feature.shape, float("nan"))
            self.register_buffer(f"action_{key}", default if value is None else torch.as_tensor(value, dtype=torch.float32))
        self.targets: ActionTargets | None = None
        if config.action_column != ACTION and dataset_meta is not None:
            self.targets = ActionTargets(
                dataset_meta.root,
                config.action_column,
                dataset_meta.stats[config.action_column],
                config.normalization_mapping["ACTION"],
                config.chunk_size,
            )
        self.perturbation: PerturbationMask | None = None
        if config.perturbation_tolerance and dataset_meta is not None:
            self.perturbation = PerturbationMask(dataset_meta.root, dataset_meta.features, config.chunk_size,
                                                 config.perturbation_tolerance)
        self.relative: RelativeEEChunks | None = None
        if config.relative_ee:
            stats = dataset_stats or {}
            self.relative = RelativeEEChunks(
                config.chunk_size,
                config.normalization_mapping["ACTION"],
                config.normalization_mapping["STATE"],
                stats.get(config.action_column),
                stats.get(OBS_STATE),
                None if dataset_meta is None else relative_range(dataset_meta.root, config.action_column,
                                                                  config.chunk_size),
            )
        self.offsets: ObjectOffsets | None = None
        if config.object_offsets:
            stats = dataset_stats or {}
            entries = None
            if dataset_meta is not None:
                entries = position_entries(dataset_meta.features[OBS_ENV_STATE]["names"], config.object_offsets)
            self.offsets = ObjectOffsets(
                len(config.object_offsets),
                config.normalization_mapping["STATE"],
                config.normalization_mapping["ENV"],
                entries,
                stats.get(OBS_STATE),
                stats.get(OBS_ENV_STATE),
                None if entries is None else offset_range(dataset_meta.root, entries),
            )
        self.reset()

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self) -> None:
        """Forget queued actions, the RTG trajectories and the episode's noise (call at every episode start)."""
        self._action_queue: deque[Tensor] = deque(maxlen=self.config.n_action_steps)
        self._streams: list[RTGActionStream] = []
        self._step = 0
        self._episode_noise: Tensor | None = None

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], noise: Tensor | None = None) -> Tensor:
        """(B, chunk_size, A) normalized actions for the current observation (call in eval mode);
        without `noise`, from the episode's noise (`episode_noise`) or fresh noise."""
        if noise is None and self.config.episode_noise:
            noise = self._noise_of_episode(batch)
        chunk = self.model.sample(self._with_offsets(batch), noise)
        return chunk if self.relative is None else self.relative.to_absolute(chunk, batch[OBS_STATE])

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], noise: Tensor | None = None) -> Tensor:
        """(B, A) normalized: the next action; a new chunk is predicted every `n_action_steps` calls."""
        if self.config.use_rtg:
            return self._select_with_rtg(batch, noise)
        if not self._action_queue:
            chunk = self.predict_action_chunk(batch, noise)
            self._action_queue.extend(chunk[:, : self.config.n_action_steps].transpose(0, 1))
        return self._action_queue.popleft()

    def _noise_of_episode(self, batch: dict[str, Tensor]) -> Tensor:
        """The sampler's starting noise drawn at this episode's first chunk (again if the batch size changes)."""
        key = self._input_key
        shape = (batch[key].shape[0], self.config.chunk_size, self.model.action_dim)
        if self._episode_noise is None or self._episode_noise.shape != shape:
            self._episode_noise = torch.randn(shape, device=batch[key].device)
        return self._episode_noise

    @property
    def _input_key(self) -> str:
        """A batch key every observation has (the first input), for the batch size and device."""
        return (self.model.encoder.cameras + self.model.encoder.vectors)[0]

    def _with_offsets(self, batch: dict[str, Tensor]) -> dict[str, Tensor]:
        """The batch with `observation.object_offsets` added when the policy uses them."""
        if self.offsets is None:
            return batch
        return {**batch, OBS_OBJECT_OFFSETS: self.offsets(batch[OBS_STATE], batch[OBS_ENV_STATE])}

    def _select_with_rtg(self, batch: dict[str, Tensor], noise: Tensor | None) -> Tensor:
        key = self._input_key
        batch_size = batch[key].shape[0]
        if len(self._streams) != batch_size:
            self._streams = [self._rtg_stream() for _ in range(batch_size)]
            self._step = 0
        t = self._step / self.config.rtg.fps
        if self._step % self.config.n_action_steps == 0:
            chunks = self._scale_actions(self.predict_action_chunk(batch, noise), inverse=True)
            for stream, chunk in zip(self._streams, chunks.double().cpu().numpy(), strict=True):
                stream.add_chunk(chunk, observation_time=t, now=t)  # the sim waits for inference
        self._step += 1
        actions = torch.as_tensor(np.stack([s.action(t) for s in self._streams]), dtype=torch.float32)
        return self._scale_actions(actions.to(batch[key].device), inverse=False)

    def _rtg_stream(self) -> RTGActionStream:
        """An RTG stream on the control clock, where no time passes while RTG computes: it plans with
        the configured t2 (`rtg.processing_time`), not the measured one, so rollouts repeat exactly."""
        config = self.config
        stream = RTGActionStream(config.rtg, config.action_representation, config.rtg_velocity_limits,
                                 config.action_feature.shape[0])
        stream.rtg.fixed_processing_time = config.rtg.processing_time
        return stream

    def _scale_actions(self, actions: Tensor, inverse: bool) -> Tensor:
        """Unnormalize (inverse) or normalize actions with the action column's stats, as the processors do."""
        stats = {key: getattr(self, f"action_{key}") for key in STAT_KEYS}
        return scale_by_stats(actions, stats, self.config.normalization_mapping["ACTION"], inverse,
                              "RTG needs the action column's dataset stats: build the policy with dataset_stats "
                              "(lerobot-train does) or set use_rtg=false")

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        """Training loss of a batch (`DuoCoreModel.loss`) and its parts, as floats."""
        if self.config.action_column == ACTION:
            target, is_pad = batch[ACTION], batch.get(f"{ACTION}_is_pad")
        elif self.targets is not None:
            if "index" not in batch:
                raise KeyError("training on a non-default action column needs the batch's frame 'index'")
            target, is_pad = self.targets(batch["index"])
        else:
            raise RuntimeError(
                f"training on {self.config.action_column!r} needs the dataset: build the policy with "
                "dataset_meta (lerobot-train does)"
            )
        if self.relative is not None:
            if self.training and self.config.hand_noise:
                batch = {**batch, OBS_STATE: self.relative.jitter_observed(batch[OBS_STATE], self.config.hand_noise)}
            target = self.relative.to_relative(target, batch[OBS_STATE])
        drop = is_pad if self.config.do_mask_loss_for_padding else None
        if self.perturbation is not None:
            if "index" not in batch:
                raise KeyError("perturbation_tolerance needs the batch's frame 'index'")
            perturbed = self.perturbation(batch["index"])
            drop = perturbed if drop is None else perturbed | drop[..., None]
        if self.training and self.config.input_noise:  # what the policy sees, after its targets are made
            noise = self.config.input_noise
            batch = {**batch, **{key: batch[key] + noise * torch.randn_like(batch[key])
                                 for key in (OBS_STATE, OBS_ENV_STATE) if key in self.model.encoder.vectors}}
        losses = self.model.loss(self._with_offsets(batch), target, drop)
        return losses["loss"], {key: value.item() for key, value in losses.items()}
