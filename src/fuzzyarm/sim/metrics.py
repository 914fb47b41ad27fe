"""Tracking-error metrics of a closed-loop run (SPEC §5.5), from plain arrays.

The error is reference minus actual position (a time lag counts like a path deviation);
``path_deviation`` and ``time_lag`` separate the two. Lengths in the robot unit (inches),
times in seconds.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from fuzzyarm.kinematics.rotations import exp_map, rotation_error

INCH = {"in": 1.0, "m": 0.0254, "mm": 25.4}
"""One inch in each length unit: tolerances written for the report's inch robots scale by it."""

OSCILLATION_WINDOW = 10
"""Cycles in which ≥ ``OSCILLATION_REVERSALS`` tip reversals mean oscillation ('*')."""
OSCILLATION_REVERSALS = 4
FLAG_THRESHOLD = 4
"""A solver flag count ``n_flags`` ≥ FLAG_THRESHOLD is the report's detected oscillation
(SPEC §4.6.2)."""


def error_norm(x_ref: np.ndarray, x: np.ndarray, rows: Sequence[int]) -> np.ndarray:
    """Position error magnitude per sample, ||x_ref − x|| over ``rows``."""
    rows = list(rows)
    return np.linalg.norm(x_ref[:, rows] - x[:, rows], axis=1)


def settling_time(t: np.ndarray, err: np.ndarray, t_set: float, tol: float) -> float | None:
    """Time after t_set [s] from which the error stays ≤ tol; None if it never does."""
    if err.size == 0 or err[-1] > tol:
        return None
    after = t >= t_set - 1e-9
    outside = np.nonzero(after & (err > tol))[0]
    first = np.nonzero(after)[0]
    if first.size == 0:
        return None
    start = first[0] if outside.size == 0 else outside[-1] + 1
    return float(max(t[start] - t_set, 0.0))


def path_deviation_and_lag(t: np.ndarray, x_ref: np.ndarray, x: np.ndarray,
                           rows: Sequence[int], t_set: float) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: distance to the reference *path* and time lag behind it [s].

    The path is the polyline of the reference positions up to t_set; the lag is the sample's
    time minus the time of the closest path point (positive = behind the reference).
    """
    rows = list(rows)
    moving = t <= t_set + 1e-9
    path, tp = x_ref[moving][:, rows], t[moving]
    p = x[:, rows]
    if len(path) < 2:
        return np.linalg.norm(p - path[:1], axis=1), np.zeros(len(t))
    a, b = path[:-1], path[1:]
    ab = b - a
    len2 = np.einsum("ij,ij->i", ab, ab)
    rel = p[:, None, :] - a[None, :, :]
    u = np.clip(np.einsum("kij,ij->ki", rel, ab) / np.where(len2 > 0, len2, 1.0), 0.0, 1.0)
    closest = a[None] + u[..., None] * ab[None]
    dist = np.linalg.norm(p[:, None, :] - closest, axis=2)
    j = np.argmin(dist, axis=1)
    k = np.arange(len(t))
    t_closest = tp[j] + u[k, j] * (tp[j + 1] - tp[j])
    return dist[k, j], t - t_closest


def reversals(signal: np.ndarray, floor: float) -> np.ndarray:
    """Boolean per cycle k ≥ 1: the increment signal_{k+1} − signal_k reverses (angle > 90°)
    relative to the previous increment, both longer than ``floor``."""
    v = np.diff(signal, axis=0)
    if len(v) < 2:
        return np.zeros(0, dtype=bool)
    speed = np.linalg.norm(v, axis=1)
    dots = np.einsum("ij,ij->i", v[1:], v[:-1])
    return (dots < 0) & (speed[1:] > floor) & (speed[:-1] > floor)


def oscillation_flag(t: np.ndarray, x_ref: np.ndarray, x: np.ndarray, rows: Sequence[int],
                     t_set: float, floor: float,
                     n_flags: ArrayLike | None = None) -> tuple[str, int]:
    """The report's result flag (SPEC §5.5) and the number of reversing cycles.

    A cycle reverses when the tip motion or the error change turns back (> 90°) against the
    previous cycle's, both moves longer than ``floor``. '*' oscillation: ≥ 4 reversals within
    10 cycles, or the solver's oscillation-flag count ``n_flags`` reached ``FLAG_THRESHOLD``
    and the tip path reversed;
    '+' lighter reversals during the motion; '-' reversals only after t_set; '' none.
    """
    rows = list(rows)
    tip = reversals(x[:, rows], floor)
    rev = tip | reversals(x_ref[:, rows] - x[:, rows], floor)
    count = int(rev.sum())
    if count == 0:
        return "", 0
    window = np.convolve(rev.astype(int), np.ones(OSCILLATION_WINDOW, dtype=int), "valid")
    peak_flags = np.nanmax(np.asarray(n_flags, float), initial=0) if n_flags is not None else 0
    flagged = peak_flags >= FLAG_THRESHOLD
    if (flagged and tip.any()) or (window.size and window.max() >= OSCILLATION_REVERSALS):
        return "*", count
    t_rev = t[1:-1][rev]
    return ("-" if np.all(t_rev > t_set) else "+"), count


def tracking_metrics(t: ArrayLike, x_ref: ArrayLike, x: ArrayLike, position_rows: Sequence[int],
                     t_set: float, tol: float = 0.01, l_max: float = 1.0,
                     n_flags: ArrayLike | None = None,
                     rotation_rows: Sequence[int] = ()) -> dict:
    """Metrics dict: max_error, integral_error (Σ‖e_k‖·T, k ≥ 1), final_error, settling_time,
    max_path_deviation, max_time_lag, oscillation, reversals, plus orientation errors [rad]
    when the task has non-position rows: the largest row difference, and on ``rotation_rows``
    (a rotation vector) the angle between the reference and the actual rotation."""
    t, x_ref, x = np.asarray(t, float), np.asarray(x_ref, float), np.asarray(x, float)
    err = error_norm(x_ref, x, position_rows)
    dt = np.diff(t)
    dev, lag = path_deviation_and_lag(t, x_ref, x, position_rows, t_set)
    moving = t <= t_set + 1e-9
    flag, count = oscillation_flag(t, x_ref, x, position_rows, t_set, 1e-5 * l_max, n_flags)
    out = {
        "max_error": float(err.max()),
        "integral_error": float(np.sum(err[1:] * dt)),
        "final_error": float(err[-1]),
        "settling_time": settling_time(t, err, t_set, tol),
        "max_path_deviation": float(dev.max()),
        "max_time_lag": float(lag[moving].max()),
        "oscillation": flag,
        "reversals": count,
    }
    rot = list(rotation_rows)
    other = [i for i in range(x.shape[1]) if i not in set(position_rows) | set(rot)]
    parts = [np.abs(x_ref[:, other] - x[:, other])] if other else []
    if rot:
        angle = np.linalg.norm(rotation_error(exp_map(x_ref[:, rot]), exp_map(x[:, rot])), axis=1)
        parts.append(angle[:, None])
    if parts:
        ori = np.concatenate(parts, axis=1).max(axis=1)
        out["max_orientation_error"] = float(ori.max())
        out["final_orientation_error"] = float(ori[-1])
    return out
