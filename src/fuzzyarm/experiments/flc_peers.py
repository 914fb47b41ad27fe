"""The report's FLCs rebuilt in the peer libraries (pyfuzzylite, simpful, scikit-fuzzy), and
the timers that compare them with fuzzyarm in one process.

Used by the reproduction's performance section (:mod:`fuzzyarm.experiments.performance`)
and by ``benchmarks/flc_peers.py``. A peer that is not installed raises ImportError from its
builder; each builder returns ``(single, vectorized)`` callables taking one value per input
(``vectorized`` is None when the peer has no array path).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from fuzzyarm.fuzzy import Controller, LeftShoulder, RightShoulder, Triangle
from fuzzyarm.fuzzy.conditions import atoms


def spec_of(ctl: Controller) -> dict:
    """The parameters every peer is built from, read off a fuzzyarm controller.

    The controller must be the report's form: each input a partition of shoulder–triangles–
    shoulder terms (``"inputs"``: name → (range, term peaks, term names), input units), one
    output of singletons (``"output"``: (name, range, {term: value})), one product-AND rule
    per combination of input terms (``"rules"``: [(((var, term), ...), output term)]);
    ``"table"`` holds the singleton value of each rule on the grid of term peaks.
    """
    inputs = {}
    for var in ctl.inputs:
        mfs = [t.mf for t in var.terms]
        if not (
            isinstance(mfs[0], LeftShoulder)
            and isinstance(mfs[-1], RightShoulder)
            and all(isinstance(mf, Triangle) for mf in mfs[1:-1])
        ):
            raise ValueError(f"input {var.name!r} is not a shoulder/triangle partition")
        peaks = tuple(next(x for x, y in mf.points() if y == 1.0) for mf in mfs)
        inputs[var.name] = (var.range, peaks, var.term_names)
    (out,) = ctl.outputs
    values = {t.name: t.mf.value for t in out.terms}
    (block,) = ctl.blocks
    rules = [
        (tuple((a.variable, a.term) for a in atoms(rule.antecedent)), rule.consequents[0][1])
        for rule in block.rules
    ]
    position = {n: {t: i for i, t in enumerate(labels)} for n, (_, _, labels) in inputs.items()}
    table = np.full([len(labels) for _, _, labels in inputs.values()], np.nan)
    for ante, o in rules:
        table[tuple(position[v][t] for v, t in ante)] = values[o]
    if np.isnan(table).any() or len(rules) != table.size:
        raise ValueError(f"{ctl.name}: expected one rule per combination of input terms")
    return {
        "inputs": inputs,
        "output": (out.name, out.range, values),
        "rules": rules,
        "table": table,
    }


# ------------------------------------------------------------------ peers


def build_fuzzylite(spec):
    import fuzzylite as fl

    ins = []
    for name, ((lo, hi), pk, labels) in spec["inputs"].items():
        terms = [fl.Ramp(labels[0], pk[1], pk[0])]
        terms += [
            fl.Triangle(labels[i], pk[i - 1], pk[i], pk[i + 1]) for i in range(1, len(pk) - 1)
        ]
        terms.append(fl.Ramp(labels[-1], pk[-2], pk[-1]))
        ins.append(
            fl.InputVariable(name=name, minimum=lo, maximum=hi, lock_range=True, terms=terms)
        )
    oname, (lo, hi), values = spec["output"]
    out = fl.OutputVariable(
        name=oname,
        minimum=lo,
        maximum=hi,
        default_value=0.0,
        defuzzifier=fl.WeightedAverage(),
        aggregation=None,
        terms=[fl.Constant(k, v) for k, v in values.items()],
    )
    engine = fl.Engine(name="bench", input_variables=ins, output_variables=[out])
    rules = [
        fl.Rule.create(
            "if " + " and ".join(f"{v} is {t}" for v, t in ante) + f" then {oname} is {o}", engine
        )
        for ante, o in spec["rules"]
    ]
    engine.rule_blocks = [
        fl.RuleBlock(
            name="rules",
            conjunction=fl.AlgebraicProduct(),
            implication=fl.AlgebraicProduct(),
            activation=fl.General(),
            rules=rules,
        )
    ]
    names = list(spec["inputs"])
    in_vars = [engine.input_variable(n) for n in names]
    out_var = engine.output_variable(oname)

    def call(*xs):
        for var, x in zip(in_vars, xs, strict=True):
            var.value = x
        engine.process()
        return out_var.value

    return call, call  # the same API takes scalars and NumPy arrays (vectorized)


def build_simpful(spec):
    import simpful as sf

    system = sf.FuzzySystem(show_banner=False, operators=["AND_PRODUCT"], verbose=False)
    for name, ((lo, hi), pk, labels) in spec["inputs"].items():
        sets = [sf.FuzzySet(points=[[pk[0], 1.0], [pk[1], 0.0]], term=labels[0])]
        sets += [
            sf.FuzzySet(points=[[pk[i - 1], 0.0], [pk[i], 1.0], [pk[i + 1], 0.0]], term=labels[i])
            for i in range(1, len(pk) - 1)
        ]
        sets.append(sf.FuzzySet(points=[[pk[-2], 0.0], [pk[-1], 1.0]], term=labels[-1]))
        system.add_linguistic_variable(
            name, sf.LinguisticVariable(sets, universe_of_discourse=[lo, hi])
        )
    oname, _, values = spec["output"]
    for k, v in values.items():
        system.set_crisp_output_value(f"o_{k}", v)
    system.add_rules(
        [
            "IF " + " AND ".join(f"({v} IS {t})" for v, t in ante) + f" THEN ({oname} IS o_{o})"
            for ante, o in spec["rules"]
        ]
    )
    names = list(spec["inputs"])

    def call(*xs):
        for n, x in zip(names, xs, strict=True):
            system.set_variable(n, float(x), verbose=False)
        return system.Sugeno_inference([oname], verbose=False)[oname]

    return call, None


def build_skfuzzy(spec):
    """Closest encoding: scikit-fuzzy has no singleton consequents, so each singleton becomes a
    narrow triangle (half-width 0.1 % of the range) and the output the centroid."""
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    ants = {}
    for name, ((lo, hi), pk, labels) in spec["inputs"].items():
        uni = np.unique(np.concatenate([np.linspace(lo, hi, 2001), pk]))
        a = ctrl.Antecedent(uni, name)
        a[labels[0]] = fuzz.trapmf(uni, [lo, lo, pk[0], pk[1]])
        for i in range(1, len(pk) - 1):
            a[labels[i]] = fuzz.trimf(uni, [pk[i - 1], pk[i], pk[i + 1]])
        a[labels[-1]] = fuzz.trapmf(uni, [pk[-2], pk[-1], hi, hi])
        ants[name] = a
    oname, (lo, hi), values = spec["output"]
    uni = np.linspace(lo, hi, 4001)
    cons = ctrl.Consequent(uni, oname)
    w = 1e-3 * (hi - lo)
    for k, v in values.items():
        cons[k] = fuzz.trimf(uni, [v - w, v, v + w])
    rules = []
    for ante, o in spec["rules"]:
        expr = ants[ante[0][0]][ante[0][1]]
        for v, t in ante[1:]:
            expr = expr & ants[v][t]
        rules.append(ctrl.Rule(expr, cons[o], and_func=np.multiply))
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)
    names = list(spec["inputs"])

    def call(*xs):
        for n, x in zip(names, xs, strict=True):
            sim.input[n] = float(x)
        sim.compute()
        return sim.output[oname]

    return call, None


PEERS = {"pyfuzzylite": build_fuzzylite, "simpful": build_simpful, "scikit-fuzzy": build_skfuzzy}
EXACT = {"pyfuzzylite", "simpful"}  # can express singleton weighted average exactly


def per_call(fn: Callable, args: list[tuple], budget: float, rounds: int = 5,
             min_calls: int = 3) -> float:
    """Median over ``rounds`` rounds of the mean time per call (seconds), cycling through
    ``args``; a round is as many calls (at least ``min_calls``) as take ``budget`` / 10."""
    fn(*args[0])
    start = time.perf_counter()
    n = 0
    while time.perf_counter() - start < budget / 10 or n < min_calls:
        fn(*args[n % len(args)])
        n += 1
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for k in range(n):
            fn(*args[k % len(args)])
        times.append((time.perf_counter() - t0) / n)
    return float(np.median(times))


def per_batch(fn: Callable, cols: list[np.ndarray], repeats: int) -> float:
    fn(*cols)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*cols)
        times.append(time.perf_counter() - t0)
    return float(np.min(times))
