"""Agreement with an independent, deliberately naive reference and with simpful / scikit-fuzzy.

The reference below evaluates one point at a time with a plain loop over the rules, straight
from the textbook definitions; it shares no code with the engine beyond the membership
functions' scalar calls.
"""

from __future__ import annotations

import functools
import warnings

import numpy as np
import pytest

from fuzzyarm.fuzzy import (
    And,
    Bell,
    Controller,
    Gaussian,
    InputVariable,
    Is,
    LeftShoulder,
    Not,
    Or,
    OutputVariable,
    RightShoulder,
    Rule,
    RuleBlock,
    Singleton,
    Term,
    Trapezoid,
    Triangle,
)

# ------------------------------------------------------------------ naive reference


def _trapz(y, x):
    """Trapezoidal rule (spelled out: NumPy 1.x has no ``trapezoid``)."""
    return float(np.sum(np.diff(x) * (y[:-1] + y[1:]) / 2.0))


def _degree(expr, mu, block):
    if isinstance(expr, Is):
        return mu(expr.variable, expr.term)
    if isinstance(expr, Not):
        return 1.0 - _degree(expr.arg, mu, block)
    vals = [_degree(a, mu, block) for a in expr.args]
    if isinstance(expr, And):
        op = (lambda a, b: a * b) if block.and_op == "prod" else min
    elif block.or_op == "max":
        op = max
    elif block.or_op == "probor":
        op = lambda a, b: a + b - a * b  # noqa: E731
    else:
        op = lambda a, b: min(1.0, a + b)  # noqa: E731
    return functools.reduce(op, vals)


@functools.cache
def _centroid(mf, lo, hi):
    if isinstance(mf, Singleton):
        return mf.value
    z = np.linspace(lo, hi, 400001)
    m = mf(z)
    return float(_trapz(m * z, z) / _trapz(m, z))


def reference(ctl, point):
    """Outputs of ``ctl`` at one point, rule by rule."""
    x = {v.name: min(max(point[v.name], v.range[0]), v.range[1]) for v in ctl.inputs}

    def mu(var, term):
        return float(ctl.variable(var).term(term).mf(x[var]))

    fired = []  # (block, rule strength, output, term)
    for block in ctl.blocks:
        for rule in block.rules:
            alpha = rule.weight * _degree(rule.antecedent, mu, block)
            for out, term in rule.consequents:
                fired.append((block, alpha, out, term))
    result = {}
    for var in ctl.outputs:
        mine = [(b, a, t) for b, a, o, t in fired if o == var.name]
        acc = mine[0][0].accumulation if mine else "sum"
        if var.defuzzifier == "wa":
            degree = {}
            for _, a, t in mine:
                degree[t] = max(degree.get(t, 0.0), a) if acc == "max" else degree.get(t, 0.0) + a
            if acc == "bsum":
                degree = {t: min(1.0, d) for t, d in degree.items()}
            if acc == "nsum":
                top = max([1.0, *degree.values()])
                degree = {t: d / top for t, d in degree.items()}
            total = sum(degree.values())
            num = sum(d * _centroid(var.term(t).mf, *var.range) for t, d in degree.items())
            result[var.name] = num / total if total > 0 else var.default
        else:  # cog over the sampled output set, rule by rule
            z = np.linspace(*var.range, var.resolution)
            s = np.zeros_like(z)
            for b, a, t in mine:
                m = var.term(t).mf(z)
                act = a * m if b.activation == "prod" else np.minimum(a, m)
                s = np.maximum(s, act) if acc == "max" else s + act
            if acc == "bsum":
                s = np.minimum(s, 1.0)
            if acc == "nsum":
                s = s / max(1.0, s.max())
            area = _trapz(s, z)
            result[var.name] = float(_trapz(s * z, z) / area) if area > 0 else var.default
    return result


# ------------------------------------------------------------------ random controllers


def _random_mf(rng, lo, hi):
    a, b, c, d = np.sort(rng.uniform(lo, hi, 4))
    kind = rng.integers(6)
    if kind == 0:
        return Triangle(a, b, c)
    if kind == 1:
        return Trapezoid(a, b, c, d)
    if kind == 2:
        return LeftShoulder(a, b)
    if kind == 3:
        return RightShoulder(c, d)
    if kind == 4:
        return Gaussian(b, 0.1 + (d - a) / 3)
    return Bell(0.2 + (c - a) / 2, 1.0 + rng.uniform(0, 2), b)


