"""The report's standard experiment (SPEC §3.5) and its metrics.

The SM² tip moves from truss node N1 to node N2 (and back) along a straight Cartesian line with
constant orientation in 5 s or 10 s (trapezoidal speed profile, 1-s ramps), logged to 15 s.
The joint references come from the ``sm2`` kinematic model (minimum-norm resolved-rate
inverse kinematics along the path). Joints 1–3 are servoed by the controller under test.

Metrics per joint and direction, in degrees: steady-state error |e(15 s)|, dynamic error
∫|e| dt [deg·s], maximum error; plus hunting (limit cycle after the motion: amplitude [deg],
period [s]), control effort ∫|τ| dt [N·m·s], chattering (mean |Δτ| per control cycle
[N·m]) and torque ripple (:func:`torque_ripple` [N·m]).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from fuzzyarm.infra.errors import InputError
from fuzzyarm.plants.mujoco_arm import Q_N1, Q_N2

if TYPE_CHECKING:
    from fuzzyarm.friction.controllers import ControllerConfig
    from fuzzyarm.plants.joint import JointPlant
    from fuzzyarm.plants.mujoco_arm import MujocoArm

DIRECTIONS = ("N1->N2", "N2->N1")
#: end of the log [s] (steady-state error taken here) and the speed-profile ramp time [s]
T_END = 15.0
T_RAMP = 1.0


@dataclass(frozen=True)
class Reference:
    """Joint reference of one experiment run at the control rate.

    t [s] (N,); q [rad], v [rad/s], a [rad/s²] of shape (N, 7); x tip path [in, rad] (N, 6).
    """

    direction: str
    duration: float
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    x: np.ndarray


def _profile(t: np.ndarray, duration: float, ramp: float):
    """Path parameter s ∈ [0, 1] with trapezoidal speed: s, ṡ [1/s], s̈ [1/s²]."""
    ramp = min(ramp, duration / 2)
    vmax = 1.0 / (duration - ramp)
    acc = vmax / ramp
    tc = np.clip(t, 0.0, duration)
    s = np.where(tc < ramp, 0.5 * acc * tc**2,
                 np.where(tc < duration - ramp, 0.5 * acc * ramp**2 + vmax * (tc - ramp),
                          1.0 - 0.5 * acc * (duration - tc) ** 2))
    sd = np.where(tc < ramp, acc * tc, np.where(tc < duration - ramp, vmax,
                                                acc * (duration - tc)))
    sdd = np.where(tc < ramp, acc, np.where(tc < duration - ramp, 0.0, -acc))
    inside = (t >= 0) & (t <= duration)
    return s, np.where(inside, sd, 0.0), np.where(inside, sdd, 0.0)


@lru_cache(maxsize=4)
def _joint_path(direction: str, samples: int = 201):
    """Joint configurations along the Cartesian line (s grid), by Newton-refined resolved rate."""
    from fuzzyarm.kinematics import preset

    robot = preset("sm2")
    q1 = np.array(Q_N1, dtype=float)
    x1, x2 = robot.fk(q1), robot.fk(np.array(Q_N2, dtype=float))
    start = q1
    if direction == "N2->N1":  # start where the forward move ends (redundancy is path-dependent)
        start = _joint_path("N1->N2", samples)[1][-1]
        x1, x2 = x2, x1
    s = np.linspace(0.0, 1.0, samples)
    qs = np.empty((samples, robot.n))
    q = start.copy()
    for i, si in enumerate(s):
        target = x1 + si * (x2 - x1)
        for _ in range(20):
            x, jac = robot.fk_jacobian(q)
            dx = target - x
            if np.max(np.abs(dx)) < 1e-10:
                break
            q = q + np.linalg.lstsq(jac, dx, rcond=None)[0]
        else:
            raise InputError(f"experiment path {direction}: IK did not converge at s={si:.3f}")
        qs[i] = q
    return s, qs, x1, x2


@lru_cache(maxsize=16)
def reference(direction: str, duration: float, rate: float = 500.0,
              t_end: float = T_END) -> Reference:
    """Reference of one run (cached): samples at ``rate`` Hz from 0 to ``t_end`` s."""
    from scipy.interpolate import CubicSpline

    if direction not in DIRECTIONS:
        raise InputError(f"direction {direction!r}; valid: {', '.join(DIRECTIONS)}")
    if not (0 < duration < t_end):
        raise InputError(f"duration must be in (0, {t_end}) s, got {duration}")
    s_grid, qs, x1, x2 = _joint_path(direction)
    spline = CubicSpline(s_grid, qs, axis=0)
    t = np.arange(round(t_end * rate) + 1) / rate
    s, sd, sdd = _profile(t, duration, T_RAMP)
    dq, ddq = spline(s, 1), spline(s, 2)
    q = spline(s)
    v = dq * sd[:, None]
    a = ddq * sd[:, None] ** 2 + dq * sdd[:, None]
    x = x1 + s[:, None] * (x2 - x1)
    return Reference(direction, float(duration), t, q, v, a, x)


def peak_speeds(duration: float = 5.0) -> np.ndarray:
    """Peak |v_ref| of each joint over both directions [rad/s] (FLC velocity normalisation)."""
    return np.max([np.max(np.abs(reference(d, duration).v), axis=0) for d in DIRECTIONS],
                  axis=0)


@njit(cache=True)
def _slips(e, t, t_from, threshold, still, min_rest):
    """Rest positions and times of e(t) after ``t_from`` (see :func:`hunting`): a rest starts
    once e stays within ``still`` of a value for ``min_rest`` seconds; returns (times [s],
    positions [rad]) of every rest, the first one included."""
    times, values = [], []
    anchor, since, resting = e[0], t[0], False
    for k in range(e.shape[0]):
        if t[k] < t_from:
            anchor, since = e[k], t[k]
            continue
        if abs(e[k] - anchor) > (threshold if resting else still):
            anchor, since, resting = e[k], t[k], False  # moving (a slip, or still settling)
        elif not resting and t[k] - since >= min_rest:
            resting = True
            times.append(since)
            values.append(anchor)
    return np.array(times), np.array(values)


def oscillation(t: np.ndarray, e: np.ndarray, t_from: float, threshold: float) -> dict:
    """A sustained oscillation of e(t) [rad] after ``t_from`` [s]: at least 4 crossings of the
    window mean with excursions beyond ``threshold`` [rad] on both sides (hysteresis).
    Returns found (bool), amplitude [rad] (half the peak-to-peak), period [s] (NaN if none)."""
    w = t >= t_from
    tw, ew = t[w], e[w] - np.mean(e[w]) if np.any(w) else e[w]
    crossings, side = [], 0
    for ti, ei in zip(tw, ew, strict=True):
        new = 1 if ei > threshold else (-1 if ei < -threshold else side)
        if side != 0 and new != side:
            crossings.append(ti)
        side = new
    amplitude = 0.5 * float(np.ptp(ew)) if len(ew) else 0.0
    if len(crossings) >= 4:
        return {"found": True, "amplitude": amplitude,
                "period": float(2 * np.mean(np.diff(crossings)))}
    return {"found": False, "amplitude": amplitude, "period": float("nan")}


def hunting(t: np.ndarray, e: np.ndarray, t_from: float, threshold: float,
            min_rest: float = 0.2) -> dict:
    """Detect hunting (a limit cycle at rest) in e(t) [rad] after the motion ends at
    ``t_from`` [s], over the whole hold, in either of two forms:

    - stick–slip: the joint rests (e within ``threshold``/4 of a value for ``min_rest`` s),
      slips (moves more than ``threshold`` — the friction's presliding range — away from that
      rest), rests again, …: at least two slips after the first rest, the last two in opposite
      directions (the integrator winding up on either side of the target); the period is
      twice the mean time between slips, the amplitude half the spread of the later rests;
    - a smooth oscillation (:func:`oscillation`) from 2 s after the motion on.

    Returns hunting (bool), amplitude [rad], period [s] (NaN without hunting) and slips (the
    number of slips after the first rest).
    """
    times, rests = _slips(np.ascontiguousarray(e, dtype=float), np.ascontiguousarray(t, float),
                          float(t_from), float(threshold), 0.25 * float(threshold),
                          float(min_rest))
    steps = np.diff(rests)
    slips = len(steps)
    if slips >= 2 and steps[-1] * steps[-2] < 0.0:
        return {"hunting": True, "amplitude": 0.5 * float(np.ptp(rests[1:])),
                "period": float(2.0 * np.mean(np.diff(times))), "slips": slips}
    smooth = oscillation(t, e, t_from + 2.0, 0.5 * threshold)
    return {"hunting": smooth["found"], "amplitude": smooth["amplitude"],
            "period": smooth["period"], "slips": slips}


def torque_ripple(t: np.ndarray, tau: np.ndarray, smooth: float = 0.2,
                  span: float = 1.0) -> float:
    """Largest rms over any ``span``-second window of the torque's fast part [N·m].

    Fast part = τ minus its centred moving average over ``smooth`` seconds (which passes
    content below ≈ 2 Hz and nulls 5 Hz): torque reversals at the SM² booms' modes and
    above (chattering, relay limit cycles, amplified sensor noise) all land here.
    """
    tau = np.asarray(tau, dtype=float)
    if len(tau) < 2:
        return 0.0
    dt = float(t[1] - t[0])
    w = max(1, round(smooth / dt)) | 1  # odd, centred
    padded = np.pad(tau, w // 2, mode="edge")
    avg = np.convolve(padded, np.ones(w) / w, mode="valid")
    sq = (tau - avg) ** 2
    n = min(len(sq), max(1, round(span / dt)))
    csum = np.concatenate([[0.0], np.cumsum(sq)])
    return float(np.sqrt(np.max(csum[n:] - csum[:-n]) / n))


def joint_metrics(t: np.ndarray, e: np.ndarray, tau: np.ndarray, duration: float,
                  threshold: float = 2e-4) -> dict:
    """Metrics of one joint's run: e [rad], tau [N·m] sampled at t [s]. Output in degrees.

    The report's protocol ends at ``T_END`` = 15 s, also when the log holds longer: the
    steady-state error is |e| there, the steady rms over the 2 s before it, the dynamic
    error, max error, effort and chattering up to it. The feasibility checks see the whole
    hold: hunting (:func:`hunting`, ``threshold`` = the presliding range [rad]) after the
    motion, and the torque ripple."""
    dt = float(t[1] - t[0])
    ae = np.abs(e)
    hunt = hunting(t, e, duration, threshold)
    end = min(round(T_END / dt), len(e) - 1)
    protocol = slice(0, end + 1)
    tail = (t >= t[end] - 2.0) & (t <= t[end])
    return {
        "steady_state_error_deg": float(np.degrees(ae[end])),
        "steady_rms_deg": float(np.degrees(np.sqrt(np.mean(e[tail] ** 2)))),
        "dynamic_error": float(np.degrees(np.trapezoid(ae[protocol], t[protocol]))),
        "max_error_deg": float(np.degrees(ae[protocol].max())),
        "hunting": bool(hunt["hunting"]),
        "hunting_amplitude_deg": float(np.degrees(hunt["amplitude"])),
        "hunting_period_s": hunt["period"],
        "slips": hunt["slips"],
        "effort": float(np.sum(np.abs(tau[protocol])) * dt),
        "chattering": float(np.mean(np.abs(np.diff(tau[protocol])))),
        "torque_ripple": torque_ripple(t, tau),
    }


def initial_memory(ref: Reference, joint: int) -> float:
    """GC direction memory at the start: the previous move went the other way."""
    return float(-np.sign(ref.q[-1, joint] - ref.q[0, joint]))


def presliding(plant: JointPlant, joint: int) -> float:
    """The joint's presliding range Fs/σ0 [rad] (the slip threshold of :func:`hunting`)."""
    p = plant.friction.params
    return float(p.fs[joint] / p.sigma0[joint]) if p.sigma0[joint] > 0 else 2e-4


