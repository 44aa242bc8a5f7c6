"""DuoCore-WB's processor pipelines (LeRobot looks up `make_duocore_pre_post_processors` here)."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import torch
from lerobot.processor import PolicyAction, PolicyProcessorPipeline, UnnormalizerProcessorStep
from lerobot.processor.factory import make_default_policy_processor_steps, make_policy_processor_pipelines
from lerobot.utils.constants import ACTION, OBS_ENV_STATE, OBS_STATE

from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig
from lerobot_policy_duocore.input_ranges import floor_ranges
from lerobot_policy_duocore.rtg.processor_rtg import RTGProcessorStep


def make_duocore_pre_post_processors(
    config: DuoCoreConfig, dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """Preprocessor: rename -> batch dim -> device -> normalize (images mean/std, state and action
    min/max from the dataset's stats, the state's and object state's ranges at least
    `input_range_floor`). Postprocessor: unnormalize -> rtg -> cpu; the `rtg` step blends
    whole chunks (B, T, A) for chunk-level callers and lets the single actions of `select_action`
    (already executed through RTG by the policy, see `DuoCorePolicy`) pass.

    The postprocessor unnormalizes with the stats of the configured action column (`action.joint`, ...)
    since that is what the policy outputs; the preprocessor normalizes the loader's `action` as usual.
    """
    if dataset_stats is not None:
        dataset_stats = floor_ranges(dataset_stats, (OBS_STATE, OBS_ENV_STATE), config.input_range_floor)
    steps = make_default_policy_processor_steps(config, dataset_stats)
    unnormalize = steps.unnormalize
    column = config.action_column
    if dataset_stats is not None and column != ACTION:
        if column not in dataset_stats:
            raise KeyError(
                f"dataset stats have no {column!r} (action_representation={config.action_representation!r})"
            )
        unnormalize = UnnormalizerProcessorStep(
            features=config.output_features,
            norm_map=config.normalization_mapping,
            stats={**dataset_stats, ACTION: dataset_stats[column]},
        )
    return make_policy_processor_pipelines(
        input_steps=[steps.rename_observations, steps.add_batch_dim, steps.to_device, steps.normalize],
        output_steps=[
            unnormalize,
            RTGProcessorStep(config.action_representation, asdict(config.rtg), config.rtg_velocity_limits),
            steps.to_cpu,
        ],
    )
