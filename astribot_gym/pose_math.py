"""Pose math shared by the env, the controllers and the policy plugin (pure numpy, no MuJoCo).

6-D rotation encoding (Zhou et al., 2019): the first two columns of R, stacked column by column,
r6 = [R11, R21, R31, R12, R22, R32]; decoded with Gram-Schmidt.
"""

from __future__ import annotations

import numpy as np


def matrix_to_rot6d(rot: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 6) first two columns, column-major."""
    rot = np.asarray(rot)
    return np.concatenate([rot[..., :, 0], rot[..., :, 1]], axis=-1)


def pose_to_vector(position: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """Position (..., 3) and rotation (..., 3, 3) -> (..., 9) pose vector [p, r6]."""
    return np.concatenate([np.asarray(position), matrix_to_rot6d(rot)], axis=-1)
