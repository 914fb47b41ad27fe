"""Compile a controller to clamped multilinear interpolation on a grid.

**Exact path ("multilinear").** Let every input have continuous piecewise-linear terms, every
rule be a conjunction (product AND, or a single literal) of literals ``x IS T`` / ``x IS NOT T``
on distinct inputs, and every output use singleton/constant consequents with the weighted
average. Then on each cell of the grid formed by all breakpoints, each literal is linear in its
input, so each rule strength, the numerator Σ α_r w_r and the denominator Σ α_r are multilinear.
If the denominator takes the same value at every grid node (e.g. the terms form a partition and
the rule table is complete), the output *is* the multilinear interpolation of its node values.
Accumulation ``max`` is exact when, in every cell, at most one rule concluding a given term is
non-zero; ``bsum`` when no term's sum exceeds 1 at a node. The tables are then filled by the
interpreter at the nodes and the result agrees with it to rounding (verified, not assumed).

**Fallback ("lookup").** Any other controller is sampled on a grid of ``resolution`` points per
input (plus every piecewise-linear breakpoint) and interpolated; the maximum error is *measured*
against the interpreter on random points and cell centres.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzyarm.fuzzy.conditions import literals
from fuzzyarm.fuzzy.inputs import NUMBER_TYPES, check_column, input_columns
from fuzzyarm.fuzzy.membership import Constant, Singleton
from fuzzyarm.infra.errors import DefinitionError, InputError

if TYPE_CHECKING:
    from fuzzyarm.fuzzy.controller import Controller

__all__ = ["CompiledController", "exactness"]

MAX_NODES = 20_000_000  # table entries per output, a guard against runaway memory
_TOL = 1e-12


@dataclass(frozen=True, eq=False)
class CompiledController:
    """Clamped multilinear interpolation on ``grids`` of ``tables`` (one per output).

    ``kind``: "multilinear" (exact) or "lookup"; ``max_error``: measured maximum absolute
    difference to the interpreter (output units); ``memory_bytes``: grids + tables;
    ``reason``: why the exact path did not apply (empty when exact).

    Calls: ``evaluate(mapping)`` (same contract as ``Controller.evaluate``), the positional
    ``compiled(x0, x1, ...)`` (inputs in controller order; a float for one output, a tuple
    otherwise) and, for numba code or the tightest loops, ``compiled.kernel`` (see there).
    """

    controller: Any
    kind: str
    grids: tuple[np.ndarray, ...]
    tables: dict[str, np.ndarray]
    max_error: float = math.nan
    memory_bytes: int = 0
    reason: str = ""

    def __post_init__(self):
        for g in self.grids:
            g.setflags(write=False)
        for t in self.tables.values():
            t.setflags(write=False)
        ctl = self.controller
        set_ = object.__setattr__
        set_(self, "_names", ctl.input_names)
        set_(self, "_outs", ctl.output_names)
        set_(self, "_ranges", [v.range for v in ctl.inputs])
        set_(self, "_clamp", ctl.out_of_range == "clamp")
        set_(self, "_tabs", [self.tables[o] for o in ctl.output_names])
        set_(self, "_floats", (float,) * len(self.grids))
        set_(self, "_kernel", None)
        if len(self.grids) > 2:
            starts = np.cumsum([0] + [len(g) for g in self.grids[:-1]]).astype(np.int64)
            set_(self, "_cat", np.concatenate(self.grids))
            set_(self, "_starts", starts)
            set_(self, "_sizes", np.array([len(g) for g in self.grids]))

    @property
    def kernel(self) -> Callable[..., Any] | None:
        """numba function ``kernel(x0[, x1])`` of floats with the tables baked in.

        Returns a float (one output) or an ndarray of outputs; returns NaN when an input is
        NaN/inf (or out of range with ``out_of_range="raise"``) instead of raising. Callable from
        other ``@njit`` code. Only for 1 or 2 inputs (``None`` otherwise). Compiled on first use
        (not cached on disk: its constants differ per controller).
        """
        if self._kernel is None and len(self.grids) <= 2:
            object.__setattr__(self, "_kernel", _make_kernel(self))
        return self._kernel

    # -- checks -----------------------------------------------------------------------------
    def _check_scalar(self, name: str, x: float, lo: float, hi: float) -> float:
        if not math.isfinite(x):
            raise InputError(f"input {name!r} is not finite ({x})")
        if (x < lo or x > hi) and not self._clamp:
            raise InputError(f"input {name!r} = {x:g} is outside its range [{lo:g}, {hi:g}]")
        return x

    # -- evaluation -------------------------------------------------------------------------
    def _scalar(self, xs: list[float]) -> list[float]:
        for name, x, (lo, hi) in zip(self._names, xs, self._ranges, strict=True):
            self._check_scalar(name, x, lo, hi)
        kernel = self.kernel
        if kernel is None:
            return [float(v[0]) for v in self._batch([np.array([x]) for x in xs])]
        v = kernel(*xs)
        return [v] if len(self._outs) == 1 else v.tolist()

    def _batch(self, cols: list[np.ndarray]) -> list[np.ndarray]:
        from fuzzyarm.fuzzy import kernels  # numba is imported on first evaluation only

        g = self.grids
        outs = []
        for t in self._tabs:
            out = np.empty(len(cols[0]))
            if len(g) == 1:
                kernels.interp1_batch(g[0], t, cols[0], out)
            elif len(g) == 2:
                kernels.interp2_batch(g[0], g[1], t, cols[0], cols[1], out)
            else:
                x = np.ascontiguousarray(np.stack(cols, axis=1))
                kernels.interpn_batch(self._cat, self._starts, self._sizes, t.ravel(), x, out)
            outs.append(out)
        return outs

    def _plain(self, xs):
        """``xs`` as floats if they are all plain numbers, else None (cheap when all floats)."""
        types = tuple(map(type, xs))
        if types == self._floats:
            return xs
        if len(types) == len(self._floats) and all(t in NUMBER_TYPES for t in types):
            try:
                return [float(x) for x in xs]
            except OverflowError:  # an integer beyond float range: evaluate() says which
                return None
        return None

    def __call__(self, *xs):
        """Positional call in input order: a float (one output) or a tuple of floats.

        Array arguments give arrays (broadcast shape).
        """
        kernel = self._kernel or self.kernel
        if kernel is not None and (plain := self._plain(xs)) is not None:
            v = kernel(*plain)
            if len(self._outs) == 1:
                if v == v:
                    return v
            elif not np.isnan(v).any():
                return tuple(v.tolist())
        if len(xs) != len(self._names):
            raise InputError(f"expected {len(self._names)} inputs ({', '.join(self._names)})")
        out = self.evaluate(dict(zip(self._names, xs, strict=True)))
        vals = [out[o] for o in self._outs]
        return vals[0] if len(vals) == 1 else tuple(vals)

    def evaluate(self, inputs: Mapping[str, Any]) -> dict[str, Any]:
        """Same contract as ``Controller.evaluate``: floats for scalars, arrays otherwise."""
        names = self._names
        kernel = self._kernel
        if kernel is not None and type(inputs) is dict and len(inputs) == len(names):
            try:
                xs = [inputs[n] for n in names]
            except KeyError:
                xs = None
            plain = None if xs is None else self._plain(xs)
            if plain is not None:
                v = kernel(*plain)
                if len(self._outs) == 1:
                    if v == v:
                        return {self._outs[0]: v}
                elif not np.isnan(v).any():
                    return dict(zip(self._outs, v.tolist(), strict=True))
        if not isinstance(inputs, Mapping):
            raise InputError(f"inputs must be a mapping of name to value, got {inputs!r}")
        if len(inputs) == len(names) and all(type(inputs.get(n)) in NUMBER_TYPES for n in names):
            values = []
            for n in names:
                try:
                    values.append(float(inputs[n]))
                except OverflowError:
                    raise InputError(f"input {n!r} is too large for a float") from None
            return dict(zip(self._outs, self._scalar(values), strict=True))
        cols, shape, scalar = input_columns(inputs, names)
        cols = [np.ascontiguousarray(x) for x in cols]
        for n, x, (lo, hi) in zip(names, cols, self._ranges, strict=True):
            check_column(n, x, lo, hi, outside_ok=self._clamp)
        outs = self._batch(cols)
        if scalar:
            return {o: float(v[0]) for o, v in zip(self._outs, outs, strict=True)}
        return {o: v.reshape(shape) for o, v in zip(self._outs, outs, strict=True)}


def _make_kernel(compiled: CompiledController):
    """Generate the scalar numba kernel with grids, tables and ranges as constants."""
    from numba import njit

    from fuzzyarm.fuzzy import kernels

    interp1, interp2 = kernels.interp1, kernels.interp2
    clamp = compiled._clamp
    (lo0, hi0), *rest = compiled._ranges
    g0 = np.array(compiled.grids[0])
    tabs = [np.array(t) for t in compiled._tabs]
    multi = len(tabs) > 1
    nan = math.nan

    def bad(x, lo, hi):
        return not (-math.inf < x < math.inf) or (not clamp and (x < lo or x > hi))

    bad = njit(bad)
    if len(compiled.grids) == 1:
        if multi:
            stack = np.ascontiguousarray(np.stack(tabs))

            def kernel(x0):
                out = np.empty(stack.shape[0])
                for k in range(stack.shape[0]):
                    out[k] = nan if bad(x0, lo0, hi0) else interp1(g0, stack[k], x0)
                return out
        else:
            t0 = tabs[0]

            def kernel(x0):
                return nan if bad(x0, lo0, hi0) else interp1(g0, t0, x0)
    else:
        (lo1, hi1) = rest[0]
        g1 = np.array(compiled.grids[1])
        if multi:
            stack = np.ascontiguousarray(np.stack(tabs))

            def kernel(x0, x1):
                out = np.empty(stack.shape[0])
                invalid = bad(x0, lo0, hi0) or bad(x1, lo1, hi1)
                for k in range(stack.shape[0]):
                    out[k] = nan if invalid else interp2(g0, g1, stack[k], x0, x1)
                return out
        else:
            t0 = tabs[0]

            def kernel(x0, x1):
                if bad(x0, lo0, hi0) or bad(x1, lo1, hi1):
                    return nan
                return interp2(g0, g1, t0, x0, x1)

    return njit(kernel)


# ------------------------------------------------------------------------------ building


def _breakpoints(var) -> np.ndarray:
    """Grid of all term breakpoints of an input inside its range, plus the range ends."""
    lo, hi = var.range
    pts = [lo, hi]
    for t in var.terms:
        if t.mf.piecewise_linear:
            pts.extend(p[0] for p in t.mf.points() if lo < p[0] < hi)
    return np.unique(np.array(pts, dtype=float))


def _structural_reason(ctl) -> str:
    """Why the controller cannot be exactly multilinear by its form ("" if it can)."""
    if ctl.plan().general_reason:
        return ctl.plan().general_reason
    for var in ctl.inputs:
        for t in var.terms:
            if not (t.mf.piecewise_linear and t.mf.is_continuous()):
                return f"input {var.name!r}, term {t.name!r} is not continuous piecewise-linear"
    for var in ctl.outputs:
        if var.defuzzifier not in ("wa", "tsk", "cog"):
            return f"output {var.name!r} uses defuzzifier {var.defuzzifier!r}"
        for t in var.terms:
            if not isinstance(t.mf, Singleton | Constant):
                return f"output {var.name!r}, term {t.name!r} is not a singleton/constant"
    for block in ctl.blocks:
        for i, rule in enumerate(block.rules, start=1):
            lits = literals(rule.antecedent)
            where = f"rule {i} of block {block.name!r}"
            if lits is None:
                return f"{where} is not a conjunction of (negated) atoms"
            variables = [a.variable for a, _ in lits]
            if len(set(variables)) != len(variables):
                return f"{where} uses an input twice"
            if block.and_op == "min" and len(lits) > 1:
                return f"{where}: AND MIN over several inputs is not multilinear"
    return ""


def _max_reason(ctl, grids) -> str:
    """For ``max`` accumulation: a term with two rules non-zero in one cell breaks exactness."""
    cells = math.prod(max(len(g) - 1, 1) for g in grids)
    if cells > 2_000_000:
        return "too many grid cells to verify max accumulation"
    masks = {}
    for var, g in zip(ctl.inputs, grids, strict=True):
        for t in var.terms:
            y = t.mf.degrees(g)
            nz = (y[:-1] > 0) | (y[1:] > 0) if len(g) > 1 else y > 0
            nn = (y[:-1] < 1) | (y[1:] < 1) if len(g) > 1 else y < 1
            masks[(var.name, t.name, False)] = nz
            masks[(var.name, t.name, True)] = nn
    shape = tuple(max(len(g) - 1, 1) for g in grids)
    index = {v.name: i for i, v in enumerate(ctl.inputs)}
    for block in ctl.blocks:
        if block.accumulation != "max":
            continue
        counts: dict[tuple[str, str], np.ndarray] = {}
        for rule in block.rules:
            m = np.ones(shape, dtype=np.int32)
            for atom, neg in literals(rule.antecedent):
                view = [1] * len(shape)
                view[index[atom.variable]] = shape[index[atom.variable]]
                m = m * masks[(atom.variable, atom.term, neg)].reshape(view)
            for cons in rule.consequents:
                counts[cons] = counts.get(cons, 0) + m
        for (vname, tname), c in counts.items():
            if np.max(c) > 1:
                return (
                    f"accumulation 'max': several rules concluding {vname} IS {tname} "
                    "overlap in one cell"
                )
    return ""


def exactness(ctl: Controller, grids: tuple[np.ndarray, ...] | None = None) -> str:
    """Reason the exact multilinear path does not apply, or "" if it does (structurally).

    The node check (constant denominator, bounded sums) is done by ``compile_controller``.
    """
    reason = _structural_reason(ctl)
    if reason:
        return reason
    grids = grids if grids is not None else tuple(_breakpoints(v) for v in ctl.inputs)
    return _max_reason(ctl, grids)


def _node_inputs(ctl, grids) -> dict[str, np.ndarray]:
    mesh = np.meshgrid(*grids, indexing="ij")
    return {v.name: m for v, m in zip(ctl.inputs, mesh, strict=True)}


def _node_reason(ctl, grids) -> str:
    """Check the denominator is constant and bounded sums do not saturate at the nodes."""
    plan = ctl.plan()
    mesh = _node_inputs(ctl, grids)
    cols = [mesh[n].reshape(-1) for n in ctl.input_names]
    w = plan.strengths(cols)
    for out in plan.fast.outputs:
        raw = out.incidence @ w  # per-term plain sums
        if out.accumulation == "bsum" and np.max(raw, initial=0.0) > 1.0 + _TOL:
            return f"output {out.name!r}: bounded sum saturates at a grid node"
        # nsum rescales numerator and denominator alike, so the plain sum is what must be constant
        denom = (out.term_degrees(w) if out.accumulation == "max" else raw).sum(axis=0)
        if denom.size and np.ptp(denom) > _TOL * max(1.0, float(np.max(denom))):
            return (
                f"output {out.name!r}: the sum of rule strengths varies over the grid "
                f"({np.min(denom):.6g} to {np.max(denom):.6g}), so the weighted average is "
                "not multilinear"
            )
    return ""


def _tables(ctl, grids) -> dict[str, np.ndarray]:
    size = math.prod(len(g) for g in grids)
    if size > MAX_NODES:
        raise DefinitionError(
            f"controller {ctl.name!r}: a table of {size} nodes per output is too large "
            f"(limit {MAX_NODES}); lower the resolution"
        )
    mesh = _node_inputs(ctl, grids)
    out = ctl.evaluate({n: mesh[n].reshape(-1) for n in ctl.input_names})
    shape = tuple(len(g) for g in grids)
    return {
        o: np.ascontiguousarray(np.asarray(out[o], dtype=float).reshape(shape))
        for o in ctl.output_names
    }


def _check_points(ctl, grids, n: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Seeded random points in the input ranges plus the centres of (up to n) grid cells."""
    rng = np.random.default_rng(seed)
    cols = []
    for v, g in zip(ctl.inputs, grids, strict=True):
        lo, hi = v.range
        centres = g[:-1] + 0.5 * np.diff(g) if len(g) > 1 else g
        rand = rng.uniform(lo, hi, n)
        cols.append(np.concatenate([rand, rng.choice(centres, size=n)]))
    if len(grids) == 1:
        g = grids[0]
        cols[0] = np.concatenate([cols[0], g[:-1] + 0.5 * np.diff(g), g])
    return dict(zip(ctl.input_names, cols, strict=True))


