"""The evaluation plan of a controller: checks once, then dispatches to one evaluator.

``Controller.plan()`` builds a :class:`Plan` on first use. It refuses up front what would
overflow (:mod:`fuzzyarm.fuzzy.bounds`), then evaluates through the fast vectorised evaluator
(:mod:`fuzzyarm.fuzzy.fast`) when the controller's form allows, else through the general one
(:mod:`fuzzyarm.fuzzy.general`, fuzzylite's semantics); :func:`fuzzyarm.fuzzy.general.reason`
says which. Inputs are checked and clamped here (:mod:`fuzzyarm.fuzzy.inputs`), so both
evaluators see flat, finite float columns (N,). With ``diagnostics="warning"`` the evaluators
run with NaN defaults, so that the points where no rule fired are known: the plan warns and
puts the defaults in.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from fuzzyarm.fuzzy.bounds import check_output
from fuzzyarm.fuzzy.fast import FastPlan
from fuzzyarm.fuzzy.general import GeneralPlan, reason
from fuzzyarm.fuzzy.inputs import check_column, input_columns, plain_numbers, scalar_inputs
from fuzzyarm.infra.errors import DefinitionError, EvaluationWarning, warn

__all__ = ["Plan"]


class Plan:
    """Precomputed evaluation of a controller (built by ``Controller.plan()``)."""

    def __init__(self, ctl):
        self.ctl = ctl
        self.names = ctl.input_names
        self.ranges = [v.range for v in ctl.inputs]
        self.clamp = ctl.out_of_range == "clamp"
        self.outside_ok = ctl.out_of_range != "raise"
        self.warn = ctl.diagnostics == "warning"
        if self.warn:  # NaN where no rule fires, filled in (with a warning) by ``evaluate``
            nan = tuple(replace(v, default=math.nan) for v in ctl.outputs)
            ctl = replace(ctl, outputs=nan, diagnostics="none")
        #: why the fast path does not apply ("" if it does; then ``general`` is None)
        self.general_reason = reason(ctl)
        for v in ctl.outputs:  # both evaluators: sums that can overflow are refused up front
            counts = [
                sum(c == (v.name, t.name) for r in ctl.rules for c in r.consequents)
                for t in v.terms
            ]
            check_output(v, counts, self.ranges)
        self.general = GeneralPlan(ctl) if self.general_reason else None
        self.fast = FastPlan(ctl) if self.general is None else None
        self.scalar_path = None if self.fast is None else self.fast.scalar_path

    def prepare(self, inputs: Mapping[str, Any]) -> tuple[list[np.ndarray], tuple, bool]:
        """Validate and clamp inputs: (flat float columns (N,), broadcast shape, all scalar)."""
        if plain_numbers(inputs, self.names):
            return [np.array([x]) for x in self._scalars(inputs)], (), True
        cols, shape, scalar = input_columns(inputs, self.names)
        for k, (name, (lo, hi)) in enumerate(zip(self.names, self.ranges, strict=True)):
            check_column(name, cols[k], lo, hi, outside_ok=self.outside_ok)
            if self.warn:
                self._outside(name, cols[k], lo, hi)
            if self.clamp:
                cols[k] = np.minimum(np.maximum(cols[k], lo), hi)
        return cols, shape, scalar

    def _scalars(self, inputs: Mapping[str, Any]) -> list[float]:
        if self.warn:
            xs = scalar_inputs(inputs, self.names, self.ranges, False, self.outside_ok)
            for name, x, (lo, hi) in zip(self.names, xs, self.ranges, strict=True):
                self._outside(name, np.array([x]), lo, hi)
        return scalar_inputs(inputs, self.names, self.ranges, self.clamp, self.outside_ok)

    def _outside(self, name: str, x: np.ndarray, lo: float, hi: float) -> None:
        """Warn if input ``name``'s values ``x`` leave its range [lo, hi] (MATLAB's message)."""
        out = (x < lo) | (x > hi)
        if out.any():
            what = "clamped to it" if self.clamp else "evaluated as given"
            where = f" (at {int(out.sum())} of {len(x)} points)" if len(x) > 1 else ""
            warn(
                f"input {name!r} expects a value in range [{lo:g}, {hi:g}], but has a value of "
                f"{float(x[out][0]):g}{where}; {what}",
                EvaluationWarning,
            )

    def _defaults(self, out: dict[str, Any]) -> dict[str, Any]:
        """``out`` with the NaN where no rule fired replaced by each output's default, and a
        warning for each output where that happened (``diagnostics="warning"``)."""
        for var in self.ctl.outputs:
            y = np.asarray(out[var.name], dtype=float)
            missing = np.isnan(y)
            if not missing.any() or math.isnan(var.default):
                continue
            where = f" at {int(missing.sum())} of {y.size} points" if y.ndim else ""
            warn(
                f"no rules fired for output {var.name!r}{where}; defuzzified output value set to "
                f"its default {var.default:g}",
                EvaluationWarning,
            )
            out[var.name] = np.where(missing, var.default, y) if y.ndim else var.default
        return out

    def _fast(self, what: str) -> FastPlan:
        if self.fast is None:
            raise DefinitionError(
                f"controller {self.ctl.name!r}: {what} needs the fast path, but "
                f"{self.general_reason}"
            )
        return self.fast

    def strengths(self, cols: list[np.ndarray]) -> np.ndarray:
        """Firing strength of every rule (all blocks, in order): (R, N) (fast path only)."""
        return self._fast("rule strengths").strengths(cols)

    def term_degrees(self, cols: list[np.ndarray]) -> dict[str, np.ndarray]:
        """Accumulated degree of every output term: {output: (T, N)} (fast path only)."""
        return self._fast("rule strengths").term_degrees(cols)

    def evaluate(self, inputs: Mapping[str, Any]) -> dict[str, Any]:
        """Crisp outputs for ``inputs`` (see ``Controller.evaluate``)."""
        if self.scalar_path is not None and plain_numbers(inputs, self.names):
            values = self.scalar_path(self._scalars(inputs))
            out = dict(zip(self.ctl.output_names, values, strict=True))
        else:
            cols, shape, scalar = self.prepare(inputs)
            evaluator = self.fast if self.general is None else self.general
            columns = evaluator.evaluate_columns(cols)
            if scalar:
                out = {k: float(v[0]) for k, v in columns.items()}
            else:
                out = {k: v.reshape(shape) for k, v in columns.items()}
        return self._defaults(out) if self.warn else out
