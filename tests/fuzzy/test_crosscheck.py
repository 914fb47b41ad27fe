"""Cross-checks against independent engines on files written in other tools' styles.

simpful (installed with the test extra) is built by hand here from the same definitions, so
a disagreement points at our reader or our inference. pyfuzzylite pins NumPy < 2 and is not
installed in the main environment; its check runs only where it is importable.

simpful's Sugeno inference multiplies a rule's weight into the numerator only (not into the
sum of firing strengths), unlike MATLAB; the Sugeno cross-checks therefore use unweighted
rules (weighted Sugeno rules are checked against a hand computation in test_fis.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.fuzzy import load
from fuzzyarm.infra import shipped

simpful = pytest.importorskip("simpful")

EXAMPLES = shipped.DATA / "controllers"
DATA = Path(__file__).parent / "data"


def system(operators=None):
    return simpful.FuzzySystem(operators=operators, show_banner=False, verbose=False)


def points(term: str, *pts):
    return simpful.FuzzySet(points=[list(p) for p in pts], term=term)


def variable(fs, name, universe, *sets):
    fs.add_linguistic_variable(name, simpful.LinguisticVariable(list(sets), name, universe))


def samples(ctl, n: int, seed: int) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    return [{v.name: float(rng.uniform(*v.range)) for v in ctl.inputs} for _ in range(n)]


def test_mamdani_fcl_in_jfuzzylogic_style_matches_simpful():
    ctl = load(DATA / "fan_jfuzzylogic.fcl")
    fs = system()
    variable(
        fs,
        "temperature",
        [0, 40],
        points("cold", (0, 1), (12, 1), (20, 0)),
        points("mild", (15, 0), (22, 1), (29, 0)),
        points("hot", (25, 0), (32, 1), (40, 1)),
    )
    variable(
        fs,
        "humidity",
        [0, 100],
        points("dry", (0, 1), (30, 1), (60, 0)),
        points("humid", (40, 0), (70, 1), (100, 1)),
    )
    variable(
        fs,
        "speed",
        [0, 100],
        points("off", (0, 1), (25, 0)),
        points("low", (10, 0), (35, 1), (60, 0)),
        points("high", (50, 0), (80, 1), (100, 1)),
    )
    fs.add_rules(
        [
            "IF (temperature IS cold) THEN (speed IS off)",
            "IF (temperature IS mild) AND (humidity IS dry) THEN (speed IS low)",
            "IF (temperature IS hot) OR (humidity IS humid) THEN (speed IS high)",
            "IF (temperature IS mild) AND (humidity IS humid) THEN (speed IS high) WEIGHT 0.5",
        ]
    )
    for x in samples(ctl, 40, seed=3):
        for k, v in x.items():
            fs.set_variable(k, v)
        ref = fs.Mamdani_inference(["speed"], subdivisions=2001)["speed"]
        # both integrate numerically over 0..100 %; the grids differ
        assert ctl.evaluate(x)["speed"] == pytest.approx(ref, abs=0.1)


def test_joint1_example_matches_simpful_sugeno():
    ctl = load(EXAMPLES / "joint1_error_only.fcl")
    peaks = [-0.0873, -0.0175, -0.0025, 0.0, 0.0026, 0.0175, 0.0873]
    names = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
    values = [-1.0, -0.667, -0.333, 0.0, 0.333, 0.667, 1.0]
    fs = system(["AND_PRODUCT"])
    sets = []
    for k, name in enumerate(names):
        pts = [(peaks[j], float(j == k)) for j in (k - 1, k, k + 1) if 0 <= j < len(peaks)]
        sets.append(points(name, *pts))
    variable(fs, "e", [-0.5, 0.5], *sets)
    for name, value in zip(names, values, strict=True):
        fs.set_crisp_output_value(name, value)
    fs.add_rules([f"IF (e IS {n}) THEN (u IS {n})" for n in names])
    for e in np.concatenate([np.linspace(-0.12, 0.12, 49), peaks]):
        fs.set_variable("e", float(e))
        ref = fs.Sugeno_inference(["u"])["u"]
        assert ctl.evaluate({"e": float(e)})["u"] == pytest.approx(ref, abs=1e-12)


def test_fikm_example_matches_simpful_sugeno_with_product_and():
    ctl = load(EXAMPLES / "fikm_element.fcl")
    fs = system(["AND_PRODUCT"])
    for var in ctl.inputs:  # the partitions, rebuilt from their peaks as point sets
        peaks = [t.mf.points()[1][0] if len(t.mf.points()) == 3 else None for t in var.terms]
        peaks[0], peaks[-1] = var.terms[0].mf.a, var.terms[-1].mf.b
        sets = []
        for k, t in enumerate(var.terms):
            pts = [(peaks[j], float(j == k)) for j in (k - 1, k, k + 1) if 0 <= j < len(peaks)]
            sets.append(points(t.name, *pts))
        variable(fs, var.name, list(var.range), *sets)
    for t in ctl.outputs[0].terms:
        fs.set_crisp_output_value(t.name, t.mf.value)
    fs.add_rules(
        [
            f"IF (c IS {r.antecedent.args[0].term}) AND (dx IS {r.antecedent.args[1].term}) "
            f"THEN (dtheta IS {r.consequents[0][1]})"
            for r in ctl.rules
        ]
    )
    for x in samples(ctl, 60, seed=5):
        fs.set_variable("c", x["c"])
        fs.set_variable("dx", x["dx"])
        ref = fs.Sugeno_inference(["dtheta"])["dtheta"]
        assert ctl.evaluate(x)["dtheta"] == pytest.approx(ref, abs=1e-12)


def test_first_order_sugeno_fis_matches_simpful():
    ctl = load(DATA / "steer_matlab.fis")
    fs = system(["AND_PRODUCT"])
    variable(
        fs,
        "offset",
        [-2, 2],
        simpful.SigmoidFuzzySet(-0.5, -4, "left"),
        simpful.GaussianFuzzySet(0, 0.4, "centre"),
        simpful.SigmoidFuzzySet(0.5, 4, "right"),
    )
    variable(
        fs,
        "heading",
        [-1, 1],
        simpful.GaussianFuzzySet(-0.6, 0.5, "in"),
        simpful.GaussianFuzzySet(0.6, 0.5, "out"),
    )
    fs.set_output_function("hard_right", "-1.2*offset - 0.5*heading + 0.1")
    fs.set_crisp_output_value("straight", 0.0)
    fs.set_output_function("hard_left", "-1.2*offset - 0.5*heading - 0.1")
    fs.add_rules(
        [
            "IF (offset IS left) THEN (wheel IS hard_right)",
            "IF (offset IS centre) AND (NOT (heading IS in)) THEN (wheel IS straight)",
            "IF (offset IS right) AND (heading IS out) THEN (wheel IS hard_left)",
            "IF (offset IS left) OR (heading IS out) THEN (wheel IS straight)",
        ]
    )
    for x in samples(ctl, 40, seed=7):
        for k, v in x.items():
            fs.set_variable(k, v)
        ref = fs.Sugeno_inference(["wheel"])["wheel"]
        assert ctl.evaluate(x)["wheel"] == pytest.approx(ref, abs=1e-12)


def test_pyfuzzylite_agrees_on_the_joint1_controller():
    fl = pytest.importorskip("fuzzylite")
    ctl = load(EXAMPLES / "joint1_error_only.fcl")
    terms = []
    for t in ctl.inputs[0].terms:
        pts = t.mf.points()
        if len(pts) == 3:
            terms.append(fl.Triangle(t.name, *(p[0] for p in pts)))
        else:  # shoulders: Ramp(start, end) rises from start (0) to end (1)
            (x0, y0), (x1, _) = pts
            terms.append(fl.Ramp(t.name, x1, x0) if y0 == 1.0 else fl.Ramp(t.name, x0, x1))
    engine = fl.Engine(
        name="joint1",
        input_variables=[fl.InputVariable(name="e", minimum=-0.5, maximum=0.5, terms=terms)],
        output_variables=[
            fl.OutputVariable(
                name="u",
                minimum=-1.0,
                maximum=1.0,
                default_value=0.0,
                defuzzifier=fl.WeightedAverage(),
                aggregation=fl.UnboundedSum(),
                terms=[fl.Constant(t.name, t.mf.value) for t in ctl.outputs[0].terms],
            )
        ],
        rule_blocks=[
            fl.RuleBlock(
                name="table1",
                conjunction=fl.AlgebraicProduct(),
                implication=fl.AlgebraicProduct(),
                activation=fl.General(),
                rules=[
                    fl.Rule.create(f"if e is {n} then u is {n}") for n in ctl.inputs[0].term_names
                ],
            )
        ],
    )
    for e in np.linspace(-0.12, 0.12, 49):
        engine.input_variable("e").value = float(e)
        engine.process()
        ref = float(engine.output_variable("u").value)
        assert ctl.evaluate({"e": float(e)})["u"] == pytest.approx(ref, abs=1e-12)
