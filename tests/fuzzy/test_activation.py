"""Rule activation methods (fuzzylite's General, First, Last, Highest, Lowest, Proportional,
Threshold) and hedges in conclusions, on a small rule block checked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyarm.fuzzy import dumps_fcl, dumps_fis, dumps_fll, loads_fcl, loads_fll
from fuzzyarm.fuzzy.model import RuleActivation
from fuzzyarm.infra.errors import DefinitionError, ParseError

# at x = 0.3: lo = 0.7, mid = 0.6, hi = 0.3; at x = 0.5: lo = hi = 0.5, mid = 1.
BLOCK = """\
Engine: pick
InputVariable: x
  range: 0 1
  lock-range: true
  term: lo Ramp 1 0
  term: mid Triangle 0 0.5 1
  term: hi Ramp 0 1
OutputVariable: y
  range: 0 4
  aggregation: none
  defuzzifier: {defuzzifier}
  default: -1
  term: a Constant 1
  term: b Constant 2
  term: c Constant 4
RuleBlock: r
  conjunction: Minimum
  activation: {activation}
  rule: if x is lo then y is a
  rule: if x is mid then y is b
  rule: if x is hi then y is c
  rule: if x is lo then y is c with 0
"""


def controller(activation: str, defuzzifier: str = "WeightedAverage TakagiSugeno"):
    return loads_fll(BLOCK.format(activation=activation, defuzzifier=defuzzifier))


def wa(*pairs: tuple[float, float]) -> float:
    """Σ w z / Σ w of (w, z) pairs."""
    return sum(w * z for w, z in pairs) / sum(w for w, _ in pairs)


@pytest.mark.parametrize(
    ("activation", "at_03", "at_05"),
    [
        ("General", wa((0.7, 1), (0.6, 2), (0.3, 4)), wa((0.5, 1), (1, 2), (0.5, 4))),
        ("First 1 0", 1.0, 1.0),
        ("First 2 0.5", wa((0.7, 1), (0.6, 2)), wa((0.5, 1), (1, 2))),
        ("Last 1 0", 4.0, 4.0),
        ("Last 2 0", wa((0.6, 2), (0.3, 4)), wa((1, 2), (0.5, 4))),
        ("Last 3 0.55", wa((0.7, 1), (0.6, 2)), 2.0),
        ("Highest 2", wa((0.7, 1), (0.6, 2)), wa((1, 2), (0.5, 1))),  # tie: earlier rule
        ("Highest 1", 1.0, 2.0),
        ("Lowest 1", 4.0, 1.0),  # the weight-0 rule never fires; tie: earlier rule
        ("Lowest 2", wa((0.3, 4), (0.6, 2)), wa((0.5, 1), (0.5, 4))),
        ("Proportional", wa((0.7, 1), (0.6, 2), (0.3, 4)), wa((0.5, 1), (1, 2), (0.5, 4))),
        ("Threshold > 0.5", wa((0.7, 1), (0.6, 2)), 2.0),
        ("Threshold >= 0.5", wa((0.7, 1), (0.6, 2)), wa((0.5, 1), (1, 2), (0.5, 4))),
        ("Threshold < 0.5", 4.0, -1.0),  # x=0.5: only the 0-degree rule: 0/0 -> default
        ("Threshold == 1", -1.0, 2.0),
        ("Threshold != 0.5", wa((0.7, 1), (0.6, 2), (0.3, 4)), 2.0),
    ],
)
def test_each_activation_method_on_a_hand_checked_block(activation, at_03, at_05):
    ctl = controller(activation)
    got = ctl.evaluate({"x": np.array([0.3, 0.5])})["y"]
    np.testing.assert_allclose(got, [at_03, at_05], rtol=1e-12)
    assert ctl.evaluate({"x": 0.3})["y"] == pytest.approx(at_03, rel=1e-12)
    assert repr(loads_fll(dumps_fll(ctl))) == repr(ctl)


def test_proportional_normalises_the_strengths():
    """Weighted sum: General gives Σ w z; Proportional divides each w by Σ w first."""
    general = controller("General", "WeightedSum TakagiSugeno").evaluate({"x": 0.3})["y"]
    proportional = controller("Proportional", "WeightedSum TakagiSugeno").evaluate({"x": 0.3})
    assert general == pytest.approx(0.7 * 1 + 0.6 * 2 + 0.3 * 4 + 0.0 * 4)
    assert proportional["y"] == pytest.approx(wa((0.7, 1), (0.6, 2), (0.3, 4)))


def test_fll_reads_the_parameters_and_fuzzylite_defaults():
    blocks = {a: controller(a).blocks[0].rule_activation for a in ("First", "Threshold")}
    assert blocks["First"] == RuleActivation("first", rules=1, threshold=0.0)
    assert blocks["Threshold"] == RuleActivation("threshold", comparison=">", threshold=0.0)
    act = controller("Threshold <= 0.25").blocks[0].rule_activation
    assert (act.method, act.comparison, act.threshold) == ("threshold", "<=", 0.25)
    assert "activation: Last 2 0.5" in dumps_fll(controller("Last 2 0.5"))


@pytest.mark.parametrize(
    ("activation", "message"),
    [
        ("Sometimes", "unknown rule activation 'Sometimes'"),
        ("First 1", "takes 2 parameters, got 1"),
        ("Highest two", "bad parameters"),
        ("Threshold ~ 0.5", "unknown comparison '~'"),
        ("Lowest -1", "rules must be an integer ≥ 0"),
    ],
)
def test_bad_activation_lines_carry_line_and_column(activation, message):
    with pytest.raises(ParseError) as info:
        loads_fll(BLOCK.format(activation=activation, defuzzifier="WeightedAverage"), "b.fll")
    assert "b.fll:18:15:" in str(info.value) and message in str(info.value)


def test_rule_activation_is_validated():
    with pytest.raises(DefinitionError, match="threshold must be a finite number"):
        RuleActivation("first", threshold=math.inf)
    with pytest.raises(DefinitionError, match="unknown rule activation"):
        RuleActivation("random")


HEDGED = """\
Engine: hedged
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
OutputVariable: y
  range: 0 1
  aggregation: none
  defuzzifier: WeightedSum TakagiSugeno
  term: one Constant 1
