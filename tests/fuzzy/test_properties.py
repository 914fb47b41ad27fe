"""Property tests: output bounds, monotone tables, exact compilation, rule text round trip."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzyarm.fuzzy import (
    And,
    Controller,
    InputVariable,
    Is,
    Not,
    Or,
    OutputVariable,
    Rule,
    RuleBlock,
    Singleton,
    Term,
    parse_rule,
)

SETTINGS = settings(max_examples=40, deadline=None)


@st.composite
def peaks(draw, lo=-1.0, hi=1.0):
    n = draw(st.integers(2, 6))
    gaps = draw(st.lists(st.floats(0.05, 1.0), min_size=n - 1, max_size=n - 1))
    start = draw(st.floats(lo, lo + 0.5))
    pts = np.concatenate([[0.0], np.cumsum(gaps)])
    pts = start + pts * (hi - start) / max(pts[-1], 1e-9) * draw(st.floats(0.5, 1.0))
    return [float(p) for p in pts]


def partition(name, pts):
    return InputVariable.partition(name, (-1.5, 1.5), pts, [f"T{i}" for i in range(len(pts))])


@st.composite
def table_controllers(draw, monotone=False, complete=True):
    """1- or 2-input controllers over partitions with a (random or monotone) rule table."""
    n_in = draw(st.integers(1, 2))
    ins = [partition(name, draw(peaks())) for name in ("x", "y")[:n_in]]
    sizes = [len(v.terms) for v in ins]
    n_out = sum(s - 1 for s in sizes) + 1 if monotone else draw(st.integers(1, 6))
    values = draw(st.lists(st.floats(-10, 10), min_size=n_out, max_size=n_out))
    if monotone:
        values = sorted(values)
    u = OutputVariable(
        "u",
        (-10, 10),
        [Term(f"W{k}", Singleton(v)) for k, v in enumerate(values)],
        default=draw(st.floats(-10, 10)),
    )
    rules = []
    for cell in np.ndindex(*sizes):
        if not complete and draw(st.booleans()):
            continue
        k = sum(cell) if monotone else draw(st.integers(0, n_out - 1))
        atoms = [Is(v.name, v.terms[i].name) for v, i in zip(ins, cell, strict=True)]
        rules.append(Rule(atoms[0] if len(atoms) == 1 else And(*atoms), (("u", f"W{k}"),)))
    return Controller("prop", ins, [u], [RuleBlock("r", rules)])


def _points(ctl, n=300, seed=0):
    rng = np.random.default_rng(seed)
    return {v.name: rng.uniform(-2.0, 2.0, n) for v in ctl.inputs}


@SETTINGS
@given(table_controllers(complete=False))
def test_output_stays_within_consequents_and_default(ctl):
    out = ctl.outputs[0]
    vals = [t.mf.value for t in out.terms] + [out.default]
    u = ctl.evaluate(_points(ctl))["u"]
    assert np.all(np.isfinite(u))
    assert np.all(u >= min(vals) - 1e-9) and np.all(u <= max(vals) + 1e-9)


@SETTINGS
@given(table_controllers(monotone=True))
def test_monotone_rule_tables_give_monotone_outputs(ctl):
    line = np.linspace(-2.0, 2.0, 401)
    for axis, var in enumerate(ctl.inputs):
        for other in (-0.7, 0.1, 0.9):
            pts = {
                v.name: (line if i == axis else np.full_like(line, other))
                for i, v in enumerate(ctl.inputs)
            }
            u = ctl.evaluate(pts)["u"]
            assert np.all(np.diff(u) >= -1e-12), var.name


@SETTINGS
@given(table_controllers())
def test_compile_equals_interpreter_on_exact_controllers(ctl):
    compiled = ctl.compile(check_points=500)
    assert compiled.kind == "multilinear", compiled.reason
    pts = _points(ctl, 1000, seed=1)
    ref, got = ctl.evaluate(pts)["u"], compiled.evaluate(pts)["u"]
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)


names = st.sampled_from(["e", "v", "speed", "c_1"])
terms = st.sampled_from(["NB", "ZE", "PS", "fast"])
atoms = st.builds(Is, names, terms)
exprs = st.recursive(
    atoms,
    lambda inner: st.one_of(
        st.builds(Not, inner),
        st.lists(inner, min_size=2, max_size=3).map(lambda a: And(*a)),
        st.lists(inner, min_size=2, max_size=3).map(lambda a: Or(*a)),
    ),
    max_leaves=6,
)


def _flat(expr):
    """Parsing flattens nested same-operator chains; compare modulo that."""
    if isinstance(expr, Is):
        return expr
    if isinstance(expr, Not):
        return Not(_flat(expr.arg))
    args = []
    for a in expr.args:
        a = _flat(a)
        args.extend(a.args if type(a) is type(expr) else [a])
    return type(expr)(*args)


@SETTINGS
@given(
    exprs,
    st.lists(st.tuples(names, terms), min_size=1, max_size=2),
    st.sampled_from([1.0, 0.5, 0.25]),
)
def test_rule_text_round_trip(expr, consequents, weight):
    rule = Rule(expr, tuple(consequents), weight)
    again = parse_rule(str(rule))
    assert again == Rule(_flat(expr), tuple(consequents), weight)


@SETTINGS
@given(
    table_controllers(complete=False),
    st.sampled_from(["sum", "max", "bsum", "nsum"]),
    st.sampled_from(["prod", "min"]),
    st.booleans(),
)
def test_scalar_path_equals_array_path(ctl, accumulation, and_op, negate):
    block = ctl.blocks[0]
    rules = []
    for k, rule in enumerate(block.rules):
        ante = rule.antecedent
        if negate and k % 3 == 0:
            first = ante.args[0] if isinstance(ante, And) else ante
            ante = And(Not(first), *ante.args[1:]) if isinstance(ante, And) else Not(first)
        rules.append(Rule(ante, rule.consequents, 1.0 if k % 2 else 0.6))
    block = RuleBlock("r", rules, and_op=and_op, accumulation=accumulation)
    ctl = Controller(ctl.name, ctl.inputs, ctl.outputs, [block] if rules else [])
    pts = _points(ctl, 60, seed=2)
    batch = ctl.evaluate(pts)["u"]
    if rules:
        assert ctl.plan().scalar_path is not None
    for k in range(60):
        point = {n: float(v[k]) for n, v in pts.items()}
        assert abs(ctl.evaluate(point)["u"] - batch[k]) <= 1e-12 * max(1.0, abs(batch[k]))