def checked_hold(hold: float) -> float:
    """A run's end time [s], checked: from the protocol's 15 s up to an hour."""
    if not (isinstance(hold, (int, float)) and math.isfinite(hold) and T_END <= hold <= 3600.0):
        raise InputError(f"hold must be {T_END:g} … 3600 s, got {hold!r}")
    return float(hold)


def run_joint(plant: JointPlant, joint: int, config: ControllerConfig, direction: str,
              duration: float, keep_log: bool = False, hold: float = T_END,
              law=None) -> dict:
    """One joint (0-based) of one run on the joint plant: a :func:`joint_metrics` row plus
    joint (1-based), direction and duration; ``keep_log`` adds arrays t, e [rad], tau [N·m].
    ``hold`` [s]: the log's end (≥ 15 s; longer holds let slow hunting show). The error is the
    sensed side's (``plant.sensor``). ``law``: another control law (see
    :func:`~fuzzyarm.plants.joint.simulate_joint`)."""
    from fuzzyarm.friction.controllers import JointController
    from fuzzyarm.plants.joint import simulate_joint

    ref = reference(direction, duration, plant.control_rate, t_end=checked_hold(hold))
    log = simulate_joint(plant, joint, JointController(config), ref.q[:, joint],
                         ref.v[:, joint], ref.a[:, joint], hyst0=initial_memory(ref, joint),
                         law=law)
    q = log["q_link"] if plant.sensed_index == 4 else log["q"]
    return metrics_row(ref, joint, q, log["tau"], keep_log, presliding(plant, joint))


