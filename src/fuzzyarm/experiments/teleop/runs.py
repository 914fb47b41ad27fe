"""The teleoperation study's sessions (SPEC §6.3–6.5), each in simulated time
(deterministic; the bird emulator's seed 0) except the real-time rate search.

The operator is the emulated bird following scripted moves (:data:`~.data.MOVE_TIME` s
each, then :data:`~.data.REST_TIME` s still), with its noise, 20-Hz rate, jitter, drops and
30-ms latency. "Dynamic arm" is the MuJoCo SM² (flexible booms, LuGre friction, GC residual,
fuzzy-e servos at 500 Hz); "kinematic arm" executes setpoints ideally. Parts (each returns
tidy rows; inches, radians, seconds):

- ``planar``: the 3-link vertical-plane mode (``sm2-planar3``) at 30 Hz (§6.3);
- ``spatial``: the 7-DOF arm in 6-D at 15 Hz, Examples 1 and 2 (§6.4), also at 40 Hz
  (per-axis errors for the x-against-y-and-z claim, §6.5);
- ``stretched``: FIKM against pinv and DLS on a noisy stream to 99 % of the reach (§6.5);
- ``full_stretch``: boom vibration when the target is at or beyond the reach (§6.5);
- ``rates``: smoothness of the dynamic arm against the loop rate (§6.5);
- ``realtime``: the highest loop rate this machine sustains in real time.
"""

from __future__ import annotations

import contextvars
import math

import numpy as np

from fuzzyarm.experiments.teleop.data import (
    MAX_ERROR_SHARE,
    MOVE_TIME,
    ORIENTATION_TOL,
    PLANAR_MOVES,
    RATE_VARIANTS,
    RATES,
    REALTIME_RATES,
    RESAMPLE,
    REST_TIME,
    REST_TOL,
    SEEDED_STREAMS,
    SEEDED_STREAMS_QUICK,
    SETTLE_LIMIT,
    SPATIAL_EXAMPLES,
    STRETCH_FRACTIONS,
    STRETCH_NEAR,
)
from fuzzyarm.plants.arms import have_mujoco


def _session(config, duration: float):
    """``run_session``, but an interrupted session (Ctrl-C, SIGTERM) interrupts the study:
    the loop ends a session cleanly on KeyboardInterrupt, and a study cannot use half of one."""
    from fuzzyarm.teleop import run_session

    log = run_session(config, duration)
    if log.meta.get("interrupted"):
        raise KeyboardInterrupt
    return log


def script(robot_name: str, moves, start_rest: float = 1.0):
    """Bird waypoints for ``moves`` from the robot's home tip pose, the move windows
    [(t_start, t_stop, position length [in])] and the session duration [s]."""
    from fuzzyarm.kinematics import preset
    from fuzzyarm.teleop import TaskMap

    robot = preset(robot_name)
    tm = TaskMap(robot)
    pose = tm.pose(robot.fk(robot.q_home))
    points, windows, t = [(0.0, *pose)], [], start_rest
    for move in moves:
        move = np.asarray(move, dtype=float)
        points.append((t, *pose))
        pose = pose + move
        windows.append((t, t + MOVE_TIME, float(np.linalg.norm(move[:3]))))
        t += MOVE_TIME
        points.append((t, *pose))
        t += REST_TIME
    return tuple(points), windows, t


#: FIKM parameters of the running task's sessions (set by :func:`study_task`)
FIKM_PARAMS: contextvars.ContextVar[dict | None] = contextvars.ContextVar("fikm_params",
                                                                          default=None)


def session(robot: str, moves=None, waypoints=None, duration=None, **config):
    """Run one simulated session on a scripted bird; returns (log, windows). FIKM sessions
    take the task's FIKM parameters (:data:`FIKM_PARAMS`) under their own options."""
    from dataclasses import replace

    from fuzzyarm.teleop import BirdConfig, SessionConfig

    windows = []
    if moves is not None:
        waypoints, windows, duration = script(robot, moves)
    bird = replace(config.pop("bird", BirdConfig()), waypoints=waypoints)
    cfg = SessionConfig(robot=robot, bird=bird, **{"ik_rate": None, **config})  # one IK
    # step per cycle: the report's configuration, unless the study's run says otherwise
    if cfg.method != "fikm":
        cfg = cfg.with_(scheme=None)
    elif FIKM_PARAMS.get():
        cfg = cfg.with_(solver_options={**FIKM_PARAMS.get(), **cfg.solver_options})
    return _session(cfg, duration), windows


def _orientation_error(log) -> np.ndarray | None:
    names = [a for a in ("alpha", "beta", "gamma") if f"target_{a}" in log.columns]
    if not names:
        return None
    return np.max([np.abs(log.column(f"target_{a}") - log.column(f"tip_{a}"))
                   for a in names], axis=0)


