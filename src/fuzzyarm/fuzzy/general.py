"""The general evaluator: fuzzylite's inference semantics, rule by rule, vectorised over points.

Used (through :class:`fuzzyarm.fuzzy.plan.Plan`) for controllers outside the fast path:
hedges, operators beyond min/prod/max/probor/bsum, Tsukamoto or weighted-sum outputs, formula
(``Function``) consequents, ``lock_previous``/``lock_range`` outputs, midpoint integration, and
chained controllers, where an output appears in another rule's antecedent. :func:`reason` says
which of these applies ("" if none).

Semantics, for N points at once:

* rules run in dependency order: a rule reading output ``y`` runs after every rule concluding
  ``y`` (otherwise in block and file order); a cycle is a ``DefinitionError``;
* an atom on an input is its hedged membership degree; on an output, the hedged degree of that
  output term accumulated so far (0 before any rule concluded it);
* firing strength = weight × antecedent (the block's t-norm / s-norm, left to right); the
  block's :class:`~fuzzyarm.fuzzy.model.RuleActivation` chooses, point by point, which rules
  fire (and, ``proportional``, rescales their strengths); a block with a method other than
  ``general`` computes all its strengths before any of its rules concludes; every consequent
  of a rule that fires records (term, strength) in its output, in order, after its conclusion
  hedges (which, as in fuzzylite, carry on to the following consequents);
* weighted defuzzifiers group the records by term with the accumulation s-norm (``sum`` for
  ``nsum``) and return Σ A_t z_t / Σ A_t (``ws``: Σ A_t z_t, NaN when Σ A_t = 0, as
  fuzzylite), the sums over the terms recorded at that point, with z_t the constant, linear or
  formula value, the term's inverse at A_t (``tsukamoto``) or its centroid (``wa``);
* integrating defuzzifiers build the output set ⊕_records (A ⊗ μ_t(z)) — ⊗ the block's
  activation t-norm, ⊕ the accumulation s-norm — on ``resolution`` points (``midpoint``: cell
  midpoints, ``points``: ends included, both defuzzified on the samples alone as fuzzylite and
  MATLAB do; ``trapezoid``: ends included, trapezoidal rule); maxima are exact ties;
* a result that is not a number (no rule fired, or 0/0) is replaced by the previous point's
  value when ``lock_previous`` is set, then by ``default`` unless that is NaN; ``lock_range``
  clips to the output range.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzyarm.fuzzy.conditions import And, Is, Not, atoms
from fuzzyarm.fuzzy.defuzzify import maximum_of_points, sampled_value, set_value, term_centroid
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import Constant, Linear, Singleton
from fuzzyarm.fuzzy.norms import HEDGES, SNORMS, TNORMS
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["GeneralPlan", "reason"]

_FAST = {  # the operators the fast path knows, by RuleBlock attribute
    "and_op": ("prod", "min"),
    "or_op": ("max", "probor", "bsum"),
    "activation": ("prod", "min"),
    "accumulation": ("sum", "max", "bsum", "nsum"),
}


def reason(ctl) -> str:
    """Why ``ctl`` needs the general evaluator ("" if the fast path applies)."""
    outputs = set(ctl.output_names)
    for block in ctl.blocks:
        for attr, value in block.operators.items():
            if value not in _FAST[attr]:
                return f"block {block.name!r} uses {attr} {value!r}"
        for rule in block.rules:
            for atom in atoms(rule.antecedent):
                if atom.hedges:
                    return f"rule '{rule}' uses hedges"
                if atom.variable in outputs:
                    return f"rule '{rule}' reads output {atom.variable!r} (chained)"
            if any(rule.conclusion_hedges):
                return f"rule '{rule}' uses hedges in its conclusion"
        if block.rule_activation.method != "general":
            return f"block {block.name!r} uses rule activation {block.rule_activation.method!r}"
    for var in ctl.outputs:
        if var.defuzzifier in ("tsukamoto", "ws"):
            return f"output {var.name!r} uses defuzzifier {var.defuzzifier!r}"
        if var.integration == "midpoint":
            return f"output {var.name!r} uses midpoint integration"
        if var.lock_previous or var.lock_range:
            return f"output {var.name!r} locks its previous value or its range"
        if any(isinstance(t.mf, Function) for t in var.terms):
            return f"output {var.name!r} has a formula term"
    for var in ctl.inputs:
        if not var.terms:
            return f"input {var.name!r} has no terms"
    return ""


def _units(ctl) -> list[tuple[Any, tuple]]:
    """(block, rules) units in dependency order: one rule each for ``general`` blocks, a
    whole block otherwise (stable: block and file order where dependencies allow)."""
    units = []
    for b in ctl.blocks:
        if b.rule_activation.method == "general":
            units += [(b, (r,)) for r in b.rules]
        elif b.rules:
            units.append((b, b.rules))
    outputs = set(ctl.output_names)
    concludes: dict[str, list[int]] = {}
    for i, (_, rules) in enumerate(units):
        for r in rules:
            for v, _t in r.consequents:
                concludes.setdefault(v, []).append(i)
    needs = [
        {
            j
            for r in rules
            for a in atoms(r.antecedent)
            if a.variable in outputs
            for j in concludes.get(a.variable, [])
        }
        for _, rules in units
    ]
    done: list[int] = []
    placed: set[int] = set()
    while len(done) < len(units):
        ready = [i for i in range(len(units)) if i not in placed and needs[i] <= placed]
        if not ready:
            stuck = next(i for i in range(len(units)) if i not in placed)
            block, rules = units[stuck]
            what = (
                f"rule '{rules[0]}'"
                if block.rule_activation.method == "general"
                else f"block {block.name!r} (rule activation {block.rule_activation.method!r} "
                "takes its rules together)"
            )
            raise DefinitionError(
                f"controller {ctl.name!r}: rules read outputs in a cycle ({what})"
            )
        done.append(ready[0])
        placed.add(ready[0])
    return [units[i] for i in done]


_COMPARE = {
    "<": operator.lt,
    "<=": operator.le,
    "==": operator.eq,
    "!=": operator.ne,
    ">=": operator.ge,
    ">": operator.gt,
}


def select(act, w: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Strengths and firing mask (R, N) of a block's rules under rule activation ``act``
    (strengths ``w`` (R, N); mask ``None``: all fire)."""
    method = act.method
    if method == "general":
        return w, None
    positive = w > 0.0
    if method in ("first", "last"):
        ok = positive & (w >= act.threshold)
        seen = ok if method == "first" else ok[::-1]
        chosen = seen & (np.cumsum(seen, axis=0) <= act.rules)
        return w, chosen if method == "first" else chosen[::-1]
    if method in ("highest", "lowest"):
        key = np.where(positive, -w if method == "highest" else w, np.inf)
        order = np.argsort(key, axis=0, kind="stable")
        rank = np.empty_like(order)
        np.put_along_axis(rank, order, np.arange(len(w))[:, None] + 0 * order, axis=0)
        return w, positive & (rank < act.rules)
    if method == "proportional":
        total = np.where(positive, w, 0.0).sum(axis=0)
        return np.where(positive, w / np.where(total > 0.0, total, 1.0), 0.0), positive
    return w, _COMPARE[act.comparison](w, act.threshold)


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
        self.units = _units(ctl)
        self.implication = {}
        self.accumulation = {}
        for block, rules in self.units:
            for rule in rules:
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
        # term index -> (accumulated degree, recorded-at mask or None for everywhere)
        grouped: dict[str, dict[int, tuple[np.ndarray, Any]]] = {v: {} for v in ctl.output_names}
        inputs = {v.name: v for v in ctl.inputs}
        outputs = {v.name: v for v in ctl.outputs}

        def atom(a: Is) -> np.ndarray:
            if a.term is None:
                y = np.full(n, np.nan)
            elif a.variable in inputs:
                y = inputs[a.variable].term(a.term).mf.degrees(values[a.variable])
            else:
                index = outputs[a.variable].term_names.index(a.term)
                y = grouped[a.variable].get(index, (np.zeros(n), None))[0]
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

        for block, rules in self.units:
            strengths = np.array([r.weight * expr(r.antecedent, block) for r in rules])
            strengths, fires = select(block.rule_activation, strengths)
            for k, rule in enumerate(rules):
                w, mask = strengths[k], None if fires is None else fires[k]
                if mask is not None and not mask.any():
                    continue
                for (v, t), hedges in zip(rule.consequents, rule.conclusion_hedges, strict=True):
                    for h in reversed(hedges):
                        w = HEDGES[h](w)
                    index = outputs[v].term_names.index(t)
                    records[v].append((index, w if mask is None else np.where(mask, w, 0.0)))
                    acc = self.accumulation[v]
                    s = SNORMS["sum" if acc == "nsum" else acc]
                    a = records[v][-1][1]
                    if index in grouped[v]:
                        old, seen = grouped[v][index]
                        both = None if seen is None or mask is None else seen | mask
                        grouped[v][index] = (s(old, a), both)
                    else:
                        grouped[v][index] = (a, mask)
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
            for index, (a, seen) in grouped.items():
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
                    z = term_centroid(mf, *var.range, var.resolution)
                if seen is None:
                    num, den = num + a * z, den + a
                else:
                    num, den = np.where(seen, num + a * z, num), np.where(seen, den + a, den)
            if var.defuzzifier == "ws":
                return np.where(den != 0.0, num, np.nan)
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
        if var.integration != "trapezoid" or kind in ("mom", "som", "lom"):
            return sampled_value(kind, z, y)
        return set_value(kind, z, y)

    @staticmethod
    def _finish(var, y: np.ndarray) -> np.ndarray:
        y = np.array(y, dtype=float)
        y[np.isinf(y)] = np.nan  # e.g. a Tsukamoto inverse at degree 1: no value, like NaN
        if var.lock_previous:
            previous = np.nan
            for i in range(len(y)):
                if np.isnan(y[i]):
                    y[i] = previous
                else:
                    previous = y[i]
        if not np.isnan(var.default):
            y[np.isnan(y)] = var.default
        if var.lock_range:
            y = np.clip(y, *var.range)
        return y


def _crisp_maximum(var, grouped: Mapping[int, tuple], n: int) -> np.ndarray:
    """Mean/smallest/largest of maximum over point-mass terms."""
    idx = sorted(grouped)
    a = np.array([np.broadcast_to(grouped[i][0], (n,)) for i in idx])
    values = np.array([var.terms[i].mf.value for i in idx])
    return maximum_of_points(var.defuzzifier, a, values)
