"""Least-squares fitting of singleton consequents from data.

With a weighted-average output and singleton (or constant) consequents, the output is linear
in the singleton values: ``u(x) = Σ_t φ_t(x) w_t`` with ``φ_t = A_t / Σ_s A_s`` the normalised
accumulated term degrees. Fitting the values ``w`` to measured (input, output) pairs is therefore
a linear least-squares problem — how the report's compensators were "obtained directly from
experiments". Points where no rule fires give the output's default and are left out.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.membership import Constant, Singleton
from fuzzyarm.fuzzy.model import Term
from fuzzyarm.infra.errors import DefinitionError, InputError

__all__ = ["design_matrix", "fit_consequents"]


def design_matrix(ctl: Controller, inputs: Mapping[str, Any], output: str) -> np.ndarray:
    """Normalised term degrees φ (N, T) of ``output`` at ``inputs`` (rows of NaN: none fire)."""
    var = ctl.variable(output)
    if var not in ctl.outputs:
        raise DefinitionError(f"{output!r} is not an output of controller {ctl.name!r}")
    if var.defuzzifier not in ("wa", "tsk", "cog") or not all(
        isinstance(t.mf, Singleton | Constant) for t in var.terms
    ):
        raise DefinitionError(
            f"output {output!r}: fitting needs singleton/constant terms and a weighted-average "
            f"defuzzifier (got {var.defuzzifier!r})"
        )
    plan = ctl.plan()
    cols, _, _ = plan.prepare(inputs)
    a = plan.term_degrees(cols)[output]  # (T, N)
    total = a.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        phi = np.where(total > 0, a / total, np.nan)
    return phi.T


def _bounds_for(var, used: np.ndarray, bounds) -> tuple[np.ndarray, np.ndarray]:
    n = int(used.sum())
    if bounds is None:
        return np.full(n, -np.inf), np.full(n, np.inf)
    names = [t.name for t, u in zip(var.terms, used, strict=True) if u]
    if isinstance(bounds, Mapping):
        unknown = [k for k in bounds if k not in var.term_names]
        if unknown:
            raise InputError(f"bounds: output {var.name!r} has no term {unknown[0]!r}")
        pairs = [bounds.get(n_, (-np.inf, np.inf)) for n_ in names]
    else:
        pairs = [bounds] * n
    try:
        lo = np.array([float(p[0]) for p in pairs])
        hi = np.array([float(p[1]) for p in pairs])
    except (TypeError, ValueError, IndexError):
        raise InputError(f"bounds must be (lo, hi) or {{term: (lo, hi)}}, got {bounds!r}") from None
    if np.any(lo > hi):
        raise InputError(f"bounds: lower bound above upper bound in {bounds!r}")
    return lo, hi


def fit_consequents(
    ctl: Controller,
    inputs: Mapping[str, Any],
    targets: Mapping[str, Any] | Any,
    ridge: float = 0.0,
    bounds: tuple[float, float] | Mapping[str, tuple[float, float]] | None = None,
) -> Controller:
    """A new controller whose singleton values minimise the squared output error.

    ``inputs``: {input name: array} (broadcast together, N points, input units);
    ``targets``: {output name: array} or one array for a single-output controller (output
    units); ``ridge``: penalty λ·Σ w² (pulls values towards 0); ``bounds``: ``(lo, hi)`` for all
    values or ``{term: (lo, hi)}`` per term (solved with ``scipy.optimize.lsq_linear``).
    Terms no rule concludes, or that never fire on the data, keep their values.
    """
    if not isinstance(targets, Mapping):
        if len(ctl.outputs) != 1:
            raise InputError(
                f"controller {ctl.name!r} has {len(ctl.outputs)} outputs: pass targets as "
                f"{{output: values}}"
            )
        targets = {ctl.outputs[0].name: targets}
    ridge = float(ridge)
    if not ridge >= 0.0:
        raise InputError(f"ridge must be ≥ 0, got {ridge}")
    new_outputs = list(ctl.outputs)
    for name, values in targets.items():
        if name not in ctl.output_names:
            raise InputError(f"unknown output {name!r} (outputs: {', '.join(ctl.output_names)})")
        phi = design_matrix(ctl, inputs, name)
        y = np.asarray(values, dtype=float).reshape(-1)
        if y.size != phi.shape[0]:
            raise InputError(
                f"targets for {name!r} have {y.size} values for {phi.shape[0]} input points"
            )
        if not np.all(np.isfinite(y)):
            raise InputError(f"targets for {name!r} contain NaN or inf")
        fired = np.isfinite(phi[:, 0])
        phi, y = phi[fired], y[fired]
        if len(y) == 0:
            raise InputError(f"no rule fires on the data for output {name!r}: nothing to fit")
        used = np.any(phi > 0, axis=0)
        m = phi[:, used]
        k = m.shape[1]
        if ridge > 0:
            m = np.vstack([m, np.sqrt(ridge) * np.eye(k)])
            y = np.concatenate([y, np.zeros(k)])
        var = ctl.variable(name)
        lo, hi = _bounds_for(var, used, bounds)
        if bounds is None:
            w = np.linalg.lstsq(m, y, rcond=None)[0]
        else:
            from scipy.optimize import lsq_linear

            w = lsq_linear(m, y, bounds=(lo, hi), method="bvls").x
        fitted = iter(w.tolist())
        terms = []
        for t, u in zip(var.terms, used, strict=True):
            if u:
                value = next(fitted)
                mf = Constant(value) if isinstance(t.mf, Constant) else Singleton(value)
                terms.append(Term(t.name, mf))
            else:
                terms.append(t)
        new_outputs[ctl.output_names.index(name)] = dataclasses.replace(var, terms=tuple(terms))
    return dataclasses.replace(ctl, outputs=tuple(new_outputs))
