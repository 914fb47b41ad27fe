"""Position IK benchmark on TRAC-IK's protocol (Beeson & Ames 2015), for any pose-task robot.

Seeded random joint vectors within the limits (±π for unlimited joints) → their FK poses →
each per-cycle solver iterated as a position IK solver, ``q ← clamp(q + step(q, e(q)))`` with
e the full 6-D pose error (position, rotation vector of R_target·Rᵀ), from the home pose and,
as a second column, from a random start. A solve succeeds when ‖position error‖ ≤ ``tol``
(robot unit) and the rotation angle ≤ ``tol`` [rad]; the time view counts solves that succeed
within ``time_limit`` [s] wall time, the iteration view those within ``iterations`` cycles.
Times include the solver's reset and every error evaluation; the project's solvers run their
own numba cycle inside a numba loop (the clock is read every few iterations), any other
solver through ``step``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit

from fuzzyarm.fuzzy.kernels import interp2
from fuzzyarm.ik.baselines import _JacobianSolver, ik_cycle_chain
from fuzzyarm.ik.fikm import FIKM, _step_chain
from fuzzyarm.ik.oscillation import push_sign_flag
from fuzzyarm.ik.peers import PEERS, make_peer
from fuzzyarm.ik.registry import make_solver, parse_option
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.jitcache import guard_module
from fuzzyarm.kinematics import Robot
from fuzzyarm.kinematics.kernels import chain_pose_error

TRAC_IK_ANCHORS = {"panda": (0.9970, 0.38), "iiwa14": (0.9984, 0.31)}
"""TRAC-IK's published solve rate and mean time [ms] on these arms (its paper's protocol)."""
STARTS = ("home", "random")
CLOCKS = {"wall": time.perf_counter, "cpu": time.thread_time}
"""Clocks of the time view: wall time (the protocol's) or this thread's CPU time."""


@dataclass(frozen=True)
class Attempt:
    """One solve: converged (within the run's caps), wall time [s] and iterations to the end,
    joint-limit clamps counted."""

    converged: bool
    seconds: float
    iterations: int
    clamps: int


@dataclass
class BenchSpec:
    """What to run: ``poses`` targets of seed ``seed``, ``methods`` (registry names, each
    optionally ``name:key=value;key=value``; a ``+rr`` suffix adds random restarts),
    tolerance ``tol``, ``time_limit`` [s], ``iterations`` budget, ``clock`` "wall" (the
    protocol's) or "cpu" (this thread's CPU time: robust on a loaded machine)."""

    poses: int = 100
    seed: int = 0
    methods: Sequence[str] = ("pinv", "dls", "dls-adaptive", "sdls", "transpose", "fikm",
                              "pinv+rr", "dls+rr", "sdls+rr", "fikm+rr",
                              "dls+rr:limits=true")
    tol: float = 1e-5
    time_limit: float = 5e-3
    iterations: int = 500
    clock: str = "wall"


def _sample(robot: Robot, rng: np.random.Generator, count: int) -> np.ndarray:
    lo = np.where(np.isfinite(robot.q_min), robot.q_min, -math.pi)
    hi = np.where(np.isfinite(robot.q_max), robot.q_max, math.pi)
    return rng.uniform(lo, hi, size=(count, robot.n))


def targets(robot: Robot, poses: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_target (N, n), target poses (N, 4, 4), random starts (N, n)) for a seed."""
    rng = np.random.default_rng(seed)
    q_target = _sample(robot, rng, poses)
    return q_target, np.ascontiguousarray(robot.pose(q_target)), _sample(robot, rng, poses)


CONVERGED, CLAMPED, NONFINITE = 1, 2, 4
"""Bits of ``_advance``'s return code."""


@njit(cache=True)
def _advance(frames, axes, q, dq, lo, hi, target, tol, e):
    """q += dq clamped to [lo, hi] (skipped when dq is empty), then the pose error e (6,)
    toward ``target``; returns CONVERGED | CLAMPED | NONFINITE bits."""
    code = 0
    if dq.shape[0] == q.shape[0]:
        for j in range(q.shape[0]):
            v = q[j] + dq[j]
            if v < lo[j] or v > hi[j]:
                code |= CLAMPED
                v = min(max(v, lo[j]), hi[j])
            q[j] = v
    chain_pose_error(frames, axes, q, target, e)
    p2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2]
    r2 = e[3] * e[3] + e[4] * e[4] + e[5] * e[5]
    if not (math.isfinite(p2) and math.isfinite(r2)):
        return code | NONFINITE
    if p2 <= tol * tol and r2 <= tol * tol:
        code |= CONVERGED
    return code


STALLED = 8
"""Return code of a fused chunk whose error stopped falling (restart due)."""


@njit(cache=True)
def _after_step(frames, axes, q, dq, lo, hi, target, tol, e, patience, st):
    """Apply dq, evaluate the error and the stall count; st = [best |e|², since, clamps]."""
    code = _advance(frames, axes, q, dq, lo, hi, target, tol, e)
    if code & CLAMPED:
        st[2] += 1.0
    if code & (CONVERGED | NONFINITE) or patience <= 0:
        return code & (CONVERGED | NONFINITE)
    size = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3] + e[4] * e[4] + e[5] * e[5]
    if size < st[0] * (1.0 - 2e-3):
        st[0] = size
        st[1] = 0.0
    else:
        st[1] += 1.0
    return STALLED if st[1] >= patience else 0


