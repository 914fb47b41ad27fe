"""fuzzylite's FCL and FIS dialects, and the .fis files MATLAB reads, evaluated as MATLAB does.

Every file here is written for the test (small controllers in each dialect's syntax).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.fuzzy import (
    Complement,
    Constant,
    Function,
    Gaussian,
    Ramp,
    Singleton,
    dumps_fcl,
    dumps_fis,
    load,
    loads_fcl,
    loads_fis,
    loads_fll,
)
from fuzzyarm.infra.errors import EvaluationWarning, FileWarning, ParseError

DATA = Path(__file__).parent / "data"


def quiet(call, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EvaluationWarning)
        return call(*args, **kwargs)


# ------------------------------------------------------------------------------ FCL

CHAINED_FCL = """\
FUNCTION_BLOCK dimmer
VAR_INPUT
  ambient: REAL;
END_VAR
VAR_OUTPUT
  power: REAL;
  inverse: REAL;
END_VAR
FUZZIFY ambient
  RANGE := (0 .. 1);
  TERM dark := Triangle 0 0.25 0.5;
  TERM bright := Triangle 0.5 0.75 1;
END_FUZZIFY
DEFUZZIFY power
  RANGE := (0 .. 1);
  TERM low := Triangle 0 0.25 0.5;
  TERM high := Triangle 0.5 0.75 1;
  METHOD : COG;
  ACCU : ESUM;
  DEFAULT := nan;
END_DEFUZZIFY
DEFUZZIFY inverse
  RANGE := (0 .. 1);
  TERM low := Triangle 0 0.25 0.5;
  TERM high := Triangle 0.5 0.75 1;
  METHOD : COG;
  ACCU : MAX;
  DEFAULT := nan;
END_DEFUZZIFY
RULEBLOCK first
  AND : EPROD;
  ACT : MIN;
  RULE 1 : if ambient is dark then power is high
  RULE 2 : if ambient is bright then power is low
END_RULEBLOCK
RULEBLOCK second
  AND : EPROD;
  ACT : MIN;
  RULE 1 : if power is low then inverse is high
  RULE 2 : if power is very high then inverse is low
END_RULEBLOCK
END_FUNCTION_BLOCK
"""

CHAINED_FLL = """\
Engine: dimmer
InputVariable: ambient
  range: 0 1
  lock-range: true
  term: dark Triangle 0 0.25 0.5
  term: bright Triangle 0.5 0.75 1
OutputVariable: power
  range: 0 1
  aggregation: EinsteinSum
  defuzzifier: Centroid 1001
  default: nan
  term: low Triangle 0 0.25 0.5
  term: high Triangle 0.5 0.75 1
OutputVariable: inverse
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 1001
  default: nan
  term: low Triangle 0 0.25 0.5
  term: high Triangle 0.5 0.75 1
RuleBlock: first
  conjunction: EinsteinProduct
  implication: Minimum
  rule: if ambient is dark then power is high
  rule: if ambient is bright then power is low
RuleBlock: second
  conjunction: EinsteinProduct
  implication: Minimum
  rule: if power is low then inverse is high
  rule: if power is very high then inverse is low
"""


def test_fcl_chained_rules_fuzzylite_norms_and_hedges_read_as_their_fll():
    fcl = loads_fcl(CHAINED_FCL)
    fll = loads_fll(CHAINED_FLL)
    assert fcl.rules == fll.rules
    assert [(b.and_op, b.accumulation) for b in fcl.blocks] == [
        ("einstein_prod", "einstein_sum"),
        ("einstein_prod", "max"),
    ]
    # the same controller, up to the integration rule FCL does not store
    outputs = tuple(replace(v, integration="trapezoid") for v in fll.outputs)
    fll = replace(fll, outputs=outputs)
    x = {"ambient": np.linspace(0.05, 0.95, 19)}
    for out in ("power", "inverse"):
        np.testing.assert_allclose(fcl.evaluate(x)[out], fll.evaluate(x)[out], rtol=1e-12)
    back = loads_fcl(dumps_fcl(fcl))  # the writer writes the dialect back
    assert back.rules == fcl.rules and back.blocks == fcl.blocks


def test_fcl_function_terms_repeated_terms_and_tsk_without_accu():
    text = """\
FUNCTION_BLOCK approx
VAR_INPUT x: REAL; END_VAR
VAR_OUTPUT y: REAL; f: REAL; END_VAR
FUZZIFY x
  RANGE := (0 .. 2);
  TERM near := Triangle 0 1 2;
  TERM near := Triangle 0 0.5 1;
  TERM far := Triangle 0.5 1.5 2;
END_FUZZIFY
DEFUZZIFY y
  RANGE := (0 .. 1);
  TERM a := Linear 1 0;
  TERM b := Linear 0 0.5;
  METHOD : COGS;
