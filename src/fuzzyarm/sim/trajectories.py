"""Reference trajectories x_ref(t) in task space (SPEC §5.3); all hold the target after t_set.

Every trajectory is a frozen dataclass, callable on a time [s] (→ (m,)) or an array of times
(→ (len(t), m)), with ``t_set`` [s], ``start`` and ``target`` task vectors (robot units:
inches, radians).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.infra.errors import DefinitionError
from fuzzyarm.kinematics import Robot


def _vector(values, label: str) -> np.ndarray:
    arr = np.array(values, dtype=float).reshape(-1)
    if arr.size == 0 or not np.all(np.isfinite(arr)):
        raise DefinitionError(f"trajectory: {label} must be finite numbers, got {values!r}")
    arr.setflags(write=False)
    return arr


def _check_times(t_set: float, t_ramp: float | None = None) -> None:
    if not (np.isfinite(t_set) and t_set > 0):
        raise DefinitionError(f"trajectory: t_set must be a positive time [s], got {t_set!r}")
    if t_ramp is not None and not (0 <= t_ramp <= t_set / 2):
        raise DefinitionError(f"trajectory: t_ramp must be in [0, t_set/2] = [0, {t_set / 2}] s,"
                              f" got {t_ramp!r}")


def linear_s(t: ArrayLike, t_set: float) -> np.ndarray:
    """Normalised path parameter s ∈ [0, 1] at constant velocity: s = t/t_set, then 1."""
    return np.clip(np.asarray(t, dtype=float) / t_set, 0.0, 1.0)


def profile_s(t: ArrayLike, t_set: float, t_ramp: float = 1.0) -> np.ndarray:
    """Normalised s ∈ [0, 1] with linear acceleration for t_ramp, cruise, linear deceleration.

    SPEC §5.3 item 2 with L = 1, v_max = 1/(t_set − t_ramp); e.g. t_set = 5, t_ramp = 1:
    s(0.5) = 0.03125, s(1) = 0.125, s(2.5) = 0.5, s(4) = 0.875, s(4.5) = 0.96875.
    """
    t = np.clip(np.asarray(t, dtype=float), 0.0, t_set)
    if t_ramp == 0:
        return t / t_set
    v = 1.0 / (t_set - t_ramp)
    rising = 0.5 * v * t**2 / t_ramp
    cruise = v * (t - t_ramp / 2)
    falling = 1.0 - 0.5 * v * (t_set - t) ** 2 / t_ramp
    return np.where(t < t_ramp, rising, np.where(t <= t_set - t_ramp, cruise, falling))


@dataclass(frozen=True)
class Linear:
    """Straight line from ``start`` to ``target`` at constant velocity, reached at ``t_set``."""

    start: np.ndarray
    target: np.ndarray
    t_set: float

    def s(self, t: ArrayLike) -> np.ndarray:
        """Normalised path parameter at time t [s]."""
        return linear_s(t, self.t_set)

    def __call__(self, t: ArrayLike) -> np.ndarray:
        s = self.s(t)
        return self.start + np.asarray(s)[..., None] * (self.target - self.start)


@dataclass(frozen=True)
class LinearProfile(Linear):
    """Straight line with the trapezoidal velocity profile (ramps of ``t_ramp`` seconds)."""

    t_ramp: float = 1.0

    def s(self, t: ArrayLike) -> np.ndarray:
        """Normalised path parameter at time t [s] (trapezoidal velocity)."""
        return profile_s(t, self.t_set, self.t_ramp)


@dataclass(frozen=True)
class Ellipse3:
    """Two quarter ellipses start → ``via`` → target (SPEC §5.3 item 3), trapezoidal in time.

    The via point is passed with velocity perpendicular to its radius from the origin (the
    general rotated construction; any dimension). Only ``position_rows`` follow the curve;
    other task rows (orientation) move linearly with the same profile.
    """

    start: np.ndarray
    via: np.ndarray
    target: np.ndarray
    t_set: float
    t_ramp: float = 1.0
    position_rows: tuple[int, ...] | None = None
    samples: int = 2001
    _arc: np.ndarray = field(init=False, repr=False)
    _points: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        rows = list(self.position_rows or range(self.start.size))
        p0, pm, pf = self.start[rows], self.via, self.target[rows]
        if pm.shape != p0.shape:
            raise DefinitionError(f"ellipse3: the via point needs {len(rows)} position values, "
                                  f"got {pm.size}")
        radius = np.linalg.norm(pm)
        if radius < 1e-9:
            raise DefinitionError("ellipse3: the via point must not be the origin (its radial "
                                  "direction defines the curve)")
        u = pm / radius
        d0, df = p0 - pm, pf - pm
        a0, af = d0 @ u, df @ u
        perp0, perpf = d0 - a0 * u, df - af * u
        phi = np.linspace(0.0, np.pi / 2, self.samples)[:, None]
        first = pm + u * a0 * (1 - np.sin(phi)) + perp0 * np.cos(phi)
        second = pm + u * af * (1 - np.cos(phi)) + perpf * np.sin(phi)
        points = np.vstack([first, second[1:]])
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
        arc = arc / arc[-1] if arc[-1] > 0 else np.linspace(0.0, 1.0, arc.size)
        object.__setattr__(self, "_arc", arc)
        object.__setattr__(self, "_points", points)

    def __call__(self, t: ArrayLike) -> np.ndarray:
        s = profile_s(t, self.t_set, self.t_ramp)
        out = self.start + np.asarray(s)[..., None] * (self.target - self.start)
        rows = list(self.position_rows or range(self.start.size))
        pos = np.stack([np.interp(s, self._arc, self._points[:, k]) for k in range(len(rows))],
                       axis=-1)
        out[..., rows] = pos
        return out


@dataclass(frozen=True)
class JointLinear:
    """Joint-space interpolation q0 → qf (profiled or constant velocity), x_ref = f(q_ref)."""

    robot: Robot
    q0: np.ndarray
    qf: np.ndarray
    t_set: float
    profile: bool = True
    t_ramp: float = 1.0

    @property
    def start(self) -> np.ndarray:
        """Task vector at q0."""
        return self.robot.fk(self.q0)

    @property
    def target(self) -> np.ndarray:
        """Task vector at qf."""
        return self.robot.fk(self.qf)

    def q_ref(self, t: ArrayLike) -> np.ndarray:
        """Reference joint angles [rad] at time t [s]."""
        s = profile_s(t, self.t_set, self.t_ramp) if self.profile else linear_s(t, self.t_set)
        return self.q0 + np.asarray(s)[..., None] * (self.qf - self.q0)

    def __call__(self, t: ArrayLike) -> np.ndarray:
        return self.robot.fk(self.q_ref(t))


def _same_size(a: np.ndarray, b: np.ndarray, what: str) -> None:
    if a.shape != b.shape:
        raise DefinitionError(f"{what}: start has {a.size} values but target has {b.size}")


def linear(x0: ArrayLike, xf: ArrayLike, t_set: float) -> Linear:
    """Constant-velocity straight line x0 → xf, reached at t_set [s]."""
    x0, xf = _vector(x0, "x0"), _vector(xf, "xf")
    _same_size(x0, xf, "linear")
    _check_times(t_set)
    return Linear(x0, xf, float(t_set))


def linear_profile(x0: ArrayLike, xf: ArrayLike, t_set: float,
                   t_ramp: float = 1.0) -> LinearProfile:
    """Straight line x0 → xf with trapezoidal velocity (ramps t_ramp [s]), reached at t_set."""
    x0, xf = _vector(x0, "x0"), _vector(xf, "xf")
    _same_size(x0, xf, "linear-profile")
    _check_times(t_set, t_ramp)
    return LinearProfile(x0, xf, float(t_set), float(t_ramp))


def ellipse3(x0: ArrayLike, x_via: ArrayLike, xf: ArrayLike, t_set: float,
             t_ramp: float = 1.0, position_rows: Sequence[int] | None = None) -> Ellipse3:
    """Three-point trajectory of two quarter ellipses through ``x_via`` (SPEC §5.3 item 3).

    ``position_rows`` (default: all) are the task rows that follow the curve; ``x_via`` gives
    values for those rows only (or a full task vector, then its position rows are used).
    """
    x0, xf, via = _vector(x0, "x0"), _vector(xf, "xf"), _vector(x_via, "x_via")
    _same_size(x0, xf, "ellipse3")
    _check_times(t_set, t_ramp)
    rows = tuple(range(x0.size)) if position_rows is None else tuple(int(r) for r in position_rows)
    if via.size == x0.size and len(rows) != x0.size:
        via = via[list(rows)]
        via.setflags(write=False)
    return Ellipse3(x0, via, xf, float(t_set), float(t_ramp), rows)


def joint_linear(robot: Robot, q0: ArrayLike, qf: ArrayLike, t_set: float, profile: bool = True,
                 t_ramp: float = 1.0) -> JointLinear:
    """Joint-space interpolation q0 → qf [rad]; the task reference is f(q_ref(t))."""
    q0, qf = _vector(q0, "q0"), _vector(qf, "qf")
    if q0.shape != (robot.n,) or qf.shape != (robot.n,):
        raise DefinitionError(f"joint trajectory: q0 and qf need {robot.n} joint angles")
    _check_times(t_set, t_ramp if profile else None)
    return JointLinear(robot, q0, qf, float(t_set), bool(profile), float(t_ramp))
