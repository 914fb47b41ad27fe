"""Classic per-cycle IK baselines: pseudo-inverse, damped least squares (fixed and adaptive),
selectively damped least squares (Buss & Kim 2005) and the Jacobian transpose.

All work on the weighted task ``W·J·dq = W·dx`` where W is 1 on position rows and
``orientation_scale`` (default ``robot.l_max`` [in/rad], SPEC §6.4) on orientation rows, so
mixed inch/radian tasks are balanced. Damping values are in the weighted task unit (inches).
Every ``step`` returns a finite dq [rad]: at singular poses and unreachable targets too.
Each step is one fused numba call (``ik_cycle_planar`` / ``ik_cycle_chain``): FK, Jacobian,
weighting and the method's solve.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.jitcache import guard_module
from fuzzyarm.kinematics import Robot
from fuzzyarm.kinematics.kernels import chain_fk_jac, planar_fk_jac

OK, BAD_INPUT, BAD_OUTPUT = 0, 1, 2
"""Return codes of the fused cycles."""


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


DLS, PINV, ADAPTIVE, SDLS, TRANSPOSE = 0, 1, 2, 3, 4
"""Method codes of the fused cycles; ``params`` per method: DLS (λ), PINV (rcond),
ADAPTIVE (ε, λ_max), SDLS (γ_max), TRANSPOSE (gain, ≤ 0 for the optimal step)."""


@njit(cache=True)
def _clamp_max_abs(w, limit):
    """Scale w in place so that its largest absolute entry is at most ``limit``."""
    peak = 0.0
    for v in w:
        peak = max(peak, abs(v))
    if peak > limit:
        for j in range(w.shape[0]):
            w[j] *= limit / peak


@njit(cache=True)
def _transpose_solve(J, e, gain, dq, diag):
    m, n = J.shape
    for j in range(n):
        acc = 0.0
        for i in range(m):
            acc += J[i, j] * e[i]
        dq[j] = acc
    a = gain
    if gain <= 0.0:  # a = <e, J g> / |J g|², g = Jᵀe
        num = 0.0
        den = 0.0
        for i in range(m):
            jg = 0.0
            for j in range(n):
                jg += J[i, j] * dq[j]
            num += e[i] * jg
            den += jg * jg
        a = num / den if den > 1e-300 else 0.0
    for j in range(n):
        dq[j] *= a
    diag[0] = a


@njit(cache=True)
def _block_norms(A, col, npos):
    """‖A[:npos, col]‖ + ‖A[npos:, col]‖: norms of a column's position and orientation blocks."""
    a = 0.0
    b = 0.0
    for r in range(A.shape[0]):
        if r < npos:
            a += A[r, col] * A[r, col]
        else:
            b += A[r, col] * A[r, col]
    return np.sqrt(a) + np.sqrt(b)


@njit(cache=True)
def _svd_solve(method, J, e, params, npos, dq, diag):
    """PINV, ADAPTIVE and SDLS from one SVD of J (m×n); writes dq and diag."""
    m, n = J.shape
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    k = s.shape[0]
    smax = max(s[0], 1e-300)
    smin = s[k - 1]
    cond = s[0] / smin if smin > 0.0 else np.inf
    ue = np.zeros(k)
    for i in range(k):
        for r in range(m):
            ue[i] += U[r, i] * e[r]
    dq[:] = 0.0
    if method == PINV:
        for i in range(k):
            if s[i] > params[0] * smax:
                dq += (ue[i] / s[i]) * Vt[i]
        diag[0], diag[1] = smin, cond
    elif method == ADAPTIVE:  # λ² = (1 − (σ_min/ε)²)·λ_max² below ε, else 0
        ratio = min(smin / params[0], 1.0)
        lam2 = (1.0 - ratio * ratio) * params[1] * params[1]
        for i in range(k):
            if s[i] > 1e-12 * smax:
                dq += (s[i] / (s[i] * s[i] + lam2) * ue[i]) * Vt[i]
        diag[0], diag[1], diag[2] = np.sqrt(lam2), smin, cond
    else:  # SDLS, blocks = position rows [0, npos) and orientation rows [npos, m)
        rho = np.zeros(n)  # per joint: Σ over blocks of ‖J[block, j]‖
        for j in range(n):
            rho[j] = _block_norms(J, j, npos)
        phi = np.empty(n)
        for i in range(k):
            if s[i] <= 1e-9 * smax:
                continue
            N = _block_norms(U, i, npos)
            M = 0.0
            for j in range(n):
                M += abs(Vt[i, j]) * rho[j]
            M /= s[i]
            gamma = min(1.0, N / M) * params[0] if M > 0.0 else params[0]
            for j in range(n):
                phi[j] = ue[i] / s[i] * Vt[i, j]
            _clamp_max_abs(phi, gamma)
            dq += phi
        _clamp_max_abs(dq, params[0])
        diag[0], diag[1] = smin, cond


