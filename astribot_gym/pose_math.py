"""Pose math shared by the env, the controllers, the recorder and the policy plugin (no MuJoCo).

Rigid transforms are pinocchio `SE3` / SO(3) maps; vectors are numpy arrays.

Pose vector (9): position p (3) and the 6-D rotation r6 = first two columns of R, column by column
[R11, R21, R31, R12, R22, R32] (Zhou et al., 2019), decoded with Gram-Schmidt.

End-effector action representations (per arm, 9-D each; poses are in the base frame):
- ``ee_delta_ego``: dT = T_t^-1 T_{t+1}, the motion expressed in the end effector's current frame:
  dp = R_t^T (p_{t+1} - p_t), dR = R_t^T R_{t+1}.
- ``ee_delta_base``: the same motion expressed in the base frame: dp = p_{t+1} - p_t,
  dR = R_{t+1} R_t^T (a rotation about the end effector's own position).
- ``ee_abs``: the target pose T_{t+1} itself.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from astribot_gym.conventions import EE_REPRESENTATIONS


#: The pose vector of the identity transform (the "no motion" delta).
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0])


def matrix_to_rot6d(rot: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 6) first two columns, column-major."""
    rot = np.asarray(rot)
    return np.concatenate([rot[..., :, 0], rot[..., :, 1]], axis=-1)


def rot6d_to_matrix(r6: np.ndarray, eps: float = 1e-9) -> np.ndarray:
    """(..., 6) -> (..., 3, 3) by Gram-Schmidt on the two columns.

    Raises:
        ValueError: if a first column has (near) zero length or the two columns are (near) parallel.
    """
    r6 = np.asarray(r6, dtype=np.float64)
    a, b = r6[..., 0:3], r6[..., 3:6]
    na = np.sqrt(np.sum(a * a, axis=-1, keepdims=True))
    if np.any(na < eps):
        raise ValueError("6-D rotation has a zero first column")
    x = a / na
    b = b - np.sum(x * b, axis=-1, keepdims=True) * x
    nb = np.sqrt(np.sum(b * b, axis=-1, keepdims=True))
    if np.any(nb < eps):
        raise ValueError("6-D rotation has parallel columns")
    y = b / nb
    out = np.empty(r6.shape[:-1] + (3, 3))
    out[..., :, 0] = x
    out[..., :, 1] = y
    out[..., 0, 2] = x[..., 1] * y[..., 2] - x[..., 2] * y[..., 1]
    out[..., 1, 2] = x[..., 2] * y[..., 0] - x[..., 0] * y[..., 2]
    out[..., 2, 2] = x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]
    return out


def pose_to_vector(position: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """Position (..., 3) and rotation (..., 3, 3) -> (..., 9) pose vector [p, r6]."""
    return np.concatenate([np.asarray(position), matrix_to_rot6d(rot)], axis=-1)


def vector_to_pose(vector: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(..., 9) pose vector -> position (..., 3), rotation (..., 3, 3)."""
    vector = np.asarray(vector, dtype=np.float64)
    return vector[..., :3].copy(), rot6d_to_matrix(vector[..., 3:9])


def to_se3(vector: np.ndarray) -> pin.SE3:
    p, r = vector_to_pose(vector)
    return pin.SE3(r, p)


def from_se3(transform: pin.SE3) -> np.ndarray:
    return pose_to_vector(transform.translation, transform.rotation)


def delta(start: np.ndarray, end: np.ndarray, representation: str) -> np.ndarray:
    """The 9-D action that moves pose vector `start` to `end` in `representation`."""
    t0, t1 = to_se3(start), to_se3(end)
    if representation == "ee_delta_ego":
        return from_se3(t0.actInv(t1))
    if representation == "ee_delta_base":
        rot = pin.SE3(t1.rotation @ t0.rotation.T, t1.translation - t0.translation)
        return from_se3(rot)
    if representation == "ee_abs":
        return from_se3(t1)
    raise ValueError(f"unknown representation {representation!r}; expected one of {EE_REPRESENTATIONS}")


def apply(start: np.ndarray, action: np.ndarray, representation: str) -> np.ndarray:
    """The pose vector reached from `start` by the 9-D `action` (inverse of `delta`)."""
    t0, a = to_se3(start), to_se3(action)
    if representation == "ee_delta_ego":
        return from_se3(t0 * a)
    if representation == "ee_delta_base":
        return pose_to_vector(t0.translation + a.translation, a.rotation @ t0.rotation)
    if representation == "ee_abs":
        return from_se3(a)
    raise ValueError(f"unknown representation {representation!r}; expected one of {EE_REPRESENTATIONS}")


def trajectory_to_actions(poses: np.ndarray, representation: str) -> np.ndarray:
    """(N + 1, 9) absolute poses -> (N, 9) actions, action t moving pose t to pose t + 1."""
    poses = np.asarray(poses, dtype=np.float64)
    return np.stack([delta(poses[t], poses[t + 1], representation) for t in range(len(poses) - 1)])


def compose_chunk(start: np.ndarray, actions: np.ndarray, representation: str) -> np.ndarray:
    """Absolute poses (N, 9) reached by applying a chunk of (N, 9) actions one after another from `start`."""
    poses = np.empty((len(actions), 9))
    current = np.asarray(start, dtype=np.float64)
    for t, action in enumerate(np.asarray(actions, dtype=np.float64)):
        current = apply(current, action, representation)
        poses[t] = current
    return poses


def convert_actions(
    actions: np.ndarray, start: np.ndarray, source: str, target: str
) -> np.ndarray:
    """Re-express a chunk of (N, 9) actions, starting from pose `start`, in another representation."""
    if source == target:
        return np.array(actions, dtype=np.float64)
    poses = np.concatenate([np.asarray(start, dtype=np.float64)[None], compose_chunk(start, actions, source)])
    return trajectory_to_actions(poses, target)


def interpolate(start: np.ndarray, end: np.ndarray, fraction: float) -> np.ndarray:
    """Pose vector a `fraction` of the way from `start` to `end` (geodesic on SE(3))."""
    return from_se3(pin.SE3.Interpolate(to_se3(start), to_se3(end), fraction))


def limit_distance(target: np.ndarray, anchor: np.ndarray, max_position: float, max_angle: float) -> np.ndarray:
    """`target` moved toward `anchor` until it is within `max_position` (m) and `max_angle` (rad) of it."""
    ta, tt = to_se3(anchor), to_se3(target)
    offset = tt.translation - ta.translation
    distance = float(np.linalg.norm(offset))
    position = ta.translation + offset * min(1.0, max_position / distance) if distance > 0 else tt.translation
    rotvec = pin.log3(ta.rotation.T @ tt.rotation)
    angle = float(np.linalg.norm(rotvec))
    rot = ta.rotation @ pin.exp3(rotvec * (max_angle / angle)) if angle > max_angle else tt.rotation
    return pose_to_vector(position, rot)


def pose_error(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(position error in m, rotation error in rad) between two pose vectors."""
    ta, tb = to_se3(a), to_se3(b)
    return float(np.linalg.norm(ta.translation - tb.translation)), float(
        np.linalg.norm(pin.log3(ta.rotation.T @ tb.rotation))
    )
