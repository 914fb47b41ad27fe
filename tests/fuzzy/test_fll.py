"""FLL: reading, writing, round trips, errors with line:column, chained and hybrid controllers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.fuzzy import Is, Not, dumps_fll, load, loads_fll, save
from fuzzyarm.infra.errors import DefinitionError, ParseError

CHAINED = """\
Engine: chain
InputVariable: light
  enabled: true
  range: 0 1
  lock-range: false
  term: dark Ramp 0.6 0
  term: bright Ramp 0.4 1
OutputVariable: lamp
  enabled: true
  range: 0 1
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  lock-previous: false
  term: off Triangle 0 0 0.6
  term: on Triangle 0.4 1 1
OutputVariable: fan
  enabled: true
  range: -1 1
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: 0.5
  lock-previous: false
  term: slow Constant -1
  term: fast Linear 2 0.25
RuleBlock: fan_rules
  enabled: true
  conjunction: Minimum
  disjunction: AlgebraicSum
  implication: none
  activation: General
  rule: if lamp is very on then fan is fast
  rule: if lamp is not on or light is somewhat dark then fan is slow with 0.5
RuleBlock: lamp_rules
  enabled: true
  conjunction: none
  disjunction: none
  implication: AlgebraicProduct
  activation: General
  rule: if light is dark then lamp is on
  rule: if light is bright then lamp is off
"""


def test_fll_reads_the_definitions():
    ctl = loads_fll(CHAINED)
    lamp, fan = ctl.outputs
    assert (lamp.defuzzifier, lamp.resolution, lamp.integration) == ("cog", 200, "midpoint")
    assert math.isnan(lamp.default) and fan.default == 0.5 and fan.defuzzifier == "tsk"
    assert ctl.out_of_range == "extend"
    rule = ctl.blocks[0].rules[0]
    assert rule.antecedent == Is("lamp", "on", ("very",))
    second = ctl.blocks[0].rules[1].antecedent
    assert second.args[0] == Not(Is("lamp", "on")) and second.args[1].hedges == ("somewhat",)
    assert ctl.blocks[0].or_op == "probor" and ctl.blocks[1].activation == "prod"


def test_chained_controller_is_evaluated_in_dependency_order():
    """The fan rules come first in the file but read lamp: they must run after lamp's rules."""
    ctl = loads_fll(CHAINED)
    x = 0.1
    dark, bright = (0.6 - x) / 0.6, 0.0
    on, off = dark, bright  # lamp term degrees (max aggregation of one rule each)
    w_fast = on**2
    w_slow = 0.5 * ((1 - on) + math.sqrt(dark) - (1 - on) * math.sqrt(dark))
    fast = 2 * x + 0.25
    expected = (w_fast * fast + w_slow * -1) / (w_fast + w_slow)
    assert ctl.evaluate({"light": x})["fan"] == pytest.approx(expected, rel=1e-12)
    z = 0.0 + (np.arange(200) + 0.5) / 200
    mu = np.maximum(on * np.interp(z, [0.4, 1], [0, 1]), off * np.interp(z, [0, 0.6], [1, 0]))
    assert ctl.evaluate({"light": x})["lamp"] == pytest.approx((z * mu).sum() / mu.sum())


def test_fll_round_trip_is_exact(tmp_path):
    ctl = loads_fll(CHAINED)
    text = dumps_fll(ctl)
    assert repr(loads_fll(text)) == repr(ctl)  # repr: the NaN default is not == itself
    assert dumps_fll(loads_fll(text)) == text
    path = save(ctl, tmp_path / "c.fll")
    assert repr(load(path)) == repr(ctl)