def _measure(compiled: CompiledController, ctl, check: dict[str, np.ndarray]) -> float:
    """Largest |interpreter − compiled|; NaN on both sides (a NaN default) agrees, NaN on one
    side only counts as an infinite error."""
    ref = ctl.evaluate(check)
    got = compiled.evaluate(check)
    worst = 0.0
    for o in ctl.output_names:
        a, b = np.asarray(ref[o], dtype=float), np.asarray(got[o], dtype=float)
        both = np.isnan(a) & np.isnan(b)
        diff = np.where(both, 0.0, np.abs(a - b))
        worst = max(worst, float(np.max(np.where(np.isnan(diff), np.inf, diff), initial=0.0)))
    return worst


def compile_controller(
    ctl: Controller, resolution: int = 201, check_points: int = 20000
) -> CompiledController:
    """Compile ``ctl``: exact multilinear interpolation when possible, else a lookup table.

    ``resolution``: points per input of the lookup grid (breakpoints are added to it);
    ``check_points``: random (and as many cell-centre) points used to measure ``max_error``.
    The tables are built without ``diagnostics`` (no warning per node).
    """
    if ctl.diagnostics != "none":
        ctl = replace(ctl, diagnostics="none")
    if not isinstance(resolution, int) or not 2 <= resolution <= MAX_NODES:
        raise DefinitionError(
            f"resolution must be an integer from 2 to {MAX_NODES}, got {_short(resolution)}"
        )
    if not isinstance(check_points, int) or not 0 <= check_points <= MAX_NODES:
        raise DefinitionError(
            f"check_points must be an integer from 0 to {MAX_NODES}, got {_short(check_points)}"
        )
    for var in ctl.inputs:
        lo, hi = var.range
        if not math.isfinite(hi - lo):
            raise DefinitionError(
                f"controller {ctl.name!r}: input {var.name!r} has a range [{lo:g}, {hi:g}] too "
                "wide to compile (its width overflows a float); evaluate it with the interpreter "
                "or give a narrower range"
            )
    grids = tuple(_breakpoints(v) for v in ctl.inputs)
    reason = exactness(ctl, grids) or _node_reason(ctl, grids)
    if reason:
        return _lookup(ctl, resolution, check_points, reason)
    compiled = _build(ctl, "multilinear", grids, check_points, "")
    scale = max(1.0, *(float(np.max(np.abs(t), initial=0.0)) for t in compiled.tables.values()))
    if not compiled.max_error <= 1e-12 * scale:  # never trust the theory without checking it
        reason = f"exact path failed verification (error {compiled.max_error:.3g})"
        return _lookup(ctl, resolution, check_points, reason)
    return compiled


