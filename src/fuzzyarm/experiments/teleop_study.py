"""The report's teleoperation observations (SPEC §6.3–6.5), re-run on the simulated SM².

Every run is a teleoperation session in simulated time (deterministic; the bird emulator's
seed 0) except the real-time rate search. The operator is the emulated bird following
scripted moves (``MOVE_TIME`` s each, then ``REST_TIME`` s still), with its noise, 20-Hz
rate, jitter, drops and 30-ms latency. "Dynamic arm" is the MuJoCo SM² (flexible booms,
LuGre friction, GC residual, fuzzy-e servos at 500 Hz); "kinematic arm" executes setpoints
ideally. Parts (each returns tidy rows; inches, radians, seconds):

- ``planar``: the 3-link vertical-plane mode (``sm2-planar3``) at 30 Hz (§6.3);
- ``spatial``: the 7-DOF arm in 6-D at 15 Hz, Examples 1 and 2 (§6.4), also at 40 Hz;
- ``axes``: per-axis tracking on the dynamic arm (x against y and z, §6.5);
- ``stretched``: FIKM against pinv and DLS on a noisy stream to 99 % of the reach (§6.5);
- ``full_stretch``: boom vibration when the target is at or beyond the reach (§6.5);
- ``rates``: smoothness of the dynamic arm against the loop rate (§6.5);
- ``realtime``: the highest loop rate this machine sustains in real time.

"Works" (the report's "satisfactory") is judged by two operator-level criteria fixed here:
the largest position error stays within ``MAX_ERROR_SHARE`` of the largest move, and after
every move the tip settles (position within ``REST_TOL``, orientation within
``ORIENTATION_TOL`` for 6-D) within ``SETTLE_LIMIT`` s of the target stopping. Both must
hold on the kinematic arm (the loop and the IK); on the dynamic arm the FIKM must follow
(the first criterion), since its rest error is the arm's own (DLS shows the same).
"""

from __future__ import annotations

import contextvars
import csv
import io
import math
from pathlib import Path

import numpy as np

from fuzzyarm.teleop.arms import have_mujoco

MOVE_TIME, REST_TIME = 3.0, 2.0
"""s per scripted move and per rest after it."""
PLANAR_MOVES = ((10.0, 0, 0, 0, 0), (0, 0, 15.0, 0, 0), (-20.0, 0, 0, 0, 0), (0, 0, -15.0, 0, 0))
"""3-link example: moves (dx, dy, dz [in], dα, dγ [rad]) of the operator; x is radial."""
SPATIAL_EXAMPLES = {
    1: ((10.0, 0, 0, 0, 0), (0, 10.0, 0, 0, 0), (0, 0, 10.0, 0, 0), (-10.0, -10.0, -10.0, 0, 0)),
    2: ((6.0, 6.0, 0, 0.3, 0), (0, 0, -8.0, 0, 0.4), (-6.0, -6.0, 8.0, -0.3, -0.4)),
}
"""7-DOF Examples 1 (position along x, y, z, then back) and 2 (position with α and γ)."""
REST_TOL = {"kinematic": 0.1, "mujoco": 0.5}
"""in: settled position error (kinematic: 5× the bird's noise; dynamic: the servos' static
error against friction and the GC residual is up to about 0.3 in)."""
ORIENTATION_TOL = 0.01
"""rad: settled orientation error (6-D)."""
MAX_ERROR_SHARE = 0.25
SETTLE_LIMIT = 1.0
"""s after the target stops."""
STRETCH_NEAR = 0.99
"""Reach fraction of the 'close to stretched-out' stream."""
STRETCH_FRACTIONS = (0.90, 0.97, 1.00, 1.05)
RATES = (15.0, 30.0, 60.0, 120.0, 240.0)
REALTIME_RATES = (40.0, 250.0, 1000.0, 2000.0, 4000.0)
RESAMPLE = 100.0
"""Hz: the tip is resampled at this rate before differentiating (rate-independent roughness)."""


