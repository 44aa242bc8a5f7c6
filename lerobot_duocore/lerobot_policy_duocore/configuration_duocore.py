"""DuoCore-WB configuration: the paper's whole-body diffusion-transformer policy (`--policy.type=duocore`)."""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs import FeatureType, NormalizationMode, PolicyFeature
from lerobot.configs.policies import PreTrainedConfig
from lerobot.optim.optimizers import AdamWConfig
from lerobot.optim.schedulers import DiffuserSchedulerConfig
from lerobot.utils.constants import ACTION, OBS_ENV_STATE, OBS_IMAGES

from astribot_gym.conventions import ACTION_REPRESENTATIONS, BASE_VELOCITY_NAMES, CONTROL_HZ, STATE_NAMES
from astribot_gym.recording.schema import ACTION_COLUMNS
from lerobot_policy_duocore.rtg.config import RTGConfig

#: Inputs, model sizes, training targets and schedule per preset. "paper": the paper's widths at 224x224 (49
#: tokens per camera, 148 in all with three cameras and the state token); the paper gives no depths: ours are
#: 4 encoder layers (run once per chunk) and 3 decoder layers (run at every denoising step). "cpu": 64x64
#: images (4 tokens per camera) through the ResNet-18 layout at half its width (32-256 channels: a quarter of
#: its FLOPs; measured here, batch 16, 3 cameras: 68 training samples/s against 21 at full width and 64 px;
#: 112 px at full width trained at 11-12 in lerobot-train), a narrower, shallower transformer, and images
#: randomly shifted by up to 4 px in training (`image_shift`, DrQ's augmentation: `cpu_v2`, without it, did
#: not follow the toy when only the toy moved, a sign of telling its 74 demonstrations apart by their
#: background; README). Both see
#: the cameras and the robot state, as the paper's policy does. "state": no cameras; the robot state and the
#: task's privileged object state (`observation.environment_state`), two tokens, for fast CPU training of a
#: state-based policy. The CPU presets predict the clean chunk ("sample"), which fits in far fewer steps:
#: measured on 74 ThrowToy demos, state preset, 1500 steps, the chunk error (normalized units) was 0.03-0.05
#: per arm against 0.34-0.51 with epsilon prediction; "paper" keeps Diffusion Policy's epsilon prediction for
#: long GPU runs. "paper" learns the paper's ego deltas (the `action` column, so it trains on any LeRobot
#: dataset); the CPU presets learn absolute end-effector targets (`ee_abs`): measured on ThrowToy (74 demos,
#: 1500 steps, a demo's own seed, state preset), the ego deltas' small errors, which the controller
#: integrates into the hand target, brought the hand down 13-17 cm beside the toy, absolute targets 1-3 cm.
#: The CPU presets do not see the measured base velocity (`state_exclude`): with it,
#: the policy copied it into its base command (the demos' command is the velocity a step later), so a base
#: at rest stayed at rest: measured on StoreCatFood (run `state_v6`, demo 0's frame 23 cm before the drive's
#: goal), the predicted base speed was 0.36 m/s with the recorded 0.38 m/s in the state and 0.02 m/s with 0,
#: where the demo drove at 0.35 m/s. `relative_ee` (off in every preset) fits the hand targets closer: on
#: its own training frames (StoreCatFood, 50 demos, 6000 steps) the first predicted hand target missed the
#: recorded one by 1.1 cm (median; 2.3 cm at the 90th percentile) with absolute targets (run `state_v8`) and
#: by 0.14 cm (0.42 cm) relative (`state_v9`), but no closed-loop success came of it yet (README). The
#: state preset's learning rate and warm-up are those of its measured runs (README: 6000 steps, ~25 min).
#: The CPU presets execute 16 steps (0.8 s, half a chunk) of each chunk before the next observation
#: (`n_action_steps`; `astribot-bench` observes every n_action_steps / 20 Hz), "paper" re-plans at the
#: paper's 20 Hz. Measured (2026-12-24, 20 evaluation trials each through RTG): StoreCatFood's `state_v43`
#: 17/20 at 16 steps against 13/20 re-planned at 20 Hz; the shipped ThrowToy state checkpoint 17/20 at
#: both; ThrowToy's `cpu_v2` 2/20 at 16, 1/20 at 32 (whole chunks) and 0/20 at 20 Hz.
PRESETS: dict[str, dict[str, object]] = {
    "paper": {
        "action_representation": "ee_delta_ego",
        "cameras": None,
        "use_environment_state": False,
        "state_exclude": [],
        "relative_ee": False,
        "image_size": None,
        "backbone_width": 64,
        "image_shift": 0,
        "dim_model": 384,
        "n_heads": 6,
        "dim_feedforward": 1536,
        "n_encoder_layers": 4,
        "n_decoder_layers": 3,
        "prediction_type": "epsilon",
        "optimizer_lr": 1e-4,
        "scheduler_warmup_steps": 500,
        "n_action_steps": 1,
    },
    "cpu": {
        "action_representation": "ee_abs",
        "cameras": None,
        "use_environment_state": False,
        "state_exclude": list(BASE_VELOCITY_NAMES),
        "relative_ee": False,
        "image_size": 64,
        "backbone_width": 32,
        "image_shift": 4,
        "dim_model": 128,
        "n_heads": 4,
        "dim_feedforward": 512,
        "n_encoder_layers": 2,
        "n_decoder_layers": 3,
        "prediction_type": "sample",
        "optimizer_lr": 3e-4,
        "scheduler_warmup_steps": 300,
        "n_action_steps": 16,
    },
    "state": {
        "action_representation": "ee_abs",
        "cameras": [],
        "use_environment_state": True,
        "state_exclude": list(BASE_VELOCITY_NAMES),
        "relative_ee": False,
        "image_size": None,
        "backbone_width": 64,
        "image_shift": 0,
        "dim_model": 128,
        "n_heads": 4,
        "dim_feedforward": 512,
        "n_encoder_layers": 2,
        "n_decoder_layers": 3,
        "prediction_type": "sample",
        "optimizer_lr": 5e-4,
        "scheduler_warmup_steps": 200,
        "n_action_steps": 16,
    },
}