def test_catalogue_terms_round_trip():
    terms = [
        "Arc 0 1", "Binary 0.5 inf", "Concave 0.4 0.6", "Cosine 0.5 0.4",
        "Discrete 0 0 0.5 1 1 0", "Function max(0, 1 - abs(x - 0.5) * 2)", "Gaussian 0.5 0.2",
        "GaussianProduct 0.3 0.1 0.6 0.1",
        "Bell 0.5 0.2 2", "PiShape 0 0.3 0.6 1", "Ramp 1 0", "Rectangle 0.2 0.8",
        "SemiEllipse 0 1", "Sigmoid 0.5 10", "SigmoidDifference 0.2 20 20 0.8",
        "SigmoidProduct 0.2 20 -20 0.8", "Spike 0.5 1", "SShape 0 1", "Trapezoid 0 0.2 0.8 1",
        "Triangle 0 0.5 1", "ZShape 0 1",
    ]  # fmt: skip
    body = "".join(f"  term: t{i} {t}\n" for i, t in enumerate(terms))
    text = (
        "Engine: all\nInputVariable: x\n  range: 0 1\n" + body
        + "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid\n"
        + body + "RuleBlock: r\n"
        + "".join(f"  rule: if x is t{i} then y is t{i}\n" for i in range(len(terms)))
    )  # fmt: skip
    ctl = loads_fll(text)
    assert repr(loads_fll(dumps_fll(ctl))) == repr(ctl)
    y = ctl.evaluate({"x": np.linspace(0, 1, 11)})["y"]
    assert np.all((y > 0) & (y < 1))


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("Engine: e\nInputVariable: x\n  range: 0 a\n", ":3:12:", "expected a number"),
        ("Engine: e\nInputVariable: x\n  range: 0 1\n  term: A Blob 1\n", ":4:11:", "Blob"),
        ("Engine: e\nInputVariable: x\n  range: 0 1\n  term: A Triangle 0 1\n", ":4:11:",
         "Triangle needs 3 numbers"),
        ("Engine: e\nInputVariable: x\n  range: 0 1\n  term: A Triangle 0 1 2 0.5\n", ":4:",
         "heights other than 1"),
        ("Engine: e\nInputVariable: x\n  range: 0 1\n  colour: red\n", ":4:3:",
         "unknown variable property"),
        (CHAINED.replace("light is dark then", "light is dim then"), ":42:21:", "no term 'dim'"),
        (CHAINED.replace("then lamp is on", "then lamp on"), ":42:36:", "expected 'is'"),
        (CHAINED.replace("activation: General", "activation: Often"), ":33:15:",
         "unknown rule activation 'Often'"),
        ("InputVariable: x\n", ":1:1:", "expected 'Engine: name' first"),
    ],
)  # fmt: skip
def test_fll_errors_carry_line_and_column(text, where, message):
    with pytest.raises(ParseError) as info:
        loads_fll(text, file="c.fll")
    assert f"c.fll{where}" in str(info.value) and message in str(info.value)


def test_writer_refuses_what_fll_cannot_hold():
    ctl = load_shipped_wa()
    with pytest.raises(DefinitionError, match="weighted average cannot use term centroids"):
        dumps_fll(ctl)


def load_shipped_wa():
    from fuzzyarm.fuzzy import loads_fcl

    return loads_fcl(
        "FUNCTION_BLOCK f VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR "
        "FUZZIFY x RANGE := (0 .. 1); TERM a := (0, 1) (1, 0); END_FUZZIFY "
        "DEFUZZIFY y RANGE := (0 .. 1); TERM b := (0, 0) (0.5, 1) (1, 0); METHOD : COGS; "
        "END_DEFUZZIFY RULEBLOCK r AND : MIN; RULE 1 : IF x IS a THEN y IS b; END_RULEBLOCK "
        "END_FUNCTION_BLOCK"
    )


def test_flc_convert_handles_fll(tmp_path, capsys):
    src = tmp_path / "c.fll"
    text = CHAINED.replace("lamp is very on", "light is bright")
    src.write_text(text.replace("lamp is not on or light is somewhat", "light is"))
    fcl, back = tmp_path / "c.fcl", tmp_path / "back.fll"
    assert main(["flc", "convert", str(src), str(fcl)]) == 0
    assert main(["flc", "convert", str(fcl), str(back)]) == 0
    a, b = load(src), load(back)
    x = {"light": np.linspace(0, 1, 7)}
    np.testing.assert_allclose(a.evaluate(x)["fan"], b.evaluate(x)["fan"], rtol=1e-12)
    assert main(["flc", "convert", str(src), str(tmp_path / "x.yaml")]) == 2
    assert "unknown controller file type" in capsys.readouterr().err
    src.write_text(CHAINED)  # chained rules and hedges: fuzzylite's FCL dialect holds them
    assert main(["flc", "convert", str(src), str(fcl)]) == 0
    assert load(fcl).rules == load(src).rules