def _random_expr(rng, ins, depth=0):
    if depth >= 2 or rng.random() < 0.4:
        var = ins[rng.integers(len(ins))]
        atom = Is(var.name, var.terms[rng.integers(len(var.terms))].name)
        return Not(atom) if rng.random() < 0.2 else atom
    kind = And if rng.random() < 0.6 else Or
    return kind(*[_random_expr(rng, ins, depth + 1) for _ in range(rng.integers(2, 4))])


def random_controller(seed):
    rng = np.random.default_rng(seed)
    ins = []
    for i in range(rng.integers(1, 4)):
        lo = float(rng.uniform(-2, 0))
        hi = lo + float(rng.uniform(0.5, 3))
        terms = [
            Term(f"T{k}", _random_mf(rng, lo - 0.3, hi + 0.3)) for k in range(rng.integers(2, 5))
        ]
        ins.append(InputVariable(f"x{i}", (lo, hi), terms))
    wa = OutputVariable(
        "u",
        (-5, 5),
        [Term(f"S{k}", Singleton(float(rng.uniform(-5, 5)))) for k in range(4)],
        default=float(rng.uniform(-1, 1)),
    )
    fuzzy_terms = [Term(f"F{k}", _random_mf(rng, 0.0, 10.0)) for k in range(3)]
    cog = OutputVariable("v", (0.0, 10.0), fuzzy_terms, defuzzifier="cog", default=5.0)
    centroid_wa = OutputVariable("w", (0.0, 10.0), fuzzy_terms, defuzzifier="wa")
    rules = []
    for _ in range(rng.integers(2, 9)):
        cons = [
            ("u", f"S{rng.integers(4)}"),
            ("v", f"F{rng.integers(3)}"),
            ("w", f"F{rng.integers(3)}"),
        ]
        keep = [c for c in cons if rng.random() < 0.8] or cons[:1]
        rules.append(Rule(_random_expr(rng, ins), tuple(keep), float(rng.choice([1.0, 0.7]))))
    block = RuleBlock(
        "r",
        rules,
        and_op=str(rng.choice(["prod", "min"])),
        or_op=str(rng.choice(["max", "probor", "bsum"])),
        activation=str(rng.choice(["prod", "min"])),
        accumulation=str(rng.choice(["sum", "max", "bsum", "nsum"])),
    )
    return Controller(f"random{seed}", ins, [wa, cog, centroid_wa], [block])


@pytest.mark.parametrize("seed", range(40))
def test_engine_agrees_with_naive_reference(seed):
    ctl = random_controller(seed)
    rng = np.random.default_rng(1000 + seed)
    pts = {v.name: rng.uniform(v.range[0] - 0.5, v.range[1] + 0.5, 12) for v in ctl.inputs}
    batch = ctl.evaluate(pts)
    for k in range(12):
        point = {n: float(a[k]) for n, a in pts.items()}
        ref = reference(ctl, point)
        scalar = ctl.evaluate(point)
        for name, value in ref.items():
            tol = 1e-9 if name == "u" else 2e-5  # cog: trapezoid vs exact-linear integration
            assert scalar[name] == pytest.approx(value, abs=tol), (name, point, str(ctl.rules))
            assert batch[name][k] == pytest.approx(scalar[name], abs=1e-12)
    # a lookup table reproduces the interpreter at its nodes
    compiled = ctl.compile(resolution=9, check_points=50)
    nodes = {v.name: rng.choice(g, 20) for v, g in zip(ctl.inputs, compiled.grids, strict=True)}
    want, got = ctl.evaluate(nodes), compiled.evaluate(nodes)
    for name in ctl.output_names:
        np.testing.assert_allclose(got[name], want[name], rtol=0, atol=1e-12)


# ------------------------------------------------------------------ simpful (singleton Sugeno)