#: why a claim may not reproduce: (regex on the claim, what it depends on); read by the
#: reproduction report (:mod:`fuzzyarm.experiments.reproduce`)
CLAIM_REASONS = (
    (r"^7-DOF teleoperation", "The FIKM's 6-row EQ 3-22 weighting has a small per-cycle gain "
     "under the reconstruction (λ_min 0.04–0.13): at 15 Hz it lags a moving operator "
     "(docs/teleop.md)."),
    (r"^x-direction", "x is the FIKM's slow direction on the SM²; the simulated arm's own "
     "share of the error is nearly equal in x, y and z (docs/teleop.md)."),
    (r"^Stretching", "Depends on the servo gains (the friction study's tuning under the "
     "rest-stiffness cap) and the boom stiffness, which the report does not give."),
    (r".", "Depends on the simulated arm and the reconstructed FIKM parameters."),
)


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
    cfg = SessionConfig(robot=robot, bird=bird, **config)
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


RATE_VARIANTS = {"commanded": ("commanded", False), "measured": ("measured", False),
                 "commanded, filter per second": ("commanded", True)}
"""Feedback of the rate runs, and whether the dx filter keeps its 15-Hz time constant."""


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


PARTS = {"planar": planar, "spatial": spatial, "stretched": stretched,
         "full_stretch": full_stretch, "rates": rates}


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
    tasks = [("planar", {"arm": arm, "method": method}) for arm in _arms()
             for method in (("fikm",) if quick else ("fikm", "dls"))]
    runs = [("fikm", 15.0)] if quick else [("fikm", 15.0), ("dls", 15.0), ("fikm", 40.0)]
    tasks += [("spatial", {"example": example, "arm": arm, "method": m, "rate": r})
              for example in ((1,) if quick else (1, 2)) for arm in _arms()
              for m, r in runs]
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
                                      scheme=3 if method == "fikm" else None, arm=arm),
                        0.2)


def realtime(quick: bool = False, seconds: float | None = None,
             fikm_params: dict | None = None) -> list[dict]:
    """Real-time sessions (wall clock) of the 7-DOF FIKM loop on the kinematic arm at rising
    rates; missed deadlines, compute and jitter per rate."""
    from fuzzyarm.teleop import SessionConfig

    seconds = (1.0 if quick else 2.0) if seconds is None else seconds
    rows = []
    for rate in (40.0, 1000.0) if quick else REALTIME_RATES:
        log = _session(SessionConfig(robot="sm2", rate=rate, realtime=True,
                                        solver_options=dict(fikm_params or {})), seconds)
        s = log.summary()
        rows.append({"rate": rate, "seconds": seconds, "cycles": s["cycles"],
                     "missed_deadlines": s["missed_deadlines"],
                     "compute_us_p50": s["compute_us_p50"],
                     "compute_us_p99": s["compute_us_p99"],
                     "jitter_us_p99": s["jitter_us_p99"], "rate_hz": s["rate_hz"]})
    return rows


# ---- verdicts ---------------------------------------------------------------------------------
def _verdict(claim: str, ok: bool | None, detail: str) -> dict:
    return {"claim": claim, "reproduced": bool(ok), "detail": detail}


def _works_detail(row: dict) -> str:
    settle = "never" if row["worst_settle"] is None else f"{row['worst_settle']:.2f} s"
    return (f"{row['arm']} arm: max error {row['max_error']:.2f} in "
            f"({row['max_error_share']:.0%} of a {row['largest_move']:.0f}-in move), rms "
            f"{row['rms_error']:.2f} in, slowest settling {settle}, rests up to "
            f"{row['worst_rest_error']:.2f} in off")


def _works_verdict(claim: str, rows: list[dict], faster: list[dict]) -> dict:
    """The FIKM works when it meets both criteria on the kinematic arm (the loop and the IK)
    and follows the operator on the dynamic arm (max-error criterion); the dynamic arm's rest
    error belongs to the arm, shown by DLS on the same arm."""
    fikm = [r for r in rows if r["method"] == "fikm"]
    kin = [r for r in fikm if r["arm"] == "kinematic"]
    dyn = [r for r in fikm if r["arm"] == "mujoco"]
    ok = all(r["works"] for r in kin) and all(r["max_error_share"] <= MAX_ERROR_SHARE
                                              for r in dyn)
    parts = [f"Example {r['example']}, " + _works_detail(r) for r in kin + dyn]
    for r in rows:
        if r["method"] == "dls" and r["arm"] == "mujoco":
            parts.append(f"DLS on the dynamic arm, Example {r['example']}: max error "
                         f"{r['max_error_share']:.0%} of the move, rests up to "
                         f"{r['worst_rest_error']:.2f} in off (the arm's static error: GC "
                         f"residual against the servos)")
    parts += [f"FIKM at {r['rate']:g} Hz, Example {r['example']}, {r['arm']} arm: max error "
              f"{r['max_error_share']:.0%} ({'works' if r['works'] else 'no'})"
              for r in faster if r["method"] == "fikm"]
    if not dyn:
        parts.append(NOT_RUN)
    return _verdict(claim, ok, "; ".join(parts) + f" (criteria: max error ≤ "
                    f"{MAX_ERROR_SHARE:.0%} of the largest move; settled within "
                    f"{SETTLE_LIMIT:g} s on the kinematic arm)")


