"""The general evaluator: fuzzylite's inference semantics, rule by rule, vectorised over points.

Used (through :class:`fuzzyarm.fuzzy.inference.Plan`) for controllers outside the fast path:
hedges, operators beyond min/prod/max/probor/bsum, Tsukamoto or weighted-sum outputs, formula
(``Function``) consequents, ``lock_previous``/``lock_range`` outputs, midpoint integration, and
chained controllers, where an output appears in another rule's antecedent. :func:`reason` says
which of these applies ("" if none).

Semantics, for N points at once:

* rules run in dependency order: a rule reading output ``y`` runs after every rule concluding
  ``y`` (otherwise in block and file order); a cycle is a ``DefinitionError``;
* an atom on an input is its hedged membership degree; on an output, the hedged degree of that
  output term accumulated so far (0 before any rule concluded it);
* firing strength = weight × antecedent (the block's t-norm / s-norm, left to right); every
  consequent records (term, strength) in its output, in order;
* weighted defuzzifiers group the records by term with the accumulation s-norm (``sum`` for
  ``nsum``) and return Σ A_t z_t / Σ A_t (``ws``: Σ A_t z_t), with z_t the constant, linear or
  formula value, the term's inverse at A_t (``tsukamoto``) or its centroid (``wa``);
* integrating defuzzifiers build the output set ⊕_records (A ⊗ μ_t(z)) — ⊗ the block's
  activation t-norm, ⊕ the accumulation s-norm — on ``resolution`` points (``midpoint``: cell
  midpoints and Σ z μ / Σ μ, as fuzzylite; ``trapezoid``: ends included, trapezoidal rule);
* a result that is not a number (no rule fired, or 0/0) is replaced by the previous point's
  value when ``lock_previous`` is set, then by ``default`` unless that is NaN; ``lock_range``
  clips to the output range.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzyarm.errors import DefinitionError
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import Constant, Linear, Singleton
from fuzzyarm.fuzzy.model import And, Is, Not, atoms
from fuzzyarm.fuzzy.norms import HEDGES, SNORMS, TNORMS

__all__ = ["GeneralPlan", "reason"]

_FAST_AND = ("prod", "min")
_FAST_OR = ("max", "probor", "bsum")
_FAST_ACCUMULATION = ("sum", "max", "bsum", "nsum")


def reason(ctl) -> str:
    """Why ``ctl`` needs the general evaluator ("" if the fast path applies)."""
    outputs = set(ctl.output_names)
    for block in ctl.blocks:
        for attr, fast in (
            ("and_op", _FAST_AND),
            ("or_op", _FAST_OR),
            ("activation", _FAST_AND),
            ("accumulation", _FAST_ACCUMULATION),
        ):
            if getattr(block, attr) not in fast:
                return f"block {block.name!r} uses {attr} {getattr(block, attr)!r}"
        for rule in block.rules:
            for atom in atoms(rule.antecedent):
                if atom.hedges:
                    return f"rule '{rule}' uses hedges"
                if atom.variable in outputs:
                    return f"rule '{rule}' reads output {atom.variable!r} (chained)"
    for var in ctl.outputs:
        if var.defuzzifier in ("tsukamoto", "ws"):
            return f"output {var.name!r} uses defuzzifier {var.defuzzifier!r}"
        if var.integration != "trapezoid":
            return f"output {var.name!r} uses {var.integration} integration"
        if var.lock_previous or var.lock_range:
            return f"output {var.name!r} locks its previous value or its range"
        if any(isinstance(t.mf, Function) for t in var.terms):
            return f"output {var.name!r} has a formula term"
    for var in ctl.inputs:
        if not var.terms:
            return f"input {var.name!r} has no terms"
    return ""


def _order(ctl) -> list[tuple[Any, Any]]:
    """(block, rule) pairs in dependency order (stable: block and file order otherwise)."""
    items = [(b, r) for b in ctl.blocks for r in b.rules]
    outputs = set(ctl.output_names)
    concludes: dict[str, list[int]] = {}
    for i, (_, r) in enumerate(items):
        for v, _t in r.consequents:
            concludes.setdefault(v, []).append(i)
    needs = [
        {
            j
            for a in atoms(r.antecedent)
            if a.variable in outputs
            for j in concludes.get(a.variable, [])
        }
        for _, r in items
    ]
    done: list[int] = []
    placed: set[int] = set()
    while len(done) < len(items):
        ready = [i for i in range(len(items)) if i not in placed and needs[i] <= placed]
        if not ready:
            stuck = next(i for i in range(len(items)) if i not in placed)
            raise DefinitionError(
                f"controller {ctl.name!r}: rules read outputs in a cycle (rule '{items[stuck][1]}')"
            )
        done.append(ready[0])
        placed.add(ready[0])
    return [items[i] for i in done]


def _grid(var) -> np.ndarray:
    lo, hi = var.range
    if var.integration == "midpoint":
        dx = (hi - lo) / var.resolution
        return lo + (np.arange(var.resolution) + 0.5) * dx
    return np.linspace(lo, hi, var.resolution)


class GeneralPlan:
    """Evaluation of any controller with the semantics above (built by ``Plan``)."""

    def __init__(self, ctl):
        self.ctl = ctl
        self.order = _order(ctl)
        self.implication = {}
        self.accumulation = {}
        for block, rule in self.order:
            for v, _t in rule.consequents:
                self.implication[v] = block.activation
                self.accumulation[v] = block.accumulation
        self.grids = {v.name: _grid(v) for v in ctl.outputs}

    def evaluate_columns(self, cols: list[np.ndarray]) -> dict[str, np.ndarray]:
        """Crisp outputs (N,) for validated input columns (N,) in controller order."""
        ctl = self.ctl
        n = len(cols[0]) if cols else 1
        values = dict(zip(ctl.input_names, cols, strict=True))
        records: dict[str, list[tuple[int, np.ndarray]]] = {v: [] for v in ctl.output_names}
        grouped: dict[str, dict[int, np.ndarray]] = {v: {} for v in ctl.output_names}
        inputs = {v.name: v for v in ctl.inputs}
        outputs = {v.name: v for v in ctl.outputs}

        def atom(a: Is) -> np.ndarray:
            if a.term is None:
                y = np.full(n, np.nan)
            elif a.variable in inputs:
                y = inputs[a.variable].term(a.term).mf.degrees(values[a.variable])
            else:
                index = outputs[a.variable].term_names.index(a.term)
                y = grouped[a.variable].get(index, np.zeros(n))
            for h in reversed(a.hedges):
                y = HEDGES[h](y)
            return np.broadcast_to(y, (n,))

        def expr(e, block) -> np.ndarray:
            if isinstance(e, Is):
                return atom(e)
            if isinstance(e, Not):
                return 1.0 - expr(e.arg, block)
            op = TNORMS[block.and_op] if isinstance(e, And) else SNORMS[block.or_op]
            out = expr(e.args[0], block)
            for arg in e.args[1:]:
                out = op(out, expr(arg, block))
            return out

        for block, rule in self.order:
            w = rule.weight * expr(rule.antecedent, block)
            for v, t in rule.consequents:
                index = outputs[v].term_names.index(t)
                records[v].append((index, w))
                group = grouped[v]
                acc = self.accumulation[v]
                s = SNORMS["sum" if acc == "nsum" else acc]
                group[index] = s(group[index], w) if index in group else w
        result = {}
        for var in ctl.outputs:
            env = {**values, **result}
            with np.errstate(all="ignore"):
                y = self._defuzzify(var, records[var.name], grouped[var.name], env, cols, n)
            result[var.name] = self._finish(var, np.broadcast_to(y, (n,)).astype(float))
        return result

    def _defuzzify(self, var, records, grouped, env, cols, n) -> np.ndarray:
        if not records:
            return np.full(n, np.nan)
        crisp = all(isinstance(t.mf, Singleton | Constant) for t in var.terms)
        if var.defuzzifier in ("wa", "tsk", "tsukamoto", "ws") or crisp:
            num = np.zeros(n)
            den = np.zeros(n)
            for index, a in grouped.items():
                mf = var.terms[index].mf
                if isinstance(mf, Singleton | Constant):
                    z = mf.value
                elif isinstance(mf, Linear):
                    z = mf.value(np.array(cols))
                elif isinstance(mf, Function):
                    z = mf.value(env)
                elif var.defuzzifier == "tsukamoto":
                    z = mf.inverse(a)
                else:
                    from fuzzyarm.fuzzy.inference import term_centroid

                    z = term_centroid(mf, *var.range, var.resolution)
                num = num + a * z
                den = den + a
            if var.defuzzifier == "ws":
                return num
            if var.defuzzifier in ("mom", "som", "lom") and crisp:
                return _crisp_maximum(var, grouped, n)
            return num / den
        return self._set(var, records, n)

    def _set(self, var, records, n) -> np.ndarray:
        z = self.grids[var.name]
        imp = TNORMS[self.implication[var.name]]
        acc = self.accumulation[var.name]
        s = SNORMS["sum" if acc == "nsum" else acc]
        mu = {}
        y = np.zeros((n, len(z)))
        for index, a in records:
            if index not in mu:
                mu[index] = var.terms[index].mf.degrees(z)[None, :]
            y = s(y, imp(a[:, None], mu[index]))
        if acc == "nsum":
            y = y / np.maximum(1.0, y.max(axis=1, keepdims=True))
        kind = var.defuzzifier
        if kind in ("mom", "som", "lom"):
            top = (y > 0) & (y == y.max(axis=1, keepdims=True))
            hit = np.where(top, z, np.nan)
            f = {"mom": np.nanmean, "som": np.nanmin, "lom": np.nanmax}[kind]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                return f(hit, axis=1)
        if var.integration == "midpoint":
            if kind == "cog":
                return (y * z).sum(axis=1) / y.sum(axis=1)
            cum = np.cumsum(y, axis=1)
            total = cum[:, -1:]
            k = np.argmax(cum >= 0.5 * total, axis=1)
            return np.where(total[:, 0] > 0, z[k], np.nan)
        dz = np.diff(z)
        seg = 0.5 * (y[:, :-1] + y[:, 1:]) * dz
        area = seg.sum(axis=1)
        if kind == "cog":
            zm = 0.5 * (z[:-1] + z[1:])
            moment = (seg * zm).sum(axis=1) + ((y[:, 1:] - y[:, :-1]) * dz**2 / 12.0).sum(axis=1)
            return moment / area
        cum = np.concatenate([np.zeros((n, 1)), np.cumsum(seg, axis=1)], axis=1)
        half = 0.5 * area
        k = np.clip((cum < half[:, None]).sum(axis=1), 1, len(z) - 1)
        rows = np.arange(n)
        lo, hi = cum[rows, k - 1], cum[rows, k]
        frac = (half - lo) / np.where(hi > lo, hi - lo, 1.0)
        return np.where(area > 0, z[k - 1] + frac * dz[k - 1], np.nan)

    @staticmethod
    def _finish(var, y: np.ndarray) -> np.ndarray:
        y = np.array(y, dtype=float)
        if var.lock_previous:
            previous = np.nan
            for i in range(len(y)):
                if np.isnan(y[i]):
                    y[i] = previous
                else:
                    previous = y[i]
        if not np.isnan(var.default):
            y[~np.isfinite(y)] = var.default
        if var.lock_range:
            y = np.clip(y, *var.range)
        return y

    def evaluate(self, cols: list[np.ndarray], shape: tuple, scalar: bool) -> dict[str, Any]:
        out = self.evaluate_columns(cols)
        if scalar:
            return {k: float(v[0]) for k, v in out.items()}
        return {k: v.reshape(shape) for k, v in out.items()}


def _crisp_maximum(var, grouped: Mapping[int, np.ndarray], n: int) -> np.ndarray:
    """Mean/smallest/largest of maximum over point-mass terms."""
    idx = sorted(grouped)
    a = np.array([grouped[i] for i in idx])
    vals = np.array([var.terms[i].mf.value for i in idx])[:, None]
    top = a.max(axis=0)
    hit = (a >= top) & (top > 0)
    if var.defuzzifier == "som":
        u = np.where(hit, vals, np.inf).min(axis=0)
    elif var.defuzzifier == "lom":
        u = np.where(hit, vals, -np.inf).max(axis=0)
    else:
        u = (hit * vals).sum(axis=0) / np.maximum(hit.sum(axis=0), 1)
    return np.where(top > 0, u, np.nan)
