"""The fast evaluator: vectorised inference for the common controller form.

Applies when :func:`fuzzyarm.fuzzy.general.reason` finds nothing beyond it (min/prod AND,
max/probor/bsum OR, min/prod activation, sum/max/bsum/nsum accumulation, no hedges, no
chaining). A :class:`FastPlan` is built once per controller (precomputed NumPy breakpoint
arrays, rule index tables, consequent incidence matrices) and then evaluates any number of
input points at once: every input is a flat column (N,), so a scalar call is simply N = 1.

Semantics (FCL, IEC 61131-7):

* firing strength of a rule = weight × antecedent degree (``and_op``/``or_op``, NOT = 1 − x);
* accumulation per output term: ``max`` keeps the strongest rule concluding the term, ``sum``
  adds them, ``bsum`` = min(1, sum), ``nsum`` = sum / max(1, largest sum);
* ``wa``/``tsk``: Σ_t A_t z_t / Σ_t A_t with z_t the singleton/constant value, the linear TSK
  value, or the centroid of a fuzzy term;
* ``cog``/``bisector``/``mom``/``som``/``lom``: the rule outputs (scaled by ``prod`` or clipped
  by ``min`` activation) are accumulated into one fuzzy set sampled on ``resolution`` points of
  the output range (trapezoidal rule, or the samples alone for ``integration="points"``); a
  maximum is one within a relative 1e-12 of the largest degree (exact under ``"points"``);
  all-singleton outputs are treated as point masses (cog = weighted average).

When no rule fires (Σ A = 0, or an empty accumulated set) the output's ``default`` is returned.
"""

from __future__ import annotations

import bisect

import numpy as np

from fuzzyarm.fuzzy.bounds import check_spans
from fuzzyarm.fuzzy.conditions import And, Is, Not, Or, has_not, literals
from fuzzyarm.fuzzy.defuzzify import (
    TIE,
    maximum_of_points,
    sampled_value,
    set_value,
    term_centroid,
)
from fuzzyarm.fuzzy.membership import Constant, Linear, Singleton
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["FastPlan"]

_SET_CHUNK = 2_000_000  # max elements of one (points × terms × resolution) work array


class _Fuzzifier:
    """Degrees of all terms of one input variable: x (N,) → (T, N)."""

    def __init__(self, var):
        check_spans(var)
        mfs = [t.mf for t in var.terms]
        self.merged = all(mf.piecewise_linear and mf.is_continuous() for mf in mfs)
        if self.merged:
            # every term is linear between consecutive breakpoints of the union
            xs = np.unique(np.concatenate([[p[0] for p in mf.points()] for mf in mfs]))
            self.xs = xs
            self.Y = np.array([mf.degrees(xs) for mf in mfs])
            self.dY = np.diff(self.Y, axis=1)
            self.dx = np.diff(xs)
            self.xs_list = xs.tolist()
            self.y0 = np.ascontiguousarray(self.Y.T[:-1, :, None])  # (K-1, T, 1) per segment
            self.dy0 = np.ascontiguousarray(self.dY.T[:, :, None])
        else:
            self.mfs = mfs

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if not self.merged:
            return np.array([mf.degrees(x) for mf in self.mfs]).reshape(len(self.mfs), -1)
        if len(self.xs) == 1:
            return np.repeat(self.Y, len(x), axis=1)
        if len(x) == 1:  # cheap scalar path
            return self.scalar(float(x[0]))
        k = np.searchsorted(self.xs, x, side="right") - 1
        np.minimum(np.maximum(k, 0, out=k), len(self.xs) - 2, out=k)
        with np.errstate(over="ignore"):  # far beyond the end points: inf, clipped to 1
            t = (x - self.xs[k]) / self.dx[k]
        np.minimum(np.maximum(t, 0.0, out=t), 1.0, out=t)
        return self.Y[:, k] + self.dY[:, k] * t

    def scalar(self, x: float) -> np.ndarray:
        """Degrees (T, 1) at one point."""
        xs = self.xs_list
        k = min(max(bisect.bisect_right(xs, x) - 1, 0), len(xs) - 2)
        t = min(max((x - xs[k]) / (xs[k + 1] - xs[k]), 0.0), 1.0)
        return self.y0[k] + self.dy0[k] * t


def _and(op: str, args: list[np.ndarray]) -> np.ndarray:
    out = args[0]
    for a in args[1:]:
        out = out * a if op == "prod" else np.minimum(out, a)
    return out


def _or(op: str, args: list[np.ndarray]) -> np.ndarray:
    out = args[0]
    for a in args[1:]:
        if op == "max":
            out = np.maximum(out, a)
        elif op == "probor":
            out = out + a - out * a
        else:
            out = np.minimum(1.0, out + a)
    return out


