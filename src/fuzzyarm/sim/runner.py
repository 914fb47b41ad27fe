"""Closed-loop kinematic simulation (SPEC §5.4) of any IK solver ``(q, dx) -> dq``.

Mode 2 (default): a controller at ``rate`` f_c [Hz] runs N = t_end·f_c cycles; the robot
executes the commanded increments ideally (θ_{k+1} = θ_k + dθ_k) and keeps servoing to the
target after t_set. Mode 1: the path is divided into ``steps`` equal time steps over t_set.
Closed loop by default, dx_k = x_ref(t_{k+1}) − f(θ_k); ``closed_loop=False`` feeds the
open-loop path increments dx_k = x_ref(t_{k+1}) − x_ref(t_k) instead. On the rotation rows of
a pose task the "difference" is the rotation error (``Robot.task_error``).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.ik.base import IKSolver
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import Robot
from fuzzyarm.sim.metrics import INCH
from fuzzyarm.sim.result import SimResult

STUCK_RATIO = 0.05
"""A run that ends off target with ‖Jᵀe‖ < STUCK_RATIO·σ_max·‖e‖ (the error cannot be reduced
to first order: the arm is stretched against the workspace boundary) is "unreachable"."""
MAX_CYCLES = 1_000_000
"""Upper bound on the cycles of one run (about a minute of compute and ~100 MB of records)."""


def _times(rate: float, t_set: float, t_end: float, mode: int, steps) -> np.ndarray:
    if mode == 1:
        try:
            whole = int(steps) == steps and 1 <= steps <= MAX_CYCLES
        except (TypeError, ValueError, OverflowError):  # None, NaN, inf, text
            whole = False
        if not whole:
            raise InputError(f"simulation mode 1 needs an integer 'steps' in 1 … {MAX_CYCLES}, "
                             f"got {steps!r}")
        return t_set * np.arange(int(steps) + 1) / int(steps)
    if mode != 2:
        raise InputError(f"simulation mode must be 1 (fixed steps) or 2 (controller rate), "
                         f"got {mode!r}")
    if not (np.isfinite(rate) and rate > 0):
        raise InputError(f"controller rate must be a positive frequency [Hz], got {rate!r}")
    if not (np.isfinite(t_end) and t_end > 0):
        raise InputError(f"t_end must be a positive time [s], got {t_end!r}")
    product = float(t_end) * float(rate)  # inf for 1e308 Hz: no cycle count
    cycles = round(product) if np.isfinite(product) else 0
    if not 1 <= cycles <= MAX_CYCLES:
        raise InputError(f"t_end·rate = {product:g} cycles; a run needs 1 … {MAX_CYCLES}")
    return np.arange(cycles + 1) / rate


def simulate(robot: Robot, solver: IKSolver, trajectory: Callable[[np.ndarray], np.ndarray],
             q0: ArrayLike, rate: float = 40.0,
             t_set: float | None = None, t_end: float = 7.0, mode: int = 2,
             steps: int | None = None, closed_loop: bool = True) -> SimResult:
    """Run ``solver`` on ``robot`` along ``trajectory`` from joint angles ``q0`` [rad].

    ``t_set`` [s] defaults to the trajectory's; ``rate`` [Hz] and ``t_end`` [s] apply to
    mode 2, ``steps`` to mode 1. Never raises for workspace, limit or NaN trouble: the run
    stops at a non-finite dq (status "nan"), clips at joint limits ("joint-limit"; the
    cycles clipped are counted in ``config["limit_clamps"]``), and
    reports targets beyond reach ("unreachable") in ``SimResult.status``.
    """
    q = np.array(q0, dtype=float).reshape(-1)
    if q.shape != (robot.n,) or not np.all(np.isfinite(q)):
        raise InputError(f"q0 must be {robot.n} finite joint angles [rad] for robot "
                         f"{robot.name!r}, got {q0!r}")
    if not robot.within_limits(q):
        raise InputError(f"q0 = {q.tolist()} lies outside the joint limits of {robot.name!r}")
    if t_set is None:
        t_set = float(getattr(trajectory, "t_set", t_end))
    t = _times(rate, t_set, t_end, mode, steps)
    x_ref = np.asarray(trajectory(t), dtype=float)
    if x_ref.shape != (len(t), robot.m) or not np.all(np.isfinite(x_ref)):
        raise InputError(f"trajectory must give finite task vectors of size {robot.m} for "
                         f"robot {robot.name!r}, got shape {x_ref.shape}")
    N = len(t) - 1
    xs, qs = np.empty((N + 1, robot.m)), np.empty((N + 1, robot.n))
    dxs, dqs = np.empty((N, robot.m)), np.empty((N, robot.n))
    diags: list[dict] = []
    solver.reset(q.copy())
    status_nan = limit_hit = False
    clamps = 0
    done = N
    for k in range(N):
        x = robot.fk_jacobian(q)[0]
        xs[k], qs[k] = x, q
        if robot.rotation:  # rotation rows: the rotation vector of R_ref·Rᵀ, not a difference
            dx = robot.task_error(x_ref[k + 1], x if closed_loop else x_ref[k])
        else:
            dx = x_ref[k + 1] - (x if closed_loop else x_ref[k])
        q_in = q.copy()  # the solver may keep or modify its argument
        start = time.perf_counter_ns()
        dq = np.asarray(solver.step(q_in, dx), dtype=float)
        elapsed = (time.perf_counter_ns() - start) * 1e-3
        if dq.shape != (robot.n,):
            raise InputError(f"IK solver {getattr(solver, 'name', solver)!r} returned dq of "
                             f"shape {dq.shape}, expected ({robot.n},)")
        dxs[k], dqs[k] = dx, dq
        diags.append(dict(getattr(solver, "diagnostics", {}) or {}, step_us=elapsed))
        if not np.all(np.isfinite(dq)):
            status_nan, done = True, k + 1
            break
        q_next = q + dq
        if not robot.within_limits(q_next):
            limit_hit = True
            clamps += 1
            q_next = np.clip(q_next, robot.q_min, robot.q_max)
        q = q_next
    if status_nan:  # keep the cycles up to the bad command; last state = the pose it saw
        xs[done], qs[done] = xs[done - 1], qs[done - 1]
    else:
        xs[done], qs[done] = robot.fk_jacobian(q)[0], q
    xs, qs, dxs, dqs, t, x_ref = (xs[:done + 1], qs[:done + 1], dxs[:done], dqs[:done],
                                  t[:done + 1], x_ref[:done + 1])
    keys = list(dict.fromkeys(key for d in diags for key in d))
    diagnostics = {key: np.array([float(d.get(key, np.nan)) for d in diags]) for key in keys}

    if status_nan:
        status = "nan"
    elif _unreachable(robot, x_ref, xs, qs[-1], 1e-2 * INCH.get(robot.unit, 1.0)):
        status = "unreachable"
    else:
        status = "joint-limit" if limit_hit else "ok"
    config = {"rate": N / t_set if mode == 1 else float(rate),
              "t_set": float(t_set), "t_end": float(t[-1]), "mode": int(mode), "steps": N,
              "position_rows": list(robot.position_rows), "l_max": robot.l_max,
              "trajectory": type(trajectory).__name__, "closed_loop": bool(closed_loop),
              "limit_clamps": clamps}
    if robot.rotation:
        config["rotation_rows"] = list(robot.rotation_rows)
    if robot.unit != "in":  # the report's robots keep their saved configs as they were
        config["unit"] = robot.unit
    return SimResult(t=t, x_ref=x_ref, x=xs, q=qs, dx=dxs, dq=dqs, diagnostics=diagnostics,
                     status=status, robot_name=robot.name,
                     method=str(getattr(solver, "name", type(solver).__name__)), config=config)


def _unreachable(robot: Robot, x_ref: np.ndarray, x: np.ndarray, q_end: np.ndarray,
                 tol: float = 1e-2) -> bool:
    """True if the reference leaves the reach bound, or the run ends more than ``tol`` off
    target where the position error is first-order irreducible (see STUCK_RATIO)."""
    rows = list(robot.position_rows)
    dist = np.linalg.norm(x_ref[:, rows] - robot.base_position, axis=1)
    if np.any(dist > robot.reach * (1 + 1e-9)):
        return True
    e = x_ref[-1, rows] - x[-1, rows]
    if np.linalg.norm(e) <= tol:
        return False
    J = robot.jacobian(q_end)[rows]
    sigma_max = np.linalg.norm(J, 2)
    return bool(np.linalg.norm(J.T @ e) < STUCK_RATIO * sigma_max * np.linalg.norm(e))
