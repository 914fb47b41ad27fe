"""From the operator's 5-DOF pose to the robot's task vector, and the workspace it must stay in.

A *pose* is what the bird measures, in the robot's base frame: ``(x, y, z, α, γ)`` [in, in,
in, rad, rad]; the report's missing third angle β is 0 (SPEC §6.2). ``InputMap`` takes device
coordinates to that frame (scale and offset, SPEC §8 item 22). ``TaskMap`` takes a pose to
the robot's task vector, by the robot's kind of task:

- ``planar`` (2 rows, e.g. ``sm2-planar3``): the pose is projected into the arm's vertical
  plane by rotation about joint 1 (SPEC §6.3): X = radial distance √(x² + y²) from the base
  (``projection="radial"``, the report's) or the signed component along the plane's azimuth
  (``"signed"``), Y = z;
- ``position`` (3 rows): (x, y, z);
- ``pose`` (the SM² task [x, y, z, α, β, γ] of SPEC §6.4): (x, y, z, α, 0, γ).

Targets beyond reach are clamped onto the workspace boundary (a sphere or annulus about the
first joint, less ``margin`` inches).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import Robot

POSE_FIELDS = ("x", "y", "z", "alpha", "gamma")
"""The operator's pose: positions [in] then the angles α and γ [rad] (β = 0)."""


def _vector(values, size: int, name: str) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected {size} numbers, got {values!r}") from None
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: expected {size} finite numbers, got {values!r}")
    return arr


@dataclass(frozen=True, eq=False)
class InputMap:
    """Device → robot coordinates: p = offset[:3] + scale·p_device [in], angles offset[3:] +
    angle [rad]. ``scale`` is one factor or one per axis (non-zero)."""

    scale: float | tuple = 1.0
    offset: tuple = (0.0, 0.0, 0.0, 0.0, 0.0)
    _scale: np.ndarray = field(init=False, repr=False)
    _offset: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        scale = np.asarray(self.scale, dtype=float).reshape(-1)
        if scale.size == 1:
            scale = np.repeat(scale, 3)
        if scale.shape != (3,) or not np.all(np.isfinite(scale)) or np.any(scale == 0):
            raise InputError(f"input scale must be one or three finite non-zero factors, got "
                             f"{self.scale!r}")
        object.__setattr__(self, "_scale", np.concatenate([scale, [1.0, 1.0]]))
        object.__setattr__(self, "_offset", _vector(self.offset, 5, "input offset"))

    def to_robot(self, device: np.ndarray) -> np.ndarray:
        """Robot-frame pose (5,) of a device pose (5,)."""
        return self._offset + self._scale * device

    def to_device(self, pose: np.ndarray) -> np.ndarray:
        """Device pose (5,) of a robot-frame pose (5,) (the inverse of :meth:`to_robot`)."""
        return (np.asarray(pose, dtype=float) - self._offset) / self._scale


@lru_cache(maxsize=16)
def max_reach(robot: Robot) -> float:
    """Largest distance of the TCP from the first joint's origin [robot unit, inches].

    Planar arms: the sum of the link lengths. Other chains: a numerical maximum of
    ‖p(q) − p_0‖ (L-BFGS-B from the home pose and seeded random starts, inside the joint
    limits), never above the bound ``Robot.reach``.
    """
    if robot.planar:
        return float(np.sum(robot.dh[:, 2]))
    from scipy.optimize import minimize

    rows, base = list(robot.position_rows), robot.base_position

    def negative_square(q):
        x, J = robot.fk_jacobian(q)
        d = x[rows] - base
        return -float(d @ d), -2.0 * (J[rows].T @ d)

    lo = np.where(np.isfinite(robot.q_min), robot.q_min, -math.pi)
    hi = np.where(np.isfinite(robot.q_max), robot.q_max, math.pi)
    rng = np.random.default_rng(0)
    starts = [np.clip(robot.q_home, lo, hi), *rng.uniform(lo, hi, (8, robot.n))]
    best = 0.0
    for q0 in starts:
        res = minimize(negative_square, q0, jac=True, method="L-BFGS-B",
                       bounds=list(zip(lo, hi, strict=True)))
        best = max(best, math.sqrt(max(-res.fun, 0.0)))
    return min(best, robot.reach)


def _inner_reach(robot: Robot) -> float:
    """Radius of the hole in a planar arm's workspace (0 when the links can fold home)."""
    if not robot.planar:
        return 0.0
    lengths = robot.dh[:, 2]
    return float(max(0.0, 2 * lengths.max() - lengths.sum()))


