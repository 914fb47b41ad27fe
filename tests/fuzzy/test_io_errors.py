"""Malformed controller files: the error names the file, line, column and what was expected."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzyarm.fuzzy import load, loads_fcl, loads_fis, save
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import FuzzyarmError, InputError, ParseError

EXAMPLES = shipped.DATA / "controllers"

# the smallest complete FCL controller, shared with the other reader tests
GOOD_FCL = (Path(__file__).parent / "cases" / "minimal.fcl").read_text(encoding="utf-8")


def test_the_unmodified_text_is_valid():
    assert loads_fcl(GOOD_FCL).evaluate({"x": 0.25})["y"] == pytest.approx(0.25)


@pytest.mark.parametrize(
    "old, new, line, column, message",
    [
        (
            "TERM a := (0, 1)",
            "TERM a foo (0, 1)",
            10,
            12,
            "expected ':=' after TERM name, got 'foo'",
        ),
        (
            "TERM b := (0, 0) (1, 1);",
            "TERM b := (0, 0) (1, 1)",
            12,
            1,
            "expected ';' after the definition of term 'b', got 'END_FUZZIFY'",
        ),
        ("(1, 0);", "(1; 0);", 10, 24, "expected ',' between a point's x and y, got ';'"),
        ("TERM lo := 0;", "TERM lo := TRIAN 0 1;", 14, 16, "TRIAN takes 3 numbers, got 2"),
        ("TERM lo := 0;", "TERM lo := wiggle 1;", 14, 16, "unknown membership function 'wiggle'"),
        (
            "TERM lo := 0;",
            "TERM lo := Linear;",
            14,
            16,
            "Linear takes one coefficient per input and then a constant",
        ),
        (
            "TERM b := (0, 0) (1, 1);",
            "TERM b := (1, 0) (0, 1);",
            11,
            15,
            "variable 'x', term 'b': point x values must be non-decreasing",
        ),
        (
            "TERM b := (0, 0) (1, 1);",
            "TERM b := (0, 0) (1, 2);",
            11,
            15,
            "variable 'x', term 'b': degrees must be in [0, 1]",
        ),
        (
            "TERM b := (0, 0) (1, 1);",
            "TERM b := TRIANGLE 1 0.5 0;",
            11,
            15,
            "variable 'x', term 'b': breakpoints must be ordered",
        ),
        (
            "TERM hi := 1;",
            "TERM hi := GAUSS 1 0;",
            15,
            16,
            "variable 'y', term 'hi': gaussian sigma must be > 0",
        ),
        ("METHOD : COGS;", "METHOD : FANCY;", 16, 14, "unsupported defuzzification METHOD 'FANCY'"),
        ("AND : PROD;", "AND : XPROD;", 19, 11, "unsupported AND 'XPROD' (supported: PROD, MIN"),
        (
            "RULE 1 : IF x IS a THEN",
            "RULE 1 : IF x IS c THEN",
            20,
            22,
            "variable 'x' has no term 'c' (terms: a, b)",
        ),
        (
            "RULE 1 : IF x IS a THEN",
            "RULE 1 : IF z IS a THEN",
            20,
            17,
            "unknown variable 'z' (inputs: x; outputs: y)",
        ),
        ("THEN y IS lo;", "THEN y IS lo WITH 2;", 20, 37, "rule 1: rule 'IF x IS a THEN y IS lo"),
        (
            "RULE 2 : IF x IS b THEN",
            "RULE 2 : IF x b THEN",
            21,
            19,
            "expected 'IS' after 'x', got 'b'",
        ),
        (
            "RULE 2 : IF x IS b THEN",
            "RULE 2 : IF (x IS b THEN",
            21,
            25,
            "expected ')' to close '(', got 'THEN'",
        ),
        (
            "RULE 2 : IF x IS b THEN y IS hi;",
            "RULE 2 : IF x IS b y IS hi;",
            21,
            24,
            "expected 'THEN' after the condition of rule 2, got 'y'",
        ),
        (
            "    x : REAL;\nEND_VAR\nVAR_OUTPUT",
            "    x : INT;\nEND_VAR\nVAR_OUTPUT",
            3,
            9,
            "unsupported type 'INT' (only REAL)",
        ),
        ("FUZZIFY x", "FUZZIFY w", 8, 9, "variable 'w' is not declared in VAR_INPUT"),
        (
            "RANGE := (0 .. 1);",
            "RANGE := (1 .. 0);",
            9,
            5,
            "RANGE needs finite limits with lo < hi",
        ),
        (
            "RANGE := (0 .. 1);",
            "RANGE := (0 , 1);",
            9,
            17,
            "expected '..' between the RANGE limits",
        ),
        ("END_RULEBLOCK\n", "END_RULEBLOCK\n(* unfinished", 23, 1, "unterminated comment"),
        (
            "TERM lo := 0;",
            "TERM lo := 0 @;",
            14,
            18,
            "expected ';' after the definition of term 'lo', got '@'",
        ),
        (
            "END_FUNCTION_BLOCK\n",
            "",
            23,
            1,
            "expected VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK, "
            "got end of file",
        ),
        (
            "FUNCTION_BLOCK t",
            "FUNCTION_BLOC t",
            1,
            1,
            "expected 'FUNCTION_BLOCK' at the start of an FCL file, got 'FUNCTION_BLOC'",
        ),
        ("DEFAULT", "DEFAULT", 0, 0, ""),
    ],
)
def test_fcl_errors_point_at_the_offending_token(old, new, line, column, message):
    if old == "DEFAULT":  # "x | NC" holds the previous output; anything else after "|" is wrong
        text = GOOD_FCL.replace("METHOD : COGS;", "METHOD : COGS;\n    DEFAULT := 1 | 2;")
        line, column, message = 17, 20, "expected NC after 'DEFAULT := x |'"
    else:
        assert old in GOOD_FCL
        text = GOOD_FCL.replace(old, new, 1)
    with pytest.raises(ParseError) as info:
        loads_fcl(text, file="ctl.fcl")
    err = info.value
    assert message in err.reason
    assert (err.file, err.line, err.column) == ("ctl.fcl", line, column)
    assert str(err).startswith(f"ctl.fcl:{line}:{column}: ")


def test_undeclared_or_undefined_variables():
    text = GOOD_FCL.replace("    y : REAL;\n", "    y : REAL;\n    z : REAL;\n")
    with pytest.raises(ParseError, match=r":7:5: variable 'z' has no DEFUZZIFY block"):
        loads_fcl(text, file="f.fcl")


GOOD_FIS = """[System]
Name='t'
Type='sugeno'
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='prod'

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
MF1='lo':'constant',[0]
MF2='hi':'constant',[1]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
"""


def test_the_unmodified_fis_text_is_valid():
    assert loads_fis(GOOD_FIS).evaluate({"x": 0.25})["y"] == pytest.approx(0.25)


@pytest.mark.parametrize(
    "old, new, line, column, message",
    [
        ("Type='sugeno'", "Type='fancy'", 3, 6, "unsupported Type 'fancy' (supported: mamdani"),
        ("Type='sugeno'", "Type=sugeno", 3, 6, "Type: expected a quoted string"),
        ("AndMethod='prod'", "AndMethod='hamacher'", 7, 11, "unsupported AndMethod 'hamacher'"),
        (
            "Range=[0 1]\nNumMFs=2\nMF1='a'",
            "Range=[1 0]\nNumMFs=2\nMF1='a'",
            11,
            7,
            "[Input1] Range: expected [lo hi] with lo < hi",
        ),
        (
            "MF1='a':'trimf',[0 0 1]",
            "MF1='a':'trimf',[0 0]",
            13,
            5,
            "trimf takes 3 parameters, got 2",
        ),
        (
            "MF1='a':'trimf',[0 0 1]",
            "MF1='a':'trimf',[1 0 0]",
            13,
            5,
            "variable 'x', term 'a' (trimf): breakpoints must be ordered",
        ),
        (
            "MF1='a':'trimf',[0 0 1]",
            "MF1='a':'gaussmf',[0 0]",
            13,
            5,
            "variable 'x', term 'a' (gaussmf): gaussian sigma must be > 0",
        ),
        (
            "MF1='a':'trimf',[0 0 1]",
            "MF1='a':'blobmf',[0 1]",
            13,
            5,
            "variable 'x', term 'a' (blobmf): unsupported membership function type",
        ),
        (
            "MF1='a':'trimf',[0 0 1]",
            "MF1='a' 'trimf' [0 0 1]",
            13,
            5,
            "[Input1] MF1: expected 'name':'type',[params]",
        ),
        ("MF2='b':'trimf',[0 1 1]", "MF2='b':'trimf',[0 x 1]", 14, 5, "expected numbers"),
        (
            "MF2='hi':'constant',[1]",
            "MF2='hi':'trimf',[0 1 1]",
            21,
            5,
            "Sugeno outputs need constant or linear terms",
        ),
        ("NumMFs=2\nMF1='lo'", "NumMFs=3\nMF1='lo'", 16, 1, "[Output1]: missing MF3="),
        ("Name='x'\n", "", 9, 1, "[Input1]: missing Name="),
        ("2, 2 (1) : 1", "2, 3 (1) : 1", 25, 1, "term index 3 of 'y' is not in 1..2"),
        ("2, 2 (1) : 1", "2, 2 (1) : 3", 25, 12, "expected connective 1 (AND) or 2 (OR)"),
        ("2, 2 (1) : 1", "2 2 2 (1) : 1", 25, 1, "expected 1 input and 1 output indices"),
        ("2, 2 (1) : 1", "2, 2 : 1", 25, 1, "expected a rule like '1 2, 3 (1) : 1'"),
        ("NumRules=2", "NumRules=3", 6, 10, "NumRules=3 but [Rules] has 2 rules"),
        ("[Output1]", "[Output2]", 16, 1, "expected section [Output1], got [Output2]"),
        ("[Rules]", "[Rulez]", 23, 1, "unknown section [Rulez]"),
        ("AndMethod='prod'", "AndMethod 'prod'", 7, 1, "expected 'Key=value'"),
    ],
)
def test_fis_errors_name_line_column_and_expectation(old, new, line, column, message):
    assert old in GOOD_FIS
    with pytest.raises(ParseError) as info:
        loads_fis(GOOD_FIS.replace(old, new, 1), file="ctl.fis")
    err = info.value
    assert message in err.reason
    assert (err.file, err.line, err.column) == ("ctl.fis", line, column)


def test_load_names_the_path_in_every_error(tmp_path):
    bad = tmp_path / "bad.fcl"
    bad.write_text(GOOD_FCL.replace("TERM a :=", "TERM a ="))
    with pytest.raises(ParseError, match=rf"^{bad}:10:12: expected ':=' after TERM name, got '='"):
        load(bad)
    with pytest.raises(InputError, match=r"no such file"):
        load(tmp_path / "missing.fcl")
    with pytest.raises(InputError, match=r"unknown controller file type '.txt' \(supported: .fcl"):
        load(tmp_path / "ctl.txt")
    binary = tmp_path / "binary.fis"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(InputError, match="not a text file"):
        load(binary)


def test_save_is_atomic_and_refuses_what_the_format_cannot_hold(tmp_path):
    ctl = load(EXAMPLES / "fikm_element.fcl")
    target = tmp_path / "out" / "fikm.fcl"
    assert save(ctl, target) == target
    assert load(target) == ctl
    with pytest.raises(InputError, match="unknown controller file type"):
        save(ctl, tmp_path / "fikm.json")
    dimmer = load(Path(__file__).parent / "data" / "dimmer_fuzzylite.fcl")
    fis = tmp_path / "dimmer.fis"
    fis.write_text("keep me")
    shapes = load(Path(__file__).parent / "data" / "shapes_fuzzylite.fcl")
    with pytest.raises(FuzzyarmError, match=r"PiecewiseLinear has no \.fis equivalent"):
        save(shapes, fis)
    assert fis.read_text() == "keep me"  # nothing written on failure
    save(dimmer, fis)
    assert load(fis).outputs[0].defuzzifier == "cog"
    assert [p.name for p in fis.parent.iterdir() if p.name.startswith(".")] == []


DATA = Path(__file__).parent / "data"
SOURCES = [
    (loads_fcl, (EXAMPLES / "amplification.fcl").read_text()),
    (loads_fcl, (DATA / "fan_jfuzzylogic.fcl").read_text()),
    (loads_fcl, (DATA / "shapes_fuzzylite.fcl").read_text()),
    (loads_fis, (DATA / "tipper_matlab.fis").read_text()),
    (loads_fis, (DATA / "sugeno_matlab.fis").read_text()),
]
PIECES = [
    *" ;:=(),.-1e0x\n'[]",
    "TERM",
    "RULE",
    "IS",
    "AND",
    "NOT",
    "END_VAR",
    "(*",
    "..",
    ":=",
    "nan",
    "inf",
    "1e999",
]


@settings(max_examples=300, deadline=None)
@given(
    source=st.sampled_from(SOURCES),
    where=st.floats(0, 1),
    cut=st.integers(0, 5),
    insert=st.sampled_from(["", *PIECES]),
)
def test_any_damaged_file_gives_a_parse_error_or_a_controller(source, where, cut, insert):
    reader, text = source
    pos = int(where * (len(text) - 1))
    damaged = text[:pos] + insert + text[pos + cut :]
    try:
        reader(damaged, file="damaged")
    except ParseError as exc:
        assert exc.file == "damaged" and exc.line >= 1 and exc.column >= 1
