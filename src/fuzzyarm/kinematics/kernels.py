"""numba kernels for one configuration: forward kinematics and task Jacobian in one pass.

All kernels write into caller-owned arrays (no allocation in the hot loop) and take plain
arrays, so other numba code (IK solvers, real-time loops) can call them. The arguments that
describe the robot come from ``Robot.kernel_args()``; call ``robot.kernel(*args, q, x, J)``.
Lengths are in the robot's unit (inches for the report's robots), angles in radians.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def planar_fk_jac(lengths, offsets, q, x_out, J_out):
    """Planar n-link tip (x, y) and its 2×n Jacobian (SPEC §5.2).

    ``lengths`` (n,) link lengths, ``offsets`` (n,) constant joint-angle offsets [rad]
    (θ̃_k = θ_k + offset_k), ``q`` (n,) joint angles [rad]. Writes ``x_out`` (2,), ``J_out`` (2, n).
    """
    n = q.shape[0]
    phi = 0.0
    sx = 0.0
    sy = 0.0
    for k in range(n):
        phi += q[k] + offsets[k]
        cx = lengths[k] * np.cos(phi)
        cy = lengths[k] * np.sin(phi)
        sx += cx
        sy += cy
        J_out[0, k] = -cy
        J_out[1, k] = cx
    x_out[0] = sx
    x_out[1] = sy
    # J_1j = -Σ_{k≥j} l_k S_{1..k}, J_2j = Σ_{k≥j} l_k C_{1..k}: suffix sums of the link terms.
    for k in range(n - 2, -1, -1):
        J_out[0, k] += J_out[0, k + 1]
        J_out[1, k] += J_out[1, k + 1]


@njit(cache=True)
def _rotate_about(T, axis, angle, out):
    """out = T · Rot(axis, angle) for a 4×4 homogeneous T and a unit axis (Rodrigues)."""
    c = np.cos(angle)
    s = np.sin(angle)
    v = 1.0 - c
    ux, uy, uz = axis[0], axis[1], axis[2]
    R00 = c + ux * ux * v
    R01 = ux * uy * v - uz * s
    R02 = ux * uz * v + uy * s
    R10 = uy * ux * v + uz * s
    R11 = c + uy * uy * v
    R12 = uy * uz * v - ux * s
    R20 = uz * ux * v - uy * s
    R21 = uz * uy * v + ux * s
    R22 = c + uz * uz * v
    for i in range(3):
        a0, a1, a2 = T[i, 0], T[i, 1], T[i, 2]
        out[i, 0] = a0 * R00 + a1 * R10 + a2 * R20
        out[i, 1] = a0 * R01 + a1 * R11 + a2 * R21
        out[i, 2] = a0 * R02 + a1 * R12 + a2 * R22
        out[i, 3] = T[i, 3]


@njit(cache=True)
def _compose(A, B, out):
    """out = A · B for 4×4 homogeneous transforms with last row (0, 0, 0, 1)."""
    for i in range(3):
        for j in range(4):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]
        out[i, 3] += A[i, 3]
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@njit(cache=True)
def log_rotation(T, out):
    """Rotation vector [rad] (angle in [0, π]) of the rotation block of T, into out (3,).

    Near θ = π the axis comes from the symmetric part (as ``rotations.log_map``)."""
    vx = T[2, 1] - T[1, 2]
    vy = T[0, 2] - T[2, 0]
    vz = T[1, 0] - T[0, 1]
    c = (T[0, 0] + T[1, 1] + T[2, 2] - 1.0) / 2.0
    theta = math.atan2(0.5 * math.sqrt(vx * vx + vy * vy + vz * vz), c)  # acos loses digits
    c = min(1.0, max(-1.0, c))
    if theta > math.pi - 1e-3:
        k = 0
        best = -1.0
        for i in range(3):
            d = (T[i, i] - c) / (1.0 - c)
            if d > best:
                best, k = d, i
        uk = math.sqrt(max(best, 0.0))
        for i in range(3):
            out[i] = uk if i == k else (T[k, i] + T[i, k]) / (2.0 * (1.0 - c) * uk)
        dot = out[0] * vx + out[1] * vy + out[2] * vz
        sign = -theta if dot < 0.0 else theta
        for i in range(3):
            out[i] *= sign
        return
    f = 0.5 + theta * theta / 12.0 if theta < 1e-6 else theta / (2.0 * math.sin(theta))
    out[0] = f * vx
    out[1] = f * vy
    out[2] = f * vz


@njit(cache=True)
def chain_fk_jac(frames, axes, cartesian, linear, q, x_out, J_out):
    """Serial revolute chain: task vector and task Jacobian.

    The chain is ``T = F_0 · R_1(q_1) · F_1 · … · R_n(q_n) · F_n`` with fixed frames
    ``frames`` (n+1, 4, 4) and unit joint axes ``axes`` (n, 3) in the local frames.
    The task vector is one row per code in ``cartesian`` (int array): 0, 1, 2 the TCP
    position components x, y, z (robot length unit), 3, 4, 5 the components of the TCP
    rotation vector [rad] (``log_rotation``; the 6-D pose task) — followed by ``linear``
    rows (k, n+1): ``x = linear[:, :n] · q + linear[:, n]`` (the report's orientation
    coordinates α, β, γ of SPEC §6.4). Position rows of J are the geometric
    ``z_j × (p_TCP − o_j)``, rotation rows the angular rows ``z_j``, linear rows their
    constant coefficients. Writes ``x_out`` (len(cartesian) + k,) and ``J_out`` (same, n).
    """
    n = q.shape[0]
    T = frames[0].copy()
    tmp = np.empty((4, 4))
    origins = np.empty((n, 3))
    zs = np.empty((n, 3))
    for j in range(n):
        for r in range(3):
            origins[j, r] = T[r, 3]
            zs[j, r] = T[r, 0] * axes[j, 0] + T[r, 1] * axes[j, 1] + T[r, 2] * axes[j, 2]
        _rotate_about(T, axes[j], q[j], tmp)
        _compose(tmp, frames[j + 1], T)
    p = T[:3, 3]
    npos = cartesian.shape[0]
    rot = np.zeros(3)
    for r in range(npos):
        if cartesian[r] >= 3:
            log_rotation(T, rot)
            break
    for r in range(npos):
        c = cartesian[r]
        x_out[r] = p[c] if c < 3 else rot[c - 3]
    for j in range(n):
        dx = p[0] - origins[j, 0]
        dy = p[1] - origins[j, 1]
        dz = p[2] - origins[j, 2]
        v0 = zs[j, 1] * dz - zs[j, 2] * dy
        v1 = zs[j, 2] * dx - zs[j, 0] * dz
        v2 = zs[j, 0] * dy - zs[j, 1] * dx
        for r in range(npos):
            c = cartesian[r]
            if c >= 3:
                J_out[r, j] = zs[j, c - 3]
            else:
                J_out[r, j] = v0 if c == 0 else (v1 if c == 1 else v2)
    for r in range(linear.shape[0]):
        acc = linear[r, n]
        for j in range(n):
            acc += linear[r, j] * q[j]
            J_out[npos + r, j] = linear[r, j]
        x_out[npos + r] = acc


@njit(cache=True)
def chain_pose_error(frames, axes, q, target, out):
    """Pose error of a serial chain (args as ``chain_fk_jac``) at q toward the 4×4 ``target``:
    ``out`` (6,) = [p_target − p (robot unit), rotation vector of R_target·Rᵀ (rad, base
    frame)], the 6-D task error of ``Robot.task_error``."""
    n = q.shape[0]
    T = frames[0].copy()
    tmp = np.empty((4, 4))
    for j in range(n):
        _rotate_about(T, axes[j], q[j], tmp)
        _compose(tmp, frames[j + 1], T)
    M = np.zeros((4, 4))
    for i in range(3):
        out[i] = target[i, 3] - T[i, 3]
        for j in range(3):
            M[i, j] = target[i, 0] * T[j, 0] + target[i, 1] * T[j, 1] + target[i, 2] * T[j, 2]
    log_rotation(M, out[3:])
