"""Where a FIKM cycle spends its time (SPEC §6.3: FLC ≈ 80 %, Jacobian + weighting ≈ 15 %,
the rest < 5 % in the report's C code on SM²'s 3-link model).

The cycle of :class:`fuzzyarm.ik.fikm.FIKM` is split into three parts, each timed alone in
the same process (``calls`` cycles per round, the parts in turn within each round, median of
``repeats`` rounds, µs per cycle):

- ``flc``: the m·n element mappings FM(c̃_ij, dx̃_i) and the ρ FLC (Table 9) — either
  *interpreted* (the engine's :meth:`fuzzyarm.fuzzy.Controller.evaluate` on the arrays, one
  call per controller and cycle) or *compiled* (the compiled tables, one numba
  ``interp2`` per element as in the fused cycle);
- ``jacobian_weighting``: FK + Jacobian (the robot's numba kernel, with its sin/cos) and the
  EQ 3-22 weighting w²/(wcsum·wjsum) applied to the element results, in one numba call;
- ``other``: the rest of the cycle — the error of the last move, ρ's low-pass filter, the
  amplification and dx filter, and the oscillation ring.

The compiled parts loop over their cycles inside numba (no Python call per cycle; the fused
cycle of ``FIKM.step`` makes one call for all three); the shares are of the sum of the three
medians and sum to 1.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from fuzzyarm.fuzzy import interp2
from fuzzyarm.ik.oscillation import push_sign_flag
from fuzzyarm.infra.jitcache import guard_module
from fuzzyarm.kinematics.kernels import chain_fk_jac, planar_fk_jac

ROBOTS = ("sm2", "planar3")
"""The report's 7-DOF arm and 3-link model (``--robot``)."""
REPORT_SHARES = {"flc": 0.80, "jacobian_weighting": 0.15, "other": 0.05}
"""SPEC §6.3: FLC ≈ 80 %, Jacobian + weighting and filtering ≈ 15 %, math < 5 %."""
PARTS = ("flc", "jacobian_weighting", "other")


@njit(cache=True)
def _flc_compiled(C, dx, s, c_grid, dx_grid, table, e_grid, n_grid, rtable, err, count, fm,
                  reps):
    """``reps`` times: element results fm (m, n) [rad] and ρ from the compiled tables."""
    m, n = C.shape
    rho = 0.0
    for _ in range(reps):
        for i in range(m):
            for j in range(n):
                fm[i, j] = interp2(c_grid, dx_grid, table, C[i, j] * s, dx[i] * s)
        rho += interp2(e_grid, n_grid, rtable, err * s, count)
    return rho


@njit(cache=True)
def _weighting(C, fm, row_sum, dq):
    """EQ 3-22: dq_j = Σ_i |c_ij|² / (wcsum_j · wjsum_i) · fm_ij."""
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
        for i in range(m):
            w = abs(C[i, j])
            if w > 0.0:
                acc += w * w / (col * row_sum[i]) * fm[i, j]
        dq[j] = acc


@njit(cache=True)
def _jw_planar(lengths, offsets, q, x, J, fm, row_sum, dq, reps):
    """``reps`` times: FK + Jacobian of a planar arm, then the weighting."""
    for _ in range(reps):
        planar_fk_jac(lengths, offsets, q, x, J)
        _weighting(J, fm, row_sum, dq)


@njit(cache=True)
def _jw_chain(frames, axes, codes, linear, q, x, J, fm, row_sum, dq, reps):
    """``reps`` times: FK + Jacobian of a serial chain, then the weighting."""
    for _ in range(reps):
        chain_fk_jac(frames, axes, codes, linear, q, x, J)
        _weighting(J, fm, row_sum, dq)


@njit(cache=True)
def _other(x, x_prev, dx, dx_prev, app, dxs, dq, signs, ring, state, rho, c_rho, c_dx, band,
           reps):
    """``reps`` times: error of the last move, ρ filter, amplification, dx filter and the
    oscillation ring."""
    m = x.shape[0]
    total = 0.0
    for _ in range(reps):
        err = 0.0
        for i in range(m):
            d = x_prev[i] + dx_prev[i] - x[i]
            err += d * d
        state[0] = c_rho * rho + (1.0 - c_rho) * state[0]
        for i in range(m):
            app[i] = c_dx * state[0] * dx[i] + (1.0 - c_dx) * app[i]
            dxs[i] = app[i]
            x_prev[i] = x[i]
            dx_prev[i] = dx[i]
        _, nxt, _ = push_sign_flag(dq, signs, ring, int(state[1]), band)
        state[1] = nxt
        total += np.sqrt(err)
    return total


