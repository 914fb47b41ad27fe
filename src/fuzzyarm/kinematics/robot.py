"""Serial revolute robots: forward kinematics, Jacobians and joint limits, batched.

Every robot is a chain ``T(q) = F_0 · R_1(q_1) · F_1 · … · R_n(q_n) · F_n`` of fixed frames
``F_i`` and joint rotations ``R_j`` about unit axes. DH tables (standard or modified), planar
link lists, chain files and URDF files all compile to this form. The task vector ``x`` is a
choice of TCP position components (the robot's length unit: inches for the report's robots,
metres for the arm presets), then, for the 6-D pose task, the TCP rotation vector [rad]
(``kinematics.rotations``), then optional *linear* rows ``c · q + c_0`` (the report's
orientation coordinates α, β, γ, radians; SPEC §6.4). Task errors go through
``Robot.task_error``: a difference, except on rotation rows (the rotation vector of R_t·Rᵀ).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.kinematics import kernels
from fuzzyarm.kinematics.rotations import exp_map, log_map, rotation_error, unwrap

DH_COLUMNS = ("theta_offset", "d", "a", "alpha")


def rot_x(angle: float) -> np.ndarray:
    """4×4 rotation about x by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(angle: float) -> np.ndarray:
    """4×4 rotation about z by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def translate(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    """4×4 translation (length unit of the robot)."""
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def _rotation_batch(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotations (..., 4, 4) about a fixed unit ``axis`` by angles (...,) [rad] (Rodrigues)."""
    c, s = np.cos(angle)[..., None, None], np.sin(angle)[..., None, None]
    K = np.array(
        [[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]], dtype=float
    )
    R = np.eye(3) + s * K + (1.0 - c) * (K @ K)
    out = np.zeros((*angle.shape, 4, 4))
    out[..., :3, :3] = R
    out[..., 3, 3] = 1.0
    return out