def _short(value: Any) -> str:
    """``repr(value)``, shortened to 40 characters for messages (huge integers)."""
    text = repr(value) if not isinstance(value, int) or abs(value) < 10**30 else "a huge integer"
    return text if len(text) <= 40 else text[:37] + "..."


def _lookup(ctl, resolution: int, check_points: int, reason: str) -> CompiledController:
    size = resolution ** len(ctl.inputs)
    if size > MAX_NODES:
        raise DefinitionError(
            f"controller {ctl.name!r}: a lookup table of {resolution} points per input for "
            f"{len(ctl.inputs)} inputs is too large (limit {MAX_NODES} nodes); lower the "
            f"resolution ({reason})"
        )
    grids = tuple(
        np.unique(np.concatenate([np.linspace(*v.range, resolution), _breakpoints(v)]))
        for v in ctl.inputs
    )
    return _build(ctl, "lookup", grids, check_points, reason)


def _build(ctl, kind: str, grids, check_points: int, reason: str) -> CompiledController:
    tables = _tables(ctl, grids)
    memory = sum(g.nbytes for g in grids) + sum(t.nbytes for t in tables.values())
    compiled = CompiledController(ctl, kind, grids, tables, memory_bytes=memory, reason=reason)
    error = _measure(compiled, ctl, _check_points(ctl, grids, check_points))
    object.__setattr__(compiled, "max_error", error)
    return compiled
