"""Fixed-point form of an export table: Q-formats, integer grids and tables, a proven bound.

Word length N ∈ {8, 16, 32} bits. Every input i is a signed N-bit Q-format with ``F_i``
fraction bits (real value = raw / 2^F_i, step h_i = 2^-F_i), the largest F_i with
max(|lo_i|, |hi_i|)·2^F_i ≤ 2^(N-1) − 1; every output likewise with ``F_o`` from the largest
finite |table value| (LSB = 2^-F_o). The most negative raw value, −2^(N-1), is never a table
value: it is the "no rule fired" code (NaN). Interpolation weights have W = N − 2 fraction bits
(W = 30 for N = 32); intermediate products are 32-bit (N ≤ 16) or 64-bit (N = 32) and cannot
overflow: (x − g)·2^W < 2^(2N−2) and (b − a)·w ≤ 2^(N+1)·2^(N−2).

The C code (see :mod:`fuzzyarm.deploy.c_code`) does, per evaluation:

1. input raw x clamped to [ĝ_0, ĝ_last] (the quantised range ends);
2. per input the cell k with ĝ_k ≤ x < ĝ_k+1 and the weight ŵ = round((x − ĝ_k)·2^W /
   (ĝ_k+1 − ĝ_k)) (integer division rounded to nearest: |ŵ − w̃| ≤ 1/2 of 2^-W);
3. the 2^n corner values of the quantised table T̂ = round(T·2^F_o), reduced one input at a time
   (last input first) by a ← a + round((b − a)·ŵ / 2^W): each stage is a convex combination
   (0 ≤ ŵ ≤ 2^W) rounded to nearest, so it stays in range and adds at most LSB/2.

**Bound.** Let f be the engine's table interpolant (exact path: the controller itself) and x a
real input, x_c = clamp(x), converted to raw by rounding to nearest (the driver does). The
quantised input x̂ satisfies |x̂_i − x_c,i| ≤ h_i/2 (rounding is monotone, so an in-range x
rounds inside [ĝ_0, ĝ_last] and an out-of-range one clamps to its end, where φ below is exact).
Interpolating T on the quantised grid ĝ equals f∘φ, φ the per-axis piecewise-linear map with
φ(ĝ_j) = g_j, and |φ(y) − y| ≤ e_i := max_j |ĝ_j − g_j| ≤ h_i/2 (computed per input). Move
from x_c to φ(x̂) one input at a time, each by at most r_i = h_i/2 + e_i. Along input i, with
the other inputs fixed, f is a convex combination (weights from the other inputs) of the
piecewise-linear interpolants of the table lines along i, so the change is at most

    V_i = the largest total variation of any table line along i over a window of width r_i

(≤ L_i·r_i, L_i the largest edge slope; smaller than that where a window reaches past a
near-vertical edge of a discontinuous term):

    |f(φ(x̂)) − f(x_c)| ≤ Σ_i V_i                                           (quantisation)

The result is multilinear in the weights, and its derivative in w_i is a convex combination of
table differences along i, at most D_i = max |T edge difference along i|:

    weight rounding ≤ Σ_i D_i·2^-(W+1)

Table rounding moves every node by ≤ LSB/2 and a convex combination keeps that: ≤ LSB/2; the n
reduction stages add ≤ n·LSB/2. The bound per output, in output units, is the sum

    B = Σ_i V_i + Σ_i D_i·2^-(W+1) + (n + 1)·LSB/2

(NaN nodes excluded from V_i, D_i). For a lookup table the table's measured error against the
interpreter is added (that part is measured, not proven). A point within one input step of a
cell that touches a NaN node may be NaN in one form and not the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fuzzyarm.deploy.table import ExportTable
from fuzzyarm.infra.errors import DefinitionError, InputError

BITS = (8, 16, 32)


def _frac_bits(magnitude: float, bits: int) -> int:
    """Largest F with magnitude·2^F ≤ 2^(bits-1) − 1 (bits − 2 for a zero magnitude)."""
    top = 2 ** (bits - 1) - 1
    if not magnitude > 0:
        return bits - 2
    f = math.floor(math.log2(top / magnitude))
    while magnitude * 2.0**f > top:
        f -= 1
    while magnitude * 2.0 ** (f + 1) <= top:
        f += 1
    return f


def _quantise(values: np.ndarray, f: int) -> np.ndarray:
    return np.round(np.ldexp(values, f)).astype(np.int64)


def _max_difference(table: np.ndarray, axis: int) -> float:
    """D: the largest |difference| of neighbouring nodes along ``axis`` (NaN edges skipped)."""
    if table.shape[axis] < 2:
        return 0.0
    diff = np.abs(np.diff(table, axis=axis))
    return float(np.max(diff[np.isfinite(diff)], initial=0.0))


def _window_variation(table: np.ndarray, grid: np.ndarray, axis: int, width: float) -> float:
    """V: the largest total variation of a table line along ``axis`` over any window of
    ``width`` (input units) inside the grid; NaN edges count as flat."""
    lines = np.moveaxis(table, axis, -1).reshape(-1, table.shape[axis])
    steps = np.nan_to_num(np.abs(np.diff(lines, axis=1)), nan=0.0)
    cum = np.concatenate([np.zeros((len(lines), 1)), np.cumsum(steps, axis=1)], axis=1)
    # V(b) − V(a) over [a, a + width] is piecewise linear in a: its maximum has a or a + width
    # on a grid point, so windows starting and ending at every node cover it
    ends = np.concatenate([grid, np.minimum(grid + width, grid[-1])])
    starts = np.concatenate([np.maximum(grid - width, grid[0]), grid])

    def at(x: np.ndarray) -> np.ndarray:
        k = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, len(grid) - 2)
        t = (x - grid[k]) / (grid[k + 1] - grid[k])
        return cum[:, k] + (cum[:, k + 1] - cum[:, k]) * t

    return float(np.max(at(ends) - at(starts), initial=0.0))


@dataclass(frozen=True, eq=False)
class FixedTable:
    """Integer grids and tables of an ExportTable in ``bits``-bit Q-formats, with the bound.

    ``in_frac``/``out_frac``: fraction bits per input/output; ``grids``/``tables``: int64
    arrays of the raw values (tables hold ``no_rule`` where NaN); ``weight_bits``: W;
    ``bound``: per output, the bound on |fixed − engine| in output units (module docstring);
    ``proven``: the part of it that is proven (without a lookup table's measured error).
    """

    table: ExportTable
    bits: int
    in_frac: tuple[int, ...]
    out_frac: tuple[int, ...]
    grids: tuple[np.ndarray, ...]
    tables: tuple[np.ndarray, ...]
    weight_bits: int
    proven: dict[str, float]
    bound: dict[str, float]

    @property
    def no_rule(self) -> int:
        """Raw output code for "no rule fired" (NaN): the most negative N-bit value."""
        return -(2 ** (self.bits - 1))

    @property
    def steps(self) -> tuple[float, ...]:
        """Input quantisation steps h_i [input units]."""
        return tuple(2.0**-f for f in self.in_frac)


def fixed_table(table: ExportTable, bits: int = 16) -> FixedTable:
    """Quantise ``table`` to ``bits``-bit Q-formats and derive the bound (module docstring)."""
    if bits not in BITS:
        raise InputError(f"`bits` must be one of {', '.join(map(str, BITS))}, got {bits!r}")
    in_frac = tuple(_frac_bits(max(abs(lo), abs(hi)), bits) for lo, hi in table.ranges)
    grids = []
    for name, g, f in zip(table.inputs, table.grids, in_frac, strict=True):
        raw = _quantise(g, f)
        if np.any(np.diff(raw) <= 0):
            raise DefinitionError(
                f"input {name!r}: two breakpoints fall on one {bits}-bit step "
                f"({2.0**-f:.3g}); use more `bits`"
                + ("" if table.exact else " (or a coarser `resolution`)"))
        grids.append(raw)
    weight_bits = 30 if bits == 32 else bits - 2
    n = len(table.grids)
    out_frac, tables, proven, bound = [], [], {}, {}
    for name, t in zip(table.outputs, table.tables, strict=True):
        finite = t[np.isfinite(t)]
        f_o = _frac_bits(float(np.max(np.abs(finite), initial=0.0)), bits)
        raw = np.where(np.isfinite(t), _quantise(np.nan_to_num(t), f_o), -(2 ** (bits - 1)))
        out_frac.append(f_o)
        tables.append(raw.astype(np.int64))
        lsb = 2.0**-f_o
        total = (n + 1) * lsb / 2
        for axis, (f_i, g, g_raw) in enumerate(zip(in_frac, table.grids, grids, strict=True)):
            reach = 2.0 ** -(f_i + 1) + float(np.max(np.abs(np.ldexp(g_raw, -f_i) - g)))
            total += (_window_variation(t, g, axis, reach)
                      + _max_difference(t, axis) * 2.0 ** -(weight_bits + 1))
        proven[name] = total
        bound[name] = total + table.table_error[name]
    return FixedTable(table, bits, in_frac, tuple(out_frac), tuple(grids), tuple(tables),
                      weight_bits, proven, bound)