def metrics_row(ref: Reference, joint: int, q: np.ndarray, tau: np.ndarray,
                keep_log: bool = False, threshold: float = 2e-4) -> dict:
    """The row of joint ``joint`` (0-based) that followed ``ref`` with positions q [rad] and
    torques tau [N·m] (one per control cycle), on either plant: see :func:`run_joint`;
    ``threshold`` [rad]: the slip threshold of the hunting test."""
    e = ref.q[:, joint] - q
    row = {"joint": joint + 1, "direction": ref.direction, "duration": ref.duration,
           **joint_metrics(ref.t, e, tau, ref.duration, threshold)}
    if keep_log:
        row.update(t=ref.t, e=e, tau=tau)
    return row


def run_direction(plant: JointPlant, configs: Sequence[ControllerConfig], direction: str,
                  duration: float, keep_log: bool = False, hold: float = T_END) -> list[dict]:
    """One direction on the joint plant, ``configs[j]`` the ControllerConfig of joint j."""
    return [run_joint(plant, j, c, direction, duration, keep_log, hold)
            for j, c in enumerate(configs)]


def run_arm_direction(arm: MujocoArm, configs: Sequence[ControllerConfig], direction: str,
                      duration: float, keep_log: bool = False,
                      hold: float = T_END) -> list[dict]:
    """One direction on the MuJoCo arm (rows as :func:`run_direction`); ``hold`` [s]: the
    run's end (≥ 15 s)."""
    from fuzzyarm.friction.controllers import JointController

    ref = reference(direction, duration, arm.config.joint.control_rate,
                    t_end=checked_hold(hold))
    controllers = [JointController(c) for c in configs]
    hyst0 = -np.sign(np.diff(ref.x[[0, -1], :3], axis=0)[0])
    log = arm.run(controllers, ref.q, ref.v, ref.a, hyst0=hyst0)
    return [metrics_row(ref, j, log["q"][:, j], log["tau"][:, j], keep_log,
                        presliding(arm.config.joint, j)) for j in range(3)]


def run_experiment(plant: JointPlant, configs: Sequence[ControllerConfig], duration: float,
                   keep_log: bool = False, hold: float = T_END) -> list[dict]:
    """Both directions of the standard experiment: rows of :func:`run_direction`."""
    return [row for d in DIRECTIONS for row in run_direction(plant, configs, d, duration,
                                                             keep_log, hold)]


#: the numeric metrics of :func:`joint_metrics` that :func:`average_directions` averages
AVERAGED = ("steady_state_error_deg", "steady_rms_deg", "dynamic_error", "max_error_deg",
            "hunting_amplitude_deg", "slips", "effort", "chattering", "torque_ripple",
            "rest_stiffness", "stiffness_ratio")


def average_directions(rows: list[dict]) -> list[dict]:
    """Per joint: the mean over both directions of every numeric metric (hunting: any).
    Metrics that the rows do not all carry are left out."""
    out = []
    for joint in sorted({r["joint"] for r in rows}):
        mine = [r for r in rows if r["joint"] == joint]
        avg = {"joint": joint}
        for key in AVERAGED:
            if all(key in r for r in mine):
                avg[key] = float(np.mean([r[key] for r in mine]))
        avg["hunting"] = any(r["hunting"] for r in mine)
        out.append(avg)
    return out