@njit(cache=True)
def _chunk_jacobian(frames, axes, cartesian, linear, method, w, params, ns, npos, x, J, dq,
                    diag, q, lo, hi, target, tol, e, count, patience, st):
    """Up to ``count`` iterations of a Jacobian baseline (``ik_cycle_chain``); returns
    (iterations, code)."""
    for k in range(count):
        if ik_cycle_chain(frames, axes, cartesian, linear, method, q, e, w, params, ns, npos, x,
                          J, dq, diag) != 0:
            return k + 1, NONFINITE
        code = _after_step(frames, axes, q, dq, lo, hi, target, tol, e, patience, st)
        if code:
            return k + 1, code
    return count, 0


@njit(cache=True)
def _chunk_fikm(frames, axes, cartesian, linear, fbuf, ibuf, J, C, ori_coef, dtable, rtable,
                dq, q, lo, hi, target, tol, e, count, patience, st):
    """Up to ``count`` FIKM cycles (``fikm._step_chain``); returns (iterations, code)."""
    for k in range(count):
        _step_chain(frames, axes, cartesian, linear, q, e, dq, fbuf, ibuf, J, C, ori_coef,
                    dtable, rtable)
        code = _after_step(frames, axes, q, dq, lo, hi, target, tol, e, patience, st)
        if code:
            return k + 1, code
    return count, 0


def _fused(solver, robot: Robot):
    """``run(q, e, target, count, patience, st) -> (iterations, code)`` running the solver's
    own numba cycle in a numba loop, or None when the solver has none (then each iteration
    goes through ``solver.step``)."""
    lo, hi, dq = robot.q_min, robot.q_max, np.empty(robot.n)
    if isinstance(solver, _JacobianSolver) and solver._cycle is ik_cycle_chain:
        head = (*solver._args, solver._method, solver._w, solver._params, solver._ns,
                solver._npos, solver._x, solver._J, dq, solver._diag)
        return lambda q, e, target, tol, count, patience, st: _chunk_jacobian(
            *head, q, lo, hi, target, tol, e, count, patience, st)
    if isinstance(solver, FIKM) and solver._stepper is _step_chain:
        head = (*solver._kargs, *solver._post, dq)
        return lambda q, e, target, tol, count, patience, st: _chunk_fikm(
            *head, q, lo, hi, target, tol, e, count, patience, st)
    return None


