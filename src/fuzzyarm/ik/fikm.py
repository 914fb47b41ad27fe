"""Fuzzy Inverse Kinematic Mapping (FIKM), SPEC §4: a closed-form, Jacobian-driven fuzzy IK.

Per control cycle (SPEC §4.6.5; θ_k in rad, positions in inches):

1. e_k = ||x_ref(t_k) − f(θ_k)|| over the position rows, reconstructed from the solver's memory
   as x_{k−1} + dx_{k−1} − x_k (the closed loop gives dx_k = x_ref(t_{k+1}) − f(θ_k));
2. ρ_k = FLC_ρ(e_k / l_max, n_flags) (Table 9), ρ̄_k = c_ρ·ρ_k + (1 − c_ρ)·ρ̄_{k−1} (EQ 3-32);
3. dx_amp = ρ̄_k·dx_k (amplification), dx_app = c·dx_amp + (1 − c)·dx_app,k−1 (EQ 3-33);
4. dθ_j = Σ_i w_ij²/(wcsum_j·wjsum_i) · FM(c_ij / l_max, dx_app,i / l_max) (EQ 3-11 … 3-22);
5. sign-change flag of dθ pushed into the 10-entry ring (oscillation detection, §4.6.2).

Schemes of the report (§5.6.1) are presets: 1 = amplification, 2 = + oscillation detection,
3 = + dx-input filter (0 = the bare mapping). Every step and every reconstructed value is a
keyword parameter (see ``FIKMConfig``). Spatial robots (m = 6, SPEC §6.4): orientation rows of
the coefficient matrix are K·J (K = ``orientation_scale``, default l_max) or the given
``orientation_coefficients`` (the SM² priorities c_α2,3,4,6 = −10, −20, −30, −100 by default
for the "sm2" preset), and orientation displacements (rad) are multiplied by K. The 6-D pose
task of any serial arm (rotation-vector rows, geometric angular Jacobian rows; e.g. the
"panda", "iiwa14" and "gen3" presets) takes the same K·J rows.

The whole cycle after the Jacobian runs in one numba kernel on the compiled controllers' tables.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from fuzzyarm.fuzzy.kernels import interp2
from fuzzyarm.ik.fikm_flc import (
    RHO_SINGLETONS,
    TABLE_9,
    amplification_tables,
    default_tables,
    element_tables,
)
from fuzzyarm.ik.oscillation import DEADBAND, push_sign_flag
from fuzzyarm.infra.checks import bounded, check_fields, number
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.jitcache import guard_module
from fuzzyarm.kinematics import Robot
from fuzzyarm.kinematics.kernels import chain_fk_jac, planar_fk_jac

#: SM² α-row priorities (SPEC §6.4): joint 6 takes most of the orientation task.
SM2_ALPHA_PRIORITIES = (0.0, -10.0, -20.0, -30.0, 0.0, -100.0, 0.0)


@dataclass(frozen=True)
class FIKMConfig:
    """All FIKM parameters (defaults = SPEC §4 reconstruction; lengths in inches, angles rad).

    Steps: ``amplification``, ``rho_filter`` (EQ 3-32), ``oscillation_detection``,
    ``dx_filter`` (EQ 3-33), ``filter_first`` (swap steps 4 and 5 of §4.6.5).
    ``c_dx``/``c_rho``: filter coefficients; ``rho_initial``: ρ̄_0 at the start of a motion.
    ``s``: dx partition scale (normalised); ``dx_ratio``: geometric spacing of the dx centres
    (reconstructed: 2); ``c_small``/``c_medium``: c centroids (legible: 0.3, 0.8).
    ``error_breakpoints``: ρ error partition (normalised); ``rho_singletons``: Table 9 values;
    ``table9_on``: Table 9's ON row (singleton names for error S, M, B).
    ``osc_length``/``osc_threshold``/``osc_ramp``: ring size, detection count, ramp ON/OFF;
    ``osc_deadband``: joints with |dθ_j| ≤ osc_deadband·max_k |dθ_k| count as zero for the
    sign comparison (relative; ignores round-off-sized steps of a should-be-zero column).
    ``l_max``: normalisation length (None → the robot's). ``compensate_links``: normalise
    column j by its link length ``link_lengths[j]`` instead of l_max (off, §4.3.1).
    ``dither``: aligned-links fix (§4.7.2): when every |dθ_j| ≤ ``dither_tol`` while
    ||dx|| > 0, add ±``dither_amplitude`` rad (alternating over joints).
    ``orientation_scale``: K for orientation rows (None → l_max); ``orientation_coefficients``:
    replacement orientation rows of the coefficient matrix ((m − n_pos) × n), None → K·J,
    except the "sm2" preset whose α row takes ``SM2_ALPHA_PRIORITIES``.
    ``element``/``amplifier``: optional ``Controller`` objects or FCL paths replacing the
    programmatic controllers.
    """

    amplification: bool = True
    rho_filter: bool = True
    oscillation_detection: bool = True
    dx_filter: bool = True
    filter_first: bool = False
    c_dx: float = bounded(0.4, above=0.0, at_most=1.0)
    c_rho: float = bounded(0.4, above=0.0, at_most=1.0)
    rho_initial: float = 1.0
    s: float = 0.005
    dx_ratio: float = 2.0
    c_small: float = 0.3
    c_medium: float = 0.8
    error_breakpoints: tuple = (0.0025, 0.0125, 0.05)
    rho_singletons: tuple = tuple(RHO_SINGLETONS.items())
    table9_on: tuple = TABLE_9["ON"]
    osc_length: int = 10
    osc_threshold: int = 4
    osc_ramp: bool = False
    osc_deadband: float = bounded(DEADBAND, at_least=0.0, below=1.0)
    l_max: float | None = None
    compensate_links: bool = False
    link_lengths: tuple | None = None
    dither: bool = False
    dither_amplitude: float = bounded(1e-3, at_least=0.0)
    dither_tol: float = bounded(1e-9, at_least=0.0)
    orientation_scale: float | None = None
    orientation_coefficients: tuple | None = None
    element: object = None
    amplifier: object = None


#: The report's schemes (SPEC §5.6.1) as presets; 0 is the bare mapping without modifications.
SCHEMES: dict[int, dict[str, bool]] = {
    0: {"amplification": False, "oscillation_detection": False, "dx_filter": False},
    1: {"amplification": True, "oscillation_detection": False, "dx_filter": False},
    2: {"amplification": True, "oscillation_detection": True, "dx_filter": False},
    3: {"amplification": True, "oscillation_detection": True, "dx_filter": True},
}

DIAGNOSTICS = (
    "error", "rho", "rho_filtered", "n_flags", "oscillating", "flag", "dq_norm", "dithered",
    "finite",
)
_FIELDS = tuple(f.name for f in fields(FIKMConfig))


def make_config(scheme: int = 3, **params) -> FIKMConfig:
    """``FIKMConfig`` of a scheme preset with keyword overrides; unknown names → InputError."""
    if isinstance(scheme, str) and scheme.strip().isdigit():
        scheme = int(scheme)
    if scheme not in SCHEMES:
        raise InputError(f"FIKM: unknown scheme {scheme!r}; valid: {', '.join(map(str, SCHEMES))}")
    unknown = sorted(set(params) - set(_FIELDS))
    if unknown:
        raise InputError(
            f"FIKM: unknown option {unknown[0]!r}; valid: scheme, {', '.join(_FIELDS)}"
        )
    cfg = _typed(replace(FIKMConfig(), **{**SCHEMES[scheme], **params}))
    check_fields(cfg, "FIKM")
    if not (isinstance(cfg.osc_length, int) and isinstance(cfg.osc_threshold, int)
            and 1 <= cfg.osc_threshold <= cfg.osc_length):
        raise InputError(f"FIKM: need integers 1 <= osc_threshold <= osc_length, got "
                         f"{cfg.osc_threshold!r} and {cfg.osc_length!r}")
    return cfg


_SWITCHES = ("amplification", "rho_filter", "oscillation_detection", "dx_filter",
             "filter_first", "osc_ramp", "compensate_links", "dither")
_NUMBERS = ("c_dx", "c_rho", "rho_initial", "s", "dx_ratio", "c_small", "c_medium",
            "osc_deadband", "dither_amplitude", "dither_tol")
_OPTIONAL_NUMBERS = ("l_max", "orientation_scale")


def _number(value, name: str) -> float:
    return number(value, name, "FIKM")


def _typed(cfg: FIKMConfig) -> FIKMConfig:
    """``cfg`` with every value type-checked (InputError naming the option) and normalised:
    switches → bool, numbers → float, breakpoints → 3 floats, ρ singletons → (name, value)
    pairs."""
    out = {}
    for name in _SWITCHES:
        value = getattr(cfg, name)
        if not (isinstance(value, (bool, np.bool_))
                or (isinstance(value, int) and value in (0, 1))):
            raise InputError(f"FIKM: {name} must be true or false, got {value!r}")
        out[name] = bool(value)
    for name in _NUMBERS:
        out[name] = _number(getattr(cfg, name), name)
    for name in _OPTIONAL_NUMBERS:
        value = getattr(cfg, name)
        out[name] = None if value is None else _number(value, name)
    points = cfg.error_breakpoints
    if isinstance(points, (str, bytes)) or not hasattr(points, "__len__") or len(points) != 3:
        raise InputError(f"FIKM: error_breakpoints must be 3 numbers (e1, e2, e3), got "
                         f"{points!r}")
    out["error_breakpoints"] = tuple(_number(v, "error_breakpoints") for v in points)
    rho = cfg.rho_singletons
    try:
        pairs = tuple((str(k), v) for k, v in dict(rho).items())
    except (TypeError, ValueError):
        raise InputError(f"FIKM: rho_singletons must map singleton names "
                         f"({', '.join(RHO_SINGLETONS)}) to numbers, got {rho!r}") from None
    out["rho_singletons"] = tuple((k, _number(v, f"rho_singletons[{k}]")) for k, v in pairs)
    row = cfg.table9_on
    if (isinstance(row, (str, bytes)) or not hasattr(row, "__len__") or len(row) != 3
            or not all(str(v) in RHO_SINGLETONS for v in row)):
        raise InputError(f"FIKM: table9_on must be 3 singleton names "
                         f"({', '.join(RHO_SINGLETONS)}), got {row!r}")
    out["table9_on"] = tuple(str(v) for v in row)
    for name in ("link_lengths", "orientation_coefficients"):
        value = getattr(cfg, name)
        try:
            if value is not None:
                np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"FIKM: {name} must be numbers, got {value!r}") from None
    return replace(cfg, **out)


@njit(cache=True)
def fuzzy_combine(C, dx, inv_scale, c_grid, dx_grid, table, row_sum, dq_out):
    """EQ 3-11 + EQ 3-22 in one pass: dθ_j = Σ_i k_ij · FM(C_ij·s_j, dx_i·s_j).

    ``C`` (m, n) coefficient matrix (Jacobian, inches), ``dx`` (m,) displacement (inches),
    ``inv_scale`` (n,) per-column normalisation s_j (1/l_max, or 1/l_j with per-link
    compensation), FM = clamped bilinear interpolation on the compiled element-mapping table
    ``table`` (len(c_grid), len(dx_grid)) [rad]. ``row_sum`` (m,) is scratch. Writes
    ``dq_out`` (n,) [rad].
    """
    m, n = C.shape
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += abs(C[i, j])
        row_sum[i] = acc
    for j in range(n):
        col = 0.0
        for i in range(m):
            col += abs(C[i, j])
        acc = 0.0
        if col > 0.0:
            s = inv_scale[j]
            for i in range(m):
                w = abs(C[i, j])
                if w > 0.0:  # implies row_sum[i] > 0
                    fm = interp2(c_grid, dx_grid, table, C[i, j] * s, dx[i] * s)
                    acc += w * w / (col * row_sum[i]) * fm
        dq_out[j] = acc


@njit(cache=True)
def fikm_cycle(x, J, dx, pos_rows, ori_rows, ori_coef, use_ori_coef, inv_scale, cfg, flags,
               c_grid, dx_grid, dtable, e_grid, n_grid, rtable,
               x_prev, dx_prev, app_prev, signs, ring, state, C, dxs, row_sum, dq, diag):
    """One FIKM cycle after the Jacobian (see module docstring); writes ``dq`` and ``diag``.

    ``cfg`` = [l_max, c_dx, c_rho, K, dither_amplitude, dither_tol, threshold, deadband];
    ``flags`` = [amplification, rho_filter, oscillation_detection, dx_filter, dither,
    filter_first]; ``state`` = [ρ̄, has_previous, ring position]. Non-finite inputs give
    dq = 0 and leave the state untouched (diag "finite" = 0).
    """
    m, n = J.shape
    ok = True
    for i in range(m):
        if not (math.isfinite(x[i]) and math.isfinite(dx[i])):
            ok = False
        for j in range(n):
            if not math.isfinite(J[i, j]):
                ok = False
    if not ok:
        for j in range(n):
            dq[j] = 0.0
        for k in range(diag.shape[0]):
            diag[k] = 0.0
        diag[1] = 1.0
        diag[2] = state[0]
        return
    l_max, c_dx, c_rho, K = cfg[0], cfg[1], cfg[2], cfg[3]
    # 1. error of the last move and flag count
    err = 0.0
    if state[1] > 0.0:
        for r in range(pos_rows.shape[0]):
            i = pos_rows[r]
            d = x_prev[i] + dx_prev[i] - x[i]
            err += d * d
        err = math.sqrt(err)
    count = 0
    for k in range(ring.shape[0]):
        count += ring[k]
    # 2. amplification factor and its low-pass filter
    rho = 1.0
    if flags[0]:
        n_used = float(count) if flags[2] else 0.0
        rho = interp2(e_grid, n_grid, rtable, err / l_max, n_used)
        state[0] = c_rho * rho + (1.0 - c_rho) * state[0] if flags[1] else rho
    else:
        state[0] = 1.0
    rho_bar = state[0]
    # 3. amplification and dx-input filter
    for i in range(m):
        if flags[3] and flags[5]:
            app_prev[i] = c_dx * dx[i] + (1.0 - c_dx) * app_prev[i]
            dxs[i] = rho_bar * app_prev[i]
        elif flags[3]:
            app_prev[i] = c_dx * rho_bar * dx[i] + (1.0 - c_dx) * app_prev[i]
            dxs[i] = app_prev[i]
        else:
            dxs[i] = rho_bar * dx[i]
    # 4. coefficient matrix (orientation rows scaled or replaced) and the fuzzy mapping
    for i in range(m):
        for j in range(n):
            C[i, j] = J[i, j]
    for r in range(ori_rows.shape[0]):
        i = ori_rows[r]
        dxs[i] *= K
        for j in range(n):
            C[i, j] = ori_coef[r, j] if use_ori_coef else K * J[i, j]
    fuzzy_combine(C, dxs, inv_scale, c_grid, dx_grid, dtable, row_sum, dq)
    dithered = 0.0
    if flags[4]:
        big = 0.0
        move = 0.0
        for j in range(n):
            big = max(big, abs(dq[j]))
        for i in range(m):
            move = max(move, abs(dxs[i]))
        if big <= cfg[5] and move > 0.0:
            for j in range(n):
                dq[j] += cfg[4] if j % 2 == 0 else -cfg[4]
            dithered = 1.0
    # 5. oscillation detection (always measured; used for ρ only when switched on)
    flag, nxt, _ = push_sign_flag(dq, signs, ring, int(state[2]), cfg[7])
    state[2] = nxt
    for i in range(m):
        x_prev[i] = x[i]
        dx_prev[i] = dx[i]
    state[1] = 1.0
    norm = 0.0
    for j in range(n):
        norm += dq[j] * dq[j]
    diag[0] = err
    diag[1] = rho
    diag[2] = rho_bar
    diag[3] = count
    diag[4] = 1.0 if count >= cfg[6] else 0.0
    diag[5] = flag
    diag[6] = math.sqrt(norm)
    diag[7] = dithered
    diag[8] = 1.0


# ---- packed state: every float in ``fbuf``, every int in ``ibuf`` -----------------------------
# ibuf starts with (start, stop) pairs of the parts below, so a fused kernel takes few arguments
# (numba unboxes each array argument, ~0.15 µs apiece).
_PARTS = ("params", "inv_scale", "state", "x_prev", "dx_prev", "app", "signs", "x", "dxs", "rows",
          "diag", "c_grid", "dx_grid", "e_grid", "n_grid", "pos", "ori", "ring", "flags")
_N_FLOAT_PARTS = 15
_P = {name: k for k, name in enumerate(_PARTS)}
# part indices as module constants (numba freezes global ints at compile time)
(_PARAMS, _INV_SCALE, _STATE, _X_PREV, _DX_PREV, _APP, _SIGNS, _X, _DXS, _ROWS, _DIAG, _C_GRID,
 _DX_GRID, _E_GRID, _N_GRID, _POS, _ORI, _RING, _FLAGS) = range(len(_PARTS))


@njit(cache=True)
def _part(buf, ibuf, k):
    return buf[ibuf[2 * k]:ibuf[2 * k + 1]]


@njit(cache=True)
def _run(J, dx, dq, fbuf, ibuf, C, ori_coef, dtable, rtable):
    """``fikm_cycle`` on the packed buffers (x already in its part of ``fbuf``)."""
    flags = _part(ibuf, ibuf, _FLAGS)
    fikm_cycle(
        _part(fbuf, ibuf, _X), J, dx, _part(ibuf, ibuf, _POS), _part(ibuf, ibuf, _ORI),
        ori_coef, flags[6] != 0, _part(fbuf, ibuf, _INV_SCALE), _part(fbuf, ibuf, _PARAMS),
        flags, _part(fbuf, ibuf, _C_GRID), _part(fbuf, ibuf, _DX_GRID), dtable,
        _part(fbuf, ibuf, _E_GRID), _part(fbuf, ibuf, _N_GRID), rtable,
        _part(fbuf, ibuf, _X_PREV), _part(fbuf, ibuf, _DX_PREV), _part(fbuf, ibuf, _APP),
        _part(fbuf, ibuf, _SIGNS), _part(ibuf, ibuf, _RING), _part(fbuf, ibuf, _STATE), C,
        _part(fbuf, ibuf, _DXS), _part(fbuf, ibuf, _ROWS), dq, _part(fbuf, ibuf, _DIAG),
    )


@njit(cache=True)
def _finite_q(q, x):
    for j in range(q.shape[0]):
        if not math.isfinite(q[j]):
            x[:] = np.nan
            return False
    return True


@njit(cache=True)
def _step_planar(lengths, offsets, q, dx, dq, fbuf, ibuf, J, C, ori_coef, dtable, rtable):
    """Full cycle for a planar arm: FK + Jacobian kernel, then the FIKM cycle."""
    x = _part(fbuf, ibuf, _X)
    if _finite_q(q, x):
        planar_fk_jac(lengths, offsets, q, x, J)
    _run(J, dx, dq, fbuf, ibuf, C, ori_coef, dtable, rtable)


@njit(cache=True)
def _step_chain(frames, axes, cartesian, linear, q, dx, dq, fbuf, ibuf, J, C, ori_coef, dtable,
                rtable):
    """Full cycle for a serial chain (e.g. SM² 7-DOF): FK + Jacobian kernel, FIKM cycle."""
    x = _part(fbuf, ibuf, _X)
    if _finite_q(q, x):
        chain_fk_jac(frames, axes, cartesian, linear, q, x, J)
    _run(J, dx, dq, fbuf, ibuf, C, ori_coef, dtable, rtable)


def _pack(float_parts: dict, int_parts: dict) -> tuple[np.ndarray, np.ndarray]:
    """Concatenate the named parts into (fbuf, ibuf) with the offset header."""
    head = 2 * len(_PARTS)
    bounds, fpos, ipos = [], 0, head
    for k, name in enumerate(_PARTS):
        size = len(float_parts[name]) if k < _N_FLOAT_PARTS else len(int_parts[name])
        start = fpos if k < _N_FLOAT_PARTS else ipos
        bounds += [start, start + size]
        if k < _N_FLOAT_PARTS:
            fpos += size
        else:
            ipos += size
    fbuf = np.concatenate([np.asarray(float_parts[n], float) for n in _PARTS[:_N_FLOAT_PARTS]])
    ints = [np.asarray(int_parts[n], np.int64) for n in _PARTS[_N_FLOAT_PARTS:]]
    ibuf = np.concatenate([np.asarray(bounds, np.int64), *ints])
    return fbuf, ibuf


def _load(obj):
    """A Controller from a Controller or an FCL/FIS path (None stays None)."""
    if obj is None or hasattr(obj, "compile"):
        return obj
    from fuzzyarm.fuzzy import load

    return load(obj)


class FIKM:
    """FIKM per-step IK solver (IKSolver protocol): ``step(q, dx) -> dq``.

    ``FIKM(robot, scheme=3, **params)``: ``scheme`` ∈ {0, 1, 2, 3} picks the preset, params
    override any ``FIKMConfig`` field. ``diagnostics`` holds this step's values: ``error``
    (last-move error, in), ``rho``, ``rho_filtered``, ``n_flags``, ``oscillating``, ``flag``,
    ``dq_norm`` (rad), ``dithered``, ``finite``.
    """

    def __init__(self, robot: Robot, scheme: int = 3, **params) -> None:
        cfg = make_config(scheme, **params)
        self.robot, self.scheme, self.config = robot, int(scheme), cfg
        self.name = "fikm"
        n, m = robot.n, robot.m
        l_max = float(robot.l_max if cfg.l_max is None else cfg.l_max)
        number(l_max, "l_max", "FIKM", above=0.0)
        self.l_max = l_max
        pos = [int(i) for i in robot.position_rows]
        ori = [i for i in range(m) if i not in pos]
        K = float(l_max if cfg.orientation_scale is None else cfg.orientation_scale)
        number(K, "orientation_scale", "FIKM", above=0.0)
        self._ori_coef, use_ori = self._orientation(robot, cfg, K)
        (c_grid, dx_grid, self._dtable), (e_grid, n_grid, self._rtable) = self._tables(cfg)
        params_ = [l_max, cfg.c_dx, cfg.c_rho, K, cfg.dither_amplitude, cfg.dither_tol,
                   cfg.osc_threshold, cfg.osc_deadband]
        flags = [cfg.amplification, cfg.rho_filter, cfg.oscillation_detection, cfg.dx_filter,
                 cfg.dither, cfg.filter_first, use_ori]
        z = np.zeros
        self._fbuf, self._ibuf = _pack(
            {"params": params_, "inv_scale": self._column_scales(robot, cfg, l_max),
             "state": [cfg.rho_initial, 0.0, 0.0], "x_prev": z(m), "dx_prev": z(m), "app": z(m),
             "signs": z(n), "x": z(m), "dxs": z(m), "rows": z(m), "diag": z(len(DIAGNOSTICS)),
             "c_grid": c_grid, "dx_grid": dx_grid, "e_grid": e_grid, "n_grid": n_grid},
            {"pos": pos, "ori": ori, "ring": z(cfg.osc_length), "flags": flags},
        )
        self._J, self._C = np.zeros((m, n)), np.zeros((m, n))
        self._post = (self._fbuf, self._ibuf, self._J, self._C, self._ori_coef, self._dtable,
                      self._rtable)
        self._kernel, self._kargs = robot.kernel, robot.kernel_args()
        self._q_shape, self._dx_shape = (n,), (m,)  # Robot.n/.m are properties: cache them
        self._stepper = {planar_fk_jac: _step_planar, chain_fk_jac: _step_chain}.get(self._kernel)
        self.reset(robot.q_home)

    def _view(self, name: str) -> np.ndarray:
        k = _P[name]
        buf = self._fbuf if k < _N_FLOAT_PARTS else self._ibuf
        return buf[self._ibuf[2 * k]:self._ibuf[2 * k + 1]]

    # ---- construction helpers ------------------------------------------------------------
    @staticmethod
    def _orientation(robot, cfg: FIKMConfig, K: float):
        n_ori = robot.m - len(robot.position_rows)
        if cfg.orientation_coefficients is not None:
            coef = np.asarray(cfg.orientation_coefficients, dtype=float)
            if coef.shape != (n_ori, robot.n) or not np.all(np.isfinite(coef)):
                raise InputError(
                    f"FIKM: orientation_coefficients must be finite, shape ({n_ori}, {robot.n})"
                )
            return np.ascontiguousarray(coef), True
        if robot.name == "sm2" and n_ori == 3 and robot.n == 7:
            rows = [i for i in range(robot.m) if i not in robot.position_rows]
            coef = K * np.asarray(robot.jacobian(robot.q_home))[rows]
            coef[0] = SM2_ALPHA_PRIORITIES
            return np.ascontiguousarray(coef), True
        return np.zeros((n_ori, robot.n)), False

    @staticmethod
    def _column_scales(robot, cfg: FIKMConfig, l_max: float) -> np.ndarray:
        if not cfg.compensate_links:
            return np.full(robot.n, 1.0 / l_max)
        lengths = cfg.link_lengths
        if lengths is None and getattr(robot, "planar", False):
            lengths = robot.dh[:, 2]
        if lengths is None:
            raise InputError("FIKM: compensate_links needs link_lengths for a non-planar robot")
        lengths = np.asarray(lengths, dtype=float).reshape(-1)
        if lengths.shape != (robot.n,) or not np.all(np.isfinite(lengths) & (lengths > 0)):
            raise InputError(f"FIKM: link_lengths must be {robot.n} positive lengths (in)")
        return 1.0 / lengths

    @staticmethod
    def _tables(cfg: FIKMConfig):
        """Compiled element-mapping and ρ tables (programmatic defaults or given controllers)."""
        element, amplifier = _load(cfg.element), _load(cfg.amplifier)
        if element is None or amplifier is None:
            default_el, default_amp = default_tables(
                float(cfg.s), float(cfg.c_small), float(cfg.c_medium),
                tuple(float(v) for v in cfg.error_breakpoints),
                tuple((str(k), float(v)) for k, v in dict(cfg.rho_singletons).items()),
                int(cfg.osc_threshold), int(cfg.osc_length), bool(cfg.osc_ramp),
                float(cfg.dx_ratio), tuple(cfg.table9_on),
            )
        el = default_el if element is None else element_tables(element)
        amp = default_amp if amplifier is None else amplification_tables(amplifier,
                                                                          cfg.osc_length)
        return el, amp

    # ---- IKSolver protocol ---------------------------------------------------------------
    def reset(self, q0: ArrayLike | None = None) -> None:
        """Forget the filter, amplification and oscillation memory (start of a motion)."""
        for name in ("x_prev", "dx_prev", "app", "signs", "diag", "ring"):
            self._view(name)[:] = 0
        self._view("state")[:] = (self.config.rho_initial, 0.0, 0.0)

    def step(self, q: ArrayLike, dx: ArrayLike) -> np.ndarray:
        """Joint step dq (n,) [rad] for the desired task displacement ``dx`` (m,) this cycle.

        Non-finite q or dx give dq = 0 (``diagnostics["finite"] == 0``), never NaN.
        """
        q = np.ascontiguousarray(q, dtype=float)
        dx = np.ascontiguousarray(dx, dtype=float)
        if q.shape != self._q_shape or dx.shape != self._dx_shape:
            raise InputError(
                f"FIKM: q must have shape {self._q_shape} and dx {self._dx_shape}, "
                f"got {q.shape} and {dx.shape}"
            )
        dq = np.empty(self._q_shape[0])
        if self._stepper is not None:
            self._stepper(*self._kargs, q, dx, dq, *self._post)
        else:  # a robot with its own kernel: Jacobian first, then the packed cycle
            x = self._view("x")
            if _finite_q(q, x):
                self._kernel(*self._kargs, q, x, self._J)
            _run(self._J, dx, dq, self._fbuf, self._ibuf, self._C, self._ori_coef,
                 self._dtable, self._rtable)
        return dq

    @property
    def applied_dx(self) -> np.ndarray:
        """The last displacement fed to the mapping (after amplification and filter; in,
        orientation rows × K)."""
        return self._view("dxs").copy()

    @property
    def diagnostics(self) -> dict[str, float]:
        """This step's diagnostic values (see the class docstring)."""
        return dict(zip(DIAGNOSTICS, self._view("diag").tolist(), strict=True))

    # ---- analysis helpers ----------------------------------------------------------------
    def element_mapping(self, c: ArrayLike, dx: ArrayLike) -> np.ndarray:
        """FM(c̃, dx̃) [rad] for normalised inputs (arrays broadcast), via the compiled table."""
        from scipy.interpolate import RegularGridInterpolator

        cg, dg = self._view("c_grid"), self._view("dx_grid")
        c = np.clip(np.asarray(c, float), cg[0], cg[-1])
        dx = np.clip(np.asarray(dx, float), dg[0], dg[-1])
        c, dx = np.broadcast_arrays(c, dx)
        interp = RegularGridInterpolator((cg, dg), self._dtable)
        return interp(np.stack([c, dx], axis=-1))

    def coefficients(self, J: ArrayLike) -> np.ndarray:
        """The coefficient matrix the mapping uses for Jacobian ``J`` (orientation rows done)."""
        C = np.array(J, dtype=float)
        K, use_ori = self._view("params")[3], self._view("flags")[6]
        for r, i in enumerate(self._view("ori")):
            C[..., i, :] = self._ori_coef[r] if use_ori else K * C[..., i, :]
        return C


# the cached kernels above inline these other modules' njit code (see fuzzyarm.infra.jitcache)
guard_module(__name__, [interp2, push_sign_flag, chain_fk_jac, planar_fk_jac])