def spearman(x, y) -> float:
    """Spearman rank correlation of two sequences (no ties expected)."""
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


NOT_RUN = "not run: the dynamic arm needs MuJoCo (pip install 'fuzzyarm[sim]')"


def verdicts(data: dict) -> list[dict]:
    """One verdict per §6.3–6.5 statement the data can judge (the dynamic arm's when run)."""
    out = []
    for name, claim, rate in (
            ("planar", "3-link teleoperation (joints 2-4, vertical plane) works at 30 Hz (§6.3)",
             30.0),
            ("spatial", "7-DOF teleoperation in 6-D works at 15 Hz (§6.4)", 15.0)):
        rows = [r for r in data.get(name, []) if r["rate"] == rate]
        if rows:
            out.append(_works_verdict(claim, rows, [r for r in data[name] if r["rate"] != rate]))
    spatial_rows = [r for r in data.get("spatial", []) if r["example"] == 1
                    and r["rate"] == 15.0]
    dyn = next((r for r in spatial_rows if r["arm"] == "mujoco" and r["method"] == "fikm"),
               None)
    kin = next((r for r in spatial_rows if r["arm"] == "kinematic" and r["method"] == "fikm"),
               None)
    claim = "x-direction tracking is significantly better than y and z, from the GC (§6.5)"
    if dyn is None:
        out.append(_verdict(claim, False, NOT_RUN))
    else:
        ok = dyn["rms_x"] < min(dyn["rms_y"], dyn["rms_z"])
        added = {a: dyn[f"rms_{a}"] - kin[f"rms_{a}"] for a in "xyz"}
        dls = next((r for r in spatial_rows if r["arm"] == "mujoco" and r["method"] == "dls"),
                   None)
        detail = (f"FIKM on the dynamic arm, Example 1 (equal moves along x, y, z): rms x/y/z "
                  f"{dyn['rms_x']:.2f}/{dyn['rms_y']:.2f}/{dyn['rms_z']:.2f} in; the arm's "
                  f"share (dynamic − kinematic) {added['x']:+.2f}/{added['y']:+.2f}/"
                  f"{added['z']:+.2f} in")
        if dls is not None:
            detail += (f"; DLS on the dynamic arm {dls['rms_x']:.2f}/{dls['rms_y']:.2f}/"
                       f"{dls['rms_z']:.2f} in")
        out.append(_verdict(claim, ok, detail))
    st = data.get("stretched", {}).get("rows")
    if st:
        by = {r["method"]: r for r in st}
        f, p = by["fikm"], by["pinv"]
        ok = (f["peak_joint_speed"] < p["peak_joint_speed"]
              and f["rms_joint_jerk"] <= 0.5 * p["rms_joint_jerk"])
        detail = (f"noisy bird to {STRETCH_NEAR:.0%} of the reach, 30 Hz: peak joint speed "
                  f"FIKM {f['peak_joint_speed']:.2f} vs pinv {p['peak_joint_speed']:.2f} rad/s "
                  f"({p['limit_hits']} cycles at the limit), rms jerk {f['rms_joint_jerk']:.0f}"
                  f" vs {p['rms_joint_jerk']:.0f} rad/s³")
        if "dls" in by:
            d = by["dls"]
            detail += f"; DLS {d['peak_joint_speed']:.2f} rad/s, {d['rms_joint_jerk']:.0f} rad/s³"
        detail += (f"; the price: rms error {f['rms_error']:.2f} in vs {p['rms_error']:.2f} in "
                   f"(pinv)")
        out.append(_verdict("Near the stretched-out pose FIKM moves much more smoothly than "
                            "conventional IK (§6.5)", ok, detail))
    fs = data.get("full_stretch", {}).get("rows")
    claim = "Stretching the arm completely excites tip oscillations (flexible booms, §6.5)"
    if not fs:
        out.append(_verdict(claim, False, NOT_RUN))
    else:
        by = {r["reach_fraction"]: r for r in fs}
        base = by[0.90]["deflection_rms"]
        full = max(r["deflection_rms"] for r in fs if r["reach_fraction"] >= 1.0)
        ok = full >= 2.0 * base
        detail = ("rms boom deflection at the tip in the hold: " + ", ".join(
            f"{r['reach_fraction']:.0%}: {r['deflection_rms'] * 1000:.1f} mil" for r in fs)
            + f" (×{full / base:.1f} at full stretch; criterion ×2); commanded joints chatter "
              f"{by[max(by)]['joint_ptp']:.3f} rad peak-to-peak against "
              f"{by[0.90]['joint_ptp']:.4f} at 90 %; leaving the stretch shakes the booms "
            + ", ".join(f"{r['return_deflection_ptp']:.2f}" for r in fs)
            + " in peak-to-peak")
        out.append(_verdict(claim, ok, detail))
    rr = data.get("rates")
    claim = ("Low control rates are not a disadvantage: on the dynamic arm higher loop rates "
             "are less smooth (§6.5)")
    if not rr:
        out.append(_verdict(claim, False, NOT_RUN))
    else:
        corr = {}
        for variant in dict.fromkeys(r["variant"] for r in rr):
            sub = [r for r in rr if r["variant"] == variant]
            corr[variant] = spearman([r["rate"] for r in sub], [r["tip_accel_rms"] for r in sub])
        main = [r for r in rr if r["variant"] == "commanded"]
        span = (f"{min(r['rate'] for r in main):g}–{max(r['rate'] for r in main):g} Hz: tip "
                f"rms acceleration " + " → ".join(f"{r['tip_accel_rms']:.0f}" for r in main)
                + " in/s²")
        detail = (f"{span}; rank correlation with the rate: " + ", ".join(
            f"{k} {v:+.2f}" for k, v in corr.items()) + " (criterion ≥ +0.5 for the default "
            "commanded feedback)")
        out.append(_verdict(claim, corr["commanded"] >= 0.5, detail))
    rt = data.get("realtime")
    if rt:
        held = [r for r in rt if r["missed_deadlines"] == 0]
        best = max((r["rate"] for r in held), default=0.0)
        detail = (f"highest rate with zero missed deadlines in {rt[0]['seconds']:g}-s real-time "
                  f"runs: {best:g} Hz (×{best / 15:.0f} the report's 15 Hz, ×{best / 30:.0f} its "
                  f"30 Hz); " + ", ".join(
                      f"{r['rate']:g} Hz: p99 {r['compute_us_p99']:.0f} µs, "
                      f"{r['missed_deadlines']} missed" for r in rt))
        out.append(_verdict("The 7-DOF loop runs in real time at least at the report's 15 and "
                            "30 Hz (§6.3-6.4)", best >= 30.0, detail))
    return out


