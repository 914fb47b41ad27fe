"""Compile an export with the system C compiler and compare it with the engine.

Points: ``n`` seeded random inputs in the ranges, every grid point of each input (the other
inputs random; fixed point: also ± 0.499 input step off each), every corner of the input box
and points 10 % outside each range end (clamping). Reference: the interpreter at the clamped
inputs (the C clamps). Pass criteria — floating exact: |C − engine| ≤ 1e-9 × output range;
floating lookup: |C − compiled table| ≤ 1e-9 × range (the engine's error of the table is
reported, measured); fixed: |C − engine| ≤ the stated bound (+ 1e-9 × range) — for a lookup,
the proven part against the compiled table.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzyarm.deploy.export import Export
from fuzzyarm.infra.errors import FuzzyarmError, InputError

CFLAGS = ("-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2")
_TOL = 1e-9


def compiler() -> str:
    """Path of the system C compiler ``cc`` (InputError if there is none)."""
    path = shutil.which("cc")
    if path is None:
        raise InputError("`verify` needs a C compiler: no `cc` on PATH "
                         "(install one, e.g. apt-get install gcc)")
    return path


def build(folder: Path, sources: list[str], exe: str, flags=CFLAGS) -> Path:
    """Compile ``sources`` (in ``folder``) to ``folder/exe``; FuzzyarmError with the
    compiler's message if it fails."""
    cmd = [compiler(), *flags, *sources, "-o", exe, "-lm"]
    done = subprocess.run(cmd, cwd=folder, capture_output=True, text=True)
    if done.returncode != 0:
        raise FuzzyarmError(f"the C compiler rejected the export ({' '.join(cmd)}): "
                            f"{done.stderr.strip()[:2000]}")
    return folder / exe


def run_rows(exe: Path, rows: np.ndarray) -> np.ndarray:
    """Feed ``rows`` (points, inputs) to a driver; its outputs (points, outputs)."""
    text = "\n".join(" ".join(repr(float(v)) for v in row) for row in rows) + "\n"
    done = subprocess.run([str(exe)], input=text, capture_output=True, text=True)
    if done.returncode != 0:
        raise FuzzyarmError(f"{exe.name} failed: {done.stderr.strip()}")
    return np.array([[float(v) for v in line.split()] for line in done.stdout.splitlines()])


def check_points(table, n: int, seed: int = 0, steps=None) -> np.ndarray:
    """The verification inputs (points, inputs), see the module docstring; with ``steps``
    (the fixed-point input steps) also every grid point ± 0.499 step, where input rounding
    moves the most across a steep cell."""
    rng = np.random.default_rng(seed)
    lo = np.array([r[0] for r in table.ranges])
    hi = np.array([r[1] for r in table.ranges])
    dim = len(lo)
    blocks = [rng.uniform(lo, hi, (n, dim))]
    for d, g in enumerate(table.grids):
        pts = rng.uniform(lo, hi, (len(g), dim))
        pts[:, d] = g
        blocks.append(pts)
        for side in (() if steps is None else (-0.499, 0.499)):
            near = rng.uniform(lo, hi, (len(g), dim))
            near[:, d] = np.clip(g + side * steps[d], lo[d], hi[d])
            blocks.append(near)
    corners = np.array(np.meshgrid(*[[a, b] for a, b in zip(lo, hi, strict=True)],
                                   indexing="ij")).reshape(dim, -1).T
    blocks.append(corners[:4096])
    for d in range(dim):
        out = rng.uniform(lo, hi, (2, dim))
        out[0, d], out[1, d] = lo[d] - 0.1 * (hi[d] - lo[d]), hi[d] + 0.1 * (hi[d] - lo[d])
        blocks.append(out)
    return np.concatenate(blocks)