def tracking(log, windows, arm: str) -> dict:
    """The 'works' criteria of a scripted session (see the module docstring)."""
    t, err = log.column("t"), log.column("error")
    ori = _orientation_error(log)
    tol = REST_TOL[arm]
    settle, rest = [], []
    for k, (_, stop, _) in enumerate(windows):
        end = windows[k + 1][0] if k + 1 < len(windows) else t[-1] + 1e-9
        inside = (t >= stop) & (t < end)
        rest.append(float(err[inside][-1]))
        bad = err[inside] > tol
        if ori is not None:
            bad |= ori[inside] > ORIENTATION_TOL
        if bad[-1]:
            settle.append(None)
        else:
            last_bad = np.flatnonzero(bad)
            first_ok = t[inside][last_bad[-1] + 1] if len(last_bad) else t[inside][0]
            settle.append(float(first_ok - stop))
    largest = max(w[2] for w in windows)
    max_error = float(np.nanmax(err))
    share = max_error / largest if largest > 0 else math.inf
    worst = None if any(s is None for s in settle) else max(settle)
    summary = log.summary()
    return {"max_error": max_error, "rms_error": summary["rms_error"],
            "largest_move": largest, "max_error_share": share,
            "worst_settle": worst, "worst_rest_error": max(rest),
            "settled": sum(s is not None for s in settle),
            "moves": len(settle),
            "works": share <= MAX_ERROR_SHARE and worst is not None and worst <= SETTLE_LIMIT,
            "compute_us_p99": summary["compute_us_p99"]}


def _arms() -> tuple[str, ...]:
    return ("kinematic", "mujoco") if have_mujoco() else ("kinematic",)


# ---- the parts: each evaluates one session into {"row": ..., "log"/"trace": ...} --------------
def planar(arm: str, method: str) -> dict:
    """3-link teleoperation at 30 Hz (Example 1) with ``method`` on ``arm``."""
    log, windows = session("sm2-planar3", PLANAR_MOVES, method=method, rate=30.0, arm=arm)
    return {"row": {"robot": "sm2-planar3", "example": 1, "rate": 30.0, "arm": arm,
                    "method": method, **tracking(log, windows, arm)},
            "log": log if method == "fikm" else None}


def spatial(example: int, arm: str, method: str, rate: float) -> dict:
    """7-DOF teleoperation in 6-D, Example ``example``."""
    log, windows = session("sm2", SPATIAL_EXAMPLES[example], method=method, rate=rate,
                           arm=arm)
    return {"row": {"robot": "sm2", "example": example, "rate": rate, "arm": arm,
                    "method": method, **tracking(log, windows, arm), **axis_errors(log)},
            "log": log if method == "fikm" and rate == 15.0 else None}


def axis_errors(log) -> dict:
    """RMS tracking error per Cartesian axis [in] (keys rms_x, rms_y, rms_z)."""
    out = {}
    for axis in "xyz":
        e = log.column(f"target_{axis}") - log.column(f"tip_{axis}")
        out[f"rms_{axis}"] = float(np.sqrt(np.nanmean(e**2)))
    return out


def _joints(log) -> np.ndarray:
    names = [c for c in log.columns if c[0] == "q" and c[1:].isdigit()]
    return np.vstack([log.meta["q0"], np.column_stack([log.column(c) for c in names])])


def smoothness(log) -> dict:
    """Peak commanded joint speed [rad/s], rms commanded joint jerk [rad/s³] and the cycles at
    a speed or position limit."""
    rate = log.meta["rate"]
    q = _joints(log)
    speed = np.abs(np.diff(q, axis=0)).max(axis=1) * rate
    jerk = np.diff(q, 3, axis=0) * rate**3
    return {"peak_joint_speed": float(speed.max()),
            "rms_joint_jerk": float(np.sqrt(np.mean(jerk**2))),
            "limit_hits": int(log.column("limit").sum())}


def _stretch_waypoints(fraction: float, hold: float = 6.0):
    """Out from the home tip to ``fraction`` of the reach along the home direction, a hold,
    back (robot-frame bird waypoints for sm2-planar3), the duration and the hold window."""
    from fuzzyarm.kinematics import preset
    from fuzzyarm.teleop import TaskMap

    robot = preset("sm2-planar3")
    tm = TaskMap(robot)
    home = tm.pose(robot.fk(robot.q_home))
    d = np.array([home[0], home[2]]) / math.hypot(home[0], home[2])
    out = home.copy()
    out[[0, 2]] = fraction * tm.outer * d
    t_out, t_back = 1.0 + 4.0, 1.0 + 4.0 + hold
    points = ((0.0, *home), (1.0, *home), (t_out, *out), (t_back, *out),
              (t_back + 4.0, *home))
    return points, t_back + 6.0, (t_out + 2.0, t_back)


