"""Inference: accumulation, operators, defuzzifiers, defaults and input handling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyarm.fuzzy import (
    Constant,
    Controller,
    Gaussian,
    InputVariable,
    LeftShoulder,
    Linear,
    OutputVariable,
    RightShoulder,
    RuleBlock,
    Singleton,
    Term,
    Trapezoid,
    Triangle,
    parse_rule,
)
from fuzzyarm.infra.errors import DefinitionError, InputError

# ------------------------------------------------------------------ accumulation
# (the SPEC's test vectors are in test_examples.py, on the FCL files and the Python builders)


def test_fikm_max_accumulation_keeps_strongest_rule_per_term(build):
    # at (0.55, 0.015) four rules fire with 0.25 each; two conclude PM
    ctl = build.fikm(accumulation="max")
    v = build.fikm_singletons()
    expected = (v["PM"] + v["PB"] + v["PS"]) / 3
    assert ctl.evaluate({"c": 0.55, "dx": 0.015})["dtheta"] == pytest.approx(expected, rel=1e-12)


# ------------------------------------------------------------------ operators


def _two_input(and_op="prod", activation="prod", defuzzifier="wa", rules=None, or_op="max", **out):
    ramp = [Term("LO", LeftShoulder(0, 1)), Term("HI", RightShoulder(0, 1))]
    x = InputVariable("x", (0, 1), ramp)
    y = InputVariable("y", (0, 1), ramp)
    terms = out.pop("terms", [Term("ZERO", Singleton(0.0)), Term("ONE", Singleton(1.0))])
    u = OutputVariable("u", out.pop("range", (0.0, 1.0)), terms, defuzzifier=defuzzifier, **out)
    rules = rules or ["IF x IS HI AND y IS HI THEN u IS ONE", "IF x IS LO THEN u IS ZERO"]
    block = RuleBlock(
        "r", [parse_rule(r) for r in rules], and_op=and_op, or_op=or_op, activation=activation
    )
    return Controller("two", [x, y], [u], [block])


def test_product_versus_min_and():
    point = {"x": 0.5, "y": 0.8}
    # product: α1 = 0.5·0.8 = 0.4, α2 = 0.5 → 0.4 / 0.9; min: α1 = 0.5 → 0.5
    assert _two_input("prod").evaluate(point)["u"] == pytest.approx(0.4 / 0.9, rel=1e-14)
    assert _two_input("min").evaluate(point)["u"] == pytest.approx(0.5, rel=1e-14)


@pytest.mark.parametrize(
    ("or_op", "expected"),
    [("max", 0.8), ("probor", 0.5 + 0.8 - 0.4), ("bsum", 1.0)],
)
def test_or_operators(or_op, expected):
    rules = [
        "IF x IS HI OR y IS HI THEN u IS ONE",
        "IF x IS NOT HI AND y IS NOT HI THEN u IS ZERO WITH 0.5",
    ]
    ctl = _two_input(or_op=or_op, rules=rules)
    # α1 = or(0.5, 0.8); α2 = 0.5 · (0.5 · 0.2) = 0.05 (weight 0.5)
    assert ctl.evaluate({"x": 0.5, "y": 0.8})["u"] == pytest.approx(expected / (expected + 0.05))


def test_clip_versus_scale_with_cog():
    # right triangle (0, 0, 2) fired at α = 0.5: scaling keeps its centroid 2/3; clipping
    # gives min(0.5, 1 − z/2): area 0.75, moment 7/12 → 7/9
    terms = [Term("R", Triangle(0.0, 0.0, 2.0)), Term("Z", Triangle(0.0, 0.0, 2.0))]
    common = dict(
        rules=["IF x IS HI THEN u IS R"],
        defuzzifier="cog",
        terms=terms,
        range=(0.0, 2.0),
        resolution=2001,
    )
    scaled = _two_input(activation="prod", **common).evaluate({"x": 0.5, "y": 0.0})["u"]
    clipped = _two_input(activation="min", **common).evaluate({"x": 0.5, "y": 0.0})["u"]
    assert scaled == pytest.approx(2 / 3, abs=1e-12)
    assert clipped == pytest.approx(7 / 9, abs=1e-12)


def test_cog_of_a_triangle_is_mean_of_its_corners():
    terms = [Term("T", Triangle(1.0, 2.0, 6.0)), Term("Z", Triangle(0.0, 0.5, 1.0))]
    ctl = _two_input(
        rules=["IF x IS HI THEN u IS T"], defuzzifier="cog", terms=terms, range=(0.0, 10.0)
    )
    assert ctl.evaluate({"x": 1.0, "y": 0.0})["u"] == pytest.approx(3.0, abs=1e-9)
    # off-grid corners: still (a + b + c) / 3 to grid accuracy
    terms = [Term("T", Triangle(1.003, 2.0071, 5.9917)), Term("Z", Triangle(0.0, 0.5, 1.0))]
    ctl = _two_input(
        rules=["IF x IS HI THEN u IS T"], defuzzifier="cog", terms=terms, range=(0.0, 10.0)
    )
    assert ctl.evaluate({"x": 1.0, "y": 0.0})["u"] == pytest.approx(
        (1.003 + 2.0071 + 5.9917) / 3, abs=1e-4
    )


@pytest.mark.parametrize(
    ("kind", "activation", "expected"),
    [
        ("som", "prod", 2.0),
        ("lom", "prod", 4.0),
        ("mom", "prod", 3.0),
        ("som", "min", 1.5),
        ("lom", "min", 4.5),
        ("mom", "min", 3.0),
        ("bisector", "prod", 3.0),
    ],
)
def test_maximum_and_bisector_defuzzifiers(kind, activation, expected):
    terms = [Term("T", Trapezoid(1.0, 2.0, 4.0, 5.0)), Term("Z", Triangle(8.0, 9.0, 10.0))]
    ctl = _two_input(
        rules=["IF x IS HI THEN u IS T"],
        defuzzifier=kind,
        terms=terms,
        range=(0.0, 10.0),
        activation=activation,
    )
    assert ctl.evaluate({"x": 0.5, "y": 0.0})["u"] == pytest.approx(expected, abs=1e-9)


def test_bisector_of_right_triangle():
    terms = [Term("R", Triangle(0.0, 0.0, 2.0)), Term("Z", Triangle(1.0, 2.0, 2.0))]
    ctl = _two_input(
        rules=["IF x IS HI THEN u IS R"],
        defuzzifier="bisector",
        terms=terms,
        range=(0.0, 2.0),
        resolution=4001,
    )
    # area left of z: z − z²/4 = 1/2 → z = 2 − √2
    assert ctl.evaluate({"x": 1.0, "y": 0.0})["u"] == pytest.approx(2 - math.sqrt(2), abs=1e-6)


def test_weighted_average_uses_centroids_of_fuzzy_terms():
    terms = [Term("A", Triangle(0.0, 1.0, 2.0)), Term("B", Triangle(2.0, 3.0, 7.0))]
    ctl = _two_input(
        rules=["IF x IS LO THEN u IS A", "IF x IS HI THEN u IS B"], terms=terms, range=(0, 10)
    )
    # centroids 1 and 4, degrees 0.75 / 0.25
    assert ctl.evaluate({"x": 0.25, "y": 0.0})["u"] == pytest.approx(0.75 * 1 + 0.25 * 4)


def test_cog_over_singletons_is_the_weighted_average(joint1):
    out = joint1.outputs[0]
    cog = Controller(
        joint1.name,
        joint1.inputs,
        [OutputVariable("u", out.range, out.terms, defuzzifier="cog")],
        joint1.blocks,
    )
    e = np.linspace(-0.1, 0.1, 41)
    np.testing.assert_allclose(
        cog.evaluate({"e": e})["u"], joint1.evaluate({"e": e})["u"], rtol=0, atol=1e-15
    )


def test_first_order_tsk():
    terms = [Term("ZERO", Constant(0.0)), Term("L", Linear((2.0, 0.0), 1.0))]
    ctl = _two_input(
        rules=["IF x IS LO THEN u IS ZERO", "IF x IS HI THEN u IS L"],
        defuzzifier="tsk",
        terms=terms,
    )
    x = np.array([0.0, 0.25, 0.5, 1.0])
    # u = (1 − x)·0 + x·(2x + 1)
    np.testing.assert_allclose(ctl.evaluate({"x": x, "y": 0.3})["u"], x * (2 * x + 1))


# ------------------------------------------------------------------ nothing fires → default


@pytest.mark.parametrize("kind", ["wa", "cog", "bisector", "mom", "som", "lom"])
def test_no_rule_firing_gives_the_default(kind):
    x = InputVariable("x", (0.0, 1.0), [Term("A", Triangle(0.0, 0.2, 0.4))])
    mf = Singleton(0.9) if kind == "wa" else Triangle(0.5, 0.7, 0.9)
    u = OutputVariable("u", (0.0, 1.0), [Term("T", mf)], defuzzifier=kind, default=0.25)
    ctl = Controller("d", [x], [u], [RuleBlock("r", [parse_rule("IF x IS A THEN u IS T")])])
    assert ctl.evaluate({"x": 0.8})["u"] == 0.25
    out = ctl.evaluate({"x": np.array([0.2, 0.8])})["u"]
    assert out[1] == 0.25 and np.isfinite(out).all()
    empty = Controller("e", [x], [u], [])
    assert empty.evaluate({"x": 0.2})["u"] == 0.25


# ------------------------------------------------------------------ inputs


def test_scalar_and_broadcast_outputs(fikm):
    assert type(fikm.evaluate({"c": 0.3, "dx": 0.01})["dtheta"]) is float
    out = fikm.evaluate({"c": np.array([[0.3], [-0.3]]), "dx": np.array([0.0, 0.01, 0.02])})
    assert out["dtheta"].shape == (2, 3)
    assert out["dtheta"][0, 1] == pytest.approx(fikm.evaluate({"c": 0.3, "dx": 0.01})["dtheta"])


def test_out_of_range_is_clamped_or_raises(joint1):
    assert joint1.evaluate({"e": 5.0})["u"] == 1.0
    strict = Controller(
        joint1.name, joint1.inputs, joint1.outputs, joint1.blocks, out_of_range="raise"
    )
    with pytest.raises(InputError, match=r"input 'e' = 5 is outside its range"):
        strict.evaluate({"e": 5.0})
    with pytest.raises(InputError, match="outside its range"):
        strict.evaluate({"e": np.array([0.0, -1.0])})


@pytest.mark.parametrize("bad", [math.nan, math.inf, np.array([0.0, np.nan])])
def test_non_finite_inputs_raise(joint1, bad):
    with pytest.raises(InputError, match="input 'e' is not finite"):
        joint1.evaluate({"e": bad})


def test_missing_unknown_and_non_numeric_inputs(fikm):
    with pytest.raises(InputError, match=r"missing input 'dx' \(inputs: c, dx\)"):
        fikm.evaluate({"c": 0.1})
    with pytest.raises(InputError, match="unknown input 'z'"):
        fikm.evaluate({"c": 0.1, "dx": 0.0, "z": 1.0})
    with pytest.raises(InputError, match="must be numeric"):
        fikm.evaluate({"c": "a lot", "dx": 0.0})
    with pytest.raises(InputError, match="do not broadcast"):
        fikm.evaluate({"c": np.zeros(3), "dx": np.zeros(4)})


def test_rule_weight_and_multiple_consequents():
    x = InputVariable(
        "x", (0, 1), [Term("LO", LeftShoulder(0, 1)), Term("HI", RightShoulder(0, 1))]
    )
    pair = [Term("N", Singleton(-1.0)), Term("P", Singleton(1.0))]
    u, v = OutputVariable("u", (-1, 1), pair), OutputVariable("v", (-1, 1), pair)
    rules = [
        parse_rule("IF x IS LO THEN u IS N AND v IS P"),
        parse_rule("IF x IS HI THEN u IS P, v IS N WITH 0.5"),
    ]
    ctl = Controller("w", [x], [u, v], [RuleBlock("r", rules)])
    out = ctl.evaluate({"x": 0.5})
    assert out["u"] == pytest.approx((-0.5 + 0.25) / 0.75)
    assert out["v"] == pytest.approx(-out["u"])


def test_non_piecewise_linear_inputs():
    x = InputVariable("x", (-3, 3), [Term("A", Gaussian(-1, 1)), Term("B", Gaussian(1, 1))])
    u = OutputVariable("u", (-1, 1), [Term("N", Singleton(-1.0)), Term("P", Singleton(1.0))])
    rules = [parse_rule("IF x IS A THEN u IS N"), parse_rule("IF x IS B THEN u IS P")]
    ctl = Controller("g", [x], [u], [RuleBlock("r", rules)])
    a, b = math.exp(-0.5 * 1.5**2), math.exp(-0.5 * 0.5**2)  # degrees at x = 0.5
    assert ctl.evaluate({"x": 0.5})["u"] == pytest.approx((b - a) / (a + b))


def test_conflicting_accumulation_across_blocks_is_rejected(joint1):
    other = RuleBlock("extra", joint1.blocks[0].rules[:1], accumulation="max")
    with pytest.raises(DefinitionError, match="accumulated with both 'sum' and 'max'"):
        Controller("c", joint1.inputs, joint1.outputs, [joint1.blocks[0], other])
    clip = RuleBlock("clip", joint1.blocks[0].rules[:1], activation="min")
    with pytest.raises(DefinitionError, match="activated with both 'prod' and 'min'"):
        Controller("c", joint1.inputs, joint1.outputs, [joint1.blocks[0], clip])


@pytest.mark.parametrize(("kind", "expected"), [("mom", 0.5), ("som", 0.0), ("lom", 1.0)])
def test_maximum_defuzzifiers_over_singletons(kind, expected):
    x = InputVariable(
        "x", (0, 1), [Term("LO", LeftShoulder(0, 1)), Term("HI", RightShoulder(0, 1))]
    )
    terms = [Term("A", Singleton(0.0)), Term("B", Singleton(1.0)), Term("C", Singleton(0.25))]
    u = OutputVariable("u", (0, 1), terms, defuzzifier=kind)
    rules = [
        parse_rule("IF x IS LO THEN u IS A"),
        parse_rule("IF x IS HI THEN u IS B"),
        parse_rule("IF x IS HI THEN u IS C WITH 0.5"),
    ]
    ctl = Controller("m", [x], [u], [RuleBlock("r", rules)])
    assert ctl.evaluate({"x": 0.5})["u"] == pytest.approx(expected)  # A and B tie at 0.5
    assert ctl.evaluate({"x": 0.8})["u"] == 1.0  # B alone is the strongest


def test_bisector_needs_fuzzy_sets():
    with pytest.raises(DefinitionError, match="'bisector' needs fuzzy sets"):
        OutputVariable("u", (0, 1), [Term("A", Singleton(0.5))], defuzzifier="bisector")


def test_term_centroids_are_exact_for_piecewise_linear_sets():
    from fuzzyarm.fuzzy import PiecewiseLinear, Rectangle
    from fuzzyarm.fuzzy.defuzzify import term_centroid

    assert term_centroid(Rectangle(1, 2), 0, 3) == pytest.approx(1.5, abs=1e-15)
    assert term_centroid(Triangle(1, 2, 6), 0, 10) == pytest.approx(3.0, abs=1e-14)
    assert term_centroid(LeftShoulder(1, 2), 0, 4) == pytest.approx(7 / 9, abs=1e-15)
    # 1 on [1, 3], then held at 0.5 up to the range end 5: moments 4 + 4 over area 3
    step = PiecewiseLinear([(1, 0), (1, 1), (3, 1), (3, 0.5)])
    assert term_centroid(step, 0, 5) == pytest.approx(8 / 3, abs=1e-15)
    with pytest.raises(DefinitionError, match="no area"):
        term_centroid(Triangle(5, 6, 7), 0, 4)