OutputVariable: z
  range: 0 1
  aggregation: none
  defuzzifier: WeightedSum TakagiSugeno
  term: one Constant 1
RuleBlock: r
  rule: if x is lo then y is very one and z is somewhat one
"""


def test_conclusion_hedges_carry_on_as_in_fuzzylite():
    """``then y is very one and z is somewhat one``: y gets w², z gets √(w²) = w."""
    ctl = loads_fll(HEDGED)
    assert ctl.blocks[0].rules[0].conclusion_hedges == (("very",), ("somewhat",))
    w = 0.64
    got = ctl.evaluate({"x": 1 - w})
    assert got["y"] == pytest.approx(w**2) and got["z"] == pytest.approx(w)
    assert "then y is very one and z is somewhat one" in dumps_fll(ctl)
    assert repr(loads_fll(dumps_fll(ctl))) == repr(ctl)


def test_fcl_and_fis_refuse_what_they_cannot_hold():
    hedged = loads_fll(HEDGED)  # fuzzylite's FCL has hedges: they read back
    assert loads_fcl(dumps_fcl(hedged)).rules == hedged.rules
    with pytest.raises(DefinitionError, match="rule activation 'first'"):
        dumps_fcl(controller("First 1 0"))
    with pytest.raises(DefinitionError, match="hedges"):
        dumps_fis(loads_fll(HEDGED))
    with pytest.raises(DefinitionError, match="rule activation 'highest'"):
        dumps_fis(controller("Highest 1"))
    with pytest.raises(ParseError, match="'any' is for conditions"):
        loads_fll(HEDGED.replace("very one", "any"))
