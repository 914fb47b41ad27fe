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
real input, x_c = clamp(x). The quantised input x̂ satisfies |x̂_i − x_c,i| ≤ h_i/2 (rounding is
monotone, so an in-range x rounds inside [ĝ_0, ĝ_last] and an out-of-range one to its end).
Interpolating T on the quantised grid ĝ equals f∘φ, φ the per-axis piecewise-linear map with
φ(ĝ_j) = g_j, and |φ(y) − y| ≤ max_j |ĝ_j − g_j| ≤ h/2. f is Lipschitz along input i with
L_i = the largest |edge slope| of the table along i (multilinear cells: partial derivatives are
convex combinations of edge slopes), so

    |f(φ(x̂)) − f(x_c)| ≤ Σ_i L_i·(h_i/2 + h_i/2) = Σ_i L_i·h_i                  (quantisation)

The result is multilinear in the weights, and its derivative in w_i is a convex combination of
table differences along i, at most D_i = max |T edge difference along i|:

    weight rounding ≤ Σ_i D_i·2^-(W+1)

Table rounding moves every node by ≤ LSB/2 and a convex combination keeps that: ≤ LSB/2; the n
reduction stages add ≤ n·LSB/2. The bound per output, in output units, is the sum

    B = Σ_i L_i·h_i + Σ_i D_i·2^-(W+1) + (n + 1)·LSB/2

(NaN nodes excluded from L_i, D_i). For a lookup table the table's measured error against the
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


def _edge_stats(table: np.ndarray, grids, axis: int) -> tuple[float, float]:
    """(max |slope|, max |difference|) of ``table`` along ``axis``, NaN edges skipped."""
    if table.shape[axis] < 2:
        return 0.0, 0.0
    diff = np.diff(table, axis=axis)
    view = [1] * table.ndim
    view[axis] = -1
    slope = diff / np.diff(grids[axis]).reshape(view)
    ok = np.isfinite(diff)
    if not ok.any():
        return 0.0, 0.0
    return float(np.max(np.abs(slope[ok]))), float(np.max(np.abs(diff[ok])))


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
        raise InputError(f"--bits must be one of {', '.join(map(str, BITS))}, got {bits!r}")
    in_frac = tuple(_frac_bits(max(abs(lo), abs(hi)), bits) for lo, hi in table.ranges)
    grids = []
    for name, g, f in zip(table.inputs, table.grids, in_frac, strict=True):
        raw = _quantise(g, f)
        if np.any(np.diff(raw) <= 0):
            raise DefinitionError(
                f"input {name!r}: two breakpoints fall on one {bits}-bit step "
                f"({2.0**-f:.3g}); use more --bits (or a coarser --resolution)")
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
        for axis, f_i in enumerate(in_frac):
            slope, diff = _edge_stats(t, table.grids, axis)
            total += slope * 2.0**-f_i + diff * 2.0 ** -(weight_bits + 1)
        proven[name] = total
        bound[name] = total + table.table_error[name]
    return FixedTable(table, bits, in_frac, tuple(out_frac), tuple(grids), tuple(tables),
                      weight_bits, proven, bound)
