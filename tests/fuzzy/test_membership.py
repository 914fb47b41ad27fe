"""Membership functions, variables, rules and their validation messages."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyarm.fuzzy import (
    And,
    Bell,
    Constant,
    Controller,
    Gaussian,
    InputVariable,
    Is,
    LeftShoulder,
    Linear,
    Not,
    Or,
    OutputVariable,
    PiecewiseLinear,
    Rectangle,
    RightShoulder,
    Rule,
    RuleBlock,
    Sigmoid,
    Singleton,
    Term,
    Trapezoid,
    Triangle,
    named,
    parse_rule,
    rule_table,
)
from fuzzyarm.infra.errors import DefinitionError, ParseError


def test_speed_example_spec_2_6():
    speed = InputVariable(
        "speed",
        (0.0, 120.0),
        [
            Term("slow", LeftShoulder(40, 55)),
            Term("medium", Triangle(40, 55, 75)),
            Term("fast", RightShoulder(55, 75)),
        ],
    )
    mu = {t.name: t.mf for t in speed.terms}
    assert mu["slow"](70) == 0.0
    assert mu["medium"](70) == pytest.approx(0.25, abs=1e-15)
    assert mu["fast"](70) == pytest.approx(0.75, abs=1e-15)
    assert mu["medium"](55) == 1.0
    assert mu["slow"](47.5) == pytest.approx(0.5, abs=1e-15)
    assert mu["fast"](80) == 1.0


def test_scalar_gives_float_and_array_keeps_shape():
    tri = Triangle(0.0, 1.0, 3.0)
    assert type(tri(0.5)) is float
    x = np.array([[-1.0, 0.0, 0.5], [1.0, 2.0, 3.5]])
    y = tri(x)
    assert isinstance(y, np.ndarray) and y.shape == x.shape
    np.testing.assert_allclose(y, [[0, 0, 0.5], [1, 0.5, 0]])


@pytest.mark.parametrize(
    ("mf", "x", "expected"),
    [
        (Trapezoid(0, 1, 2, 4), [-1, 0.5, 1, 1.5, 3, 4, 5], [0, 0.5, 1, 1, 0.5, 0, 0]),
        (LeftShoulder(1, 3), [0, 1, 2, 3, 4], [1, 1, 0.5, 0, 0]),
        (RightShoulder(1, 3), [0, 1, 2, 3, 4], [0, 0, 0.5, 1, 1]),
        (Rectangle(1, 2), [0.99, 1, 1.5, 2, 2.01], [0, 1, 1, 1, 0]),
        (Singleton(0.25), [0.0, 0.25, 0.5], [0, 1, 0]),
        (Triangle(1, 1, 3), [0.999, 1, 2, 3], [0, 1, 0.5, 0]),
        (LeftShoulder(2, 2), [1.9, 2, 2.1], [1, 1, 0]),
        (
            PiecewiseLinear([(0, 0.2), (1, 1), (2, 0.6)]),
            [-5, 0, 0.5, 1.5, 9],
            [0.2, 0.2, 0.6, 0.8, 0.6],
        ),
        (Gaussian(1.0, 2.0), [1.0, 3.0], [1.0, math.exp(-0.5)]),
        (Bell(2.0, 3.0, 1.0), [1.0, 3.0, -1.0], [1.0, 0.5, 0.5]),
        (Sigmoid(4.0, 1.0), [1.0, 1.5], [0.5, 1 / (1 + math.exp(-2.0))]),
    ],
)
def test_shapes(mf, x, expected):
    np.testing.assert_allclose(mf(np.array(x, dtype=float)), expected, atol=1e-15)
    assert 0.0 <= min(mf(np.linspace(-10, 10, 101))) and max(mf(np.linspace(-10, 10, 101))) <= 1


def test_points_of_piecewise_linear_shapes():
    assert Triangle(0, 1, 2).points() == ((0, 0), (1, 1), (2, 0))
    assert Trapezoid(0, 1, 2, 3).points() == ((0, 0), (1, 1), (2, 1), (3, 0))
    assert LeftShoulder(1, 2).points() == ((1, 1), (2, 0))
    assert RightShoulder(1, 2).points() == ((1, 0), (2, 1))
    assert Rectangle(1, 2).points() == ((1, 0), (1, 1), (2, 1), (2, 0))
    assert PiecewiseLinear(points=((0, 1), (1, 0))).points() == ((0.0, 1.0), (1.0, 0.0))
    with pytest.raises(DefinitionError, match="not piecewise linear"):
        Gaussian(0, 1).points()


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (
            lambda: Triangle(0.1, 0.0, 0.2),
            r"breakpoints must be ordered \(a ≤ b ≤ c\), got \(0.1, 0.0, 0.2\)",
        ),
        (lambda: Triangle(1, 1, 1), "a < c"),
        (lambda: Trapezoid(0, 2, 1, 3), "a ≤ b ≤ c ≤ d"),
        (lambda: LeftShoulder(2, 1), "a ≤ b"),
        (lambda: Triangle(0, float("nan"), 1), "finite"),
        (lambda: Triangle(0, "x", 1), "numbers"),
        (lambda: PiecewiseLinear([(0, 0), (1, 1.5)]), r"degrees must be in \[0, 1\]"),
        (lambda: PiecewiseLinear([(1, 0), (0, 1)]), "non-decreasing"),
        (lambda: PiecewiseLinear([]), "at least one point"),
        (lambda: Gaussian(0, 0), "sigma must be > 0"),
        (lambda: Bell(0, 1, 0), "a ≠ 0"),
        (lambda: Singleton(math.inf), "finite"),
    ],
)
def test_invalid_shapes_raise_definition_error(build, message):
    with pytest.raises(DefinitionError, match=message):
        build()


def test_named_prefixes_variable_and_term():
    with pytest.raises(DefinitionError) as info, named("e", "NS"):
        Triangle(0.1, 0.0, 0.2)
    assert str(info.value) == (
        "variable 'e', term 'NS': breakpoints must be ordered (a ≤ b ≤ c), got (0.1, 0.0, 0.2)"
    )


def test_variable_validation_names_variable():
    with pytest.raises(DefinitionError, match="variable 'e': duplicate term 'A'"):
        InputVariable("e", (0, 1), [Term("A", Triangle(0, 0.5, 1)), Term("A", Triangle(0, 1, 2))])
    with pytest.raises(DefinitionError, match=r"variable 'e': range must be finite with lo < hi"):
        InputVariable("e", (1, 0), [Term("A", Triangle(0, 0.5, 1))])
    with pytest.raises(DefinitionError, match="variable 'x', term 'K': inputs need membership"):
        InputVariable("x", (0, 1), [Term("K", Constant(1.0))])
    with pytest.raises(DefinitionError, match="unknown defuzzifier 'centroid'"):
        OutputVariable("u", (0, 1), [Term("A", Singleton(0.5))], defuzzifier="centroid")
    with pytest.raises(DefinitionError, match="cannot mix singletons"):
        OutputVariable(
            "u",
            (0, 1),
            [Term("A", Singleton(0.5)), Term("B", Triangle(0, 0.5, 1))],
            defuzzifier="cog",
        )
    for bad in (" lead", "trail ", "tab\tname", "line\nbreak", ""):
        with pytest.raises(DefinitionError, match="term name"):
            Term(bad, Triangle(0, 1, 2))
    assert Term("two words", Triangle(0, 1, 2)).name == "two words"  # MATLAB names have blanks


def test_partition_input_sums_to_one_and_names_bad_terms():
    e = InputVariable.partition("e", (-1.0, 1.0), (-0.5, 0.0, 0.2, 0.5), ("N", "Z", "S", "P"))
    assert e.term_names == ("N", "Z", "S", "P")
    assert e.term("N").mf == LeftShoulder(-0.5, 0.0)
    assert e.term("S").mf == Triangle(0.0, 0.2, 0.5)
    assert e.term("P").mf == RightShoulder(0.2, 0.5)
    x = np.linspace(-1.0, 1.0, 401)
    np.testing.assert_allclose(sum(t.mf(x) for t in e.terms), 1.0, atol=1e-15)
    with pytest.raises(DefinitionError, match=r"variable 'e', term 'Z': breakpoints must be"):
        InputVariable.partition("e", (-1.0, 1.0), (-0.5, 0.3, 0.2, 0.5), ("N", "Z", "S", "P"))
    with pytest.raises(DefinitionError, match="variable 'e': a partition needs two or more"):
        InputVariable.partition("e", (-1.0, 1.0), (0.0, 0.5), ("only",))


def _tiny(rules, **block):
    x = InputVariable(
        "x", (0, 1), [Term("LO", LeftShoulder(0, 1)), Term("HI", RightShoulder(0, 1))]
    )
    u = OutputVariable("u", (0, 1), [Term("A", Singleton(0.0)), Term("B", Singleton(1.0))])
    return Controller("tiny", [x], [u], [RuleBlock("r", rules, **block)])


def test_rules_referring_to_unknown_names_are_named():
    with pytest.raises(DefinitionError) as info:
        _tiny([parse_rule("IF x IS LO THEN u IS A"), parse_rule("IF x IS MID THEN u IS B")])
    assert "rule 2 of block 'r' (IF x IS MID THEN u IS B)" in str(info.value)
    assert "variable 'x' has no term 'MID' (terms: LO, HI)" in str(info.value)
    with pytest.raises(DefinitionError, match="unknown input variable 'y'"):
        _tiny([parse_rule("IF y IS LO THEN u IS A")])
    with pytest.raises(DefinitionError, match="unknown output variable 'v'"):
        _tiny([parse_rule("IF x IS LO THEN v IS A")])
    with pytest.raises(DefinitionError, match="unknown and_op 'product'"):
        _tiny([], and_op="product")


def test_linear_consequent_needs_one_coefficient_per_input():
    x = InputVariable("x", (0, 1), [Term("LO", LeftShoulder(0, 1))])
    u = OutputVariable("u", (0, 1), [Term("L", Linear((1.0, 2.0), 0.0))], defuzzifier="tsk")
    with pytest.raises(DefinitionError, match="2 coefficients for 1 inputs"):
        Controller("c", [x], [u], [RuleBlock("r", [parse_rule("IF x IS LO THEN u IS L")])])


def test_parse_rule_grammar_and_text_round_trip():
    rule = parse_rule("IF e IS NB AND (v IS PS OR NOT v IS ZE) THEN u IS NB WITH 0.5")
    assert rule == Rule(
        And(Is("e", "NB"), Or(Is("v", "PS"), Not(Is("v", "ZE")))), (("u", "NB"),), 0.5
    )
    assert parse_rule(str(rule)) == rule
    two = parse_rule("if a is X or b is not Y and c is Z then u is P, w is Q")
    assert two.antecedent == Or(Is("a", "X"), And(Not(Is("b", "Y")), Is("c", "Z")))
    assert two.consequents == (("u", "P"), ("w", "Q"))


@pytest.mark.parametrize(
    ("text", "column", "message"),
    [
        ("IF e IS NB u IS NB", 12, "expected 'THEN'"),
        ("IF e NB THEN u IS NB", 6, "expected 'IS', got 'NB'"),
        ("IF e IS NB THEN u IS NB WITH 2", 30, r"weight must be in \[0, 1\]"),
        ("IF (e IS NB THEN u IS NB", 13, r"expected '\)'"),
        ("IF e IS NB THEN u IS NB extra", 25, "expected end of rule"),
        ("IF e IS # THEN u IS NB", 9, "unexpected character '#'"),
    ],
)
def test_parse_rule_errors_locate_the_column(text, column, message):
    with pytest.raises(ParseError, match=message) as info:
        parse_rule(text, file="ctl.fcl", line=7, column=1)
    assert (info.value.file, info.value.line, info.value.column) == ("ctl.fcl", 7, column)


def test_rule_table_one_and_two_dimensional():
    one = rule_table("e", None, "u", ["N", "P"], None, ["A", None])
    assert one == (Rule(Is("e", "N"), (("u", "A"),)),)
    two = rule_table("a", "b", "u", ["X", "Y"], ["P", "Q"], [["A", ""], ["B", "C"]])
    assert [str(r) for r in two] == [
        "IF a IS X AND b IS P THEN u IS A",
        "IF a IS Y AND b IS P THEN u IS B",
        "IF a IS Y AND b IS Q THEN u IS C",
    ]
    with pytest.raises(DefinitionError, match=r"row 1 .* has 1 entries for 2 column terms"):
        rule_table("a", "b", "u", ["X"], ["P", "Q"], [["A"]])