def solve(robot: Robot, solver, target: np.ndarray, q0: np.ndarray, tol: float,
          time_limit: float, iterations: int, restart_rng: np.random.Generator | None = None,
          patience: int = 20, chunk: int = 8, clock=time.perf_counter) -> Attempt:
    """Iterate ``solver`` from q0 toward the 4×4 ``target`` until the pose error is within
    ``tol`` or both caps (``time_limit`` [s] and ``iterations``) are spent. With
    ``restart_rng``, a run whose squared error has not fallen by 0.2 % in ``patience``
    iterations starts again from a random configuration (TRAC-IK's KDL-RR idea). ``clock``
    (wall time by default; ``time.thread_time`` leaves out time the OS gave to other
    processes) is read every ``chunk`` iterations."""
    frames, axes, lo, hi = robot.frames, robot.axes, robot.q_min, robot.q_max
    e = np.empty(6)
    fused = _fused(solver, robot)
    wait = patience if restart_rng is not None else 0
    st = np.array([math.inf, 0.0, 0.0])
    it = 0
    start = clock()
    solver.reset(q0)
    q = np.array(q0, dtype=float)
    code = _advance(frames, axes, q, np.empty(0), lo, hi, target, tol, e) & (CONVERGED
                                                                          | NONFINITE)
    while not code & (CONVERGED | NONFINITE):
        if it >= iterations and clock() - start > time_limit:
            break
        if fused is not None:
            done, code = fused(q, e, target, tol, chunk, wait, st)
        else:
            done = 1
            code = _after_step(frames, axes, q, np.asarray(solver.step(q, e), dtype=float), lo,
                               hi, target, tol, e, wait, st)
        it += done
        if code == STALLED:
            q[:] = _sample(robot, restart_rng, 1)[0]
            solver.reset(q)
            st[:2] = (math.inf, 0.0)
            code = _advance(frames, axes, q, np.empty(0), lo, hi, target, tol, e) & (
                CONVERGED | NONFINITE)
    return Attempt(bool(code & CONVERGED), clock() - start, it, int(st[2]))


def _method(text: str) -> tuple[str, dict, bool]:
    """``"dls+rr:damping=0.01;nullspace=limits"`` → ("dls", {...}, True): registry name,
    options, random restarts (``+rr``)."""
    name, _, rest = text.partition(":")
    name = name.strip()
    restarts = name.endswith("+rr")
    options = dict(parse_option(part) for part in rest.split(";") if part.strip())
    return name.removesuffix("+rr"), options, restarts


def summarise(attempts: Sequence[Attempt], time_limit: float, iterations: int) -> dict:
    """solve_rate (time view), median/p99/mean ms over all attempts (a failure counts at the
    time it gave up, capped at the limit; ``mean_ms_uncapped`` not capped, for one-call
    peers), the iteration view and clamp counts."""
    secs = np.array([a.seconds for a in attempts])
    ok_time = np.array([a.converged and a.seconds <= time_limit for a in attempts])
    ok_iter = np.array([a.converged and a.iterations <= iterations for a in attempts])
    capped = np.where(ok_time, secs, np.minimum(secs, time_limit)) * 1e3
    its = [a.iterations for a in attempts if a.converged and 0 < a.iterations <= iterations]
    return {"solve_rate": float(ok_time.mean()), "median_ms": float(np.median(capped)),
            "p99_ms": float(np.percentile(capped, 99)), "mean_ms": float(capped.mean()),
            "mean_ms_uncapped": float(secs.mean() * 1e3),
            "solved_median_ms": float(np.median(secs[ok_time]) * 1e3) if ok_time.any()
            else None,
            "solve_rate_iterations": float(ok_iter.mean()),
            "median_iterations": float(np.median(its)) if its else None,
            "clamped_solves": int(sum(a.clamps > 0 for a in attempts))}