# ---- files ------------------------------------------------------------------------------------
def _csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    if rows:
        writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    return buffer.getvalue()


def _markdown(claims: list[dict], data: dict) -> str:
    lines = ["# Teleoperation study (SPEC §6.3–6.5)", "",
             "| claim | reproduced | detail |", "|---|---|---|"]
    lines += [f"| {c['claim']} | {'yes' if c['reproduced'] else '**no**'} | {c['detail']} |"
              for c in claims]
    for name in ("planar", "spatial"):
        rows = data.get(name) or []
        if rows:
            lines += ["", f"## {name}", "", "| example | arm | method | rate | max error [in] | "
                      "share of move | rms [in] | slowest settling [s] | works |",
                      "|---|---|---|---|---|---|---|---|---|"]
            for r in rows:
                settle = "never" if r["worst_settle"] is None else f"{r['worst_settle']:.2f}"
                lines.append(f"| {r['example']} | {r['arm']} | {r['method']} | {r['rate']:g} | "
                             f"{r['max_error']:.2f} | {r['max_error_share']:.0%} | "
                             f"{r['rms_error']:.2f} | {settle} | {'yes' if r['works'] else 'no'} |")
    return "\n".join(lines) + "\n"


def _jobs(jobs, quick: bool):
    return 1 if jobs is None and quick else jobs