#: ResNet-small (four stages of two residual blocks) downsamples by 32: 224 -> 7x7 tokens.
BACKBONE_STRIDE = 32
INFERENCE_SCHEDULERS = ("DDIM", "DDPM")
PREDICTION_TYPES = ("epsilon", "sample")


@PreTrainedConfig.register_subclass("duocore")
@dataclass
class DuoCoreConfig(PreTrainedConfig):
    """DuoCore-WB: RGB views, robot state and object state (any subset) -> a chunk of whole-body
    actions by conditional denoising.

    Architecture (paper, "Model Architecture"): each camera image goes through a ResNet-small (the
    ResNet-18 layout, no pretrained weights) to a (H/32)x(W/32)x(8 `backbone_width`) map, a 1x1 conv
    to `dim_model` and one token per cell, plus a learnable positional embedding table per camera (one
    vector per cell: it marks both the cell and the camera); the state is one linear token plus a learnable
    modality embedding; the task's object state (`observation.environment_state`), when used, one more linear
    token with its own modality embedding. All tokens go through a transformer encoder. The denoiser embeds the noisy action
    chunk linearly, adds a fixed sinusoidal timestep embedding per chunk position and the embedded
    diffusion step, and runs a transformer decoder that cross-attends to the encoded tokens; a
    linear layer maps back to the action dimension. Training: DDPM, MSE against the added noise
    (epsilon prediction) or the clean chunk (sample prediction). Inference: DDIM or DDPM with
    `num_inference_steps` steps.

    Fields left at None (inputs, sizes, action representation, prediction type, learning rate and
    warm-up) are filled from `PRESETS[preset]`; explicit values win.

    Args (beyond LeRobot's `PreTrainedConfig`):
        preset: "paper" (default, GPU), "cpu" or "state".
        cameras: the dataset cameras the policy sees (names after `observation.images.`); None: all of
            them, empty: none.
        use_environment_state: condition on `observation.environment_state` if the dataset has it.
        state_exclude: entries of `observation.state` the policy does not see, by name
            (`astribot_gym.conventions.STATE_NAMES`; the state must be the Astribot one); e.g. the base
            velocity, which a policy otherwise copies into its base command.
        relative_ee: learn each chunk's hand targets relative to the hands' observed poses, each chunk
            step min-max normalized over the dataset (`relative_chunks`); `ee_abs` and the Astribot
            state only. The chunk the policy outputs is absolute, as without it.
        hand_noise: with `relative_ee`, the standard deviation (m) of Gaussian noise added to the observed
            hand positions in training (the relative targets anchored on the displaced hands), so that
            the policy must find the target from the objects rather than continue the hands' motion;
            leave the arm joints out (`state_exclude`), from which the hand pose can be recomputed.
        object_offsets: bodies of `observation.environment_state` (by name: its `<body>_x/_y/_z` entries)
            whose positions relative to each observed hand are one more condition token, with its own
            modality embedding (`object_offsets.py`); needs the object state and the Astribot state.
        base_loss_weight: the weight of the base command's squared error (the Astribot actions' first three
            entries, vx, vy, wz) against the other entries' 1, the weights scaled to average 1. A base
            velocity's error integrates into where the robot stands, and its corrections are small beside
            the drive's speed: on StoreCatFood's DART demonstrations (its own training frames at the
            cabinet, `benchmarks/base_feedback_fit.py`) the policy's base command followed the cabinet's
            distance with a gain of 0.58 /s unweighted (run `state_v22`) and 0.99 /s weighted 10x
            (`state_v23`), where the labels' is 1.5 /s.
        input_frequencies: K > 0 embeds every entry of the state, object state and object offsets as its
            Fourier features at K octaves before its token's linear layer (`fourier_features`), so that the
            policy can resolve a centimetre in an entry that spans a metre; 0: the entries as they are.
        input_range_floor: the least range (the entries' own units: m, rad, rotation-matrix entries) the
            state and the object state are min-max normalized with: an entry the demonstrations hold
            nearly constant is widened about its centre to it, so that a deviation a little beyond the
            demonstrations' stays a small input (`input_ranges.py`); 0: the dataset's ranges.
        input_noise: the standard deviation of Gaussian noise added in training to every normalized entry
            of the state and the object state (min-max units: 1 is half an entry's range) as the policy sees
            them, its targets unchanged, so that no single input's last millimetre decides the chunk; 0: none.
        perturbation_tolerance: on DART demonstrations (the recorder perturbs what it executes and labels
            the expert's command), leave out of the loss each chunk entry of the hands' targets and of the
            base command whose label the perturbation executed since the chunk's first frame has moved by
            more than this (m): noise that frame cannot predict (`perturbation_mask.py`); 0: keep all.
            EE action representations only.
        object_state_weight: lambda > 0 adds an auxiliary loss in training: a linear head regresses the
            dataset's object state (`observation.environment_state`, normalized) from the image tokens,
            lambda times its mean squared error added to the denoising loss (`object_state_head.py`), so
            that the vision encoder must locate the objects; an image policy only (not with
            `use_environment_state`), which never needs the object state at inference. 0: off.
        object_state_size: the object state's entries, filled from the dataset (kept for a checkpoint).
        action_representation: which dataset column the policy learns and outputs
            (`astribot_gym.recording.schema.ACTION_COLUMNS`): "ee_delta_ego" (the paper's, column
            `action`), "ee_delta_base", "ee_abs" or "joint".
        chunk_size: actions predicted per inference (32 = 1.6 s at 20 Hz).
        n_action_steps: actions executed from each chunk before the next inference (the deployment
            loop, `astribot-bench` and `astribot-async-run`, observes every n_action_steps / 20 Hz).
        image_size: square size images are resized to before the backbone (None: as recorded).
        image_shift: training augmentation: each camera image, after resizing, is shifted by up to this
            many pixels (`random_shift`, DrQ's; 0: off).
        backbone_width: the channels of the backbone's first stage, doubled at each of the next three (64:
            ResNet-18's 64-128-256-512); its cost grows with the square.
        use_group_norm: GroupNorm instead of BatchNorm in the backbone, for very small batches (measured
            here: BatchNorm with channels-last convolutions runs the backbone 2x faster on CPU).
        dim_model / n_heads / dim_feedforward / n_encoder_layers / n_decoder_layers / dropout:
            transformer sizes.
        num_train_timesteps / beta_schedule / beta_start / beta_end: the DDPM noise schedule.
        prediction_type: what the denoiser predicts, "epsilon" (the noise) or "sample" (the clean chunk).
        clip_sample / clip_sample_range: clip the denoised chunk (actions are normalized to [-1, 1]).
        inference_scheduler / num_inference_steps: the sampler used by `predict_action_chunk`.
        episode_noise: draw the sampler's starting noise once per episode (at `reset`) and start every
            chunk of the episode from it. DDIM is deterministic given its start, so the chunks of
            nearby observations then agree, where fresh noise per chunk may pick another of the
            demonstrations' variants at every inference (a jump at each seam that RTG has to blend).
        do_mask_loss_for_padding: leave out the copy-padded steps past an episode's end.
        use_rtg: execute chunks through RTG in `select_action` (the paper's deployment): every
            `n_action_steps` steps a new chunk is blended into the executing trajectory; otherwise
            the chunk's first `n_action_steps` actions are queued as they are. Actions of another
            robot (a dataset whose action size is not the representation's) are blended as targets
            (`rtg.action_space.ActionSpace`).
        rtg: RTG settings (`--policy.rtg.smoothing=...`); rtg_velocity_limits: its per-dimension
            limits in the blending space (None: `rtg.action_space.default_velocity_limits`).
        optimizer_* / scheduler_*: AdamW and LeRobot's diffusers scheduler (cosine after a linear
            warm-up of `scheduler_warmup_steps`); the learning rate and warm-up come from the preset.
    """

    preset: str = "paper"
    action_representation: str | None = None
    cameras: list[str] | None = None
    use_environment_state: bool | None = None
    state_exclude: list[str] | None = None
    relative_ee: bool | None = None
    hand_noise: float = 0.0
    object_offsets: list[str] = field(default_factory=list)
    base_loss_weight: float = 1.0
    input_frequencies: int = 0
    input_range_floor: float = 0.0
    input_noise: float = 0.0
    perturbation_tolerance: float = 0.0
    object_state_weight: float = 0.0
    object_state_size: int | None = None

    n_obs_steps: int = 1
    chunk_size: int = 32
    n_action_steps: int | None = None

    normalization_mapping: dict[str, NormalizationMode] = field(
        default_factory=lambda: {
            "VISUAL": NormalizationMode.MEAN_STD,
            "STATE": NormalizationMode.MIN_MAX,
            "ENV": NormalizationMode.MIN_MAX,
            "ACTION": NormalizationMode.MIN_MAX,
        }
    )

    image_size: int | None = None
    backbone_width: int | None = None
    image_shift: int | None = None
    use_group_norm: bool = False
    dim_model: int | None = None
    n_heads: int | None = None
    dim_feedforward: int | None = None
    n_encoder_layers: int | None = None
    n_decoder_layers: int | None = None
    dropout: float = 0.1

    num_train_timesteps: int = 100
    beta_schedule: str = "squaredcos_cap_v2"
    beta_start: float = 0.0001
    beta_end: float = 0.02
    prediction_type: str | None = None
    clip_sample: bool = True
    clip_sample_range: float = 1.0
    inference_scheduler: str = "DDIM"
    num_inference_steps: int = 10
    episode_noise: bool = False
    do_mask_loss_for_padding: bool = True

    use_rtg: bool = True
    rtg: RTGConfig = field(default_factory=RTGConfig)
    rtg_velocity_limits: list[float] | None = None

    optimizer_lr: float | None = None
    optimizer_betas: tuple[float, float] = (0.9, 0.999)
    optimizer_eps: float = 1e-8
    optimizer_weight_decay: float = 1e-4
    optimizer_grad_clip_norm: float = 10.0
    scheduler_name: str = "cosine"
    scheduler_warmup_steps: int | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.preset not in PRESETS:
            raise ValueError(f"unknown preset {self.preset!r}; expected one of {sorted(PRESETS)}")
        for name, value in PRESETS[self.preset].items():
            if getattr(self, name) is None:
                setattr(self, name, value)
        if self.action_representation not in ACTION_REPRESENTATIONS:
            raise ValueError(
                f"unknown action_representation {self.action_representation!r}; "
                f"expected one of {ACTION_REPRESENTATIONS}"
            )
        if self.hand_noise < 0:
            raise ValueError(f"hand_noise must be >= 0 (metres), got {self.hand_noise}")
        if self.hand_noise and not self.relative_ee:
            raise ValueError("hand_noise displaces the hands that relative_ee anchors its targets on: set relative_ee")
        if not self.base_loss_weight > 0:
            raise ValueError(f"base_loss_weight must be > 0, got {self.base_loss_weight}")
        if self.input_frequencies < 0:
            raise ValueError(f"input_frequencies must be >= 0 (octaves), got {self.input_frequencies}")
        if not self.input_range_floor >= 0:
            raise ValueError(f"input_range_floor must be >= 0 (the entries' units), got {self.input_range_floor}")
        if not self.input_noise >= 0:
            raise ValueError(f"input_noise must be >= 0 (normalized units), got {self.input_noise}")
        if not self.object_state_weight >= 0:
            raise ValueError(f"object_state_weight must be >= 0, got {self.object_state_weight}")
        if not self.perturbation_tolerance >= 0:
            raise ValueError(f"perturbation_tolerance must be >= 0 (m), got {self.perturbation_tolerance}")
        if self.perturbation_tolerance and self.action_representation == "joint":
            raise ValueError("perturbation_tolerance masks the hands' and the base's entries of an EE action; "
                             "action_representation 'joint' has no hand targets")
        if self.n_obs_steps != 1:
            raise ValueError("DuoCore-WB conditions on the current observation only: n_obs_steps must be 1")
        if not 1 <= self.n_action_steps <= self.chunk_size:
            raise ValueError(
                f"n_action_steps ({self.n_action_steps}) must be in [1, chunk_size={self.chunk_size}]"
            )
        if self.dim_model % self.n_heads:
            raise ValueError(f"dim_model ({self.dim_model}) must be divisible by n_heads ({self.n_heads})")
        if self.backbone_width < 1 or self.use_group_norm and self.backbone_width % 16:
            raise ValueError(f"backbone_width must be a positive number of channels (a multiple of 16 with "
                             f"use_group_norm: 16 per group), got {self.backbone_width}")
        if self.image_shift < 0:
            raise ValueError(f"image_shift must be >= 0 pixels, got {self.image_shift}")
        if self.image_size is not None and self.image_size < BACKBONE_STRIDE:
            raise ValueError(f"image_size must be at least {BACKBONE_STRIDE} (the backbone's stride)")
        if self.inference_scheduler not in INFERENCE_SCHEDULERS:
            raise ValueError(
                f"unknown inference_scheduler {self.inference_scheduler!r}; expected one of {INFERENCE_SCHEDULERS}"
            )
        if self.prediction_type not in PREDICTION_TYPES:
            raise ValueError(f"unknown prediction_type {self.prediction_type!r}; expected one of {PREDICTION_TYPES}")
        if self.rtg.fps != CONTROL_HZ:
            raise ValueError(f"rtg.fps must be the control rate {CONTROL_HZ} Hz, got {self.rtg.fps}")
        if not 1 <= self.num_inference_steps <= self.num_train_timesteps:
            raise ValueError(
                f"num_inference_steps must be in [1, num_train_timesteps={self.num_train_timesteps}]"
            )

    @property
    def action_column(self) -> str:
        """The dataset column holding this policy's training targets."""
        return ACTION_COLUMNS[self.action_representation]

    def tokens_per_camera(self, image_shape: tuple[int, ...]) -> int:
        """Condition tokens from one (C, H, W) image: one per backbone output cell."""
        height, width = (self.image_size, self.image_size) if self.image_size else image_shape[1:]
        return -(-height // BACKBONE_STRIDE) * -(-width // BACKBONE_STRIDE)

    @property
    def state_indices(self) -> list[int] | None:
        """The `observation.state` entries the policy sees (None: all of them)."""
        if not self.state_exclude:
            return None
        return [i for i, name in enumerate(STATE_NAMES) if name not in self.state_exclude]

    @property
    def n_condition_tokens(self) -> int:
        """Camera tokens of every view, plus one each for the state, the object state and the object
        offsets if used (148 for three 224x224 views and the state)."""
        images = sum(self.tokens_per_camera(ft.shape) for ft in self.image_features.values())
        vectors = (self.robot_state_feature, self.env_state_feature)
        return images + sum(v is not None for v in vectors) + bool(self.object_offsets)

    def validate_features(self) -> None:
        """Keeps the inputs the policy uses (`cameras`, the state, `use_environment_state`), checks
        them, and keeps only the configured action column as the `action` output."""
        available = {key.removeprefix(f"{OBS_IMAGES}."): key for key in self.image_features}
        if self.cameras is not None:
            missing = set(self.cameras) - set(available)
            if missing:
                raise ValueError(f"cameras {sorted(missing)} are not in the dataset (it has {sorted(available)})")
            dropped = {key for name, key in available.items() if name not in self.cameras}
            self.input_features = {k: v for k, v in self.input_features.items() if k not in dropped}
        if self.object_state_weight:
            self._validate_object_state()
        if not self.use_environment_state:
            self.input_features = {k: v for k, v in self.input_features.items() if k != OBS_ENV_STATE}
        elif self.env_state_feature is None:
            raise ValueError(f"use_environment_state needs the dataset's '{OBS_ENV_STATE}' (recorded by "
                             "astribot-collect)")
        if self.state_exclude:
            unknown = sorted(set(self.state_exclude) - set(STATE_NAMES))
            if unknown:
                raise ValueError(f"state_exclude names {unknown}, which are not Astribot state entries "
                                 f"(astribot_gym.conventions.STATE_NAMES)")
            state = self.robot_state_feature
            if state is not None and state.shape != (len(STATE_NAMES),):
                raise ValueError(f"state_exclude needs the Astribot state ({len(STATE_NAMES)} values), the dataset's "
                                 f"'observation.state' has shape {state.shape} (to see all of it: "
                                 "--policy.state_exclude=[])")
            if len(set(self.state_exclude)) == len(STATE_NAMES):
                raise ValueError("state_exclude leaves no state entry; to drop the state, exclude nothing and "
                                 "train on a dataset without it")
        if self.relative_ee:
            if self.action_representation != "ee_abs":
                raise ValueError(f"relative_ee needs action_representation 'ee_abs' (absolute hand targets), "
                                 f"not {self.action_representation!r}")
            state = self.robot_state_feature
            if state is None or state.shape != (len(STATE_NAMES),):
                raise ValueError("relative_ee needs the Astribot 'observation.state' "
                                 f"({len(STATE_NAMES)} values: it holds the observed hand poses), the dataset has "
                                 f"{None if state is None else state.shape}")
        if self.object_offsets:
            state = self.robot_state_feature
            if self.env_state_feature is None or state is None or state.shape != (len(STATE_NAMES),):
                raise ValueError(f"object_offsets needs '{OBS_ENV_STATE}' (use_environment_state) and the Astribot "
                                 f"'observation.state' ({len(STATE_NAMES)} values: it holds the observed hands)")
        if not (self.image_features or self.robot_state_feature or self.env_state_feature):
            raise ValueError("DuoCore-WB needs at least one input: a camera, the state or the object state")
        shapes = {ft.shape for ft in self.image_features.values()}
        if len(shapes) > 1:
            raise ValueError(f"all camera images must have the same shape, got {sorted(shapes)}")
        column = self.action_column
        if column in self.output_features:
            shape = self.output_features[column].shape
        elif set(self.output_features) == {ACTION}:  # a saved config: already reduced
            shape = self.output_features[ACTION].shape
        else:
            raise ValueError(
                f"action_representation {self.action_representation!r} trains on the dataset column "
                f"{column!r}, which the dataset lacks (its action columns: {sorted(self.output_features)})"
            )
        self.output_features = {ACTION: PolicyFeature(type=FeatureType.ACTION, shape=tuple(shape))}

    def _validate_object_state(self) -> None:
        """`object_state_weight`'s needs: cameras, the dataset's object state (its size kept in
        `object_state_size`, since the policy is not given it as an input) and no object-state input."""
        if self.use_environment_state:
            raise ValueError("object_state_weight teaches the images what the object state tells; with "
                             "use_environment_state the policy is given it: set one of them")
        if not self.image_features:
            raise ValueError("object_state_weight regresses the object state from the image tokens: "
                             "it needs a camera")
        feature = self.input_features.get(OBS_ENV_STATE)
        if feature is not None:
            self.object_state_size = feature.shape[0]
        elif self.object_state_size is None:
            raise ValueError(f"object_state_weight needs the dataset's '{OBS_ENV_STATE}' (recorded by "
                             "astribot-collect)")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(
            lr=self.optimizer_lr,
            betas=self.optimizer_betas,
            eps=self.optimizer_eps,
            weight_decay=self.optimizer_weight_decay,
            grad_clip_norm=self.optimizer_grad_clip_norm,
        )

    def get_scheduler_preset(self) -> DiffuserSchedulerConfig:
        return DiffuserSchedulerConfig(name=self.scheduler_name, num_warmup_steps=self.scheduler_warmup_steps)

    @property
    def observation_delta_indices(self) -> None:
        return None

    @property
    def action_delta_indices(self) -> list[int] | None:
        """The loader chunks `action` for the paper's representation; any other column's chunks (and
        their padding) the policy gathers itself (`ActionTargets`), so the loader chunks nothing."""
        return list(range(self.chunk_size)) if self.action_column == ACTION else None

    @property
    def reward_delta_indices(self) -> None:
        return None