def stretched(method: str) -> dict:
    """``method`` on the noisy stream to 99 % of the reach (kinematic arm, 30 Hz): the row and
    the largest commanded joint speed over time."""
    from fuzzyarm.teleop import BIRD_PRESETS

    points, duration, _ = _stretch_waypoints(STRETCH_NEAR)
    log, _ = session("sm2-planar3", waypoints=points, duration=duration, method=method,
                     rate=30.0, bird=BIRD_PRESETS["noisy"])
    summary = log.summary()
    q = _joints(log)
    return {"row": {"method": method, "reach_fraction": STRETCH_NEAR, **smoothness(log),
                    "rms_error": summary["rms_error"], "max_error": summary["max_error"]},
            "trace": (log.column("t"),
                      np.abs(np.diff(q, axis=0)).max(axis=1) * log.meta["rate"])}


def deflection(log) -> np.ndarray:
    """Boom deflection at the tip [in] per cycle: true tip − kinematic tip of the measured
    joint angles (in the arm's plane)."""
    from fuzzyarm.kinematics import preset

    robot = preset(log.meta["robot"])
    names = [c for c in log.columns if c.startswith("qm")]
    qm = np.column_stack([log.column(c) for c in names])
    rows = [c for c in log.columns if c.startswith("tip_")][:len(robot.position_rows)]
    tip = np.column_stack([log.column(c) for c in rows])
    kin = np.array([robot.fk(q)[list(robot.position_rows)] for q in qm])
    return np.linalg.norm(tip - kin, axis=1)


def full_stretch(fraction: float) -> dict:
    """Boom vibration for a target at ``fraction`` of the reach, FIKM scheme 3 at 30 Hz on the
    flexible dynamic arm: rms deflection about its mean in the hold, peak-to-peak deflection
    in the 4 s of the way back; and the deflection trace."""
    points, duration, (h0, h1) = _stretch_waypoints(fraction)
    log, _ = session("sm2-planar3", waypoints=points, duration=duration, method="fikm",
                     rate=30.0, arm="mujoco")
    t = log.column("t")
    d = deflection(log)
    hold = (t >= h0) & (t < h1)
    back = (t >= h1) & (t < h1 + 4.0)
    q = _joints(log)[1:]
    tip = np.column_stack([log.column("tip_X"), log.column("tip_Y")])[hold]
    return {"row": {"reach_fraction": fraction, "deflection_rms": float(np.std(d[hold])),
                    "return_deflection_ptp": float(np.ptp(d[back])),
                    "tip_speed_rms": float(np.sqrt(np.mean(np.sum(np.diff(tip, axis=0) ** 2,
                                                                  axis=1)))
                                           * log.meta["rate"]),
                    "joint_ptp": float(np.ptp(q[hold], axis=0).max()),
                    "oscillation_share": float(np.nanmean(log.column("oscillating")[hold])),
                    "final_error": log.summary()["final_error"]},
            "trace": (t, d - np.mean(d[hold]))}


def roughness(log) -> float:
    """RMS acceleration [in/s²] of the true tip resampled at ``RESAMPLE`` Hz."""
    t = log.column("t")
    names = [c for c in log.columns if c.startswith("tip_")][:2 if "tip_X" in log.columns
                                                                else 3]
    grid = np.arange(t[0], t[-1], 1.0 / RESAMPLE)
    tip = np.column_stack([np.interp(grid, t, log.column(c)) for c in names])
    acc = np.diff(tip, 2, axis=0) * RESAMPLE**2
    return float(np.sqrt(np.mean(np.sum(acc**2, axis=1))))


def rates(variant: str, rate: float) -> dict:
    """Dynamic arm, 3-link example, FIKM scheme 3 at ``rate``: commanded feedback (default),
    measured feedback (the controller sees the lagging robot), or commanded with the dx
    filter's time constant held at its 15-Hz value (ablation of the per-cycle filter)."""
    feedback, per_second = RATE_VARIANTS[variant]
    options = {"c_dx": 1.0 - (1.0 - 0.4) ** (15.0 / rate)} if per_second else {}
    log, _ = session("sm2-planar3", PLANAR_MOVES, method="fikm", rate=rate, arm="mujoco",
                     feedback=feedback, solver_options=options)
    summary = log.summary()
    return {"row": {"variant": variant, "rate": rate, "tip_accel_rms": roughness(log),
                    "rms_error": summary["rms_error"],
                    "peak_joint_speed": smoothness(log)["peak_joint_speed"]}}