def _eval_expr(expr, degrees, block) -> np.ndarray:
    if isinstance(expr, Is):
        return degrees[expr.variable][expr.term]
    if isinstance(expr, Not):
        return 1.0 - _eval_expr(expr.arg, degrees, block)
    args = [_eval_expr(a, degrees, block) for a in expr.args]
    if isinstance(expr, And):
        return _and(block.and_op, args)
    if isinstance(expr, Or):
        return _or(block.or_op, args)
    raise DefinitionError(f"unknown rule expression {expr!r}")


class _Block:
    """Firing strengths of one rule block: degree rows (M, N) → (R, N)."""

    def __init__(self, block, row_of: dict[tuple[str, str], int], n_rows: int, with_not: bool):
        self.block = block
        self.weights = np.array([r.weight for r in block.rules])[:, None]
        lits = [literals(r.antecedent) for r in block.rules]
        self.fast = all(lit is not None for lit in lits)
        if self.fast and block.rules:
            width = max(len(lit) for lit in lits)
            ones = 2 * n_rows if with_not else n_rows  # index of the all-ones row
            idx = np.full((len(lits), width), ones, dtype=np.intp)
            for i, lit in enumerate(lits):
                for j, (atom, negated) in enumerate(lit):
                    idx[i, j] = row_of[(atom.variable, atom.term)] + (n_rows if negated else 0)
            self.idx = idx

    def fire(self, rows: np.ndarray, degrees_by_name) -> np.ndarray:
        """rows: [degrees (M, N); 1 − degrees (M, N) if any rule negates; ones (1, N)]."""
        if not self.block.rules:
            return np.zeros((0, rows.shape[1]))
        if self.fast:
            g = rows[self.idx]  # (R, L, N)
            reduce = np.multiply.reduce if self.block.and_op == "prod" else np.minimum.reduce
            w = reduce(g, axis=1)
        else:
            w = np.array(
                [_eval_expr(r.antecedent, degrees_by_name, self.block) for r in self.block.rules]
            )
        return w * self.weights


