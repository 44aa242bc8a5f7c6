"""A floor on the min-max ranges the vector inputs are normalized with (`input_range_floor`).

LeRobot's MIN_MAX maps an entry from [min, max] over the dataset to [-1, 1]. An entry the demonstrations
hold nearly constant gets a tiny range, and any deviation from it becomes a large input: on StoreCatFood's
50 demonstrations the pouch's `cat_food_r22` (the cosine of its tilt) spans 0.984-1.000, so a pouch that
swings a few degrees more than any demonstration's, as it does in a learned policy's carry, is 3-6
units outside [-1, 1], and the policy's hand targets then jumped 5-15 cm from chunk to chunk. With a
floor r, each entry's range is widened symmetrically about its centre c to at least r:

    min' = c - max(max - min, r) / 2,   max' = c + max(max - min, r) / 2,   c = (min + max) / 2,

in the entry's own units (m, rad, rotation-matrix entries, gripper closure); entries that already span
more are unchanged. The preprocessor and the policy's own uses of the state's stats (`object_offsets`,
`relative_ee`) take the same widened stats, and both are saved with the checkpoint.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
import torch


def _like(value: np.ndarray, original: Any) -> Any:
    """`value` as the type (tensor or array) and dtype of `original`."""
    if isinstance(original, torch.Tensor):
        return torch.as_tensor(value, dtype=original.dtype)
    return value.astype(np.asarray(original).dtype)


def floor_ranges(stats: dict[str, dict[str, Any]], keys: Iterable[str],
                 floor: float) -> dict[str, dict[str, Any]]:
    """`stats` with the min/max of each of `keys` (those present) widened to a range of at least `floor`
    (a shallow copy; the other features and stats are the same objects). `floor` <= 0 returns `stats`."""
    if floor <= 0:
        return stats
    widened = dict(stats)
    for key in keys:
        if "min" not in stats.get(key, {}) or "max" not in stats[key]:
            continue
        low, high = stats[key]["min"], stats[key]["max"]
        lo, hi = (np.asarray(torch.as_tensor(v).cpu(), dtype=np.float64) for v in (low, high))
        centre, half = (lo + hi) / 2, np.maximum(hi - lo, floor) / 2
        widened[key] = {**stats[key], "min": _like(centre - half, low), "max": _like(centre + half, high)}
    return widened
