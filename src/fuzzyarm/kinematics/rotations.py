"""Rotations for the 6-D pose task, batched over leading axes (radians throughout).

The task's orientation coordinates are the rotation vector r = θ·u of the tip's rotation
matrix R = exp([r]×) in the base frame (θ ∈ [0, π] as ``log_map`` returns it); the
orientation error of a target R_t seen from R is the rotation vector of R_t·Rᵀ, the rotation
that carries the tip onto the target, expressed in the base frame, so that the geometric
Jacobian's angular rows ω = J_ω·q̇ drive it to first order. Quaternions are (w, x, y, z);
roll-pitch-yaw angles are the URDF's fixed-axis convention R = Rz(yaw)·Ry(pitch)·Rx(roll).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.infra.errors import InputError

_SMALL = 1e-6
"""Below this angle [rad] exp/log use their Taylor series."""


def skew(v: np.ndarray) -> np.ndarray:
    """[v]× (..., 3, 3) of vectors v (..., 3)."""
    z = np.zeros(v.shape[:-1])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def exp_map(r: ArrayLike) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of rotation vectors r (..., 3) [rad] (Rodrigues)."""
    r = np.asarray(r, dtype=float)
    theta = np.linalg.norm(r, axis=-1)[..., None, None]
    small = theta < _SMALL
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    K = skew(r)
    return np.eye(3) + a * K + b * (K @ K)


def log_map(R: ArrayLike) -> np.ndarray:
    """Rotation vectors (..., 3) [rad], angle in [0, π], of rotation matrices R (..., 3, 3).

    Near θ = π the axis comes from the symmetric part of R (the antisymmetric part vanishes),
    its sign from the antisymmetric part while that is still above round-off.
    """
    R = np.asarray(R, dtype=float)
    vee = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                    R[..., 1, 0] - R[..., 0, 1]], -1)
    c = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    theta = np.arctan2(0.5 * np.linalg.norm(vee, axis=-1), c)  # arccos loses digits near 0, π
    c = np.clip(c, -1.0, 1.0)
    s = np.sin(theta)
    small = theta < _SMALL
    factor = np.where(small, 0.5 + theta**2 / 12.0, theta / (2.0 * np.where(small, 1.0, s)))
    out = factor[..., None] * vee
    near_pi = theta > np.pi - 1e-3
    if np.any(near_pi):
        B = (R[near_pi] + np.swapaxes(R[near_pi], -1, -2)) / 2.0  # = c·I + (1 − c)·u·uᵀ
        cn = c[near_pi][..., None]
        diag = np.clip((np.diagonal(B, axis1=-2, axis2=-1) - cn) / (1.0 - cn), 0.0, None)
        k = np.argmax(diag, axis=-1)
        rows = np.arange(len(k))
        uk = np.sqrt(diag[rows, k])
        u = B[rows, k, :] / ((1.0 - cn) * uk[:, None])
        u[rows, k] = uk
        sign = np.where(np.einsum("...i,...i", u, vee[near_pi]) < 0.0, -1.0, 1.0)
        out[near_pi] = (sign * theta[near_pi])[:, None] * u
    return out


def rotation_error(R_target: ArrayLike, R: ArrayLike) -> np.ndarray:
    """Orientation error (..., 3) [rad]: the rotation vector of R_target·Rᵀ (base frame)."""
    R_target, R = np.asarray(R_target, float), np.asarray(R, float)
    return log_map(R_target @ np.swapaxes(R, -1, -2))


def unwrap(r: ArrayLike, near: ArrayLike) -> np.ndarray:
    """The representative of rotation vector ``r`` (same rotation) closest to ``near``.

    r and r·(1 − 2π/|r|) are the same rotation; picking the one nearer to a neighbour keeps a
    path of rotation vectors continuous through θ = π.
    """
    r, near = np.asarray(r, float), np.asarray(near, float)
    theta = np.linalg.norm(r, axis=-1, keepdims=True)
    other = r * (1.0 - 2.0 * np.pi / np.where(theta > 0.0, theta, 1.0))
    closer = (np.linalg.norm(other - near, axis=-1, keepdims=True)
              < np.linalg.norm(r - near, axis=-1, keepdims=True)) & (theta > 0.0)
    return np.where(closer, other, r)


def quaternion_from_matrix(R: ArrayLike) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w ≥ 0 of a rotation matrix R (3, 3)."""
    r = log_map(R)
    theta = float(np.linalg.norm(r))
    if theta < _SMALL:
        q = np.array([1.0, *(0.5 * r)])
    else:
        q = np.array([np.cos(theta / 2), *(np.sin(theta / 2) * r / theta)])
    q /= np.linalg.norm(q)
    return q if q[0] >= 0.0 else -q


def matrix_from_quaternion(quaternion: ArrayLike) -> np.ndarray:
    """Rotation matrix (3, 3) of a quaternion (w, x, y, z); it is normalised here."""
    q = np.asarray(quaternion, dtype=float).reshape(-1)
    norm = float(np.linalg.norm(q)) if q.size == 4 else 0.0
    if q.size != 4 or not np.isfinite(norm) or norm < 1e-9:
        raise InputError(f"a quaternion needs 4 finite numbers (w, x, y, z), not all zero; "
                         f"got {q.tolist()}")
    w, x, y, z = q / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def matrix_from_rpy(rpy: ArrayLike) -> np.ndarray:
    """Rotation matrix (..., 3, 3) of roll-pitch-yaw angles (..., 3) [rad]:
    R = Rz(yaw)·Ry(pitch)·Rx(roll), the URDF ``rpy`` convention."""
    rpy = np.asarray(rpy, dtype=float)
    e = np.eye(3)
    return (exp_map(rpy[..., 2, None] * e[2]) @ exp_map(rpy[..., 1, None] * e[1])
            @ exp_map(rpy[..., 0, None] * e[0]))


def rpy_from_matrix(R: ArrayLike) -> np.ndarray:
    """Roll, pitch, yaw [rad] (3,) of a rotation matrix (inverse of ``matrix_from_rpy``;
    pitch in [−π/2, π/2])."""
    R = np.asarray(R, dtype=float)
    pitch = np.arcsin(np.clip(-R[2, 0], -1.0, 1.0))
    if abs(R[2, 0]) < 1.0 - 1e-12:
        return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])
    return np.array([0.0, pitch, np.arctan2(-R[0, 1], R[1, 1])])  # gimbal lock: roll = 0