def _median_us(parts: dict, calls: dict, repeats: int) -> dict[str, float]:
    """Per part: the median over ``repeats`` rounds of the time of one cycle [µs]
    (``parts[name]()`` runs ``calls[name]`` cycles); the parts are timed in turn within each
    round (one discarded round first), so that load from other processes falls on every part
    alike."""
    times: dict[str, list[float]] = {name: [] for name in parts}
    for round_ in range(repeats + 1):
        for name, fn in parts.items():
            start = time.perf_counter()
            fn()
            if round_:
                times[name].append((time.perf_counter() - start) / calls[name])
    return {name: float(np.median(t)) * 1e6 for name, t in times.items()}


def profile(robot_name: str = "sm2", calls: int = 2000, repeats: int = 9,
            seed: int = 6) -> dict:
    """µs per cycle and shares of each part for the interpreted and the compiled FLC:
    ``{"interpreted": {"flc": share, …}, "compiled": {…}, "us": {variant: {part: µs}}}``
    at a random configuration of ``robot_name`` with a 0.3-in (and 3-mrad) displacement."""
    from fuzzyarm.fuzzy import load
    from fuzzyarm.ik.fikm import FIKM
    from fuzzyarm.infra import shipped
    from fuzzyarm.kinematics import preset

    robot = preset(robot_name)
    rng = np.random.default_rng(seed)
    q = robot.q_home + rng.uniform(-0.3, 0.3, robot.n)
    dx = np.where(np.isin(np.arange(robot.m), robot.position_rows), 0.3, 3e-3)
    fikm = FIKM(robot, scheme=3)
    fikm.step(q, dx)  # compile the fused cycle's tables
    (c_grid, dx_grid, table), (e_grid, n_grid, rtable) = FIKM._tables(fikm.config)
    element = load(shipped.controller("fikm_element"))
    amplifier = load(shipped.controller("amplification"))
    s = 1.0 / robot.l_max
    m, n = robot.m, robot.n
    x, J = robot.fk_jacobian(q)
    fm, row_sum, dq = np.empty((m, n)), np.empty(m), np.empty(n)
    x_prev, dx_prev, app, dxs = x + 0.01, dx.copy(), dx.copy(), dx.copy()
    signs, ring, state = np.ones(n), np.zeros(10, dtype=np.int64), np.array([1.0, 0.0])

    few = max(calls // 100, 10)

    def flc_interpreted():
        for _ in range(few):
            flc_interpreted_once()

    def flc_interpreted_once():
        element.evaluate({"c": J * s, "dx": (dx * s)[:, None] + 0.0 * J})
        amplifier.evaluate({"error": 0.001, "oscillation": 1.0})

    def flc_compiled():
        _flc_compiled(J, dx, s, c_grid, dx_grid, table, e_grid, n_grid, rtable, 0.05, 1.0, fm,
                      calls)

    jw, args = (_jw_planar if robot.planar else _jw_chain), robot.kernel_args()
    x_now, J_now = np.empty(m), np.empty((m, n))

    def jacobian_weighting():
        jw(*args, q, x_now, J_now, fm, row_sum, dq, calls)

    def other():
        _other(x, x_prev, dx, dx_prev, app, dxs, dq, signs, ring, state, 1.0, 0.4, 0.4, 1e-9,
               calls)

    for part in (flc_compiled, jacobian_weighting, other):
        part()  # compile
    timed = _median_us(
        {"interpreted": flc_interpreted, "compiled": flc_compiled,
         "jacobian_weighting": jacobian_weighting, "other": other},
        {"interpreted": few, "compiled": calls, "jacobian_weighting": calls,
         "other": calls}, repeats)
    shared = {p: timed[p] for p in ("jacobian_weighting", "other")}
    us = {v: {"flc": timed[v], **shared} for v in ("interpreted", "compiled")}
    out: dict = {}
    for variant, parts in us.items():
        total = sum(parts.values())
        out[variant] = {p: parts[p] / total for p in PARTS}
    out["us"] = us
    return out


def shares_json(result: dict) -> dict:
    """The ``--json`` contract: ``{"interpreted": {"flc", "jacobian_weighting", "other"},
    "compiled": {…}}`` (shares only)."""
    return {v: {p: float(result[v][p]) for p in PARTS} for v in ("interpreted", "compiled")}


def table(result: dict, robot_name: str) -> str:
    """Plain-text table of the shares beside the report's, with µs per cycle."""
    lines = [f"FIKM cycle profile, {robot_name} (µs per cycle, median; share of the cycle)",
             f"{'part':<20}{'interpreted':>22}{'compiled':>22}{'report §6.3':>14}"]
    for p in PARTS:
        cells = [f"{result['us'][v][p]:9.2f} µs {result[v][p]:7.1%}"
                 for v in ("interpreted", "compiled")]
        report = f"{'<' if p == 'other' else '≈'}{REPORT_SHARES[p]:.0%}"
        lines.append(f"{p:<20}{cells[0]:>22}{cells[1]:>22}{report:>14}")
    return "\n".join(lines)


# the cached kernels above inline these other modules' njit code (see fuzzyarm.infra.jitcache)
guard_module(__name__, [interp2, push_sign_flag, chain_fk_jac, planar_fk_jac])