@dataclass(frozen=True, eq=False)
class TaskMap:
    """Robot-frame poses ↔ the task vector of ``robot`` (see the module docstring).

    ``projection`` ("radial" or "signed") and ``azimuth`` [rad] (the plane's direction,
    joint 1's fixed angle) apply to planar arms; ``margin`` [in] keeps clamped targets inside
    the reach.
    """

    robot: Robot
    projection: str = "radial"
    azimuth: float = 0.0
    margin: float = 0.0
    kind: str = field(init=False)
    outer: float = field(init=False)
    inner: float = field(init=False)
    _n_pos: int = field(init=False, repr=False)
    _base: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        robot = self.robot
        n_pos, n_lin = len(robot.cartesian), robot.linear.shape[0]
        if robot.m == 2 and n_lin == 0:
            kind = "planar"
        elif n_pos == 3 and n_lin == 0:
            kind = "position"
        elif n_pos == 3 and n_lin == 3:
            kind = "pose"
        else:
            raise InputError(f"robot {robot.name!r}: teleoperation needs a planar arm (2 task "
                             f"rows), a 3-D position task or the SM² pose task [x y z α β γ]; "
                             f"this one has {n_pos} position and {n_lin} other rows")
        if self.projection not in ("radial", "signed"):
            raise InputError(f"projection must be 'radial' or 'signed', got "
                             f"{self.projection!r}")
        if not (math.isfinite(self.azimuth) and math.isfinite(self.margin)
                and self.margin >= 0):
            raise InputError("azimuth must be finite and the workspace margin >= 0 in")
        outer = max_reach(robot) - self.margin
        if outer <= 0:
            raise InputError(f"workspace margin {self.margin} in leaves no workspace (reach "
                             f"{max_reach(robot):.3f} in)")
        object.__setattr__(self, "kind", kind)
        object.__setattr__(self, "_n_pos", len(robot.cartesian))
        object.__setattr__(self, "_base", robot.base_position.copy())
        object.__setattr__(self, "outer", float(outer))
        object.__setattr__(self, "inner", min(_inner_reach(robot) + self.margin, outer))

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the task rows (for log columns)."""
        return {"planar": ("X", "Y"), "position": ("x", "y", "z"),
                "pose": ("x", "y", "z", "alpha", "beta", "gamma")}[self.kind]

    @property
    def position_names(self) -> tuple[str, ...]:
        return self.names[:len(self.robot.position_rows)]

    def plane(self, p: np.ndarray) -> np.ndarray:
        """Plane coordinates (X, Y) of 3-D point(s) (..., 3) [in] (planar arms)."""
        p = np.asarray(p, dtype=float)
        if self.projection == "radial":
            X = np.hypot(p[..., 0], p[..., 1])
        else:
            X = p[..., 0] * math.cos(self.azimuth) + p[..., 1] * math.sin(self.azimuth)
        return np.stack([X, p[..., 2]], axis=-1)

    def task(self, pose: np.ndarray) -> np.ndarray:
        """Task vector (m,) of a robot-frame pose (5,)."""
        if self.kind == "planar":
            return self.plane(pose[:3])
        if self.kind == "position":
            return np.array(pose[:3], dtype=float)
        return np.array([pose[0], pose[1], pose[2], pose[3], 0.0, pose[4]])

    def position(self, p: np.ndarray) -> np.ndarray:
        """Task position rows of a 3-D point [in] (for the tip of a simulated arm)."""
        return self.plane(p) if self.kind == "planar" else np.asarray(p, dtype=float)[:3]

    def pose(self, x: ArrayLike) -> np.ndarray:
        """Robot-frame pose (5,) whose task vector is ``x`` (planar: in the arm's plane)."""
        x = np.asarray(x, dtype=float)
        if self.kind == "planar":
            c, s = math.cos(self.azimuth), math.sin(self.azimuth)
            return np.array([x[0] * c, x[0] * s, x[1], 0.0, 0.0])
        if self.kind == "position":
            return np.array([x[0], x[1], x[2], 0.0, 0.0])
        return np.array([x[0], x[1], x[2], x[3], x[5]])

    def point(self, x: ArrayLike) -> np.ndarray:
        """3-D point [in] of the task position rows of ``x`` (planar: in the arm's plane)."""
        return self.pose(x)[:3]

    def clamp(self, x: np.ndarray) -> tuple[np.ndarray, bool]:
        """``x`` with its position rows moved onto the workspace (inner ≤ r ≤ outer about
        the first joint); True if it was moved."""
        k, base = self._n_pos, self._base
        r = math.dist(x[:k], base)
        if self.inner <= r <= self.outer:
            return x, False
        out = np.array(x, dtype=float)
        d = x[:k] - base
        if r == 0.0:  # inside the hole at its centre: any direction
            d, r = np.eye(k)[0], 1.0
        out[:k] = base + d * (min(max(r, self.inner), self.outer) / r)
        return out, True