@dataclass(frozen=True)
class Verification:
    """Result per output: ``error`` (largest |C − engine|), ``bound`` (stated), ``passed``."""

    points: int
    error: dict[str, float]
    bound: dict[str, float]
    passed: dict[str, bool]

    @property
    def ok(self) -> bool:
        """Every output passed."""
        return all(self.passed.values())

    def as_dict(self) -> dict:
        """Plain JSON-able form."""
        return {"points": self.points, "error": self.error, "bound": self.bound,
                "passed": self.passed}


def _near_nan_cell(table, values: np.ndarray, points: np.ndarray, steps) -> np.ndarray:
    """Per point: a cell with a NaN node lies within ``steps`` (per input; 0: a cell the point
    lies in or on). Either form may be NaN there, the engine not (no-rule cells, see
    :mod:`fuzzyarm.deploy.table`; the fixed form's cell may be one input step off)."""
    bad = np.isnan(values)
    for axis in range(values.ndim):  # a cell is NaN if any of its corners is
        if values.shape[axis] > 1:
            lo = np.take(bad, range(values.shape[axis] - 1), axis=axis)
            hi = np.take(bad, range(1, values.shape[axis]), axis=axis)
            bad = lo | hi
    near = np.zeros(len(points), dtype=bool)
    for p, x in enumerate(points):
        box = []
        for d, g in enumerate(table.grids):
            a = int(np.clip(np.searchsorted(g, x[d] - steps[d]) - 1, 0, max(len(g) - 2, 0)))
            b = int(np.clip(np.searchsorted(g, x[d] + steps[d]), 0, max(len(g) - 2, 0)))
            box.append(slice(a, b + 1))
        near[p] = bool(bad[tuple(box)].any())
    return near


def _error(a: np.ndarray, b: np.ndarray, allowed: np.ndarray | None = None) -> float:
    both = np.isnan(a) & np.isnan(b)
    one = np.isnan(a) ^ np.isnan(b)
    if allowed is not None:
        one &= ~allowed
    diff = np.where(both | np.isnan(a) | np.isnan(b), 0.0, np.abs(a - b))
    return float(np.inf if one.any() else np.max(diff, initial=0.0))


def verify(export: Export, n: int = 1000, seed: int = 0) -> Verification:
    """Compile ``export`` (``cc -std=c99 -Wall -Wextra -pedantic -Werror``) and compare it with
    the engine at the points of :func:`check_points` (``n`` random)."""
    if not isinstance(n, int) or n < 0:
        raise InputError(f"`verify` needs a number of points >= 0, got {n!r}")
    table, fixed = export.table, export.fixed
    ctl = table.controller
    points = check_points(table, n, seed, fixed.steps if fixed else None)
    with tempfile.TemporaryDirectory(prefix="fuzzyarm-export-") as tmp:
        folder = Path(tmp)
        export.write(folder)
        exe = build(folder, [f"{export.name}.c", f"{export.name}_main.c"], "driver")
        got = run_rows(exe, points)
    lo = np.array([r[0] for r in table.ranges])
    hi = np.array([r[1] for r in table.ranges])
    clamped = np.clip(points, lo, hi)
    cols = {name: clamped[:, i] for i, name in enumerate(table.inputs)}
    engine = ctl.evaluate(cols)
    compiled = table.compiled.evaluate(cols)
    bound = export.max_error_bound
    error, passed = {}, {}
    for k, name in enumerate(table.outputs):
        a, b = np.asarray(engine[name], dtype=float), np.asarray(compiled[name], dtype=float)
        lo_o, hi_o = table.out_ranges[k]
        tol = _TOL * max(hi_o - lo_o, abs(lo_o), 1e-300)
        c = got[:, k]
        reach = fixed.steps if fixed else (0.0,) * len(table.grids)
        allowed = (_near_nan_cell(table, table.tables[k], clamped, reach)  # documented
                   if np.isnan(table.tables[k]).any() else None)
        error[name] = _error(c, a, allowed)
        if table.exact:
            passed[name] = error[name] <= bound[name] + tol
        else:
            limit = fixed.proven[name] if fixed else 0.0
            passed[name] = _error(c, b, allowed) <= limit + tol
    return Verification(len(points), error, bound, passed)
