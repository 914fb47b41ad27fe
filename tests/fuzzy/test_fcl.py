"""FCL reading and writing: dialects, semantics of what is read, and the write → read round trip."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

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
    dumps_fcl,
    load,
    loads_fcl,
)
from fuzzyarm.fuzzy.catalogue import mf_from_points
from fuzzyarm.fuzzy.fcl import tokenize
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError, ParseError

EXAMPLES = shipped.DATA / "controllers"
DATA = Path(__file__).parent / "data"


def fcl(inputs: str, outputs: str, blocks: str, extra_vars: str = "") -> str:
    """A small FCL text around the given FUZZIFY/DEFUZZIFY/RULEBLOCK bodies."""
    return f"""FUNCTION_BLOCK t
VAR_INPUT x : REAL; {extra_vars} END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x {inputs} END_FUZZIFY
DEFUZZIFY y {outputs} END_DEFUZZIFY
{blocks}
END_FUNCTION_BLOCK
"""


SIMPLE_OUT = "TERM lo := 0; TERM hi := 1; METHOD : COGS;"
SIMPLE_IN = "RANGE := (0 .. 1); TERM a := (0, 1) (1, 0); TERM b := (0, 0) (1, 1);"


def rules(text: str, ops: str = "AND : PROD; ACCU : SUM;") -> str:
    return f"RULEBLOCK r {ops} {text} END_RULEBLOCK"


# ----------------------------------------------------------------------------- lexer


def test_tokens_carry_line_and_column_and_skip_all_comment_styles():
    text = "(* multi\nline *) FUNCTION_BLOCK // to end\n  /* c */ x := (0..1);"
    toks = tokenize(text)
    assert [(t.text, t.line, t.column) for t in toks[:3]] == [
        ("FUNCTION_BLOCK", 2, 9),
        ("x", 3, 11),
        (":=", 3, 13),
    ]
    # "0..1" is a range, not the numbers "0." and ".1"
    assert [t.text for t in toks[3:8]] == ["(", "0", "..", "1", ")"]


# ----------------------------------------------------------------------------- reading


def test_keywords_are_case_insensitive_and_names_are_not():
    text = fcl(SIMPLE_IN, SIMPLE_OUT, rules("rule 1 : if x is a then y is lo;"))
    ctl = loads_fcl(text.replace("FUZZIFY", "fuzzify").replace("TERM", "Term"))
    assert ctl.rules[0] == Rule(Is("x", "a"), (("y", "lo"),))
    with pytest.raises(Exception, match="no term 'A'"):
        loads_fcl(fcl(SIMPLE_IN, SIMPLE_OUT, rules("RULE 1 : IF x IS A THEN y IS lo;")))


@pytest.mark.parametrize(
    "term, expected",
    [
        ("TRIAN 0 1 2", Triangle(0, 1, 2)),
        ("trape 0 1 2 3", Trapezoid(0, 1, 2, 3)),
        ("Triangle 0 1 2", Triangle(0, 1, 2)),
        ("Trapezoid 0 1 2 3", Trapezoid(0, 1, 2, 3)),
        ("Ramp 4 0", LeftShoulder(0, 4)),
        ("Ramp 0 4", RightShoulder(0, 4)),
        ("Rectangle 2 3", Rectangle(2, 3)),
        ("GAUSS 5 1.5", Gaussian(5, 1.5)),
        ("Gaussian 5 1.5", Gaussian(5, 1.5)),
        ("GBELL 2 3 5", Bell(2, 3, 5)),  # jFuzzyLogic: width, slope, centre
        ("Bell 5 2 3", Bell(2, 3, 5)),  # fuzzylite: centre, width, slope
        ("SIGM 2 7", Sigmoid(2, 7)),  # jFuzzyLogic: slope, centre
        ("Sigmoid 7 2", Sigmoid(2, 7)),  # fuzzylite: inflection, slope
        ("0.25", Singleton(0.25)),
        ("-3e-2", Singleton(-0.03)),
        ("(1, 0) (2, 1) (3, 0)", Triangle(1, 2, 3)),
        ("(1, 1) (2, 0)", LeftShoulder(1, 2)),
        ("(1, 0) (2, 1)", RightShoulder(1, 2)),
        ("(1,0)(2,1)(3,1)(4,0)", Trapezoid(1, 2, 3, 4)),
        ("(1, 0) (1, 1) (3, 1) (3, 0)", Rectangle(1, 3)),
        ("(0, 1) (3, 1) (6, 0)", LeftShoulder(3, 6)),  # flat start is held anyway
        ("(1, 0.2) (2, 0.8)", PiecewiseLinear(((1, 0.2), (2, 0.8)))),
        ("Discrete 0 0 2 1 4 0.5", PiecewiseLinear(((0, 0), (2, 1), (4, 0.5)))),
    ],
)
def test_term_syntaxes_of_the_standard_jfuzzylogic_and_fuzzylite(term, expected):
    text = fcl(f"RANGE := (0 .. 10); TERM t := {term};", SIMPLE_OUT, rules(""))
    assert loads_fcl(text).inputs[0].terms[0].mf == expected


def test_point_lists_hold_their_end_values():
    ctl = loads_fcl(
        fcl(
            "RANGE := (0 .. 10); TERM t := (2, 0.2) (4, 0.8);",
            SIMPLE_OUT,
            rules("RULE 1 : IF x IS t THEN y IS hi; RULE 2 : IF x IS NOT t THEN y IS lo;"),
        )
    )
    mf = ctl.inputs[0].terms[0].mf
    assert mf(0.0) == pytest.approx(0.2) and mf(10.0) == pytest.approx(0.8)
    assert mf(3.0) == pytest.approx(0.5)
    # y = mu_t / (mu_t + 1 - mu_t) = mu_t
    assert ctl.evaluate({"x": 0.0})["y"] == pytest.approx(0.2)
    assert ctl.evaluate({"x": 9.0})["y"] == pytest.approx(0.8)


@pytest.mark.parametrize(
    "method, defuzzifier",
    [
        ("COG", "cog"),
        ("COGS", "wa"),
        ("COA", "bisector"),
        ("MM", "mom"),
        ("LM", "som"),
        ("RM", "lom"),
    ],
)
def test_methods(method, defuzzifier):
    out = "RANGE := (0 .. 1); TERM lo := (0, 1) (0.5, 0); TERM hi := (0.5, 0) (1, 1);"
    ctl = loads_fcl(fcl(SIMPLE_IN, f"{out} METHOD : {method};", rules("")))
    assert ctl.outputs[0].defuzzifier == defuzzifier


def test_default_is_the_output_when_no_rule_fires_and_survives_a_round_trip():
    text = fcl(
        SIMPLE_IN, SIMPLE_OUT + " DEFAULT := 0.25;", rules("RULE 1 : IF x IS b THEN y IS hi;")
    )
    ctl = loads_fcl(text)
    assert ctl.outputs[0].default == 0.25
    assert ctl.evaluate({"x": 0.0})["y"] == 0.25  # b(0) = 0: nothing fires
    assert ctl.evaluate({"x": 0.5})["y"] == 1.0
    assert loads_fcl(dumps_fcl(ctl)).outputs[0].default == 0.25


def test_operators_default_by_de_morgan_and_accu_may_sit_in_defuzzify():
    def block(ops: str, out_extra: str = "") -> RuleBlock:
        return loads_fcl(fcl(SIMPLE_IN, SIMPLE_OUT + out_extra, rules("", ops))).blocks[0]

    b = block("AND : PROD;")
    assert (b.and_op, b.or_op, b.activation, b.accumulation) == ("prod", "probor", "min", "max")
    b = block("OR : MAX;")
    assert (b.and_op, b.or_op) == ("min", "max")
    b = block("")
    assert (b.and_op, b.or_op) == ("min", "max")
    b = block("AND : MIN; OR : BSUM; ACT : PROD; ACCU : NSUM;")
    assert (b.and_op, b.or_op, b.activation, b.accumulation) == ("min", "bsum", "prod", "nsum")
    # fuzzylite writes ACCU inside DEFUZZIFY
    assert block("AND : PROD;", " ACCU : BSUM;").accumulation == "bsum"


def test_rule_syntax_precedence_negation_consequents_and_weights():
    ins = (
        "RANGE := (0 .. 1); TERM a := (0, 1) (1, 0); TERM b := (0, 0) (1, 1);"
        " TERM c := (0, 0) (0.5, 1) (1, 0);"
    )
    text = f"""FUNCTION_BLOCK t
    VAR_INPUT x : REAL; END_VAR
    VAR_OUTPUT y : REAL; z : REAL; END_VAR
    FUZZIFY x {ins} END_FUZZIFY
    DEFUZZIFY y {SIMPLE_OUT} END_DEFUZZIFY
    DEFUZZIFY z {SIMPLE_OUT} END_DEFUZZIFY
    RULEBLOCK r
        RULE 1 : IF x IS a OR x IS b AND x IS c THEN y IS lo, z IS hi WITH 0.5;
        RULE 2 : IF (x IS a OR x IS b) AND NOT x IS c THEN y IS hi AND z IS lo;
        RULE 3 : IF NOT (x IS a AND x IS NOT b) THEN y IS hi;
    END_RULEBLOCK
    END_FUNCTION_BLOCK"""
    r1, r2, r3 = loads_fcl(text).rules
    a, b, c = Is("x", "a"), Is("x", "b"), Is("x", "c")
    assert r1 == Rule(Or(a, And(b, c)), (("y", "lo"), ("z", "hi")), 0.5)
    assert r2 == Rule(And(Or(a, b), Not(c)), (("y", "hi"), ("z", "lo")))
    assert r3 == Rule(Not(And(a, Not(b))), (("y", "hi"),))


def test_missing_range_covers_all_terms_as_written():
    ctl = loads_fcl(
        fcl("TERM a := (-2, 1) (0, 1) (3, 0); TERM b := TRIAN 1 4 6;", SIMPLE_OUT, rules(""))
    )
    assert ctl.inputs[0].range == (-2.0, 6.0)
    assert ctl.outputs[0].range == (0.0, 1.0)


def test_range_in_the_variable_declaration_jfuzzylogic_style():
    text = fcl("TERM a := (0, 1) (1, 0);", SIMPLE_OUT, rules("")).replace(
        "x : REAL;", "x : REAL; RANGE := (-5 .. 5);"
    )
    assert loads_fcl(text).inputs[0].range == (-5.0, 5.0)
    inline = text.replace("x : REAL; RANGE := (-5 .. 5);", "x : REAL RANGE(-4..4);")
    assert loads_fcl(inline).inputs[0].range == (-4.0, 4.0)


def test_tsk_terms_make_a_tsk_output():
    out = "RANGE := (-10 .. 10); TERM k := Constant 1; TERM l := Linear 2 -1; METHOD : COGS;"
    ctl = loads_fcl(
        fcl(
            SIMPLE_IN, out, rules("RULE 1 : IF x IS a THEN y IS k; RULE 2 : IF x IS b THEN y IS l;")
        )
    )
    assert ctl.outputs[0].defuzzifier == "tsk"
    assert ctl.outputs[0].terms[1].mf == Linear((2.0,), -1.0)
    # y = (1-x)·1 + x·(2x - 1) at x = 0.5: 0.5 + 0 = 0.5
    assert ctl.evaluate({"x": 0.5})["y"] == pytest.approx(0.5)


def test_fixture_files_from_other_tools_load(tmp_path):
    fan = load(DATA / "fan_jfuzzylogic.fcl")
    assert fan.input_names == ("temperature", "humidity")
    assert fan.outputs[0].range == (0.0, 100.0)
    assert fan.rules[3].weight == 0.5
    dimmer = load(DATA / "dimmer_fuzzylite.fcl")
    assert math.isnan(dimmer.outputs[0].default)
    assert dimmer.blocks[0].accumulation == "max"


# ----------------------------------------------------------------------------- round trip


@pytest.mark.parametrize(
    "path", sorted(EXAMPLES.glob("*.fcl")) + sorted(DATA.glob("*.fcl")), ids=lambda p: p.name
)
def test_write_then_read_gives_the_same_controller(path):
    ctl = load(path)
    text = dumps_fcl(ctl)
    again = loads_fcl(text)
    assert dumps_fcl(again) == text
    if not any(math.isnan(v.default) for v in ctl.outputs):
        assert again == ctl


def test_writer_uses_standard_syntax_for_the_report_controllers():
    text = dumps_fcl(load(EXAMPLES / "fikm_element.fcl"))
    assert "TERM NS := (-0.8, 0) (-0.3, 1) (0, 0);" in text
    assert "TERM PVS := 0.00625;" in text
    assert "METHOD : COGS;" in text and "ACCU : SUM;" in text
    assert "RULE 45 : if c is PM and dx is PB then dtheta is PB;" in text
    assert "ACCU : SUM;" in text.split("RULEBLOCK")[1]  # where the standard puts it


def test_writer_parenthesises_nested_conditions():
    ctl = Controller(
        "t",
        (
            InputVariable(
                "x", (0, 1), (Term("a", LeftShoulder(0, 1)), Term("b", RightShoulder(0, 1)))
            ),
        ),
        (OutputVariable("y", (0, 1), (Term("lo", Singleton(0)),)),),
        (
            RuleBlock(
                "r",
                (
                    Rule(
                        And(Or(Is("x", "a"), Is("x", "b")), Not(Or(Is("x", "a"), Is("x", "b")))),
                        (("y", "lo"),),
                    ),
                ),
            ),
        ),
    )
    text = dumps_fcl(ctl)
    assert "if (x is a or x is b) and not (x is a or x is b) then" in text
    assert loads_fcl(text) == ctl


# random controllers: shapes, operators, rules with NOT/AND/OR and weights


def _sorted(draw, n, lo=-10.0, hi=10.0):
    xs = draw(
        st.lists(st.floats(lo, hi, allow_nan=False, width=32), min_size=n, max_size=n, unique=True)
    )
    return sorted(xs)


@st.composite
def membership(draw):
    kind = draw(st.sampled_from(["tri", "trap", "ls", "rs", "rect", "pwl", "gauss", "bell", "sig"]))
    if kind == "tri":
        return Triangle(*_sorted(draw, 3))
    if kind == "trap":
        return Trapezoid(*_sorted(draw, 4))
    if kind in ("ls", "rs", "rect"):
        return {"ls": LeftShoulder, "rs": RightShoulder, "rect": Rectangle}[kind](*_sorted(draw, 2))
    if kind == "pwl":
        xs = _sorted(draw, 5)
        ys = draw(st.lists(st.sampled_from([0.0, 0.25, 0.5, 0.75, 1.0]), min_size=5, max_size=5))
        return mf_from_points(zip(xs, ys, strict=True))
    if kind == "gauss":
        return Gaussian(draw(st.floats(-10, 10)), draw(st.floats(0.1, 5)))
    if kind == "bell":
        return Bell(draw(st.floats(0.1, 5)), draw(st.floats(0.5, 4)), draw(st.floats(-10, 10)))
    return Sigmoid(draw(st.floats(-5, 5)), draw(st.floats(-10, 10)))


@st.composite
def controllers(draw):
    n_in = draw(st.integers(1, 3))
    inputs = tuple(
        InputVariable(
            f"in{i}",
            (-10.0, 10.0),
            tuple(Term(f"t{k}", draw(membership())) for k in range(draw(st.integers(1, 4)))),
        )
        for i in range(n_in)
    )
    defuzz = draw(st.sampled_from(["wa", "cog", "tsk"]))
    if defuzz == "wa":
        terms = tuple(Term(f"s{k}", Singleton(draw(st.floats(-5, 5)))) for k in range(3))
    elif defuzz == "tsk":
        terms = (
            Term("k", Constant(draw(st.floats(-5, 5)))),
            Term("l", Linear(tuple(draw(st.floats(-2, 2)) for _ in range(n_in)), 0.5)),
        )
    else:
        terms = (Term("lo", Triangle(-5, -2, 1)), Term("hi", Trapezoid(-1, 2, 3, 5)))
    output = OutputVariable("out", (-5.0, 5.0), terms, defuzz, draw(st.floats(-5, 5)))

    def literal():
        var = draw(st.sampled_from(inputs))
        atom = Is(var.name, draw(st.sampled_from(var.term_names)))
        return Not(atom) if draw(st.booleans()) else atom

    def expr(depth=0):
        if depth >= 2 or draw(st.booleans()):
            return literal()
        cls = draw(st.sampled_from([And, Or]))
        return cls(*(expr(depth + 1) for _ in range(draw(st.integers(2, 3)))))

    block_rules = tuple(
        Rule(
            expr(),
            (("out", draw(st.sampled_from(output.term_names))),),
            draw(st.sampled_from([1.0, 0.5, 0.125])),
        )
        for _ in range(draw(st.integers(1, 5)))
    )
    block = RuleBlock(
        "rules",
        block_rules,
        and_op=draw(st.sampled_from(["prod", "min"])),
        or_op=draw(st.sampled_from(["max", "probor", "bsum"])),
        activation=draw(st.sampled_from(["prod", "min"])),
        accumulation=draw(st.sampled_from(["sum", "max", "bsum", "nsum"])),
    )
    return Controller("random", inputs, (output,), (block,))


@settings(max_examples=60, deadline=None)
@given(controllers())
def test_round_trip_of_random_controllers(ctl):
    again = loads_fcl(dumps_fcl(ctl))
    assert again == ctl
    x = {v.name: np.linspace(-10, 10, 7) for v in ctl.inputs}
    np.testing.assert_allclose(again.evaluate(x)["out"], ctl.evaluate(x)["out"], rtol=0, atol=0)


@pytest.mark.parametrize("bad", ["e-dot", "1x", "RANGE", "not"])
def test_writer_refuses_names_that_are_not_fcl_identifiers(bad):
    ctl = Controller(
        "t",
        (InputVariable("x", (0, 1), (Term(bad, LeftShoulder(0, 1)),)),),
        (OutputVariable("y", (0, 1), (Term("lo", Singleton(0)),)),),
        (),
    )
    with pytest.raises(DefinitionError, match=f"term of 'x' name '{bad}' cannot be written"):
        dumps_fcl(ctl)


def test_windows_line_endings_and_byte_order_mark(tmp_path):
    text = (EXAMPLES / "joint1_error_only.fcl").read_text()
    path = tmp_path / "crlf.fcl"
    path.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode())
    assert load(path) == loads_fcl(text)


# fuzzylite's FCL exports: an input without terms, a point TSK range, DEFAULT := NC
EXPORT = """FUNCTION_BLOCK export
VAR_INPUT
    x : REAL;
    unused : REAL;
