"""Regressions for the crash classes the fuzzer found in FLL and the engine features that came
with it (formulas, the smooth terms of fuzzylite's catalogue, point ranges, resolutions): a
project error with its position, or finite results, never a traceback or a RuntimeWarning."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from fuzzyarm.fuzzy import (
    Controller,
    InputVariable,
    OutputVariable,
    Rule,
    RuleBlock,
    Term,
    dumps_fcl,
    dumps_fis,
    dumps_fll,
    loads_fcl,
    loads_fll,
)
from fuzzyarm.fuzzy import membership as mf
from fuzzyarm.fuzzy.conditions import MAX_DEPTH, Is
from fuzzyarm.fuzzy.formula import MAX_NESTING, Function
from fuzzyarm.fuzzy.model import MAX_RESOLUTION
from fuzzyarm.infra.errors import DefinitionError, ParseError

FLL = """\
Engine: e
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 101
  term: a Triangle 0 0 1
  term: b Triangle 0 1 1
RuleBlock: r
  rule: if x is lo then y is a
  rule: if x is hi then y is b
"""


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


@pytest.mark.parametrize(
    "formula",
    [
        "(" * (MAX_NESTING + 1) + "x" + ")" * (MAX_NESTING + 1),
        "-" * (MAX_NESTING + 1) + "x",
        " ^ ".join(["1"] * (MAX_NESTING + 2)),
        "max(" * (MAX_NESTING + 1) + "x" + ", 1)" * (MAX_NESTING + 1),
    ],
)
def test_formulas_nested_too_deep_are_definition_errors(formula):
    with pytest.raises(DefinitionError, match=f"nested deeper than {MAX_NESTING}"):
        Function(formula)
    text = FLL.replace("term: hi Ramp 0 1", f"term: hi Function {formula}")
    with pytest.raises(ParseError, match=r"<string>:5:\d+: .*nested deeper"):
        loads_fll(text)


def test_formulas_up_to_the_limit_and_long_chains_evaluate():
    deep = "(" * MAX_NESTING + "x" + ")" * MAX_NESTING
    assert Function(deep).value({"x": np.array([0.25])})[0] == 0.25
    chain = Function(" + ".join(["x"] * 5000) + " - 4999 * x")  # 5000 terms: not nested
    assert chain.value({"x": np.array([2.0])})[0] == pytest.approx(2.0)
    assert Function("2 ^ 3 ^ 2").value({})[()] == 512.0  # still right-associative
    assert Function("10 - 4 - 3").value({})[()] == 3.0  # still left-associative


def test_rule_parentheses_nested_too_deep_are_parse_errors_with_their_position():
    ok = "(" * MAX_DEPTH + "x is lo" + ")" * MAX_DEPTH
    assert loads_fll(FLL.replace("if x is lo", "if " + ok)).evaluate({"x": 0.0})["y"] < 0.5
    deep = "(" * (MAX_DEPTH + 1) + "x is lo" + ")" * (MAX_DEPTH + 1)
    column = len("  rule: if ") + MAX_DEPTH + 1
    with pytest.raises(ParseError, match=f"<string>:13:{column}: condition nested deeper"):
        loads_fll(FLL.replace("if x is lo", "if " + deep))
    hedged = FLL.replace("if x is lo", "if x is " + "not " * 3000 + "lo")
    with pytest.raises(ParseError, match=r"<string>:13:.*nested deeper"):
        loads_fll(hedged)


EXTREMES = (0.0, 1.0, -1.0, 1e308, -1e308, 1e-300, 5e-324, 1e15, 0.5)
X = np.array([0.0, 1.0, -1.0, 1e308, -1e308, 1e-300, 0.5, 2.0, 1e15, -1e15, 5e-324])


@pytest.mark.parametrize(
    ("kind", "arity"),
    [("SShape", 2), ("ZShape", 2), ("Arc", 2), ("SemiEllipse", 2), ("Concave", 2),
     ("Cosine", 2), ("Spike", 2), ("Ramp", 2), ("Sigmoid", 2), ("PiShape", 4),
     ("SigmoidDifference", 4), ("SigmoidProduct", 4), ("GaussianProduct", 4), ("Bell", 3)],
)  # fmt: skip
def test_smooth_terms_give_degrees_in_zero_one_for_extreme_parameters(kind, arity):
    """No warning, no NaN: overflowing intermediate steps (far tails, spans near a float's
    limit, widths of 1e-300) land on the right degree; spans a float cannot hold are refused."""
    rng = np.random.default_rng(7)
    made = 0
    for _ in range(400):
        params = rng.choice(EXTREMES, arity)
        try:
            term = getattr(mf, kind)(*params)
        except DefinitionError:
            continue
        made += 1
        y = term.degrees(X)
        assert np.isfinite(y).all() and (0 <= y).all() and (y <= 1).all(), (params, y)
        if term.monotonic:
            term.inverse(np.array([0.0, 0.5, 1.0]))  # no warning
    assert made > 10


@pytest.mark.parametrize("kind", ["Arc", "SemiEllipse", "Concave", "SShape", "ZShape", "Ramp"])
def test_spans_a_float_cannot_hold_are_definition_errors(kind):
    with pytest.raises(DefinitionError, match="further apart than a float can hold"):
        getattr(mf, kind)(-1e308, 1e308)


def test_the_rewritten_smooth_terms_keep_their_formulas():
    x = np.linspace(-1.0, 3.0, 41)
    r = 2.0
    circle = np.sqrt(np.clip(r * r - (x - 2) ** 2, 0, None)) / r
    arc = np.where(x < 0, 0.0, np.where(x > 2, 1.0, circle))
    np.testing.assert_allclose(mf.Arc(0.0, 2.0).degrees(x), arc, atol=1e-15)
    np.testing.assert_allclose(mf.Arc(2.0, 0.0).degrees(x), arc[::-1], atol=1e-15)
    semi = np.where((x >= 0) & (x <= 2), np.sqrt(np.clip(1 - (x - 1) ** 2, 0, None)), 0.0)
    np.testing.assert_allclose(mf.SemiEllipse(0.0, 2.0).degrees(x), semi, atol=1e-15)
    # inflection 1, end 2: (e - i)/(2e - i - x) below the end
    concave = np.divide(1.0, 3.0 - x, out=np.ones_like(x), where=x < 2)
    np.testing.assert_allclose(mf.Concave(1.0, 2.0).degrees(x), concave, rtol=1e-15)
    np.testing.assert_allclose(mf.Concave(1.0, 2.0).inverse(concave[x < 2]), x[x < 2])
    np.testing.assert_allclose(mf.Spike(1.0, 2.0).degrees(x), np.exp(-5.0 * np.abs(x - 1)))


def test_fll_checks_overflowing_sums_when_read_like_fcl_and_fis():
    """The FLL reader let through an output the FCL reader refuses (its conversion failed)."""
    text = FLL.replace("range: 0 1\n  aggregation", "range: -1e308 1e308\n  aggregation")
    with pytest.raises(ParseError, match=r"<string>:1:1: output 'y': .*too large"):
        loads_fll(text)


def test_a_singleton_on_an_input_converts_to_fll_as_a_zero_width_rectangle():
    """FLL's Constant on an input is a degree everywhere, not a point: it was refused on
    reading back."""
    ctl = loads_fcl(
        "FUNCTION_BLOCK f VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR "
        "FUZZIFY x RANGE := (-1 .. 1); TERM at := 0; TERM all := (-1, 1) (1, 1); END_FUZZIFY "
        "DEFUZZIFY y TERM a := 1; TERM b := 0; METHOD : COGS; END_DEFUZZIFY RULEBLOCK r "
        "RULE 1 : IF x IS at THEN y IS a; RULE 2 : IF x IS all THEN y IS b; END_RULEBLOCK "
        "END_FUNCTION_BLOCK"
    )
    text = dumps_fll(ctl)
    assert "term: at Rectangle 0 0" in text
    x = {"x": np.array([-0.5, 0.0, 0.5])}
    np.testing.assert_array_equal(loads_fll(text).evaluate(x)["y"], ctl.evaluate(x)["y"])


def test_resolutions_beyond_the_limit_are_errors_not_overflows():
    with pytest.raises(ParseError, match=r"<string>:6:17: .*resolution must be an integer in 3"):
        loads_fll(FLL.replace("Centroid 101", "Centroid " + "9" * 400))
    with pytest.raises(DefinitionError, match=f"3 … {MAX_RESOLUTION}"):
        OutputVariable("y", (0, 1), (Term("a", mf.Triangle(0, 0, 1)),), "cog",
                       resolution=MAX_RESOLUTION + 1)  # fmt: skip


def test_a_point_range_goes_to_fcl_and_is_refused_by_fis():
    text = FLL.replace("range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 101",
                       "range: 0 0\n  aggregation: none\n  defuzzifier: WeightedAverage")
    ctl = loads_fll(text.replace("Triangle 0 0 1", "Constant 0").replace("Triangle 0 1 1",
                                                                          "Constant 1"))
    assert loads_fcl(dumps_fcl(ctl)).outputs[0].range == (0.0, 0.0)
    with pytest.raises(DefinitionError, match=r"a \.fis Range needs lo < hi"):
        dumps_fis(ctl)


def test_constant_terms_of_a_centroid_output_are_written_to_fcl_as_singletons():
    """FLL allows Constant terms under a Centroid; FCL's reader wants COGS for Constant, so the
    writer gave a file it refused."""
    text = FLL.replace("Triangle 0 0 1", "Constant 0.25").replace("Triangle 0 1 1", "Constant 1")
    ctl = loads_fll(text)
    back = loads_fcl(dumps_fcl(ctl))
    x = {"x": np.linspace(0, 1, 5)}
    np.testing.assert_allclose(back.evaluate(x)["y"], ctl.evaluate(x)["y"], rtol=1e-12)


def test_names_fll_cannot_split_as_one_word_are_refused_by_its_writer():
    """A .fis term named '*)up' was written into an FLL rule that splits it at ')'."""
    for bad in ("*)up", "very", "a#b", "any"):
        ctl = Controller(
            "c",
            (InputVariable("x", (0, 1), (Term(bad, mf.Ramp(1, 0)),)),),
            (OutputVariable("y", (0, 1), (Term("a", mf.Singleton(1.0)),)),),
            (RuleBlock("r", (Rule(Is("x", bad), (("y", "a"),)),)),),
        )
        with pytest.raises(DefinitionError, match="cannot be written to FLL"):
            dumps_fll(ctl)


def test_an_fll_term_line_without_a_name_is_a_parse_error():
    with pytest.raises(ParseError, match=r"<string>:6:.*a term needs a name and a type"):
        loads_fll(FLL.replace("term: hi Ramp 0 1", "term: hi Ramp 0 1\n  term:"))


def test_an_output_without_terms_goes_to_fcl_and_back():
    text = FLL + "OutputVariable: idle\n  range: 0 2\n  defuzzifier: Centroid 50\n  default: 1\n"
    back = loads_fcl(dumps_fcl(loads_fll(text)))
    assert back.outputs[1].terms == () and back.evaluate({"x": 0.5})["idle"] == 1.0


def test_fis_refuses_implications_it_has_no_name_for():
    ctl = loads_fll(FLL.replace("RuleBlock: r", "RuleBlock: r\n  implication: BoundedDifference"))
    with pytest.raises(DefinitionError, match=r"implication .bdif. has no \.fis equivalent"):
        dumps_fis(ctl)


@pytest.mark.parametrize("at", [0.5, 2.0**53, -(2.0**60)])
def test_a_step_shoulder_converts_to_fll_and_fcl_beyond_two_to_the_53(at):
    """A step at 2**53 was written as Binary(a, a + 1) = Binary(a, a), which reads back refused."""
    ctl = loads_fcl(
        "FUNCTION_BLOCK f VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR FUZZIFY x "
        f"RANGE := (0 .. 1); TERM s := ({at!r}, 0) ({at!r}, 1); END_FUZZIFY DEFUZZIFY y "
        "TERM a := 1; METHOD : COGS; DEFAULT := 0; END_DEFUZZIFY RULEBLOCK r "
        "RULE 1 : IF x IS s THEN y IS a; END_RULEBLOCK END_FUNCTION_BLOCK"
    )
    x = {"x": np.array([0.0, 0.5, 1.0])}
    for back in (loads_fll(dumps_fll(ctl)), loads_fcl(dumps_fcl(loads_fll(dumps_fll(ctl))))):
        np.testing.assert_array_equal(back.evaluate(x)["y"], ctl.evaluate(x)["y"])


@pytest.mark.parametrize("default, expected", [("nan", np.nan), ("0.25", 0.25)])
def test_a_tsukamoto_inverse_at_infinity_gives_the_default_not_inf(default, expected):
    # a sigmoid reaches degree 1 only at +inf: the fired rule has no finite value
    ctl = loads_fll(
        "Engine: t\nInputVariable: x\n  range: 0 1\n  term: hi Ramp 0 1\n"
        f"OutputVariable: y\n  range: 0 1\n  aggregation: none\n  default: {default}\n"
        "  defuzzifier: WeightedAverage Tsukamoto\n  term: s Sigmoid 0.5 10\n"
        "RuleBlock: r\n  rule: if x is hi then y is s\n"
    )
    y = ctl.evaluate({"x": np.array([1.0, 0.5])})["y"]
    np.testing.assert_equal(y, [expected, 0.5])