class _Output:
    """Accumulation and defuzzification of one output variable."""

    def __init__(
        self,
        var,
        rules_terms: list[tuple[int, int]],
        n_rules: int,
        accumulation: str,
        activation: str,
    ):
        self.var = var
        self.name = var.name
        self.default = var.default
        self.kind = var.defuzzifier
        self.accumulation = accumulation
        self.activation = activation
        n_terms = len(var.terms)
        self.incidence = np.zeros((n_terms, n_rules))
        for r, t in rules_terms:
            self.incidence[t, r] = 1.0
        self.rule_idx = np.array([r for r, _ in rules_terms], dtype=np.intp)
        self.rule_term = np.array([t for _, t in rules_terms], dtype=np.intp)
        per_term = self.incidence.sum(axis=1)
        self.grouped_max = accumulation == "max" and bool(np.any(per_term > 1))
        if self.grouped_max:
            order = np.argsort(self.rule_term, kind="stable")
            self.max_rules = self.rule_idx[order]
            terms_sorted = self.rule_term[order]
            self.max_terms, self.max_starts = np.unique(terms_sorted, return_index=True)
        mfs = [t.mf for t in var.terms]
        lo, hi = var.range
        self.point_masses = all(isinstance(mf, Singleton | Constant) for mf in mfs)
        if self.kind in ("wa", "tsk") or self.point_masses:
            self.values = np.zeros(n_terms)
            self.linear = []
            for i, t in enumerate(var.terms):
                if isinstance(t.mf, Linear):
                    self.linear.append((i, t.mf))
                else:
                    try:
                        self.values[i] = term_centroid(t.mf, lo, hi, var.resolution)
                    except DefinitionError as exc:
                        raise DefinitionError(
                            f"variable {var.name!r}, term {t.name!r}: {exc}"
                        ) from None
        else:
            self.z = np.linspace(lo, hi, var.resolution)
            self.mz = np.array([mf.degrees(self.z) for mf in mfs])  # (T, Z)

    def term_degrees(self, w: np.ndarray) -> np.ndarray:
        """Per-term accumulated degrees A (T, N) from rule strengths w (R, N)."""
        if self.accumulation == "max" and self.grouped_max:
            out = np.zeros((len(self.var.terms), w.shape[1]))
            out[self.max_terms] = np.maximum.reduceat(w[self.max_rules], self.max_starts, axis=0)
            return out
        a = self.incidence @ w
        if self.accumulation == "bsum" and (self.kind in ("wa", "tsk") or self.point_masses):
            np.minimum(a, 1.0, out=a)
        elif self.accumulation == "nsum" and (self.kind in ("wa", "tsk") or self.point_masses):
            a = a / np.maximum(1.0, a.max(axis=0, initial=0.0))
        return a

    def defuzzify(self, w: np.ndarray, x: list[np.ndarray]) -> np.ndarray:
        if self.kind in ("wa", "tsk") or self.point_masses:
            return self._weighted(self.term_degrees(w), x)
        n = w.shape[1]
        out = np.empty(n)
        per_rule = self.activation == "min" and self.accumulation != "max"
        size = (len(self.rule_idx) if per_rule else len(self.var.terms)) * len(self.z)
        step = max(1, _SET_CHUNK // max(1, size))
        for s in range(0, n, step):
            out[s : s + step] = self._set_defuzz(self._aggregate(w[:, s : s + step], per_rule))
        return out

    def _weighted(self, a: np.ndarray, x: list[np.ndarray]) -> np.ndarray:
        if self.kind in ("mom", "som", "lom"):
            u = maximum_of_points(self.kind, a, self.values, tolerance=TIE)
            return np.where(np.isnan(u), self.default, u)
        if a.shape[1] == 1 and not self.linear:  # cheap scalar path
            total = float(np.add.reduce(a[:, 0]))
            return np.array([float(self.values @ a[:, 0]) / total if total > 0 else self.default])
        total = np.add.reduce(a, axis=0)
        num = self.values @ a
        for i, lin in self.linear:
            num = num + a[i] * lin.value(x)
        fired = total > 0
        return np.where(fired, num / np.where(fired, total, 1.0), self.default)

    def _aggregate(self, w: np.ndarray, per_rule: bool) -> np.ndarray:
        """Accumulated output set (N, Z) for rule strengths w (R, N)."""
        if per_rule:  # min activation with an additive accumulation: Σ_r min(α_r, μ_t(r))
            s = np.minimum(w[self.rule_idx][:, :, None], self.mz[self.rule_term][:, None, :])
            s = s.sum(axis=0)
        else:
            a = self.term_degrees(w)[:, :, None]  # (T, N, 1), plain sum or max per term
            act = (
                a * self.mz[:, None, :]
                if self.activation == "prod"
                else np.minimum(a, self.mz[:, None, :])
            )
            s = act.max(axis=0) if self.accumulation == "max" else act.sum(axis=0)
        if self.accumulation == "bsum":
            np.minimum(s, 1.0, out=s)
        elif self.accumulation == "nsum":
            s = s / np.maximum(1.0, s.max(axis=1, keepdims=True))
        return s

    def _set_defuzz(self, s: np.ndarray) -> np.ndarray:
        z = self.z
        if self.var.integration == "points":
            u = sampled_value(self.kind, z, s)
            return np.where(np.isnan(u), self.default, u)
        if self.kind in ("mom", "som", "lom"):
            top = s.max(axis=1, keepdims=True)
            hit = (s >= top - TIE * top) & (top > 0)
            if self.kind == "som":
                u = z[np.argmax(hit, axis=1)]
            elif self.kind == "lom":
                u = z[len(z) - 1 - np.argmax(hit[:, ::-1], axis=1)]
            else:
                u = (hit * z).sum(axis=1) / np.maximum(hit.sum(axis=1), 1)
            return np.where(top[:, 0] > 0, u, self.default)
        u = set_value(self.kind, z, s)
        return np.where(np.isnan(u), self.default, u)


class _ScalarPath:
    """One point in plain Python floats, for the common controller form.

    NumPy costs about a microsecond per operation on tiny arrays, so for a single point plain
    floats are several times cheaper. Applies when every input is a continuous piecewise-linear
    partition (merged fuzzifier), every rule a conjunction of literals, and every output a
    weighted average without linear TSK terms; the result equals the array path to rounding.
    """

    def __init__(self, plan: FastPlan):
        self.inputs = []
        for f in plan.fuzzifiers:
            segments = [(f.Y[:, k].tolist(), f.dY[:, k].tolist()) for k in range(len(f.xs) - 1)]
            self.inputs.append((f.xs_list, segments))
        self.with_not = plan.with_not
        self.rules = []
        for b in plan.blocks:
            prod = b.block.and_op == "prod"
            for idx, weight in zip(b.idx.tolist(), b.weights[:, 0].tolist(), strict=True):
                self.rules.append((idx, weight, prod))
        self.outputs = [
            (
                list(zip(o.rule_idx.tolist(), o.rule_term.tolist(), strict=True)),
                o.values.tolist(),
                o.accumulation,
                o.default,
            )
            for o in plan.outputs
        ]

    @staticmethod
    def applies(plan: FastPlan) -> bool:
        return (
            all(f.merged and len(f.xs) > 1 for f in plan.fuzzifiers)
            and all(b.fast and b.block.rules for b in plan.blocks)
            and all(
                (o.kind in ("wa", "tsk") or (o.kind == "cog" and o.point_masses)) and not o.linear
                for o in plan.outputs
            )
        )

    def __call__(self, xs: list[float]) -> list[float]:
        deg: list[float] = []
        for (grid, segments), x in zip(self.inputs, xs, strict=True):
            k = min(max(bisect.bisect_right(grid, x) - 1, 0), len(grid) - 2)
            t = min(max((x - grid[k]) / (grid[k + 1] - grid[k]), 0.0), 1.0)
            y0, dy = segments[k]
            deg += [a + b * t for a, b in zip(y0, dy, strict=True)]
        if self.with_not:
            deg += [1.0 - d for d in deg]
        deg.append(1.0)
        w = []
        for idx, weight, prod in self.rules:
            if prod:
                v = deg[idx[0]]
                if v == 0.0:  # most rules of a partition do not fire: skip them early
                    w.append(0.0)
                    continue
                for i in idx[1:]:
                    v *= deg[i]
            else:
                v = min([deg[i] for i in idx])
            w.append(v * weight)
        out = []
        for pairs, values, accumulation, default in self.outputs:
            a = [0.0] * len(values)
            if accumulation == "max":
                for r, t in pairs:
                    a[t] = max(a[t], w[r])
            else:
                for r, t in pairs:
                    a[t] += w[r]
                if accumulation == "bsum":
                    a = [min(1.0, v) for v in a]
                elif accumulation == "nsum":
                    top = max(1.0, *a)
                    a = [v / top for v in a]
            total = sum(a)
            out.append(
                sum(d * v for d, v in zip(a, values, strict=True)) / total if total > 0 else default
            )
        return out


class FastPlan:
    """The fast evaluation of a controller of the form above (built by ``Plan``)."""

    def __init__(self, ctl):
        self.fuzzifiers = [_Fuzzifier(v) for v in ctl.inputs]
        self.names = ctl.input_names
        self.term_names = [v.term_names for v in ctl.inputs]
        row_of, r = {}, 0
        for v in ctl.inputs:
            for t in v.terms:
                row_of[(v.name, t.name)] = r
                r += 1
        self.n_rows = r
        self._one = np.ones((1, 1))
        self.with_not = any(has_not(rule.antecedent) for rule in ctl.rules)
        self.blocks = [_Block(b, row_of, r, self.with_not) for b in ctl.blocks]
        self.need_dict = any(not b.fast for b in self.blocks)
        rules_terms: dict[str, list[tuple[int, int]]] = {v.name: [] for v in ctl.outputs}
        accumulation = {v.name: "sum" for v in ctl.outputs}
        activation = {v.name: "prod" for v in ctl.outputs}
        k = 0
        for b in ctl.blocks:
            for rule in b.rules:
                for vname, tname in rule.consequents:
                    var = ctl.variable(vname)
                    rules_terms[vname].append((k, var.term_names.index(tname)))
                    accumulation[vname] = b.accumulation
                    activation[vname] = b.activation
                k += 1
        self.n_rules = k
        self.outputs = [
            _Output(v, rules_terms[v.name], k, accumulation[v.name], activation[v.name])
            for v in ctl.outputs
        ]
        #: plain-float evaluation of one point, when the controller's form allows it
        self.scalar_path = _ScalarPath(self) if _ScalarPath.applies(self) else None

    def strengths(self, cols: list[np.ndarray]) -> np.ndarray:
        """Firing strength of every rule (all blocks, in order): (R, N)."""
        deg = [f(x) for f, x in zip(self.fuzzifiers, cols, strict=True)]
        n = len(cols[0])
        parts = deg + [1.0 - d for d in deg] if self.with_not else deg
        rows = np.concatenate([*parts, self._one if n == 1 else np.ones((1, n))], axis=0)
        by_name = None
        if self.need_dict:
            by_name = {
                v: dict(zip(terms, d, strict=True))
                for v, terms, d in zip(self.names, self.term_names, deg, strict=True)
            }
        if len(self.blocks) == 1:
            return self.blocks[0].fire(rows, by_name)
        ws = [b.fire(rows, by_name) for b in self.blocks]
        return np.concatenate(ws, axis=0) if ws else np.zeros((0, n))

    def term_degrees(self, cols: list[np.ndarray]) -> dict[str, np.ndarray]:
        """Accumulated degree of every output term: {output: (T, N)}."""
        w = self.strengths(cols)
        return {o.name: o.term_degrees(w) for o in self.outputs}

    def evaluate_columns(self, cols: list[np.ndarray]) -> dict[str, np.ndarray]:
        """Crisp outputs (N,) for validated input columns (N,) in controller order."""
        w = self.strengths(cols)
        return {o.name: o.defuzzify(w, cols) for o in self.outputs}