def seeded(seed: int, rate: float, ik_rate: float | None) -> dict:
    """FIKM scheme 3 on the kinematic arm following seeded brisk 6-D stream ``seed``
    (:mod:`.streams`) at ``rate`` [Hz]; ``ik_rate`` None: one IK step per cycle (the report's
    configuration), else a default session's IK steps per second. The 'works' criteria and
    the issue's tracking figures (``meets``)."""
    from fuzzyarm.experiments.teleop.streams import MAX_SHARE, REST_ERROR, brisk_moves

    log, windows = session("sm2", brisk_moves(seed), method="fikm", rate=rate,
                           arm="kinematic", ik_rate=ik_rate)
    row = tracking(log, windows, "kinematic")
    row["meets"] = bool(row["max_error_share"] <= MAX_SHARE
                        and row["worst_rest_error"] <= REST_ERROR)
    return {"row": {"robot": "sm2", "stream": seed, "rate": rate,
                    "ik_steps": log.meta.get("ik_substeps", 1), **row}}


PARTS = {"planar": planar, "spatial": spatial, "stretched": stretched,
         "full_stretch": full_stretch, "rates": rates, "seeded": seeded}


def study_task(part: str, params: dict, fikm_params: dict | None = None) -> dict:
    """One session of the study (a task for the executor); ``fikm_params``: FIKM parameters
    for its FIKM sessions."""
    token = FIKM_PARAMS.set(dict(fikm_params or {}))
    try:
        return PARTS[part](**params)
    finally:
        FIKM_PARAMS.reset(token)


def plan(quick: bool = False) -> list[tuple[str, dict]]:
    """Every simulated session of the study as (part, parameters)."""
    from fuzzyarm.teleop.session import RECOMMENDED_IK_RATE

    tasks = [("planar", {"arm": arm, "method": method}) for arm in _arms()
             for method in (("fikm",) if quick else ("fikm", "dls"))]
    runs = [("fikm", 15.0)] if quick else [("fikm", 15.0), ("dls", 15.0), ("fikm", 40.0)]
    tasks += [("spatial", {"example": example, "arm": arm, "method": m, "rate": r})
              for example in ((1,) if quick else (1, 2)) for arm in _arms()
              for m, r in runs]
    tasks += [("seeded", {"seed": seed, "rate": rate, "ik_rate": ik_rate})
              for seed in range(SEEDED_STREAMS_QUICK if quick else SEEDED_STREAMS)
              for rate, ik_rate in ((15.0, None), (40.0, RECOMMENDED_IK_RATE))]
    tasks += [("stretched", {"method": m})
              for m in (("fikm", "pinv") if quick else ("fikm", "pinv", "dls"))]
    if have_mujoco():
        tasks += [("full_stretch", {"fraction": f})
                  for f in ((0.90, 1.00) if quick else STRETCH_FRACTIONS)]
        tasks += [("rates", {"variant": v, "rate": r})
                  for v in (("commanded",) if quick else RATE_VARIANTS)
                  for r in ((15.0, 60.0, 240.0) if quick else RATES)]
    return tasks


def warm_up() -> None:
    """Compile (or load) the kernels of every session kind here, so workers find the cache."""
    from fuzzyarm.teleop import SessionConfig

    for arm in _arms():
        for method in ("fikm", "dls", "pinv"):
            _session(SessionConfig(robot="sm2-planar3", method=method,
                                      scheme=3 if method == "fikm" else None, arm=arm,
                                      ik_rate=None), 0.2)


def realtime(quick: bool = False, seconds: float | None = None,
             fikm_params: dict | None = None) -> list[dict]:
    """Real-time sessions (wall clock) of the 7-DOF FIKM loop on the kinematic arm at rising
    rates; missed deadlines, compute and jitter per rate."""
    from fuzzyarm.teleop import SessionConfig

    seconds = (1.0 if quick else 2.0) if seconds is None else seconds
    rows = []
    for rate in (40.0, 1000.0) if quick else REALTIME_RATES:
        log = _session(SessionConfig(robot="sm2", rate=rate, realtime=True, ik_rate=None,
                                        solver_options=dict(fikm_params or {})), seconds)
        s = log.summary()
        rows.append({"rate": rate, "seconds": seconds, "cycles": s["cycles"],
                     "missed_deadlines": s["missed_deadlines"],
                     "compute_us_p50": s["compute_us_p50"],
                     "compute_us_p99": s["compute_us_p99"],
                     "jitter_us_p99": s["jitter_us_p99"], "rate_hz": s["rate_hz"]})
    return rows