END_VAR
VAR_OUTPUT
    y : REAL;
END_VAR
FUZZIFY x
    RANGE := (0 .. 1);
    TERM lo := (0, 1) (1, 0);
END_FUZZIFY
FUZZIFY unused
    RANGE := (-1 .. 1);
END_FUZZIFY
DEFUZZIFY y
    RANGE := (0 .. 0);
    TERM zero := Constant 0;
    TERM one := Linear 1 0 0;
    METHOD : COGS;
    DEFAULT := {default};
END_DEFUZZIFY
RULEBLOCK r
    AND : MIN;
    RULE 1 : IF x IS lo THEN y IS one;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


@pytest.mark.parametrize(
    ("default", "lock", "value"), [("NC", True, math.nan), ("2 | NC", True, 2.0), ("3", False, 3.0)]
)
def test_fuzzylite_exports_read_and_write_back(default, lock, value):
    ctl = loads_fcl(EXPORT.format(default=default))
    assert ctl.input_names == ("x", "unused") and ctl.inputs[1].terms == ()
    y = ctl.outputs[0]
    assert y.range == (0.0, 0.0) and y.lock_previous is lock
    assert math.isnan(y.default) if math.isnan(value) else y.default == value
    # x = 1: no rule fires; NC holds the previous point's value (NaN before any: the default)
    got = ctl.evaluate({"x": np.array([1.0, 0.25, 1.0]), "unused": np.zeros(3)})["y"]
    expect = [value, 0.25, 0.25 if lock else value]
    np.testing.assert_allclose(got, expect, equal_nan=True)
    text = dumps_fcl(ctl)
    assert f"DEFAULT := {default};" in text
    assert repr(loads_fcl(text)) == repr(ctl)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("    RANGE := (-1 .. 1);\n", "", "variable 'unused' has no TERM and no RANGE"),
        ("RANGE := (-1 .. 1)", "RANGE := (1 .. 1)", "RANGE needs finite limits with lo < hi"),
        (
            "    RANGE := (0 .. 0);\n    TERM zero := Constant 0;\n    TERM one := Linear 1 0 0;\n",
            "",
            "'y' has no TERM and no RANGE",
        ),
        (
            "    TERM zero := Constant 0;\n    TERM one := Linear 1 0 0;\n    METHOD : COGS;",
            "    TERM one := (0, 0) (1, 1);\n    METHOD : COG;",
            "range must be finite with lo < hi, got (0.0, 0.0)",  # a point only for TSK
        ),
    ],
)
def test_what_fuzzylite_exports_may_leave_out_is_still_checked(old, new, message):
    text = EXPORT.format(default="NC")
    assert old in text
    with pytest.raises(ParseError, match=re.escape(message)):
        loads_fcl(text.replace(old, new))
