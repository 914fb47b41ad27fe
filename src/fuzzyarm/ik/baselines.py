"""Classic per-cycle IK baselines: pseudo-inverse, damped least squares (fixed and adaptive),
selectively damped least squares (Buss & Kim 2005) and the Jacobian transpose.

All work on the weighted task ``W·J·dq = W·dx`` where W is 1 on position rows and
``orientation_scale`` (default ``robot.l_max`` [in/rad], SPEC §6.4) on orientation rows, so
mixed inch/radian tasks are balanced. Damping values are in the weighted task unit (inches).
Every ``step`` returns a finite dq [rad]: at singular poses and unreachable targets too.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from fuzzyarm.errors import InputError
from fuzzyarm.kinematics.kernels import chain_fk_jac, planar_fk_jac

OK, BAD_INPUT, BAD_OUTPUT = 0, 1, 2
"""Return codes of the fused DLS cycles."""


@njit(cache=True)
def dls_solve(J, e, lam2, dq_out):
    """dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e by a Cholesky solve of the m×m system (numba, no allocation
    beyond m×m). With λ² = 0 at a singular J the zero-pivot directions are dropped."""
    m, n = J.shape
    A = np.empty((m, m))
    for i in range(m):
        for j in range(i + 1):
            acc = 0.0
            for k in range(n):
                acc += J[i, k] * J[j, k]
            A[i, j] = acc
        A[i, i] += lam2
    tiny = 1e-12 * (1.0 + max([A[i, i] for i in range(m)]))
    L = np.zeros((m, m))
    y = np.empty(m)
    for i in range(m):
        for j in range(i + 1):
            acc = A[i, j]
            for k in range(j):
                acc -= L[i, k] * L[j, k]
            if i == j:
                L[i, i] = math.sqrt(acc) if acc > tiny else 0.0
            else:
                L[i, j] = acc / L[j, j] if L[j, j] > 0.0 else 0.0
    for i in range(m):  # forward: L z = e
        acc = e[i]
        for k in range(i):
            acc -= L[i, k] * y[k]
        y[i] = acc / L[i, i] if L[i, i] > 0.0 else 0.0
    for i in range(m - 1, -1, -1):  # backward: Lᵀ y = z
        acc = y[i]
        for k in range(i + 1, m):
            acc -= L[k, i] * y[k]
        y[i] = acc / L[i, i] if L[i, i] > 0.0 else 0.0
    for k in range(n):
        acc = 0.0
        for i in range(m):
            acc += J[i, k] * y[i]
        dq_out[k] = acc


@njit(cache=True)
def _weighted_dls(q, dx, w, lam2, J, dq):
    """Weighted DLS on a freshly evaluated J (overwritten by W·J); returns a status code."""
    m, n = J.shape
    e = np.empty(m)
    for i in range(m):
        if not np.isfinite(dx[i]):
            return BAD_INPUT
        e[i] = dx[i] * w[i]
        for j in range(n):
            J[i, j] *= w[i]
    for j in range(n):
        if not np.isfinite(q[j]):
            return BAD_INPUT
    dls_solve(J, e, lam2, dq)
    for j in range(n):
        if not np.isfinite(dq[j]):
            return BAD_OUTPUT
    return OK


@njit(cache=True)
def dls_cycle_planar(lengths, offsets, q, dx, w, lam2, x, J, dq):
    """One fused planar FK + Jacobian + weighted DLS cycle (args as ``planar_fk_jac``)."""
    planar_fk_jac(lengths, offsets, q, x, J)
    return _weighted_dls(q, dx, w, lam2, J, dq)


@njit(cache=True)
def dls_cycle_chain(frames, axes, cartesian, linear, q, dx, w, lam2, x, J, dq):
    """One fused serial-chain FK + Jacobian + weighted DLS cycle (args as ``chain_fk_jac``)."""
    chain_fk_jac(frames, axes, cartesian, linear, q, x, J)
    return _weighted_dls(q, dx, w, lam2, J, dq)


def _positive(value, label: str, method: str, allow_zero: bool = False) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError(f"IK method {method!r}: option {label} must be a number") from None
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise InputError(f"IK method {method!r}: option {label} must be a finite "
                         f"{'non-negative' if allow_zero else 'positive'} number, got {value}")
    return value


class _JacobianSolver:
    """Shared plumbing: input checks, row weights, Jacobian evaluation, finite output."""

    name = ""

    def __init__(self, robot, orientation_scale: float | None = None):
        self.robot = robot
        scale = robot.l_max if orientation_scale is None else _positive(
            orientation_scale, "orientation_scale", self.name)
        self._w = np.full(robot.m, scale)
        self._w[list(robot.position_rows)] = 1.0
        self.diagnostics: dict[str, float] = {}

    def reset(self, q0) -> None:
        """Baselines are memoryless; clears the diagnostics."""
        self.diagnostics = {}

    def _inputs(self, q, dx) -> tuple[np.ndarray, np.ndarray]:
        q = np.ascontiguousarray(q, dtype=float)
        dx = np.ascontiguousarray(dx, dtype=float)
        if q.shape != (self.robot.n,) or dx.shape != (self.robot.m,):
            raise InputError(f"IK method {self.name!r}: q must have shape ({self.robot.n},) and "
                             f"dx ({self.robot.m},), got {q.shape} and {dx.shape}")
        return q, dx

    def step(self, q, dx) -> np.ndarray:
        """Joint increment dq (n,) [rad] for the task displacement dx (m,)."""
        q, dx = self._inputs(q, dx)
        if not math.isfinite(q.sum() + dx.sum()):  # any NaN/inf (cheaper than np.all)
            self.diagnostics = {"nonfinite_input": 1.0}
            return np.zeros(self.robot.n)
        _, J = self.robot.fk_jacobian(q)
        dq = self._solve(J * self._w[:, None], dx * self._w)
        if not math.isfinite(dq.sum()):
            self.diagnostics["nonfinite_output"] = 1.0
            return np.zeros(self.robot.n)
        return dq

    def _solve(self, J: np.ndarray, e: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class PseudoInverse(_JacobianSolver):
    """dq = J⁺ dx (Moore–Penrose, EQ 3-7 without null-space term); singular values below
    ``rcond·σ_max`` are dropped, which keeps dq finite but large near singularities."""

    name = "pinv"

    def __init__(self, robot, rcond: float = 1e-6, orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        self.rcond = _positive(rcond, "rcond", self.name)

    def _solve(self, J, e):
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        keep = s > self.rcond * max(s[0], 1e-300)
        inv = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
        self.diagnostics = {"sigma_min": float(s[-1]), "condition": _condition(s)}
        return Vt.T @ (inv * (U.T @ e))


class DampedLeastSquares(_JacobianSolver):
    """dq = Jᵀ (J Jᵀ + λ² I)⁻¹ dx with a fixed damping λ [in] (default 0.02·l_max)."""

    name = "dls"

    def __init__(self, robot, damping: float | None = None,
                 orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        lam = 0.02 * robot.l_max if damping is None else damping
        self.damping = _positive(lam, "damping", self.name, allow_zero=True)

        self._cycle = dls_cycle_planar if robot.planar else dls_cycle_chain
        self._args = robot.kernel_args()
        self._x, self._J = np.empty(robot.m), np.empty((robot.m, robot.n))
        self.diagnostics = {"damping": self.damping}

    def step(self, q, dx) -> np.ndarray:
        """Joint increment dq (n,) [rad]: one fused numba FK + Jacobian + DLS cycle."""
        q, dx = self._inputs(q, dx)
        dq = np.empty(self.robot.n)
        code = self._cycle(*self._args, q, dx, self._w, self.damping**2, self._x, self._J, dq)
        if code != OK:
            flag = "nonfinite_input" if code == BAD_INPUT else "nonfinite_output"
            self.diagnostics = {"damping": self.damping, flag: 1.0}
            return np.zeros(self.robot.n)
        if len(self.diagnostics) != 1:
            self.diagnostics = {"damping": self.damping}
        return dq


class AdaptiveDampedLeastSquares(_JacobianSolver):
    """DLS whose damping grows near singularities: λ² = (1 − (σ_min/ε)²)·λ_max² when
    σ_min < ε, else 0 (Nakamura–Hanafusa / Maciejewski style). ε and λ_max in inches
    (defaults 0.1·l_max each)."""

    name = "dls-adaptive"

    def __init__(self, robot, epsilon: float | None = None, max_damping: float | None = None,
                 orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        self.epsilon = _positive(0.1 * robot.l_max if epsilon is None else epsilon,
                                 "epsilon", self.name)
        self.max_damping = _positive(0.1 * robot.l_max if max_damping is None else max_damping,
                                     "max_damping", self.name)

    def _solve(self, J, e):
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        smin = float(s[-1])
        ratio = min(smin / self.epsilon, 1.0)
        lam2 = (1.0 - ratio**2) * self.max_damping**2
        keep = s > 1e-12 * max(s[0], 1e-300)
        factors = np.where(keep, s / np.where(keep, s**2 + lam2, 1.0), 0.0)
        self.diagnostics = {"damping": math.sqrt(lam2), "sigma_min": smin,
                            "condition": _condition(s)}
        return Vt.T @ (factors * (U.T @ e))


class SelectivelyDampedLeastSquares(_JacobianSolver):
    """Selectively damped least squares (Buss & Kim 2005): each singular direction's joint
    change is clamped to γ_i = min(1, N_i/M_i)·γ_max, the total to γ_max [rad] (default π/4).

    Position rows and (weighted) orientation rows count as the two task blocks of N_i, M_i.
    """

    name = "sdls"

    def __init__(self, robot, max_angle: float = math.pi / 4,
                 orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        self.max_angle = _positive(max_angle, "max_angle", self.name)
        pos = list(robot.position_rows)
        ori = [i for i in range(robot.m) if i not in pos]
        self._blocks = [b for b in (pos, ori) if b]

    def _solve(self, J, e):
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        rho = sum(np.linalg.norm(J[b], axis=0) for b in self._blocks)  # (n,) per-joint reach
        dq = np.zeros(J.shape[1])
        tol = 1e-9 * max(s[0], 1e-300)
        for i, sigma in enumerate(s):
            if sigma <= tol:
                continue
            u, v = U[:, i], Vt[i]
            N = sum(np.linalg.norm(u[b]) for b in self._blocks)
            M = np.abs(v) @ rho / sigma
            gamma = min(1.0, N / M) * self.max_angle if M > 0 else self.max_angle
            dq += _clamp_max_abs((u @ e) / sigma * v, gamma)
        self.diagnostics = {"sigma_min": float(s[-1]), "condition": _condition(s)}
        return _clamp_max_abs(dq, self.max_angle)


class JacobianTranspose(_JacobianSolver):
    """dq = a·Jᵀ dx with the step a = ⟨e, JJᵀe⟩/|JJᵀe|² that minimises the linearised
    error (Buss 2004), or a fixed ``gain`` [rad/in²] when given."""

    name = "transpose"

    def __init__(self, robot, gain: float | None = None,
                 orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        self.gain = None if gain is None else _positive(gain, "gain", self.name)

    def _solve(self, J, e):
        g = J.T @ e
        if self.gain is not None:
            a = self.gain
        else:
            Jg = J @ g
            den = Jg @ Jg
            a = (e @ Jg) / den if den > 1e-300 else 0.0
        self.diagnostics = {"gain": float(a)}
        return a * g


def _clamp_max_abs(w: np.ndarray, limit: float) -> np.ndarray:
    """Scale w so that its largest absolute entry is at most ``limit``."""
    peak = np.max(np.abs(w)) if w.size else 0.0
    return w * (limit / peak) if peak > limit else w


def _condition(s: np.ndarray) -> float:
    return float(s[0] / s[-1]) if s[-1] > 0 else math.inf