@njit(cache=True)
def _solve_once(method, J, e, params, npos, dq, diag):
    if method == DLS:
        dls_solve(J, e, params[0] * params[0], dq)
        diag[0] = params[0]
    elif method == TRANSPOSE:
        _transpose_solve(J, e, params[0], dq, diag)
    else:
        _svd_solve(method, J, e, params, npos, dq, diag)


@njit(cache=True)
def _weighted_solve(method, q, dx, w, params, ns, npos, J, dq, diag):
    """Weighted solve on a freshly evaluated J (overwritten by W·J); returns a status code.

    ``ns`` (4, n): the secondary objective's centres c and gains s, then the limits lo, hi
    the step respects (±inf: none). The objective's joint motion z_j = −s_j·(q_j − c_j) goes
    through the null space as dq = J#(e − J·z) + z, which is J#·e + (I − J#·J)·z for the
    linear solvers (pinv, DLS); all s = 0 leaves dq = J#·e. A joint whose step would cross a
    limit is stopped at it, its column's share of the task taken off e and its column
    zeroed, and the rest solved again (at most n passes; the clamping loop).
    """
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
    z = np.zeros(n)
    for j in range(n):
        if ns[1, j] != 0.0:
            z[j] = -ns[1, j] * (q[j] - ns[0, j])
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += J[i, j] * z[j]
        e[i] -= acc
    _solve_once(method, J, e, params, npos, dq, diag)
    fixed = np.zeros(n, dtype=np.bool_)
    for _ in range(n):
        changed = False
        for j in range(n):
            step = dq[j] + z[j]
            if fixed[j] or ns[2, j] <= q[j] + step <= ns[3, j]:
                continue
            upper = q[j] + step > ns[3, j]
            stop = (ns[3, j] if upper else ns[2, j]) - q[j]
            while not ns[2, j] <= q[j] + stop <= ns[3, j]:  # q + (limit − q) may round out
                stop = np.nextafter(stop, -np.inf if upper else np.inf)
            for i in range(m):  # the joint's share: its stop instead of its objective motion
                e[i] += J[i, j] * (z[j] - stop)
                J[i, j] = 0.0
            z[j] = stop
            fixed[j] = changed = True
        if not changed:
            break
        _solve_once(method, J, e, params, npos, dq, diag)
    for j in range(n):
        dq[j] = z[j] if fixed[j] else dq[j] + z[j]
        if not np.isfinite(dq[j]):
            return BAD_OUTPUT
    return OK


@njit(cache=True)
def ik_cycle_planar(lengths, offsets, method, q, dx, w, params, ns, npos, x, J, dq, diag):
    """One fused planar FK + Jacobian + IK solve (robot args as ``planar_fk_jac``)."""
    planar_fk_jac(lengths, offsets, q, x, J)
    return _weighted_solve(method, q, dx, w, params, ns, npos, J, dq, diag)


