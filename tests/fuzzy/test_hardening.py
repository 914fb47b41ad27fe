"""Regressions for the crash classes a mutation fuzzer found (issue 13): each input gives a
project error with its position, or finite results, never a traceback or a silent NaN."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.fuzzy import (
    Controller,
    InputVariable,
    Not,
    OutputVariable,
    PiecewiseLinear,
    Rectangle,
    Rule,
    RuleBlock,
    Sigmoid,
    Singleton,
    Term,
    dumps_fcl,
    dumps_fis,
    load,
    loads_fcl,
    loads_fis,
    parse_rule,
)
from fuzzyarm.fuzzy.conditions import MAX_DEPTH, Is
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError, InputError, ParseError

# the smallest complete FCL controller, shared with the other reader tests
GOOD_FCL = (Path(__file__).parent / "cases" / "minimal.fcl").read_text(encoding="utf-8")

RULE = "RULE 1 : IF x IS a THEN y IS lo;"


def with_condition(condition: str) -> str:
    return GOOD_FCL.replace(RULE, f"RULE 1 : IF {condition} THEN y IS lo;")


@pytest.mark.parametrize(
    "condition, column",
    [("(" * 330 + "x IS a" + ")" * 330, 117), ("NOT " * 1000 + "x IS a", 417)],
)
def test_deep_nesting_is_a_parse_error_with_its_position(condition, column):
    with pytest.raises(ParseError, match="nested deeper than 100") as info:
        loads_fcl(with_condition(condition))
    assert (info.value.line, info.value.column) == (20, column)
    with pytest.raises(ParseError, match="nested deeper than 100"):
        parse_rule(f"IF {condition} THEN y IS lo")


def test_nesting_up_to_the_limit_reads_evaluates_and_writes_back():
    deep = "(" * (MAX_DEPTH - 2) + "x IS a" + ")" * (MAX_DEPTH - 2)
    ctl = loads_fcl(with_condition("NOT NOT " + deep))
    assert ctl.evaluate({"x": 0.25})["y"] == pytest.approx(0.25)
    assert loads_fcl(dumps_fcl(ctl)) == ctl
    nots = loads_fcl(with_condition("NOT " * MAX_DEPTH + "x IS a"))
    assert loads_fcl(dumps_fcl(nots)) == nots
    assert parse_rule(f"IF {deep} THEN y IS lo").antecedent == Is("x", "a")
    expr = Is("x", "a")
    for _ in range(MAX_DEPTH + 1):
        expr = Not(expr)
    with pytest.raises(DefinitionError, match="nested deeper than 100"):
        Rule(expr, (("y", "lo"),))


@pytest.mark.parametrize(
    "space", ["\u00a0", "\u2028", "\u3000", "\u0085", "\u001c", "\u001d", "\u001e", "\u001f"]
)
def test_unicode_white_space_separates_tokens(space):
    text = GOOD_FCL.replace("TERM a := ", f"TERM{space}a{space}:={space}")
    assert loads_fcl(text) == loads_fcl(GOOD_FCL)


@pytest.mark.parametrize("char", ["é", "\u200b", "\x00", "😀", "\ud800"])
def test_any_other_character_is_a_parse_error_at_its_position(char):
    with pytest.raises(ParseError) as info:
        loads_fcl(GOOD_FCL.replace("TERM a := ", f"TERM a{char} := "))
    assert (info.value.line, info.value.column) == (10, 11)


def test_non_ascii_digits_are_not_numbers():
    with pytest.raises(ParseError, match="expected the upper RANGE limit"):
        loads_fcl(GOOD_FCL.replace("(0 .. 1)", "(0 .. \u0661)"))


def test_near_coincident_breakpoints_compile_with_a_measured_error():
    text = shipped.controller("friction/pd_tuning").read_text()
    ctl = loads_fcl(text.replace("TERM ZE := (0, 1) (0.5, 0);", "TERM ZE := (0, 1) (1e-320, 0);"))
    compiled = ctl.compile(resolution=11, check_points=200)
    assert compiled.kind == "lookup" and math.isfinite(compiled.max_error)
    x = {"ae": np.array([0.0, 1e-3, 0.2]), "vn": np.array([0.0, 5e-321, 1.0])}
    for name, value in compiled.evaluate(x).items():
        assert np.isfinite(value).all()
        assert np.abs(value - ctl.evaluate(x)[name]).max() <= compiled.max_error + 1e-12


def test_a_sliver_of_a_term_keeps_degrees_in_zero_one():
    mf = PiecewiseLinear(((0.0, 0.0), (1e-320, 1.0), (4.0, 0.5)))
    assert mf.degrees(np.array([0.0, 5e-321, 1e-320, 1.0])).tolist() == [0.0, 0.5, 1.0, 0.875]


def test_a_range_too_wide_to_compile_says_so():
    ctl = loads_fcl(GOOD_FCL.replace("(0 .. 1)", "(-1e308 .. 1e308)"))
    assert math.isfinite(ctl.evaluate({"x": 1e308})["y"])
    with pytest.raises(DefinitionError, match="too wide to compile"):
        ctl.compile()


def test_max_error_is_never_nan_with_a_nan_default():
    ctl = load(shipped.DATA.parent.parent.parent / "tests/fuzzy/data/dimmer_fuzzylite.fis")
    assert math.isnan(ctl.outputs[0].default)
    assert not math.isnan(ctl.compile(resolution=11, check_points=100).max_error)


@pytest.mark.parametrize("size", [99999999999999999999, 10**5000, 0], ids=["20", "5000", "0"])
def test_compile_rejects_an_impossible_resolution(size):
    with pytest.raises(DefinitionError, match="resolution must be an integer from 2"):
        loads_fcl(GOOD_FCL).compile(resolution=size)


SUGENO = """[System]
Name='s'
Type='sugeno'
[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='a':'trimf',[0 0 1]
MF2='b':'trimf',[0 1 1]
[Output1]
Name='y'
Range=[0 1]
NumMFs=2
MF1='p':'linear',[COEF 0]
MF2='q':'constant',[1]
[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
"""


@pytest.mark.parametrize("coefficient", ["1e308", "-1e308", "2e300"])
def test_sugeno_values_that_overflow_are_rejected_on_reading(coefficient):
    with pytest.raises(ParseError, match="too large"):
        loads_fis(SUGENO.replace("COEF", coefficient))
    ctl = loads_fis(SUGENO.replace("COEF", "1e290"))
    assert ctl.evaluate({"x": 0.5})["y"] == pytest.approx(2.5e289)


def test_mamdani_output_ranges_that_overflow_are_rejected():
    with pytest.raises(ParseError, match="too large"):
        loads_fcl(
            GOOD_FCL.replace("TERM lo := 0;", "TERM lo := (-1e307, 0) (0, 1) (1e307, 0);")
            .replace("TERM hi := 1;", "TERM hi := (0, 0) (1, 1);")
            .replace("METHOD : COGS;", "METHOD : COG;")
        )


@pytest.mark.parametrize("value", [10**400, -(10**400), 10**5000], ids=["big", "-big", "huge"])
def test_huge_integers_are_input_errors(value):
    ctl = loads_fcl(GOOD_FCL)
    compiled = ctl.compile(resolution=11, check_points=10)
    for call in (ctl.evaluate, compiled.evaluate):
        with pytest.raises(InputError, match="too large for a float"):
            call({"x": value})
        with pytest.raises(InputError, match="too large for a float"):
            call({"x": [0.5, value]})
    with pytest.raises(InputError, match="too large for a float"):
        compiled(value)


def test_a_sigmoid_without_slope_is_one_half_everywhere():
    assert Sigmoid(0.0, -1e308).degrees(np.array([1e308, 0.0])).tolist() == [0.5, 0.5]


def _controller(input_term):
    x = InputVariable("x", (0.0, 1.0), (Term("a", input_term), Term("b", Rectangle(0.0, 1.0))))
    y = OutputVariable("y", (0.0, 1.0), (Term("lo", Singleton(0.0)), Term("hi", Singleton(1.0))))
    rules = (Rule(Is("x", "a"), (("y", "lo"),)), Rule(Is("x", "b"), (("y", "hi"),)))
    return Controller("c", (x,), (y,), (RuleBlock("r", rules),))


@pytest.mark.parametrize(
    "term, written",
    [
        (Singleton(0.5), "'trimf',[0.5 0.5 0.5]"),
        (Rectangle(0.5, 0.5), "'trapmf',[0.5 0.5 0.5 0.5]"),
        (PiecewiseLinear(((0.0, 1.0), (0.0, 0.0))), "'zmf',[0 0]"),  # a step down at 0
    ],
)
def test_point_sets_convert_to_fis_as_zero_width_shapes(term, written):
    """MATLAB evaluates a zero-width trimf/trapmf as 1 at exactly that x: a singleton."""
    ctl = _controller(term)
    text = dumps_fis(ctl)
    assert f"MF1='a':{written}" in text
    xs = np.linspace(0.0, 1.0, 11)
    for back in (loads_fis(text), loads_fcl(dumps_fcl(ctl))):
        np.testing.assert_array_equal(back.evaluate({"x": xs})["y"], ctl.evaluate({"x": xs})["y"])


def test_fis_refuses_names_with_quotes():
    ctl = _controller(Rectangle(0.0, 0.5))
    renamed = Controller("it's", ctl.inputs, ctl.outputs, ctl.blocks)
    with pytest.raises(DefinitionError, match=r"cannot be written to \.fis"):
        dumps_fis(renamed)
