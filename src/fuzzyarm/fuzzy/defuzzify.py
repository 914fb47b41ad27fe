"""Defuzzification pieces both evaluators share (output units throughout).

:func:`term_centroid` (the crisp value of a fuzzy term in a weighted average),
:func:`maximum_of_points` (mean/smallest/largest of maximum over point-mass terms) and
:func:`set_value` (centroid or bisector of sampled output sets, trapezoidal rule) and
:func:`sampled_value` (every defuzzifier on the samples alone: MATLAB's and fuzzylite's rule).
"""

from __future__ import annotations

import math

import numpy as np

from fuzzyarm.fuzzy.membership import Constant, MembershipFunction, Singleton
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["term_centroid"]

#: relative tolerance of a tie at the maximum of a trapezoid-integrated set (rounding only)
TIE = 1e-12


def term_centroid(mf: MembershipFunction, lo: float, hi: float, resolution: int = 1001) -> float:
    """Centroid of membership function ``mf`` restricted to [lo, hi] (output unit).

    Exact for piecewise-linear functions, trapezoidal rule on ``resolution`` points otherwise.
    Raises ``DefinitionError`` if the function has no area on [lo, hi].
    """
    if isinstance(mf, Singleton | Constant):
        return mf.value
    if mf.piecewise_linear:
        area = moment = 0.0
        pts = mf.points()
        # linear pieces between the points (vertical edges have no width) and the held ends
        pieces = [((-math.inf, pts[0][1]), pts[0])]
        pieces += [(pts[i], pts[i + 1]) for i in range(len(pts) - 1)]
        pieces.append((pts[-1], (math.inf, pts[-1][1])))
        for (x0, y0), (x1, y1) in pieces:
            a, b = max(x0, lo), min(x1, hi)
            if b <= a:
                continue
            slope = 0.0 if math.isinf(x0) or math.isinf(x1) else (y1 - y0) / (x1 - x0)
            ref_x, ref_y = (x0, y0) if math.isfinite(x0) else (x1, y1)
            ya, yb = ref_y + slope * (a - ref_x), ref_y + slope * (b - ref_x)
            area += (b - a) * (ya + yb) / 2.0
            moment += (b - a) / 6.0 * (a * (2 * ya + yb) + b * (ya + 2 * yb))
    else:
        z = np.linspace(lo, hi, resolution)
        ys = mf.degrees(z)
        h = np.diff(z)
        area = float(np.sum(h * (ys[:-1] + ys[1:]) / 2.0))
        moment = float(np.sum(h * (ys[:-1] * z[:-1] + ys[1:] * z[1:]) / 2.0))
    if area <= 0.0:
        raise DefinitionError(f"term has no area on the output range [{lo:g}, {hi:g}]")
    return moment / area


def maximum_of_points(
    kind: str, degrees: np.ndarray, values: np.ndarray, tolerance: float = 0.0
) -> np.ndarray:
    """Mean (``"mom"``), smallest (``"som"``) or largest (``"lom"``) of maximum over
    point-mass terms: ``degrees`` (terms × points) at term ``values``; a term within
    ``tolerance`` × the highest degree of it counts as maximal (relative, so that tiny
    strengths still have one maximum). NaN where no term fires."""
    top = degrees.max(axis=0)
    hit = (degrees >= top - tolerance * top) & (top > 0)
    vals = values[:, None]
    if kind == "som":
        u = np.where(hit, vals, np.inf).min(axis=0)
    elif kind == "lom":
        u = np.where(hit, vals, -np.inf).max(axis=0)
    else:
        u = (hit * vals).sum(axis=0) / np.maximum(hit.sum(axis=0), 1)
    return np.where(top > 0, u, np.nan)


def set_value(kind: str, z: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Centroid (``"cog"``) or bisector (``"bisector"``) of output sets ``s`` (N, Z) sampled
    at ``z`` (Z,), integrated by the trapezoidal rule (the sets linear between samples);
    NaN where a set has no area."""
    dz = np.diff(z)
    seg = 0.5 * (s[:, :-1] + s[:, 1:]) * dz  # (N, Z-1) area per segment
    area = seg.sum(axis=1)
    fired = area > 0
    if kind == "cog":
        zm = 0.5 * (z[:-1] + z[1:])
        moment = (seg * zm).sum(axis=1) + ((s[:, 1:] - s[:, :-1]) * dz**2 / 12.0).sum(axis=1)
        return np.where(fired, moment / np.where(fired, area, 1.0), np.nan)
    # bisector: the z splitting the area in two halves (interpolated within a segment)
    cum = np.concatenate([np.zeros((len(s), 1)), np.cumsum(seg, axis=1)], axis=1)
    half = 0.5 * area
    k = np.clip((cum < half[:, None]).sum(axis=1), 1, len(z) - 1)
    rows = np.arange(len(s))
    lo, hi = cum[rows, k - 1], cum[rows, k]
    frac = (half - lo) / np.where(hi > lo, hi - lo, 1.0)
    return np.where(fired, z[k - 1] + frac * dz[k - 1], np.nan)


def sampled_value(kind: str, z: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Defuzzified value of output sets ``s`` (N, Z) known only at their samples ``z`` (Z,),
    as MATLAB's ``defuzz`` (on its ``NumSamplePoints``) and fuzzylite (on cell midpoints)
    compute it: centroid Σ z μ / Σ μ, bisector the first sample where the running sum of μ
    reaches half of Σ μ, mean/smallest/largest of the samples of exactly the largest degree.
    NaN where Σ μ = 0."""
    total = s.sum(axis=1)
    fired = total > 0
    if kind == "cog":
        u = (s * z).sum(axis=1) / np.where(fired, total, 1.0)
    elif kind == "bisector":
        u = z[np.argmax(np.cumsum(s, axis=1) >= 0.5 * total[:, None], axis=1)]
    else:
        hit = s == s.max(axis=1, keepdims=True)
        if kind == "som":
            u = z[np.argmax(hit, axis=1)]
        elif kind == "lom":
            u = z[len(z) - 1 - np.argmax(hit[:, ::-1], axis=1)]
        else:
            u = (hit * z).sum(axis=1) / hit.sum(axis=1)
    return np.where(fired, u, np.nan)