END_DEFUZZIFY
DEFUZZIFY f
  RANGE := (-1 .. 1);
  TERM s := Function sin(x) / (1 + x);
  METHOD : COGS;
END_DEFUZZIFY
RULEBLOCK
  AND : MIN;
  RULE 1 : if x is near then y is a;
  RULE 2 : if x is far then y is b;
  RULE 3 : if x is far then y is b;
  RULE 4 : if x is any then f is s;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""
    with pytest.warns(FileWarning, match=r":7:8: term 'near' of 'x' is defined again"):
        ctl = loads_fcl(text)
    assert ctl.inputs[0].term("near").mf.b == 0.5  # the last definition, as fuzzylite keeps
    assert ctl.variable("f").terms[0].mf == Function("sin(x) / (1 + x)")
    assert ctl.blocks[0].accumulation == "sum"  # TSK outputs: every rule counts
    x = np.array([0.75, 1.25])
    near, far = np.array([0.5, 0.0]), np.array([0.25, 0.75])
    want = (near * x + 2 * far * 0.5) / (near + 2 * far)
    np.testing.assert_allclose(ctl.evaluate({"x": x})["y"], want, rtol=1e-12)
    np.testing.assert_allclose(ctl.evaluate({"x": x})["f"], np.sin(x) / (1 + x), rtol=1e-12)
    assert "TERM s := Function sin(x) / (1 + x);" in dumps_fcl(ctl)


SINGLETONS = """\
FUNCTION_BLOCK tip
VAR_INPUT q: REAL; END_VAR
VAR_OUTPUT t: REAL; END_VAR
FUZZIFY q
  RANGE := (0 .. 10);
  TERM bad := Triangle 0 0 10;
  TERM good := Triangle 0 10 10;
END_FUZZIFY
DEFUZZIFY t
  RANGE := (0 .. 30);
  TERM low := 5;
  TERM high := 25;
  METHOD : COGS;
END_DEFUZZIFY
RULEBLOCK
  RULE 1 : if q is bad then t is low
  RULE 2 : if q is good then t is high
  RULE 3 : if q is good then t is high
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def test_fcl_no_accu_is_fuzzylites_none_in_its_exports_and_max_elsewhere():
    exported = loads_fcl(SINGLETONS)  # rules without ';': fuzzylite's exporter
    standard = loads_fcl(SINGLETONS.replace("high\n", "high;\n").replace("low\n", "low;\n"))
    assert exported.blocks[0].accumulation == "sum"
    assert standard.blocks[0].accumulation == "max"
    w = 0.4  # q = 6: bad 0.4, good 0.6
    assert exported.evaluate({"q": 6.0})["t"] == pytest.approx((w * 5 + 2 * 0.6 * 25) / 1.6)
    assert standard.evaluate({"q": 6.0})["t"] == pytest.approx(w * 5 + 0.6 * 25)


def test_fcl_cogs_over_monotonic_terms_is_tsukamoto_in_fuzzylites_exports():
    text = SINGLETONS.replace("TERM low := 5;", "TERM low := Ramp 30 0;").replace(
        "TERM high := 25;", "TERM high := Sigmoid 15 1;"
    )
    text = text.replace("  RULE 3 : if q is good then t is high\n", "")
    ctl = loads_fcl(text)
    out = ctl.outputs[0]
    assert out.defuzzifier == "tsukamoto" and out.terms[0].mf == Ramp(30.0, 0.0)
    got = ctl.evaluate({"q": 6.0})["t"]
    z_low, z_high = 30 - 30 * 0.4, 15 + math.log(0.6 / 0.4)  # each term's inverse
    assert got == pytest.approx(0.4 * z_low + 0.6 * z_high)
    standard = loads_fcl(text.replace("high\n", "high;\n").replace("low\n", "low;\n"))
    assert standard.outputs[0].defuzzifier == "wa"  # the standard's COGS: term centroids


# ------------------------------------------------------------------------------ FIS, fuzzylite

FUZZYLITE_FIS = """\
#Code automatically generated with fuzzylite 6.0.

[System]
Name='hybrid'
Type='hybrid'
NumInputs=1
NumOutputs=2
NumRules=4
AndMethod=''
OrMethod='einstein_sum'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0.000 1.000]
NumMFs=3
MF1='lo':'rampmf',[0.600 0.000]
MF2='mid':'cosinemf',[0.500 0.600]
MF3='hi':'discretemf',[0.400 0.000 1.000 1.000]

[Output1]
Name='m'
Range=[0.000 1.000]
NumMFs=2
MF1='small':'trimf',[0.000 0.250 0.500]
MF2='big':'trimf',[0.500 0.750 1.000]

