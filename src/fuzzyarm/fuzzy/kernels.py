"""numba kernels for clamped multilinear interpolation on rectilinear grids.

These are plain ``@njit(cache=True)`` functions taking NumPy arrays, callable from other numba
code (FIKM and friction loops) and from Python. Grids are 1-D ascending float64 arrays; inputs
outside a grid are clamped to its ends. Units are those of the controller's variables.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["interp1", "interp1_batch", "interp2", "interp2_batch", "interpn_batch"]


@njit(cache=True)
def _locate(grid, x):
    """Cell index k and fraction t in [0, 1] with x ≈ grid[k] + t (grid[k+1] − grid[k])."""
    n = grid.shape[0]
    if n < 2 or x <= grid[0]:
        return 0, 0.0
    if x >= grid[n - 1]:
        return n - 2, 1.0
    lo, hi = 0, n - 1  # grid[lo] <= x < grid[hi]
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if grid[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo])


@njit(cache=True)
def _buckets(grid):
    """Index for ``_cell``: the cell containing the start of each of m uniform buckets.

    Buckets are narrower than the smallest cell when possible (``single`` is then True and a
    bucket holds at most one node, so a lookup is one multiplication and one comparison:
    no unpredictable binary-search branches in batch loops); at most 8192 buckets.
    """
    n = grid.shape[0]
    span = grid[n - 1] - grid[0]
    gap = span
    for k in range(n - 1):
        gap = min(gap, grid[k + 1] - grid[k])
    ratio = span / gap  # inf or NaN for near-coincident nodes (gap ~ 1e-300)
    single = ratio < 8190.0
    m = int(ratio) + 2 if single else 8192
    inv = (m - 1) / span
    if not inv < np.inf:  # a subnormal span: every lookup walks from the first cell
        single, inv = False, 0.0
    width = span / (m - 1)
    start = np.empty(m, dtype=np.int64)
    k = 0
    for i in range(m):
        x = grid[0] + i * width
        while k < n - 2 and grid[k + 1] <= x:
            k += 1
        start[i] = k
    return start, inv, single


@njit(cache=True)
def _cell(grid, start, inv, single, x):
    """Cell index k of x, which must already be clamped to [grid[0], grid[-1]]."""
    n = grid.shape[0]
    f = (x - grid[0]) * inv
    last = start.shape[0] - 1
    k = start[int(f) if f < last else last]
    if single:  # branch-free step: random inputs would defeat branch prediction
        return k + ((grid[k + 1] <= x) & (k < n - 2))
    while k > 0 and grid[k] > x:
        k -= 1
    while k < n - 2 and grid[k + 1] <= x:
        k += 1
    return k


@njit(cache=True)
def interp1(grid, table, x):
    """Linear interpolation of ``table`` (len(grid),) at ``x`` (clamped)."""
    if grid.shape[0] == 1:
        return table[0]
    k, t = _locate(grid, x)
    return table[k] + (table[k + 1] - table[k]) * t


@njit(cache=True)
def interp2(grid0, grid1, table, x0, x1):
    """Bilinear interpolation of ``table`` (len(grid0), len(grid1)) at (x0, x1) (clamped)."""
    if grid0.shape[0] == 1 or grid1.shape[0] == 1:
        if grid0.shape[0] == 1 and grid1.shape[0] == 1:
            return table[0, 0]
        if grid0.shape[0] == 1:
            return interp1(grid1, table[0], x1)
        return interp1(grid0, table[:, 0], x0)
    i, s = _locate(grid0, x0)
    j, t = _locate(grid1, x1)
    a = table[i, j] + (table[i, j + 1] - table[i, j]) * t
    b = table[i + 1, j] + (table[i + 1, j + 1] - table[i + 1, j]) * t
    return a + (b - a) * s


@njit(cache=True)
def interp1_batch(grid, table, x, out):
    """``out[k] = interp1(grid, table, x[k])`` (to rounding) for 1-D arrays ``x``, ``out``."""
    n = grid.shape[0]
    if n == 1:
        out[:] = table[0]
        return
    start, inv, single = _buckets(grid)
    slope = np.empty(n - 1)
    for k in range(n - 1):
        slope[k] = (table[k + 1] - table[k]) / (grid[k + 1] - grid[k])
    lo, hi = grid[0], grid[n - 1]
    for p in range(x.shape[0]):
        v = min(max(x[p], lo), hi)
        k = _cell(grid, start, inv, single, v)
        if slope[k] - slope[k] == 0.0:
            out[p] = table[k] + slope[k] * (v - grid[k])
        else:  # a cell narrower than (step / max float): interpolate by the fraction
            t = (v - grid[k]) / (grid[k + 1] - grid[k])
            out[p] = table[k] + (table[k + 1] - table[k]) * t


@njit(cache=True)
def interp2_batch(grid0, grid1, table, x0, x1, out):
    """``out[k] = interp2(grid0, grid1, table, x0[k], x1[k])`` for 1-D arrays."""
    if grid0.shape[0] == 1 or grid1.shape[0] == 1:
        for p in range(x0.shape[0]):
            out[p] = interp2(grid0, grid1, table, x0[p], x1[p])
        return
    s0, inv0, one0 = _buckets(grid0)
    s1, inv1, one1 = _buckets(grid1)
    lo0, hi0 = grid0[0], grid0[grid0.shape[0] - 1]
    lo1, hi1 = grid1[0], grid1[grid1.shape[0] - 1]
    for p in range(x0.shape[0]):
        u = min(max(x0[p], lo0), hi0)
        v = min(max(x1[p], lo1), hi1)
        i = _cell(grid0, s0, inv0, one0, u)
        j = _cell(grid1, s1, inv1, one1, v)
        s = (u - grid0[i]) / (grid0[i + 1] - grid0[i])
        t = (v - grid1[j]) / (grid1[j + 1] - grid1[j])
        a = table[i, j] + (table[i, j + 1] - table[i, j]) * t
        b = table[i + 1, j] + (table[i + 1, j + 1] - table[i + 1, j]) * t
        out[p] = a + (b - a) * s


@njit(cache=True)
def interpn_batch(grids, starts, sizes, table, x, out):
    """Multilinear interpolation in d dimensions for points ``x`` (N, d).

    ``grids`` is the concatenation of the d grids, ``starts``/``sizes`` locate each one in it,
    ``table`` is the C-ordered flattened table of shape ``sizes``.
    """
    d = sizes.shape[0]
    strides = np.empty(d, dtype=np.int64)
    acc = 1
    for i in range(d - 1, -1, -1):
        strides[i] = acc
        acc *= sizes[i]
    base = np.empty(d, dtype=np.int64)
    frac = np.empty(d)
    for p in range(x.shape[0]):
        for i in range(d):
            g = grids[starts[i] : starts[i] + sizes[i]]
            k, t = _locate(g, x[p, i])
            if sizes[i] == 1:
                k, t = 0, 0.0
            base[i] = k
            frac[i] = t
        total = 0.0
        for corner in range(1 << d):
            w = 1.0
            offset = 0
            for i in range(d):
                if (corner >> i) & 1:
                    if sizes[i] == 1:
                        w = 0.0
                        break
                    w *= frac[i]
                    offset += (base[i] + 1) * strides[i]
                else:
                    w *= 1.0 - frac[i]
                    offset += base[i] * strides[i]
            if w != 0.0:
                total += w * table[offset]
        out[p] = total
