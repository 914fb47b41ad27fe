"""MATLAB's membership-function names in .fis files, with MATLAB's parameter orders, against
the formulas of MATLAB's documentation at its documented examples; and the FCL names of
fuzzylite's smooth terms."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fuzzyarm.fuzzy import dumps_fcl, dumps_fis, loads_fcl, loads_fis, loads_fll
from fuzzyarm.infra.errors import DefinitionError

X = np.linspace(0.0, 10.0, 201)


def _smf(x, a, b):
    m, u = (a + b) / 2, (x - a) / (b - a)
    return np.select([x <= a, x <= m, x <= b], [0.0, 2 * u**2, 1 - 2 * (1 - u) ** 2], 1.0)


def _sig(x, a, c):
    return 1 / (1 + np.exp(-a * (x - c)))


def _gauss(x, s, c):
    return np.exp(-((x - c) ** 2) / (2 * s**2))


# MATLAB's documented example of each function: name, parameters, formula (MATLAB's order)
EXAMPLES = {
    "trimf": ([3, 6, 8], lambda x: np.maximum(np.minimum((x - 3) / 3, (8 - x) / 2), 0)),
    "trapmf": ([1, 5, 7, 8], lambda x: np.clip(np.minimum((x - 1) / 4, (8 - x) / 1), 0, 1)),
    "gaussmf": ([2, 5], lambda x: _gauss(x, 2, 5)),
    "gauss2mf": ([2, 4, 1, 8], lambda x: np.where(x < 4, _gauss(x, 2, 4), 1) * np.where(x > 8, _gauss(x, 1, 8), 1)),  # noqa: E501
    "gbellmf": ([2, 4, 6], lambda x: 1 / (1 + np.abs((x - 6) / 2) ** 8)),
    "sigmf": ([2, 4], lambda x: _sig(x, 2, 4)),
    "dsigmf": ([5, 2, 5, 7], lambda x: np.abs(_sig(x, 5, 2) - _sig(x, 5, 7))),
    "psigmf": ([2, 3, -5, 8], lambda x: _sig(x, 2, 3) * _sig(x, -5, 8)),
    "pimf": ([1, 4, 5, 10], lambda x: _smf(x, 1, 4) * (1 - _smf(x, 5, 10))),
    "smf": ([1, 8], lambda x: _smf(x, 1, 8)),
    "zmf": ([3, 7], lambda x: 1 - _smf(x, 3, 7)),
    "linsmf": ([4, 6], lambda x: np.clip((x - 4) / 2, 0, 1)),
    "linzmf": ([4, 6], lambda x: np.clip((6 - x) / 2, 0, 1)),
}  # fmt: skip


def fis_text() -> str:
    mfs = "".join(
        f"MF{i}='t{i}':'{name}',[{' '.join(map(str, p))}]\n"
        for i, (name, (p, _)) in enumerate(EXAMPLES.items(), start=1)
    )
    rules = "".join(f"{i} 0, {i} (1) : 1\n" for i in range(1, len(EXAMPLES) + 1))
    return (
        "[System]\nName='matlab_mfs'\nType='mamdani'\nNumInputs=2\nNumOutputs=1\n"
        f"NumRules={len(EXAMPLES)}\nAndMethod='min'\nOrMethod='max'\nImpMethod='min'\n"
        "AggMethod='max'\nDefuzzMethod='centroid'\n\n"
        f"[Input1]\nName='x'\nRange=[0 10]\nNumMFs={len(EXAMPLES)}\n{mfs}\n"
        "[Input2]\nName='unused'\nRange=[0 1]\nNumMFs=1\nMF1='any':'trimf',[0 0.5 1]\n\n"
        f"[Output1]\nName='y'\nRange=[0 10]\nNumMFs={len(EXAMPLES)}\n{mfs}\n[Rules]\n{rules}"
    )


@pytest.mark.parametrize("index", range(len(EXAMPLES)))
def test_each_matlab_function_matches_its_documented_formula(index):
    ctl = loads_fis(fis_text())
    name, (params, formula) = list(EXAMPLES.items())[index]
    mf = ctl.inputs[0].terms[index].mf
    np.testing.assert_allclose(mf(X), formula(X), atol=1e-12, err_msg=name)
    line = dumps_fis(ctl).splitlines()
    assert f"MF{index + 1}='t{index + 1}':'{name}',[{' '.join(map(str, params))}]" in line


def test_fis_with_every_matlab_function_round_trips_and_converts():
    ctl = loads_fis(fis_text())
    assert repr(loads_fis(dumps_fis(ctl))) == repr(ctl)
    back = loads_fcl(dumps_fcl(ctl))  # FCL holds them too (fuzzylite's names)
    # FCL stores no sampling: the .fis file's (MATLAB's 101 points) restored
    out = [replace(v, resolution=o.resolution, integration=o.integration)
           for v, o in zip(back.outputs, ctl.outputs, strict=True)]
    back = replace(back, outputs=tuple(out), out_of_range=ctl.out_of_range)
    x = {"x": np.linspace(0, 10, 41), "unused": 0.5}
    np.testing.assert_allclose(back.evaluate(x)["y"], ctl.evaluate(x)["y"], rtol=1e-12)


def test_fis_refuses_fuzzylite_terms_matlab_has_no_name_for():
    text = (
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: c Cosine 0.5 0.5\n"
        "OutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid\n  aggregation: Maximum\n"
        "  term: t Triangle 0 0.5 1\nRuleBlock: r\n  rule: if x is c then y is t\n"
    )
    ctl = loads_fll(text)
    with pytest.raises(DefinitionError, match=r"Cosine has no \.fis equivalent"):
        dumps_fis(ctl)
    assert "TERM c := Cosine 0.5 0.5;" in dumps_fcl(ctl)
    formula = loads_fll(text.replace("Cosine 0.5 0.5", "Function 1 - x"))
    assert "TERM c := Function 1 - x;" in dumps_fcl(formula)  # fuzzylite's FCL dialect
    with pytest.raises(DefinitionError, match=r"Function has no \.fis equivalent"):
        dumps_fis(formula)


FCL_TERMS = [
    "SShape 0.1 0.6", "ZShape 0.2 0.9", "PiShape 0 0.3 0.6 1", "GaussianProduct 0.3 0.1 0.6 0.2",
    "SigmoidDifference 0.2 20 15 0.8", "SigmoidProduct 0.2 20 -20 0.8", "Cosine 0.5 0.8",
    "Spike 0.5 2", "Concave 0.4 0.6", "Arc 0 1", "SemiEllipse 0.1 0.9", "Binary 0.5 inf",
]  # fmt: skip


@pytest.mark.parametrize("term", FCL_TERMS)
def test_fcl_holds_fuzzylite_smooth_terms(term):
    text = (
        f"Engine: e\nInputVariable: x\n  range: 0 1\n  term: a {term}\n"
        "OutputVariable: y\n  range: 0 1\n  defuzzifier: WeightedAverage TakagiSugeno\n"
        "  term: one Constant 1\n  term: zero Constant 0\nRuleBlock: r\n"
        "  rule: if x is a then y is one\n  rule: if x is not a then y is zero\n"
    )
    ctl = loads_fll(text)
    back = loads_fcl(dumps_fcl(ctl))
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose(back.inputs[0].terms[0].mf(x), ctl.inputs[0].terms[0].mf(x))