[Output2]
Name='s'
Range=[0.000 10.000]
NumMFs=2
MF1='k':'constant',[2.000]
MF2='f':'function',[x * 10]

[Rules]
# RuleBlock mamdani
1.000 , 1.000 0.000 (1.000) : 1
3.200 , 2.000 0.000 (1.000) : 1
# RuleBlock takagiSugeno
2.000 , 0.000 1.000 (1.000) : 1
3.000 , 0.000 2.000 (0.500) : 1
"""


def test_fuzzylites_fis_dialect_reads_with_its_blocks_hedges_and_terms():
    ctl = loads_fis(FUZZYLITE_FIS, semantics="fuzzylite")
    assert [b.name for b in ctl.blocks] == ["mamdani", "takagiSugeno"]
    assert ctl.blocks[0].or_op == "einstein_sum" and ctl.blocks[0].and_op == "min"
    assert [t.mf.__class__.__name__ for t in ctl.inputs[0].terms] == [
        "Ramp",
        "Cosine",
        "PiecewiseLinear",
    ]
    m, s = ctl.outputs
    assert (m.defuzzifier, m.integration, m.resolution) == ("cog", "midpoint", 1000)
    assert s.defuzzifier == "tsk" and s.terms[0].mf == Constant(2.0)
    assert ctl.rules[1].antecedent.hedges == ("very",)  # index 3.2: very hi
    assert ctl.blocks[1].accumulation == "sum"
    x = 0.7
    mid = 0.5 * (1 + math.cos(2 * math.pi * (x - 0.5) / 0.6))
    hi = (x - 0.4) / 0.6
    want = (mid * 2.0 + 0.5 * hi * x * 10) / (mid + 0.5 * hi)
    assert ctl.evaluate({"x": x})["s"] == pytest.approx(want, rel=1e-12)


def test_fuzzylites_tsukamoto_fis():
    text = FUZZYLITE_FIS.replace("Type='hybrid'", "Type='tsukamoto'")
    text = text.replace("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'")
    text = text.replace("'trimf',[0.000 0.250 0.500]", "'rampmf',[0.000 0.500]")
    text = text.replace("'trimf',[0.500 0.750 1.000]", "'smf',[0.500 1.000]")
    text = text.split("[Output2]")[0].replace("NumOutputs=2", "NumOutputs=1")
    text += "[Rules]\n1 , 1 (1) : 1\n3 , 2 (1) : 1\n"
    ctl = loads_fis(text.replace("NumRules=4", "NumRules=2"), semantics="fuzzylite")
    assert ctl.outputs[0].defuzzifier == "tsukamoto"
    # at x = 0.7 only 'hi' fires (at 0.5): the S-shape's inverse at 0.5, its middle
    assert ctl.evaluate({"x": 0.7})["m"] == pytest.approx(0.75)


def test_a_rule_reading_no_input_matlab_fires_it_fuzzylite_refuses_it():
    text = FUZZYLITE_FIS.replace("3.000 , 0.000 2.000 (0.500) : 1", "0 , 0 2 (0.5) : 1")
    with pytest.raises(ParseError, match="fuzzylite writes a chained rule so"):
        loads_fis(text, semantics="fuzzylite")
    with pytest.warns(FileWarning, match="always fires"):
        ctl = loads_fis(text)
    assert ctl.rules[-1].weight == 0.5


# ------------------------------------------------------------------------------ FIS, MATLAB


def tipper() -> str:
    """MATLAB's documented tipper (three rules), from the test data's tipper."""
    text = (DATA / "tipper_matlab.fis").read_text()
    return text.replace("NumRules=4", "NumRules=3").replace("-1 -1, 2 (0.5) : 1\n", "")


def test_matlabs_documented_tipper_values_to_four_decimals():
    ctl = loads_fis(tipper())
    got = ctl.evaluate({"service": np.array([2.0, 4, 7]), "food": np.array([1.0, 5, 8])})
    np.testing.assert_array_equal(np.round(got["tip"], 4), [7.0169, 14.4585, 20.3414])
    out = ctl.outputs[0]
    assert (out.resolution, out.integration, ctl.out_of_range) == (101, "points", "extend")
    fuzzylite = loads_fis(tipper(), semantics="fuzzylite").evaluate({"service": 2.0, "food": 1.0})
    assert round(fuzzylite["tip"], 4) != 7.0169  # 1000 midpoints: another number


def test_matlab_semantics_warn_and_use_the_range_middle_when_no_rule_fires():
    text = tipper().replace("'gaussmf',[1.5 0]", "'trimf',[0 1 2]")
    text = text.replace("'gaussmf',[1.5 5]", "'trimf',[4 5 6]")
    text = text.replace("'gaussmf',[1.5 10]", "'trimf',[9 10 10.5]")
    ctl = loads_fis(text)
    with pytest.warns(EvaluationWarning, match="no rules fired for output 'tip'.*default 15"):
        assert ctl.evaluate({"service": 3.0, "food": 5.0})["tip"] == 15.0
    with pytest.warns(EvaluationWarning, match="expects a value in range .0, 10., but has"):
        beyond = ctl.evaluate({"service": 11.0, "food": 5.0})["tip"]
    assert beyond == 15.0  # as given, not clamped to 10 (where 'excellent' would fire)
    at_10 = quiet(ctl.evaluate, {"service": 10.0, "food": 5.0})["tip"]
    assert at_10 == pytest.approx(25.0, abs=0.01)
    fuzzylite = loads_fis(text, semantics="fuzzylite")
    assert math.isnan(fuzzylite.evaluate({"service": 3.0, "food": 5.0})["tip"])


TIE = """\
[System]
Name='tie'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=1
DefuzzMethod='mom'

