"""Generated controllers (hypothesis): 1–3 inputs over any scale, partitions or Gaussian terms,
1–2 outputs, incomplete rule tables with a NaN or finite default — each exported in both forms,
compiled and compared with the engine."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzyarm.deploy import export_controller, verify
from fuzzyarm.fuzzy import (
    And,
    Controller,
    Gaussian,
    InputVariable,
    Is,
    OutputVariable,
    Rule,
    RuleBlock,
    Singleton,
    Term,
)

SETTINGS = settings(max_examples=8, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@st.composite
def inputs(draw, name: str, most: int) -> InputVariable:
    scale = 10.0 ** draw(st.integers(-3, 3))
    lo = scale * draw(st.floats(-2.0, 0.5))
    hi = lo + scale * draw(st.floats(0.5, 2.0))
    n = draw(st.integers(2, most))
    gaps = draw(st.lists(st.floats(0.05, 1.0), min_size=n - 1, max_size=n - 1))
    frac = np.concatenate([[0.0], np.cumsum(gaps)]) / sum(gaps)
    inset = draw(st.sampled_from([0.0, 0.05, 0.15]))  # breakpoints apart from the ends
    peaks = [float(p) for p in lo + (hi - lo) * (inset + (1 - 2 * inset) * frac)]
    labels = [f"T{i}" for i in range(n)]
    if draw(st.integers(0, 3)) == 0:  # smooth terms: a lookup table with a measured error
        sigma = 0.3 * (hi - lo) / n
        return InputVariable(name, (lo, hi), tuple(Term(t, Gaussian(p, sigma))
                                                   for t, p in zip(labels, peaks, strict=True)))
    return InputVariable.partition(name, (lo, hi), peaks, labels)


@st.composite
def controllers(draw) -> Controller:
    n_in = draw(st.integers(1, 3))
    ins = [draw(inputs(name, 4 if n_in < 3 else 3)) for name in ("x", "y", "z")[:n_in]]
    outs = []
    for name in ("u", "w")[:draw(st.integers(1, 2))]:
        scale = 10.0 ** draw(st.integers(-2, 3))
        values = draw(st.lists(st.floats(-1.0, 1.0), min_size=2, max_size=4))
        default = draw(st.sampled_from([math.nan, 0.0]))
        outs.append(OutputVariable(name, (-scale, scale),
                                   [Term(f"W{k}", Singleton(scale * v))
                                    for k, v in enumerate(values)], default=default))
    complete = draw(st.booleans())
    rules = []
    for cell in np.ndindex(*(len(v.terms) for v in ins)):
        if not complete and draw(st.integers(0, 2)) == 0:
            continue
        atoms = [Is(v.name, v.terms[i].name) for v, i in zip(ins, cell, strict=True)]
        cons = tuple((o.name, f"W{draw(st.integers(0, len(o.terms) - 1))}") for o in outs)
        rules.append(Rule(atoms[0] if len(atoms) == 1 else And(*atoms), cons))
    if not rules:
        rules.append(Rule(Is(ins[0].name, "T0"), tuple((o.name, "W0") for o in outs)))
    return Controller("generated", ins, outs, [RuleBlock("r", rules, and_op="prod")])


@SETTINGS
@given(controllers())
def test_generated_controllers_export_and_agree_in_both_forms(cc, ctl):
    for target, bits in (("c99", 16), ("c99-fixed", 16), ("c99-fixed", 32)):
        export = export_controller(ctl, target, bits=bits, resolution=15)
        checked = verify(export, 100)
        assert checked.ok, (target, bits, checked.as_dict(), export.table.reason)
        for name, error in checked.error.items():
            lo, hi = ctl.variable(name).range
            if target == "c99" and export.table.exact:
                assert error <= 1e-9 * (hi - lo)
            elif export.table.exact:  # a lookup's bound holds a measured part: verify checks
                assert error <= export.max_error_bound[name] + 1e-9 * (hi - lo)  # the rest