@dataclass(frozen=True)
class Inertial:
    """Mass properties of one moving link, in that link's frame (the frame after its joint's
    rotation): ``mass`` [kg], centre of mass ``com`` (3,) [m], ``inertia`` (3, 3) [kg·m²]
    about the centre of mass, axes parallel to the link frame."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]


@dataclass(frozen=True, eq=False)
class Robot:
    """A serial revolute manipulator with a task vector of dimension ``m``.

    Attributes: ``frames`` (n+1, 4, 4) fixed transforms, ``axes`` (n, 3) joint axes,
    ``cartesian`` (indices of p = (x, y, z) used as task position rows), ``linear`` (k, n+1)
    extra task rows, ``q_min``/``q_max``/``q_home`` [rad] (±inf when unlimited), ``l_max``
    (longest link, used to normalise; inches for the presets), ``dh`` (n, 4) table with
    columns ``DH_COLUMNS`` and its ``convention`` when built from DH (None otherwise),
    ``planar`` (True when the closed-form planar (x, y) kernel applies), ``rotation`` (True
    for the 6-D pose task: three rotation-vector rows [rad] after the position rows),
    ``unit`` (the length unit's name, e.g. "in" or "m"), ``inertials`` (one ``Inertial`` per
    joint's child link, or None), ``joint_names`` and ``tip`` (the tip frame's name) when known.
    """

    name: str
    frames: np.ndarray
    axes: np.ndarray
    cartesian: tuple[int, ...]
    linear: np.ndarray
    q_min: np.ndarray
    q_max: np.ndarray
    q_home: np.ndarray
    l_max: float
    dh: np.ndarray | None = None
    convention: str | None = None
    planar: bool = False
    rotation: bool = False
    unit: str = "in"
    inertials: tuple[Inertial, ...] | None = None
    joint_names: tuple[str, ...] | None = None
    tip: str | None = None
    _kernel_args: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = self.axes.shape[0]
        if self.frames.shape != (n + 1, 4, 4):
            raise DefinitionError(f"robot {self.name!r}: frames must have shape ({n + 1}, 4, 4)")
        if self.linear.shape[1:] != (n + 1,):
            raise DefinitionError(f"robot {self.name!r}: linear rows must have {n + 1} columns")
        for label, arr in (("q_min", self.q_min), ("q_max", self.q_max), ("q_home", self.q_home)):
            if arr.shape != (n,):
                raise DefinitionError(f"robot {self.name!r}: {label} must have {n} values")
        if np.any(self.q_min > self.q_max):
            raise DefinitionError(f"robot {self.name!r}: q_min > q_max for some joint")
        if not np.all(np.isfinite(self.q_home)):
            raise DefinitionError(f"robot {self.name!r}: q_home must be finite")
        for label, items in (("inertials", self.inertials), ("joint_names", self.joint_names)):
            if items is not None and len(items) != n:
                raise DefinitionError(f"robot {self.name!r}: {label} needs {n} entries")
        if self.rotation and self.planar:
            raise DefinitionError(f"robot {self.name!r}: the planar kernel has no rotation rows")
        for arr in (self.frames, self.axes, self.linear, self.q_min, self.q_max, self.q_home):
            arr.setflags(write=False)
        if self.planar:
            args = (np.ascontiguousarray(self.dh[:, 2]), np.ascontiguousarray(self.dh[:, 0]))
        else:
            codes = self.cartesian + ((3, 4, 5) if self.rotation else ())
            args = (self.frames, self.axes, np.asarray(codes, dtype=np.int64), self.linear)
        object.__setattr__(self, "_kernel_args", args)

    # ---- sizes ---------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of joints."""
        return self.axes.shape[0]

    @property
    def m(self) -> int:
        """Task dimension: position rows, rotation rows (pose task), then linear rows."""
        return len(self.cartesian) + 3 * self.rotation + self.linear.shape[0]

    @property
    def position_rows(self) -> tuple[int, ...]:
        """Indices of the task rows that are positions (robot length unit)."""
        return tuple(range(len(self.cartesian)))

    @property
    def rotation_rows(self) -> tuple[int, ...]:
        """Indices of the rotation-vector rows [rad] (empty unless the pose task)."""
        k = len(self.cartesian)
        return tuple(range(k, k + 3)) if self.rotation else ()

    @property
    def reach(self) -> float:
        """Upper bound of the TCP distance from the first joint's origin (robot length unit):
        the sum of the fixed translations after the first joint. Targets farther away are
        certainly unreachable."""
        return float(np.linalg.norm(self.frames[1:, :3, 3], axis=1).sum())

    @property
    def base_position(self) -> np.ndarray:
        """Task position of the first joint's origin (the centre of ``reach``)."""
        return self.frames[0, :3, 3][list(self.cartesian)]

    # ---- evaluation (batched over leading axes) ------------------------------------------
    def _q(self, q: ArrayLike) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape[-1:] != (self.n,):
            raise InputError(f"robot {self.name!r}: q must end in {self.n} joint angles, got "
                             f"shape {q.shape}")
        return q

    def link_frames(self, q: ArrayLike) -> np.ndarray:
        """Frames (..., n+2, 4, 4) for drawing the arm: the base (F_0 applied), each link's
        frame after its joint's rotation, and the tip."""
        q = self._q(q)
        T = np.broadcast_to(self.frames[0], (*q.shape[:-1], 4, 4))
        out = [np.broadcast_to(np.eye(4), T.shape)]
        for j in range(self.n):
            T = T @ _rotation_batch(self.axes[j], q[..., j])
            out.append(T)
            T = T @ self.frames[j + 1]
        return np.stack([*out, T], axis=-3)

    def _frames_along(self, q: np.ndarray):
        """Joint frames before each rotation (n, ..., 4, 4) and the TCP pose (..., 4, 4)."""
        T = np.broadcast_to(self.frames[0], (*q.shape[:-1], 4, 4))
        before = []
        for j in range(self.n):
            before.append(T)
            T = T @ _rotation_batch(self.axes[j], q[..., j]) @ self.frames[j + 1]
        return before, T

    def pose(self, q: ArrayLike) -> np.ndarray:
        """TCP pose (..., 4, 4) in the base frame."""
        return self._frames_along(self._q(q))[1]

    def joint_positions(self, q: ArrayLike) -> np.ndarray:
        """Joint origins and TCP (..., n+1, 3), for drawing the arm."""
        before, T = self._frames_along(self._q(q))
        return np.stack([F[..., :3, 3] for F in before] + [T[..., :3, 3]], axis=-2)

    def geometric_jacobian(self, q: ArrayLike) -> np.ndarray:
        """Geometric Jacobian (..., 6, n): rows (v_x, v_y, v_z, ω_x, ω_y, ω_z)."""
        q = self._q(q)
        before, T = self._frames_along(q)
        p = T[..., :3, 3]
        cols = []
        for j, F in enumerate(before):
            z = F[..., :3, :3] @ self.axes[j]
            cols.append(np.concatenate([np.cross(z, p - F[..., :3, 3]), z], axis=-1))
        return np.stack(cols, axis=-1)

    def fk(self, q: ArrayLike) -> np.ndarray:
        """Task vector (..., m): TCP position rows, then linear rows."""
        q = self._q(q)
        if q.ndim == 1:  # one configuration: the numba kernel is ~100× cheaper
            return self.fk_jacobian(q)[0]
        T = self.pose(q)
        parts = [T[..., :3, 3][..., list(self.cartesian)]]
        if self.rotation:
            parts.append(log_map(T[..., :3, :3]))
        parts.append(q @ self.linear[:, :-1].T + self.linear[:, -1])
        return np.concatenate(parts, axis=-1)

    def jacobian(self, q: ArrayLike) -> np.ndarray:
        """Analytic task Jacobian (..., m, n)."""
        q = self._q(q)
        if q.ndim == 1:
            return self.fk_jacobian(q)[1]
        Jg = self.geometric_jacobian(q)
        rows = list(self.cartesian) + ([3, 4, 5] if self.rotation else [])
        lin = np.broadcast_to(self.linear[:, :-1], (*q.shape[:-1], *self.linear[:, :-1].shape))
        return np.concatenate([Jg[..., rows, :], lin], axis=-2)

    # ---- task-space arithmetic -----------------------------------------------------------
    def task_error(self, target: ArrayLike, x: ArrayLike) -> np.ndarray:
        """Task error (..., m) from task vector x to ``target``: the difference, except on the
        rotation rows, where it is the rotation vector [rad] of R_target·Rᵀ (base frame)."""
        target, x = np.asarray(target, dtype=float), np.asarray(x, dtype=float)
        e = target - x
        if self.rotation:
            rows = list(self.rotation_rows)
            e[..., rows] = rotation_error(exp_map(target[..., rows]), exp_map(x[..., rows]))
        return e

    def task_from_pose(self, position: ArrayLike, rotation: ArrayLike | None = None,
                       near: ArrayLike | None = None) -> np.ndarray:
        """Task vector (m,) of a TCP pose: ``position`` (3,) in the robot's unit in the base
        frame, ``rotation`` (3, 3) (needed for the pose task). The rotation vector is the
        representative closest to ``near``'s (a task vector), so a path between them stays
        short. Robots with linear (joint-defined) rows have no task vector for a pose."""
        if self.linear.shape[0]:
            raise InputError(f"robot {self.name!r}: its task has joint-defined rows, so a pose "
                             "does not fix its task vector")
        p = np.asarray(position, dtype=float).reshape(-1)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise InputError(f"robot {self.name!r}: a position needs 3 finite numbers, got "
                             f"{p.tolist()}")
        x = list(p[list(self.cartesian)])
        if self.rotation:
            if rotation is None:
                raise InputError(f"robot {self.name!r}: the pose task needs an orientation")
            r = log_map(np.asarray(rotation, dtype=float))
            if near is not None:
                r = unwrap(r, np.asarray(near, dtype=float)[list(self.rotation_rows)])
            x += list(r)
        return np.array(x)

    # ---- fast single-configuration path --------------------------------------------------
    @property
    def kernel(self):
        """The numba kernel for this robot: ``kernel(*kernel_args(), q, x_out, J_out)``."""
        return kernels.planar_fk_jac if self.planar else kernels.chain_fk_jac

    def kernel_args(self) -> tuple[np.ndarray, ...]:
        """Robot arrays to pass before ``(q, x_out, J_out)`` to ``self.kernel``."""
        return self._kernel_args

    def fk_jacobian(self, q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Task vector (m,) and Jacobian (m, n) of one configuration (numba kernel)."""
        q = np.ascontiguousarray(q, dtype=float)
        if q.shape != (self.n,):
            raise InputError(f"robot {self.name!r}: q must have shape ({self.n},), got {q.shape}")
        x = np.empty(self.m)
        J = np.empty((self.m, self.n))
        self.kernel(*self._kernel_args, q, x, J)
        return x, J

    def within_limits(self, q: ArrayLike) -> np.ndarray:
        """True where every joint angle lies inside [q_min, q_max]."""
        q = self._q(q)
        return np.all((q >= self.q_min) & (q <= self.q_max), axis=-1)


# ---- constructors ----------------------------------------------------------------------
def _limits(n: int, q_min, q_max, q_home, name: str):
    """Joint limits and home pose (n,) each [rad]: ±inf / 0 (clipped into the limits) when
    not given."""
    def vec(values, default, label):
        if values is None:
            return np.full(n, default, dtype=float)
        arr = np.asarray(values, dtype=float).reshape(-1)
        if arr.shape != (n,):
            raise DefinitionError(f"robot {name!r}: {label} needs {n} joint values, got "
                                  f"{arr.size}")
        if np.any(np.isnan(arr)):
            raise DefinitionError(f"robot {name!r}: {label} must not contain NaN")
        return arr.copy()

    lo, hi = vec(q_min, -np.inf, "q_min"), vec(q_max, np.inf, "q_max")
    home = vec(q_home, 0.0, "q_home")
    home = np.clip(home, lo, hi) if q_home is None else home
    return lo, hi, home


def planar(lengths: Sequence[float], offsets: Sequence[float] | None = None, *, name="planar",
           q_min=None, q_max=None, q_home=None, l_max: float | None = None,
           row_order: str = "xy") -> Robot:
    """Planar n-link arm with tip (x, y) = Σ l_k (cos, sin)(Σ_{i≤k} (θ_i + offset_i)).

    ``lengths`` in the robot's unit (inches), ``offsets`` [rad] constant joint offsets
    (e.g. −δ for the SM² effective link 4, SPEC §6.3). ``row_order="yx"`` gives the task
    rows as (y, x), the cosine-row-first ordering of the report's printed EQ 3-47.
    """
    if row_order not in ("xy", "yx"):
        raise DefinitionError(f"robot {name!r}: row_order must be 'xy' or 'yx', got "
                              f"{row_order!r}")
    lengths = np.asarray(lengths, dtype=float).reshape(-1)
    if lengths.size == 0 or not np.all(np.isfinite(lengths)) or np.any(lengths <= 0):
        raise DefinitionError(f"robot {name!r}: link lengths must be positive and finite")
    offs = np.zeros_like(lengths) if offsets is None else np.asarray(offsets, float).reshape(-1)
    if offs.shape != lengths.shape or not np.all(np.isfinite(offs)):
        raise DefinitionError(f"robot {name!r}: need {lengths.size} finite joint offsets")
    table = np.column_stack([offs, np.zeros_like(lengths), lengths, np.zeros_like(lengths)])
    robot = from_dh(table, "standard", name=name, cartesian=(0, 1) if row_order == "xy" else (1, 0),
                    q_min=q_min, q_max=q_max, q_home=q_home, l_max=l_max)
    # the closed-form planar kernel writes (x, y); the (y, x) order uses the chain kernel
    return replace(robot, planar=True) if row_order == "xy" else robot


def _dh_table(table, name: str) -> np.ndarray:
    rows = []
    for i, row in enumerate(table):
        if isinstance(row, dict):
            unknown = set(row) - set(DH_COLUMNS)
            if unknown:
                raise DefinitionError(f"robot {name!r}: DH row {i + 1}: unknown keys "
                                      f"{sorted(unknown)}; valid: {list(DH_COLUMNS)}")
            row = [row.get(k, 0.0) for k in DH_COLUMNS]
        try:
            values = [float(v) for v in row]
        except (TypeError, ValueError):
            raise DefinitionError(f"robot {name!r}: DH row {i + 1} must be numbers") from None
        if len(values) != 4 or not all(np.isfinite(values)):
            raise DefinitionError(f"robot {name!r}: DH row {i + 1} must be 4 finite numbers "
                                  f"{DH_COLUMNS}")
        rows.append(values)
    if not rows:
        raise DefinitionError(f"robot {name!r}: DH table is empty")
    return np.array(rows)


def from_dh(table: Sequence, convention: str = "standard", *, name: str = "dh-arm",
            cartesian: Sequence[int] = (0, 1, 2), linear=None, base=None, tool=None,
            q_min=None, q_max=None, q_home=None, l_max: float | None = None,
            rotation: bool = False, unit: str = "in") -> Robot:
    """Serial revolute chain from a DH table (rows θ_off, d, a, α; lengths in the robot unit).

    standard: ``T_i = Rz(θ_i + θ_off)·Tz(d)·Tx(a)·Rx(α)``; modified (Craig):
    ``T_i = Rx(α)·Tx(a)·Rz(θ_i + θ_off)·Tz(d)``. ``cartesian`` picks the TCP position
    components used as task rows, ``linear`` (k, n+1) appends rows ``c·q + c_0``;
    ``base``/``tool`` are optional 4×4 transforms; ``rotation``/``unit`` as ``chain``.
    """
    if convention not in ("standard", "modified"):
        raise DefinitionError(f"robot {name!r}: DH convention must be 'standard' or 'modified', "
                              f"got {convention!r}")
    dh = _dh_table(table, name)
    n = dh.shape[0]
    frames = [np.eye(4) if base is None else np.asarray(base, float)] + [np.eye(4)] * n
    for i, (off, d, a, alpha) in enumerate(dh):
        if convention == "standard":
            frames[i + 1] = rot_z(off) @ translate(z=d) @ translate(x=a) @ rot_x(alpha)
        else:
            frames[i] = frames[i] @ rot_x(alpha) @ translate(x=a) @ rot_z(off)
            frames[i + 1] = translate(z=d)
    if tool is not None:
        frames[n] = frames[n] @ np.asarray(tool, float)
    axes = np.tile([0.0, 0.0, 1.0], (n, 1))
    robot = chain(frames, axes, name=name, cartesian=cartesian, linear=linear, q_min=q_min,
                  q_max=q_max, q_home=q_home, l_max=l_max, rotation=rotation, unit=unit)
    dh.setflags(write=False)
    return replace(robot, dh=dh, convention=convention)


def chain(frames: ArrayLike, axes: ArrayLike, *, name: str = "chain",
          cartesian: Sequence[int] = (0, 1, 2), linear=None, q_min=None, q_max=None,
          q_home=None, l_max: float | None = None, rotation: bool = False, unit: str = "in",
          inertials: Sequence[Inertial] | None = None,
          joint_names: Sequence[str] | None = None, tip: str | None = None) -> Robot:
    """Robot from fixed frames (n+1, 4, 4) and joint axes (n, 3) (normalised here).

    ``rotation=True`` gives the 6-D pose task (position rows, then the TCP rotation vector);
    ``unit`` names the length unit; ``inertials`` (n) the links' mass properties."""
    frames = np.array(frames, dtype=float)
    axes = np.array(axes, dtype=float).reshape(-1, 3)
    n = axes.shape[0]
    if n == 0:
        raise DefinitionError(f"robot {name!r}: needs at least one revolute joint")
    if not (np.all(np.isfinite(frames)) and np.all(np.isfinite(axes))):
        raise DefinitionError(f"robot {name!r}: frames and axes must be finite")
    norms = np.linalg.norm(axes, axis=1)
    if np.any(norms < 1e-12):
        raise DefinitionError(f"robot {name!r}: joint axes must be non-zero")
    cartesian = tuple(int(c) for c in cartesian)
    if not cartesian or any(c not in (0, 1, 2) for c in cartesian) or len(set(cartesian)) != len(
            cartesian):
        raise DefinitionError(f"robot {name!r}: cartesian rows must be distinct indices in 0..2")
    try:
        lin = np.zeros((0, n + 1)) if linear is None else np.array(linear, dtype=float)
    except ValueError:  # ragged rows
        lin = np.zeros((0, 0))
    if lin.ndim != 2 or lin.shape[1] != n + 1 or not np.all(np.isfinite(lin)):
        raise DefinitionError(f"robot {name!r}: linear rows must be finite with {n + 1} columns")
    if l_max is None:
        steps = np.linalg.norm(frames[:, :3, 3], axis=1)
        l_max = float(steps.max()) if steps.max() > 0 else 1.0
    if not (np.isfinite(l_max) and l_max > 0):
        raise DefinitionError(f"robot {name!r}: l_max must be positive")
    lo, hi, home = _limits(n, q_min, q_max, q_home, name)
    return Robot(name=name, frames=frames, axes=axes / norms[:, None], cartesian=cartesian,
                 linear=lin, q_min=lo, q_max=hi, q_home=home, l_max=float(l_max),
                 rotation=bool(rotation), unit=str(unit),
                 inertials=None if inertials is None else tuple(inertials),
                 joint_names=None if joint_names is None else tuple(joint_names), tip=tip)
