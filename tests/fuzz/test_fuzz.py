"""Property-based fuzzing (bounded): mutated and generated FCL/.fis texts, bad evaluation calls
and the crash corpus go through load → evaluate → compile → convert → load with only project
errors or finite results. Long campaigns: ``tests/fuzz/campaign.py`` and the atheris harness."""

from __future__ import annotations

import random
import warnings

import numpy as np
import oracle
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzyarm.errors import InputError
from fuzzyarm.fuzzy import loads_fcl

SEEDS = oracle.seeds()
FAST = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # an overflow warning is stderr noise
        yield


def test_the_seeds_pass_the_whole_pipeline():
    assert len(SEEDS) >= 10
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