@njit(cache=True)
def ik_cycle_chain(frames, axes, cartesian, linear, method, q, dx, w, params, ns, npos, x, J,
                   dq, diag):
    """One fused serial-chain FK + Jacobian + IK solve (robot args as ``chain_fk_jac``)."""
    chain_fk_jac(frames, axes, cartesian, linear, q, x, J)
    return _weighted_solve(method, q, dx, w, params, ns, npos, J, dq, diag)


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
    """Shared plumbing: input checks, row weights, one fused numba cycle per step."""

    name = ""
    _method = DLS
    _diagnostic_names: tuple[str, ...] = ()

    def __init__(self, robot: Robot, orientation_scale: float | None = None) -> None:
        self.robot = robot
        scale = robot.l_max if orientation_scale is None else _positive(
            orientation_scale, "orientation_scale", self.name)
        self._w = np.full(robot.m, scale)
        self._w[list(robot.position_rows)] = 1.0
        self._npos = len(robot.position_rows)
        self._params = np.zeros(2)
        self._ns = np.zeros((4, robot.n))  # no secondary objective, no limits (_weighted_solve)
        self._ns[2], self._ns[3] = -np.inf, np.inf
        self._cycle = ik_cycle_planar if robot.planar else ik_cycle_chain
        self._args = robot.kernel_args()
        self._x, self._J = np.empty(robot.m), np.empty((robot.m, robot.n))
        self._diag = np.zeros(3)
        self.diagnostics: dict[str, float] = {}

    def reset(self, q0: ArrayLike) -> None:
        """Baselines are memoryless; clears the diagnostics."""
        self.diagnostics = {}

    def step(self, q: ArrayLike, dx: ArrayLike) -> np.ndarray:
        """Joint increment dq (n,) [rad] for the task displacement dx (m,)."""
        q = np.ascontiguousarray(q, dtype=float)
        dx = np.ascontiguousarray(dx, dtype=float)
        n = self.robot.n
        if q.shape != (n,) or dx.shape != (self.robot.m,):
            raise InputError(f"IK method {self.name!r}: q must have shape ({n},) and "
                             f"dx ({self.robot.m},), got {q.shape} and {dx.shape}")
        dq = np.empty(n)
        code = self._cycle(*self._args, self._method, q, dx, self._w, self._params, self._ns,
                           self._npos, self._x, self._J, dq, self._diag)
        if code != OK:
            flag = "nonfinite_input" if code == BAD_INPUT else "nonfinite_output"
            self.diagnostics = {flag: 1.0}
            return np.zeros(n)
        values = self._diag.tolist()
        self.diagnostics = {k: values[i] for i, k in enumerate(self._diagnostic_names)}
        return dq


NULLSPACE = ("none", "limits", "posture")
"""Secondary objectives of the linear solvers (EQ 3-7's null-space term), each the negative
gradient of a cost H(q) [rad per cycle]: ``limits`` H = ½·Σ_j ((q_j − c_j)/(r_j/2))² over the
joints with finite limits (c_j mid-range, r_j the range; Liégeois 1977), ``posture``
H = ½·‖q − q_ref‖² (q_ref = ``posture``, default the home pose)."""


def _nullspace(robot: Robot, kind: str, gain, posture, method: str,
               limits: bool = False) -> np.ndarray:
    """(4, n) centres and gains of the secondary objective ``kind`` (see ``NULLSPACE``), then
    the limits each step keeps (the robot's with ``limits``, else ±inf)."""
    if kind not in NULLSPACE:
        raise InputError(f"IK method {method!r}: option nullspace must be one of "
                         f"{', '.join(NULLSPACE)}, got {kind!r}")
    gain = _positive(gain, "nullspace_gain", method, allow_zero=True)
    if not isinstance(limits, (bool, np.bool_)):
        raise InputError(f"IK method {method!r}: option limits must be true or false, got "
                         f"{limits!r}")
    ns = np.zeros((4, robot.n))
    ns[2], ns[3] = (robot.q_min, robot.q_max) if limits else (-np.inf, np.inf)
    if kind == "limits":
        finite = np.isfinite(robot.q_min) & np.isfinite(robot.q_max)
        span = np.where(finite, robot.q_max - robot.q_min, 1.0)
        ns[0] = np.where(finite, (robot.q_min + robot.q_max) / 2, 0.0)
        ns[1] = np.where(finite, gain * 4.0 / span**2, 0.0)
    elif kind == "posture":
        ref = robot.q_home if posture is None else np.asarray(posture, dtype=float).reshape(-1)
        if ref.shape != (robot.n,) or not np.all(np.isfinite(ref)):
            raise InputError(f"IK method {method!r}: option posture needs {robot.n} finite "
                             "joint angles [rad]")
        ns[0], ns[1] = ref, gain
    elif posture is not None:
        raise InputError(f"IK method {method!r}: option posture needs nullspace=posture")
    return ns


class _NullSpaceSolver(_JacobianSolver):
    """A linear solver with an optional null-space secondary objective (``NULLSPACE``):
    ``nullspace`` = none | limits | posture, ``nullspace_gain`` k [1/cycle] (default 0.05),
    ``posture`` (n,) [rad]. The task is not disturbed to first order: dq = J#·e + (I − J#·J)·z
    with z = −k·∇H. ``limits=True`` keeps every step inside the joint limits by the
    clamping loop (a joint that would cross stops at its limit and the others take its share
    of the task)."""

    def _secondary(self, nullspace: str, nullspace_gain: float, posture, limits) -> None:
        self.nullspace, self.limits = nullspace, bool(limits)
        self._ns = _nullspace(self.robot, nullspace, nullspace_gain, posture, self.name,
                              limits)