def run_bench(robot: Robot, spec: BenchSpec, progress=None) -> dict:
    """The benchmark document: per method and start, ``summarise``'s fields; ``methods``
    holds the home-start column (the protocol's), ``random_start`` the second; ``best`` the
    project's method with the highest solve rate, ``time_ratios`` every method's mean time
    over the best's (peers such as ikpy included, ``peers.PEERS``)."""
    if not robot.rotation or robot.m != 6 or robot.planar:
        raise InputError(f"ik bench: robot {robot.name!r} has no 6-D pose task (the arms "
                         "panda, iiwa14, gen3, or a chain file with task: pose)")
    if not (isinstance(spec.poses, int) and 1 <= spec.poses <= 100_000):
        raise InputError(f"ik bench: `poses` must be an integer in 1 … 100000, got {spec.poses}")
    for label, value in (("tol", spec.tol), ("time limit", spec.time_limit)):
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"ik bench: {label} must be positive, got {value}")
    if not (isinstance(spec.iterations, int) and spec.iterations >= 1):
        raise InputError(f"ik bench: `iterations` must be a positive integer, got "
                         f"{spec.iterations}")
    if spec.clock not in CLOCKS:
        raise InputError(f"ik bench: clock must be one of {', '.join(CLOCKS)}, got "
                         f"{spec.clock!r}")
    clock = CLOCKS[spec.clock]
    methods = [_method(text) for text in spec.methods]
    if not methods:
        raise InputError("ik bench: name at least one method")
    solvers = {text: (make_peer(name, robot, spec.tol) if name in PEERS
                      else make_solver(name, robot, **opts), rr)
               for text, (name, opts, rr) in zip(spec.methods, methods, strict=True)}
    _, poses, random_q = targets(robot, spec.poses, spec.seed)
    out: dict = {"robot": robot.name, "unit": robot.unit, "poses": spec.poses, "seed": spec.seed,
                 "tol": spec.tol, "time_limit_ms": spec.time_limit * 1e3, "clock": spec.clock,
                 "iterations": spec.iterations, "methods": {}, "random_start": {}}
    for text, (solver, rr) in solvers.items():
        peer = hasattr(solver, "attempt")
        if not peer:
            solve(robot, solver, poses[0], robot.q_home.copy(), spec.tol, 0.0, 2)  # compile
        for start, key in zip(STARTS, ("methods", "random_start"), strict=True):
            attempts = []
            for k in range(spec.poses):
                q0 = robot.q_home.copy() if start == "home" else random_q[k].copy()
                if peer:  # one call; the iteration view = solved without the time limit
                    ok, seconds, _ = solver.attempt(poses[k], q0)
                    attempts.append(Attempt(ok, seconds, 0, 0))
                else:
                    rng = np.random.default_rng([spec.seed, k, 1]) if rr else None
                    attempts.append(solve(robot, solver, poses[k], q0, spec.tol,
                                          spec.time_limit, spec.iterations, rng, clock=clock))
                if progress is not None:
                    progress()
            out[key][text] = summarise(attempts, spec.time_limit, spec.iterations)
    home = out["methods"]
    best = max((m for m in home if m.partition(":")[0].removesuffix("+rr") not in PEERS),
               key=lambda m: (home[m]["solve_rate"], -home[m]["mean_ms"]), default=None)
    if best is not None:  # mean time per solve relative to the best of the project's methods
        out["best"] = best
        out["time_ratios"] = {m: row["mean_ms_uncapped"] / home[best]["mean_ms_uncapped"]
                              for m, row in home.items()}
    anchor = TRAC_IK_ANCHORS.get(robot.name)
    if anchor is not None:
        out["trac_ik"] = {"solve_rate": anchor[0], "mean_ms": anchor[1]}
    return out


# the cached kernels above inline these other modules' njit code (see fuzzyarm.infra.jitcache)
guard_module(__name__, [chain_pose_error, ik_cycle_chain, _step_chain, interp2, push_sign_flag])