[Input1]
Name='x'
Range=[0 1]
NumMFs=1
MF1='a':'trimf',[0 0.5 1]

[Output1]
Name='y'
Range=[0 5]
NumMFs=1
MF1='t':'trimf',[0 1.5 3]

[Rules]
1, 1 (1e-17) : 1
"""


def test_maxima_ties_hold_for_tiny_strengths():
    """Strength 1e-17 clips the triangle to a plateau over (0, 3): its middle, 1.5, as in
    MATLAB; an absolute tie tolerance made every sample a maximum (the range's middle, 2.5)."""
    ctl = loads_fis(TIE)
    assert ctl.evaluate({"x": 0.5})["y"] == pytest.approx(1.5)
    fcl = loads_fcl(dumps_fcl(ctl))  # the trapezoid-integrated path: a relative tolerance
    assert fcl.evaluate({"x": 0.5})["y"] == pytest.approx(1.5)


def test_files_matlab_reads_load_as_matlab_evaluates_them(tmp_path):
    text = tipper()
    text = text.replace("Name='service'", "Name='qualité du service'")
    text = text.replace("MF2='good':'gaussmf',[1.5 5]", "MF2='poor':'gaussmf',[-1.5 5]")
    text = text.replace("Name='tip'", "Name='food'")
    text = text.replace("MF1='rancid':'trapmf',[0 0 1 3]", "MF1='rancid':'trimf',[1 1 1]")
    text = text.replace("AggMethod='max'", "AggMethod='probor'")
    text = text.replace("2 0, 2 (1) : 1", "2 0, -2 (1) : 1")
    path = tmp_path / "tipper.fis"
    path.write_bytes(text.encode("cp1252"))  # MATLAB on Windows writes accents so
    with pytest.warns(FileWarning) as caught:
        ctl = load(path)
    messages = " ".join(str(w.message) for w in caught)
    assert "term 'poor' is used twice; this one is read as 'poor_2'" in messages
    assert "variable name 'food' is used twice; this one is read as 'food_2'" in messages
    service, food = ctl.inputs
    assert service.name == "qualité du service" and ctl.output_names == ("food_2",)
    assert service.terms[1].mf == Gaussian(5.0, 1.5)  # |sigma|
    assert food.terms[0].mf == Singleton(1.0)  # trimf [1 1 1]: 1 at exactly 1
    assert ctl.blocks[0].accumulation == "probor"
    out = ctl.outputs[0]
    assert out.terms[-1].name == "not average" and out.terms[-1].mf == Complement(out.terms[1].mf)
    z = np.linspace(0, 30, 7)
    np.testing.assert_array_equal(out.terms[-1].mf(z), 1 - out.terms[1].mf(z))
    got = quiet(ctl.evaluate, {"qualité du service": 5.0, "food": 1.0})["food_2"]
    assert 0 < got < 30
    back = dumps_fis(ctl)  # the complement is a negative index again, the singleton trimf
    assert "2 0, -2 (1) : 1" in back and "'trimf',[1 1 1]" in back


def test_text_that_is_neither_utf8_nor_windows_1252_names_line_and_column(tmp_path):
    path = tmp_path / "bad.fis"
    path.write_bytes(tipper().replace("Name='tip'", "Name='t\x81p'", 1).encode("latin-1"))
    with pytest.raises(ParseError, match=r"bad.fis:\d+:8: not UTF-8 nor Windows-1252 text"):
        load(path)
    assert load(path, encoding="latin-1").output_names == ("t\x81p",)


def test_wtsum_is_the_weighted_sum_and_round_trips():
    text = (DATA / "sugeno_matlab.fis").read_text().replace("'wtaver'", "'wtsum'")
    ctl = loads_fis(text)
    assert {v.defuzzifier for v in ctl.outputs} == {"ws"}
    assert "DefuzzMethod='wtsum'" in dumps_fis(ctl)