def _simpful_system(ctl):
    sf = pytest.importorskip("simpful")
    system = sf.FuzzySystem(show_banner=False, operators=["AND_PRODUCT"], verbose=False)
    for var in ctl.inputs:
        sets = [
            sf.FuzzySet(points=[list(p) for p in t.mf.points()], term=t.name) for t in var.terms
        ]
        system.add_linguistic_variable(
            var.name, sf.LinguisticVariable(sets, universe_of_discourse=list(var.range))
        )
    out = ctl.outputs[0]
    for t in out.terms:
        system.set_crisp_output_value(f"{out.name}_{t.name}", t.mf.value)
    rules = []
    for rule in ctl.rules:
        parts = rule.antecedent.args if isinstance(rule.antecedent, And) else (rule.antecedent,)
        cond = " AND ".join(f"({a.variable} IS {a.term})" for a in parts)
        ((var, term),) = rule.consequents
        rules.append(f"IF {cond} THEN ({var} IS {var}_{term})")
    system.add_rules(rules)
    return system


def _simpful_eval(system, ctl, point):
    for name, value in point.items():
        system.set_variable(name, value, verbose=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return system.Sugeno_inference([ctl.output_names[0]], verbose=False)[ctl.output_names[0]]


@pytest.mark.parametrize("which", ["joint1", "fikm"])
def test_cross_check_with_simpful(which, joint1, fikm):
    ctl = {"joint1": joint1, "fikm": fikm}[which]
    system = _simpful_system(ctl)
    rng = np.random.default_rng(5)
    for _ in range(25):
        point = {v.name: float(rng.uniform(*v.range)) for v in ctl.inputs}
        expected = _simpful_eval(system, ctl, point)
        assert ctl.evaluate(point)[ctl.output_names[0]] == pytest.approx(expected, abs=1e-12)


# ------------------------------------------------------------------ scikit-fuzzy (Mamdani COG)


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_cross_check_with_scikit_fuzzy_mamdani():
    fuzz = pytest.importorskip("skfuzzy")
    ctrl = pytest.importorskip("skfuzzy.control")
    universe = np.linspace(0.0, 10.0, 1001)
    shapes = {"lo": (0.0, 0.0, 5.0), "mid": (0.0, 5.0, 10.0), "hi": (5.0, 10.0, 10.0)}
    outs = {"small": (0.0, 2.0, 4.0), "medium": (3.0, 5.0, 7.0), "large": (5.0, 8.0, 10.0)}
    table = {
        ("lo", "lo"): "small",
        ("lo", "mid"): "small",
        ("mid", "lo"): "medium",
        ("mid", "mid"): "medium",
        ("mid", "hi"): "large",
        ("hi", "mid"): "large",
        ("hi", "hi"): "large",
        ("lo", "hi"): "medium",
        ("hi", "lo"): "medium",
    }

    sk_x, sk_y = ctrl.Antecedent(universe, "x"), ctrl.Antecedent(universe, "y")
    sk_u = ctrl.Consequent(universe, "u")
    for name, abc in shapes.items():
        sk_x[name] = fuzz.trimf(universe, list(abc))
        sk_y[name] = fuzz.trimf(universe, list(abc))
    for name, abc in outs.items():
        sk_u[name] = fuzz.trimf(universe, list(abc))
    sk_rules = [ctrl.Rule(sk_x[a] & sk_y[b], sk_u[c]) for (a, b), c in table.items()]
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(sk_rules))

    terms = [Term(n, Triangle(*abc)) for n, abc in shapes.items()]
    x, y = InputVariable("x", (0, 10), terms), InputVariable("y", (0, 10), terms)
    u = OutputVariable(
        "u",
        (0, 10),
        [Term(n, Triangle(*abc)) for n, abc in outs.items()],
        defuzzifier="cog",
        resolution=1001,
    )
    rules = [Rule(And(Is("x", a), Is("y", b)), (("u", c),)) for (a, b), c in table.items()]
    block = RuleBlock("r", rules, and_op="min", activation="min", accumulation="max")
    ours = Controller("mamdani", [x, y], [u], [block])

    rng = np.random.default_rng(11)
    for _ in range(15):
        px, py = (float(v) for v in np.round(rng.uniform(0, 10, 2), 2))  # on the universe
        sim.input["x"], sim.input["y"] = px, py
        sim.compute()
        # scikit-fuzzy adds the clipping points to its universe; we integrate the set sampled
        # on the 1001 grid points, so the two agree to grid accuracy, O(h²)
        assert ours.evaluate({"x": px, "y": py})["u"] == pytest.approx(sim.output["u"], abs=2e-5)
