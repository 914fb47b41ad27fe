"""Property-based fuzzing (bounded): mutated and generated FCL/.fis/FLL texts, bad evaluation
calls and the crash corpus go through load → evaluate → compile → convert → load with only
project errors or finite results. Long campaigns: ``tests/fuzz/campaign.py`` and the atheris
harness."""

from __future__ import annotations

import os
import random
import warnings

import numpy as np
import oracle
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzyarm.fuzzy import loads_fcl
from fuzzyarm.infra.errors import InputError

SEEDS = oracle.seeds()
FAST = settings(  # FUZZYARM_FUZZ_EXAMPLES=N: N fresh random examples (tests/conftest.py)
    max_examples=int(os.environ.get("FUZZYARM_FUZZ_EXAMPLES", 200)),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # an overflow warning is stderr noise
        yield


def test_the_seeds_pass_the_whole_pipeline():
    assert len(SEEDS) >= 10 and sum(fmt == "fll" for _, fmt, _ in SEEDS) >= 15
    for name, fmt, text in SEEDS:
        assert oracle.check(text, fmt) == "passed", name


@FAST
@given(st.sampled_from(SEEDS), st.integers(0, 2**32 - 1))
def test_mutated_seeds_give_project_errors_or_finite_results(seed, key):
    _, fmt, text = seed
    oracle.check(oracle.mutate(text, random.Random(key)), fmt, seed=key, compile_=key % 3 == 0)


NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e308, -1e308, 1e-300, 5e-324, 0.5, 1.0]),
)


@st.composite
def fcl_texts(draw):
    """Small FCL controllers with random numbers, shapes and nested conditions."""
    lo = draw(NUMBERS)
    hi = draw(NUMBERS)
    terms = []
    for k in range(draw(st.integers(1, 3))):
        points = draw(st.lists(NUMBERS, min_size=1, max_size=4))
        shape = draw(st.sampled_from(["points", "TRIAN", "GAUSS", "SIGM", "number"]))
        if shape == "points":
            degrees = draw(st.lists(st.sampled_from(["0", "1", "0.5"]), min_size=len(points),
                                    max_size=len(points)))
            body = " ".join(f"({x!r}, {y})" for x, y in zip(points, degrees, strict=True))
        elif shape == "number":
            body = repr(points[0])
        else:
            arity = 3 if shape == "TRIAN" else 2
            body = shape + " " + " ".join(repr(draw(NUMBERS)) for _ in range(arity))
        terms.append(f"TERM t{k} := {body};")
    outs = " ".join(f"TERM o{k} := {draw(NUMBERS)!r};" for k in range(2))
    depth = draw(st.integers(0, 120))
    inner = " AND ".join(f"x IS t{k}" for k in range(len(terms)))
    nested = "(" * depth + inner + ")" * depth
    condition = draw(st.sampled_from(["NOT " * depth + "x IS t0", nested]))
    method = draw(st.sampled_from(["COGS", "COG", "MM", "LM", "RM", "COA"]))
    return (
        f"FUNCTION_BLOCK f VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR\n"
        f"FUZZIFY x RANGE := ({lo!r} .. {hi!r}); {' '.join(terms)} END_FUZZIFY\n"
        f"DEFUZZIFY y {outs} METHOD : {method}; DEFAULT := {draw(NUMBERS)!r}; "
        f"END_DEFUZZIFY\nRULEBLOCK r RULE 1 : IF {condition} THEN y IS o0 WITH "
        f"{draw(NUMBERS)!r}; RULE 2 : IF x IS NOT t0 THEN y IS o1; END_RULEBLOCK\n"
        "END_FUNCTION_BLOCK\n"
    )


@FAST
@given(fcl_texts())
def test_generated_fcl_gives_project_errors_or_finite_results(text):
    oracle.check(text, "fcl", compile_=False)


FLL_TERMS = {  # kind: parameter count (Discrete and Function are drawn separately)
    "Triangle": 3, "Trapezoid": 4, "Rectangle": 2, "Gaussian": 2, "GaussianProduct": 4,
    "Bell": 3, "Sigmoid": 2, "SigmoidDifference": 4, "SigmoidProduct": 4, "Ramp": 2,
    "SShape": 2, "ZShape": 2, "PiShape": 4, "Cosine": 2, "Spike": 2, "Concave": 2, "Arc": 2,
    "SemiEllipse": 2, "Binary": 2,
}  # fmt: skip
FORMULAS = ("{x}", "1 - {x}", "{x} ^ 2", "sin({x}) * cos({x})", "1 / {x}", "log({x})",
            "exp({x} * 1000)", "max(0, min(1, {x}))", "sqrt({x} - 0.5)", "{x} % 0",
            "gt({x}, 0.5) and 1")  # fmt: skip
PARAMS = st.one_of(st.floats(-2, 2), NUMBERS)  # half of them plausible, half extreme