def run_all(out_dir, quick: bool = False, progress: bool = True, jobs=None,
            params: dict | None = None, realtime_rows: list[dict] | None = None) -> dict:
    """Every part into ``out_dir`` (CSV, NPZ logs, PNG, Markdown); returns files and claims.

    The real-time runs go first, alone in this process; the simulated sessions then run on
    ``jobs`` (worker processes, None: one per CPU, 1: here; or an open executor) with the
    same results whatever it is (``quick``: here, unless ``jobs`` says otherwise — starting
    workers costs more than its few runs). ``params``: FIKM parameters (a parameter set of
    :mod:`fuzzyarm.ik.params`) for every FIKM session (default: the SPEC reconstruction)."""
    import time

    from tqdm import tqdm

    from fuzzyarm.infra.executor import executor_of
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.report import teleop_figures as figs

    start = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tasks = plan(quick)
    if realtime_rows is None:  # first, alone in this process
        realtime_rows = realtime(quick, fikm_params=params)
    data: dict = {"realtime": realtime_rows}
    with tqdm(total=len(tasks), desc="teleop study", unit="run",
              disable=not progress) as bar, executor_of(_jobs(jobs, quick)) as ex:
        if ex.kind != "serial":
            warm_up()
        results = ex.map(study_task, [(part, kw, params) for part, kw in tasks],
                         done=lambda i, r: bar.update(1))
    logs, traces = {}, {}
    for name in PARTS:
        data[name] = [r["row"] for (part, _), r in zip(tasks, results, strict=True)
                      if part == name]
    for (part, params), r in zip(tasks, results, strict=True):
        if r.get("log") is not None:
            key = (f"planar_{params['arm']}" if part == "planar"
                   else f"spatial{params['example']}_{params['arm']}")
            logs[key] = r["log"]
        if r.get("trace") is not None:
            label = (params["method"] if part == "stretched"
                     else f"{params['fraction']:.0%} of reach")
            traces.setdefault(part, {})[label] = r["trace"]
    data["stretched"] = {"rows": data["stretched"], "traces": traces.get("stretched", {})}
    data["full_stretch"] = {"rows": data["full_stretch"],
                            "traces": traces.get("full_stretch", {})}
    files = []
    for name in ("planar", "spatial", "rates", "realtime"):
        if data[name]:
            files.append(atomic_write(out / f"{name}.csv", _csv(data[name])))
    for name in ("stretched", "full_stretch"):
        if data[name]["rows"]:
            files.append(atomic_write(out / f"{name}.csv", _csv(data[name]["rows"])))
    titles = {"planar": "Figures 50/51: 3-link teleoperation at 30 Hz",
              "spatial1": "Figure 52: 7-DOF teleoperation at 15 Hz, Example 1",
              "spatial2": "Figure 53: 7-DOF teleoperation at 15 Hz, Example 2"}
    for key, log in logs.items():
        files.append(log.save(out / "logs" / f"{key}.npz"))
        kind, arm = key.split("_")
        files.append(figs.session_figure(log, out / f"teleop_{key}.png",
                                         f"{titles[kind]} ({arm} arm)"))
    if data["stretched"]["traces"]:
        files.append(figs.smoothness_figure(
            data["stretched"]["traces"], 1.0, out / "teleop_stretched.png",
            f"Noisy bird to {STRETCH_NEAR:.0%} of the reach, 30 Hz: commanded joint speed"))
    if data["full_stretch"]["traces"]:
        files.append(figs.vibration_figure(
            data["full_stretch"]["traces"], out / "teleop_full_stretch.png",
            "Dynamic arm, FIKM at 30 Hz: boom deflection at the tip"))
    if data["rates"]:
        files.append(figs.rate_figure(data["rates"], out / "teleop_rates.png"))
    if data["realtime"]:
        files.append(figs.sustained_rate_figure(data["realtime"],
                                                out / "teleop_realtime.png"))
    claims = verdicts(data)
    files.append(atomic_write(out / "claims.json", dumps_json(claims, indent=2) + "\n"))
    files.append(atomic_write(out / "teleop_study.md", _markdown(claims, data)))
    result = {"claims": claims, "files": [str(f) for f in files],
              "seconds": round(time.perf_counter() - start, 2)}
    atomic_write(out / "summary.json", dumps_json(result, indent=2) + "\n")
    return result
