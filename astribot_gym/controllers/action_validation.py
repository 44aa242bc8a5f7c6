"""Checking and clipping actions: every action mode rejects and clips the same way."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from gymnasium import spaces


def validate_action(action: object, space: spaces.Box, names: Sequence[str]) -> np.ndarray:
    """Return `action` as a float64 copy clipped to `space`.

    Raises:
        ValueError: if the action is not numeric, has the wrong shape, or holds NaN / inf (naming the
            offending components).
    """
    try:
        a = np.array(action, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f"action must be a numeric array of shape {space.shape}: {err}") from None
    if a.shape != space.shape:
        raise ValueError(f"action must have shape {space.shape}, got {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        listed = ", ".join(f"{names[i]}={a[i]}" for i in np.flatnonzero(bad))
        raise ValueError(f"action has non-finite components: {listed}")
    return np.clip(a, space.low, space.high)
