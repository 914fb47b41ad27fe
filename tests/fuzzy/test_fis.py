"""MATLAB .fis reading and writing: MATLAB conventions, round trip, and what .fis cannot hold."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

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
    RightShoulder,
    Rule,
    RuleBlock,
    Sigmoid,
    Singleton,
    Term,
    Trapezoid,
    Triangle,
    dumps_fis,
    load,
    loads_fis,
)
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError

EXAMPLES = shipped.DATA / "controllers"
DATA = Path(__file__).parent / "data"


def test_mamdani_file_with_or_dont_care_negation_and_weights():
    ctl = load(DATA / "tipper_matlab.fis")
    assert ctl.name == "tipper" and ctl.input_names == ("service", "food")
    block = ctl.blocks[0]
    assert (block.and_op, block.or_op, block.activation, block.accumulation) == (
        "min",
        "max",
        "min",
        "max",
    )
    assert ctl.outputs[0].defuzzifier == "cog"
    assert ctl.inputs[0].terms[0].mf == Gaussian(0.0, 1.5)  # gaussmf is [sigma c]
    # trapmf [0 0 1 3] stays a trapezoid: MATLAB evaluates inputs below 0 as given (degree 0)
    assert ctl.inputs[1].terms[0].mf == Trapezoid(0.0, 0.0, 1.0, 3.0)
    assert ctl.inputs[1].terms[1].mf == Trapezoid(7.0, 9.0, 10.0, 10.0)
    s, f = "service", "food"
    assert ctl.rules == (
        Rule(Or(Is(s, "poor"), Is(f, "rancid")), (("tip", "cheap"),)),
        Rule(Is(s, "good"), (("tip", "average"),)),
        Rule(Or(Is(s, "excellent"), Is(f, "delicious")), (("tip", "generous"),)),
        Rule(And(Not(Is(s, "poor")), Not(Is(f, "rancid"))), (("tip", "average"),), 0.5),
    )
    # no rule fires nowhere here; MATLAB's no-firing value is the middle of the range
    assert ctl.outputs[0].default == 15.0


def test_sugeno_file_with_linear_and_constant_outputs():
    ctl = load(DATA / "sugeno_matlab.fis")
    out = ctl.outputs[0]
    assert out.defuzzifier == "tsk"
    assert [t.mf for t in out.terms] == [
        Linear((-1.0, 2.0), 0.5),
        Constant(0.0),
        Linear((1.0, 1.0), -0.5),
    ]
    assert ctl.inputs[0].terms[0].mf == Sigmoid(-2.0, 0.0)
    assert ctl.inputs[1].terms[1].mf == Bell(1.5, 2.0, 4.0)
    # MATLAB: z = Σ w_r z_r / Σ w_r over rules, computed here by hand
    x, y = 1.0, 3.0
    neg, pos = 1 / (1 + np.exp(2 * x)), 1 / (1 + np.exp(-2 * x))
    small, large = 1 / (1 + abs(y / 1) ** 4), 1 / (1 + abs((y - 4) / 1.5) ** 4)
    w = [neg * small, pos * large, 0.7 * (neg + large - neg * large)]
    z = [-x + 2 * y + 0.5, x + y - 0.5, 0.0]  # rules conclude down, up, level
    expected = sum(wi * zi for wi, zi in zip(w, z, strict=True)) / sum(w)
    assert ctl.evaluate({"x": x, "y": y})["z"] == pytest.approx(expected, rel=1e-12)


def test_sugeno_with_constants_only_is_the_singleton_weighted_average():
    text = (DATA / "sugeno_matlab.fis").read_text()
    text = text.replace("'linear',[-1 2 0.5]", "'constant',[-2]").replace(
        "'linear',[1 1 -0.5]", "'constant',[3]"
    )
    out = loads_fis(text).outputs[0]
    assert out.defuzzifier == "wa"
    assert [t.mf for t in out.terms] == [Singleton(-2.0), Singleton(0.0), Singleton(3.0)]
    assert loads_fis(text).blocks[0].accumulation == "sum"


@pytest.mark.parametrize("path", sorted(DATA.glob("*.fis")), ids=lambda p: p.name)
def test_fis_round_trip(path):
    ctl = load(path)
    text = dumps_fis(ctl)
    assert dumps_fis(loads_fis(text)) == text
    if not any(np.isnan(v.default) for v in ctl.outputs):  # NaN != NaN
        assert loads_fis(text) == ctl


@pytest.mark.parametrize("stem", ["joint1_error_only", "fikm_element", "amplification", "speed"])
def test_report_controllers_convert_to_fis_and_evaluate_identically(stem):
    ctl = load(EXAMPLES / f"{stem}.fcl")
    fis = loads_fis(dumps_fis(ctl))
    rng = np.random.default_rng(1)
    x = {v.name: rng.uniform(*v.range, size=200) for v in ctl.inputs}
    for name in ctl.output_names:
        np.testing.assert_allclose(fis.evaluate(x)[name], ctl.evaluate(x)[name], atol=1e-15)
    # equal controllers apart from what the format has no field for (the rule block name) and
    # the shoulders' class (MATLAB's linzmf/linsmf read back as the ramps they are)
    assert fis.outputs == ctl.outputs and fis.rules == ctl.rules
    for a, b in zip(fis.inputs, ctl.inputs, strict=True):
        xs = np.linspace(*b.range, 1001)
        assert a.range == b.range and a.term_names == b.term_names
        for s, t in zip(a.terms, b.terms, strict=True):
            np.testing.assert_array_equal(s.mf.degrees(xs), t.mf.degrees(xs))


def test_writer_output_is_matlab_shaped():
    text = dumps_fis(load(EXAMPLES / "joint1_error_only.fcl"))
    assert "Type='sugeno'" in text and "DefuzzMethod='wtaver'" in text
    assert "MF1='NB':'linzmf',[-0.0873 -0.0175]" in text  # a shoulder, exact beyond the range
    assert "MF4='ZE':'trimf',[-0.0025 0 0.0026]" in text
    assert "MF2='NM':'constant',[-0.667]" in text
    assert "\n1, 1 (1) : 1\n" in text
    assert "Default=" not in text  # 0 is the middle of [-1 1]: MATLAB's own no-firing value
    assert "Default=1\n" in dumps_fis(load(EXAMPLES / "amplification.fcl"))


def _one_input(mf=None, rules=None, accumulation="sum", defuzz="wa", out_terms=None):
    x = InputVariable(
        "x", (0, 1), (Term("a", mf or LeftShoulder(0, 1)), Term("b", RightShoulder(0, 1)))
    )
    terms = out_terms or (Term("lo", Singleton(0)), Term("hi", Singleton(1)))
    y = OutputVariable("y", (0, 1), terms, defuzz)
    rules = rules or (Rule(Is("x", "a"), (("y", "lo"),)), Rule(Is("x", "b"), (("y", "hi"),)))
    return Controller("c", (x,), (y,), (RuleBlock("r", rules, accumulation=accumulation),))


@pytest.mark.parametrize(
    "ctl, message",
    [
        (
            _one_input(mf=PiecewiseLinear(((0, 0), (0.5, 1), (0.7, 0.5), (1, 0)))),
            "term 'a': PiecewiseLinear has no .fis equivalent",
        ),
        (
            _one_input(
                rules=(Rule(And(Or(Is("x", "a"), Is("x", "b")), Is("x", "a")), (("y", "lo"),)),)
            ),
            "only 'v IS t' and 'v IS NOT t' conditions fit a .fis rule",
        ),
        (
            _one_input(rules=(Rule(And(Is("x", "a"), Is("x", "b")), (("y", "lo"),)),)),
            "'x' appears twice",
        ),
        (
            _one_input(
                accumulation="max",
                rules=(Rule(Is("x", "a"), (("y", "lo"),)), Rule(Is("x", "b"), (("y", "lo"),))),
            ),
            "MATLAB Sugeno systems sum over rules",
        ),
        (_one_input(defuzz="cog"), "Mamdani .fis outputs need fuzzy sets"),
        (
            _one_input(
                out_terms=(Term("lo", Triangle(0, 0.2, 0.5)), Term("hi", Triangle(0.5, 0.8, 1)))
            ),
            "a weighted average of fuzzy sets has no .fis equivalent",
        ),
    ],
)
def test_what_fis_cannot_express_is_refused_with_a_reason(ctl, message):
    with pytest.raises(DefinitionError, match=message.replace("(", r"\(").replace(")", r"\)")):
        dumps_fis(ctl)


def test_max_accumulation_converts_when_each_term_has_one_rule():
    ctl = _one_input(accumulation="max")
    again = loads_fis(dumps_fis(ctl))
    x = {"x": np.linspace(0, 1, 11)}
    np.testing.assert_allclose(again.evaluate(x)["y"], ctl.evaluate(x)["y"], atol=1e-15)


def test_windows_line_endings(tmp_path):
    text = (DATA / "tipper_matlab.fis").read_text()
    path = tmp_path / "crlf.fis"
    path.write_bytes(text.replace("\n", "\r\n").encode())
    assert load(path) == loads_fis(text)


def test_fuzzylite_fis_export_reads_like_its_fcl_export():
    # fuzzylite writes extra keys (Enabled, Lock*), Default=nan and indices like "1.000"
    text = (DATA / "dimmer_fuzzylite.fis").read_text()
    fis, fcl = loads_fis(text, semantics="fuzzylite"), load(DATA / "dimmer_fuzzylite.fcl")
    assert fis.inputs == fcl.inputs and fis.rules == fcl.rules
    assert np.isnan(fis.outputs[0].default)
    # fuzzylite integrates by midpoints, which FCL does not store
    out = fcl.outputs[0]
    fcl = replace(fcl, outputs=(replace(out, integration="midpoint", resolution=1000),))
    x = {"ambient": np.linspace(0, 1, 41)}
    np.testing.assert_allclose(fis.evaluate(x)["power"], fcl.evaluate(x)["power"], atol=1e-12)