class PseudoInverse(_NullSpaceSolver):
    """dq = J⁺ dx + (I − J⁺J)·z (Moore–Penrose, EQ 3-7; z the optional secondary objective);
    singular values below ``rcond·σ_max`` are dropped, which keeps dq finite but large near
    singularities."""

    name = "pinv"
    _method = PINV
    _diagnostic_names = ("sigma_min", "condition")

    def __init__(self, robot: Robot, rcond: float = 1e-6, orientation_scale: float | None = None,
                 nullspace: str = "none", nullspace_gain: float = 0.05, posture=None,
                 limits: bool = False):
        super().__init__(robot, orientation_scale)
        self.rcond = _positive(rcond, "rcond", self.name)
        self._params[0] = self.rcond
        self._secondary(nullspace, nullspace_gain, posture, limits)


class DampedLeastSquares(_NullSpaceSolver):
    """dq = Jᵀ (J Jᵀ + λ² I)⁻¹ (dx − J·z) + z with a fixed damping λ [robot unit] (default
    0.02·l_max) and the optional secondary objective z."""

    name = "dls"
    _method = DLS
    _diagnostic_names = ("damping",)

    def __init__(self, robot: Robot, damping: float | None = None,
                 orientation_scale: float | None = None, nullspace: str = "none",
                 nullspace_gain: float = 0.05, posture=None,
                 limits: bool = False):
        super().__init__(robot, orientation_scale)
        lam = 0.02 * robot.l_max if damping is None else damping
        self.damping = _positive(lam, "damping", self.name, allow_zero=True)
        self._params[0] = self.damping
        self._secondary(nullspace, nullspace_gain, posture, limits)


class AdaptiveDampedLeastSquares(_NullSpaceSolver):
    """DLS whose damping grows near singularities: λ² = (1 − (σ_min/ε)²)·λ_max² when
    σ_min < ε, else 0 (Nakamura–Hanafusa / Maciejewski style). ε and λ_max in the robot's
    unit (defaults 0.1·l_max each); the optional secondary objective as DLS."""

    name = "dls-adaptive"
    _method = ADAPTIVE
    _diagnostic_names = ("damping", "sigma_min", "condition")

    def __init__(self, robot: Robot, epsilon: float | None = None, max_damping: float | None = None,
                 orientation_scale: float | None = None, nullspace: str = "none",
                 nullspace_gain: float = 0.05, posture=None,
                 limits: bool = False):
        super().__init__(robot, orientation_scale)
        self._secondary(nullspace, nullspace_gain, posture, limits)
        self.epsilon = _positive(0.1 * robot.l_max if epsilon is None else epsilon,
                                 "epsilon", self.name)
        self.max_damping = _positive(0.1 * robot.l_max if max_damping is None else max_damping,
                                     "max_damping", self.name)
        self._params[:] = (self.epsilon, self.max_damping)


class SelectivelyDampedLeastSquares(_JacobianSolver):
    """Selectively damped least squares (Buss & Kim 2005): each singular direction's joint
    change is clamped to γ_i = min(1, N_i/M_i)·γ_max, the total to γ_max [rad] (default π/4).

    Position rows and (weighted) orientation rows count as the two task blocks of N_i, M_i.
    """

    name = "sdls"
    _method = SDLS
    _diagnostic_names = ("sigma_min", "condition")

    def __init__(self, robot: Robot, max_angle: float = math.pi / 4,
                 orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        self.max_angle = _positive(max_angle, "max_angle", self.name)
        self._params[0] = self.max_angle


class JacobianTranspose(_JacobianSolver):
    """dq = a·Jᵀ dx with the step a = ⟨e, JJᵀe⟩/|JJᵀe|² that minimises the linearised
    error (Buss 2004), or a fixed ``gain`` [rad/in²] when given."""

    name = "transpose"
    _method = TRANSPOSE
    _diagnostic_names = ("gain",)

    def __init__(self, robot: Robot, gain: float | None = None,
                 orientation_scale: float | None = None):
        super().__init__(robot, orientation_scale)
        self.gain = None if gain is None else _positive(gain, "gain", self.name)
        self._params[0] = -1.0 if self.gain is None else self.gain


# the cached kernels above inline these other modules' njit code (see fuzzyarm.infra.jitcache)
guard_module(__name__, [chain_fk_jac, planar_fk_jac])