@st.composite
def fll_texts(draw):
    """Small FLL controllers: any term kind with random numbers, hedges, norms, activation
    methods and every defuzzifier, a rule that may read an output (chained)."""
    lo, hi = sorted((draw(PARAMS), draw(PARAMS)))
    terms = []
    for k in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from([*FLL_TERMS, "Discrete", "Function"]))
        if kind == "Function":
            body = draw(st.sampled_from(FORMULAS)).format(x="x")
        else:
            n = FLL_TERMS.get(kind) or 2 * draw(st.integers(1, 3))
            body = " ".join(repr(v) for v in sorted(draw(PARAMS) for _ in range(n)))
        terms.append(f"  term: t{k} {kind} {body}")
    tsk = draw(st.booleans())
    if tsk:
        outs = [f"  term: o0 Constant {draw(PARAMS)!r}",
                f"  term: o1 Linear {draw(PARAMS)!r} {draw(PARAMS)!r}",
                f"  term: o2 Function {draw(st.sampled_from(FORMULAS)).format(x='in')}"]
        defuzzifier = draw(st.sampled_from(["WeightedAverage", "WeightedSum TakagiSugeno"]))
    else:
        kind = draw(st.sampled_from(["Triangle", "Ramp", "Gaussian", "Concave", "Arc", "ZShape"]))
        outs = [f"  term: o{k} {kind} " + " ".join(
            repr(v) for v in sorted(draw(PARAMS) for _ in range(FLL_TERMS[kind])))
            for k in range(3)]
        defuzzifier = draw(st.sampled_from(
            ["Centroid 50", "Bisector 50", "MeanOfMaximum 50", "SmallestOfMaximum 20",
             "LargestOfMaximum 20", "WeightedAverage Tsukamoto"]))
    hedges = st.lists(st.sampled_from(["not", "very", "somewhat", "seldom", "extremely"]),
                      max_size=3).map(" ".join)
    activation = draw(st.sampled_from(
        ["General", "First 1 0", "Last 2 0.5", "Highest 1", "Lowest 2", "Proportional",
         "Threshold >= 0.25", "Threshold != 0"]))
    tnorm = st.sampled_from(["Minimum", "AlgebraicProduct", "EinsteinProduct", "DrasticProduct",
                             "HamacherProduct", "NilpotentMinimum", "BoundedDifference"])
    snorm = st.sampled_from(["Maximum", "AlgebraicSum", "EinsteinSum", "HamacherSum",
                             "NilpotentMaximum", "NormalizedSum", "BoundedSum", "DrasticSum"])
    reads = draw(st.sampled_from(["in is", "out is"]))  # out: a chained rule
    return "\n".join([
        "Engine: g", "InputVariable: in", f"  range: {lo!r} {hi!r}",
        f"  lock-range: {draw(st.sampled_from(['true', 'false']))}", *terms,
        "OutputVariable: out", "  range: {!r} {!r}".format(*sorted((draw(PARAMS), draw(PARAMS)))),
        f"  lock-range: {draw(st.sampled_from(['true', 'false']))}",
        f"  aggregation: {'none' if tsk else draw(snorm)}", f"  defuzzifier: {defuzzifier}",
        f"  default: {draw(PARAMS)!r}",
        f"  lock-previous: {draw(st.sampled_from(['true', 'false']))}", *outs,
        "OutputVariable: z", "  range: 0 1", "  aggregation: none",
        "  defuzzifier: WeightedAverage TakagiSugeno", "  default: nan", "  term: c Constant 1",
        "RuleBlock: r", f"  conjunction: {draw(tnorm)}", f"  disjunction: {draw(snorm)}",
        f"  implication: {draw(tnorm)}", f"  activation: {activation}",
        f"  rule: if in is {draw(hedges)} t0 and in is any then out is {draw(hedges)} o0",
        f"  rule: if in is t{len(terms) - 1} or in is not t0 then out is o1 with "
        f"{draw(st.sampled_from([0.0, 0.5, 1.0, 1e-300]))!r}",
        f"  rule: if in is {draw(hedges)} t0 then out is o2",
        "RuleBlock: s",
        f"  rule: if {reads} {draw(hedges)} {'t0' if reads == 'in is' else 'o0'} then z is c",
    ]) + "\n"  # fmt: skip


@FAST
@given(fll_texts())
def test_generated_fll_gives_project_errors_or_finite_results(text):
    oracle.check(text, "fll", compile_=False)


BAD_VALUES = st.one_of(
    NUMBERS,
    st.integers(-(10**400), 10**400),
    st.sampled_from([10**400, -(10**5000), True, None, "1", "x", b"1", [], [[]], {}, object()]),
    st.lists(NUMBERS, max_size=4),
    st.lists(st.lists(NUMBERS, min_size=2, max_size=2), max_size=3),
)
CONTROLLER = loads_fcl(next(t for n, f, t in SEEDS if n == "fikm_element.fcl"))
COMPILED = CONTROLLER.compile(resolution=11, check_points=100)


@settings(max_examples=300, deadline=None)
@given(
    st.dictionaries(st.sampled_from(["c", "dx", "other"]), BAD_VALUES, max_size=3),
    st.booleans(),
)
def test_bad_evaluation_calls_are_input_errors_or_finite(inputs, compiled):
    target = COMPILED if compiled else CONTROLLER
    try:
        out = target.evaluate(inputs)
    except InputError:
        return
    assert np.isfinite(np.asarray(out["dtheta"], dtype=float)).all()


@pytest.mark.parametrize("path", sorted(oracle.CORPUS.iterdir()), ids=lambda p: p.name)
def test_the_crash_corpus_stays_fixed(path):
    assert oracle.check(path.read_text(encoding="utf-8"), path.suffix[1:]) in (
        "passed",
        "rejected",
    )
