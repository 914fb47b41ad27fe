"""Least-squares fitting of singleton consequents."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzyarm.fuzzy import Singleton, Term, Triangle, fit_consequents
from fuzzyarm.fuzzy.fit import design_matrix
from fuzzyarm.infra.errors import DefinitionError, InputError


def _zeroed(ctl):
    out = ctl.outputs[0]
    terms = tuple(Term(t.name, Singleton(0.0)) for t in out.terms)
    return dataclasses.replace(ctl, outputs=(dataclasses.replace(out, terms=terms),))


def _values(ctl):
    return np.array([t.mf.value for t in ctl.outputs[0].terms])


def test_recovers_the_singletons_from_exact_data(joint1):
    e = np.linspace(-0.1, 0.1, 400)
    fitted = fit_consequents(_zeroed(joint1), {"e": e}, joint1.evaluate({"e": e})["u"])
    np.testing.assert_allclose(_values(fitted), _values(joint1), atol=1e-12)
    assert fitted.compile().kind == "multilinear"
    assert fitted.evaluate({"e": 0.001})["u"] == pytest.approx(0.12808, abs=5e-6)


def test_two_inputs_with_noise(fikm):
    rng = np.random.default_rng(3)
    c, dx = rng.uniform(-1, 1, 4000), rng.uniform(-0.06, 0.06, 4000)
    y = fikm.evaluate({"c": c, "dx": dx})["dtheta"] + rng.normal(0, 1e-4, c.size)
    fitted = fit_consequents(_zeroed(fikm), {"c": c, "dx": dx}, {"dtheta": y})
    np.testing.assert_allclose(_values(fitted), _values(fikm), atol=2e-4)


def test_ridge_shrinks_and_bounds_hold(joint1):
    e = np.linspace(-0.1, 0.1, 200)
    y = joint1.evaluate({"e": e})["u"]
    plain = _values(fit_consequents(_zeroed(joint1), {"e": e}, y))
    ridge = _values(fit_consequents(_zeroed(joint1), {"e": e}, y, ridge=1.0))
    assert np.linalg.norm(ridge) < np.linalg.norm(plain)
    bounded = _values(fit_consequents(_zeroed(joint1), {"e": e}, y, bounds=(-0.5, 0.5)))
    assert bounded.min() >= -0.5 - 1e-12 and bounded.max() <= 0.5 + 1e-12
    assert bounded[0] == pytest.approx(-0.5) and bounded[-1] == pytest.approx(0.5)
    per_term = _values(fit_consequents(_zeroed(joint1), {"e": e}, y, bounds={"PB": (0, 0.9)}))
    assert per_term[-1] == pytest.approx(0.9)
    assert per_term[0] == pytest.approx(-1.0, abs=0.05)


def test_design_matrix_rows_sum_to_one(fikm):
    phi = design_matrix(fikm, {"c": np.linspace(-1, 1, 50), "dx": 0.013}, "dtheta")
    assert phi.shape == (50, len(fikm.outputs[0].terms))
    np.testing.assert_allclose(phi.sum(axis=1), 1.0)


def test_fit_errors(joint1):
    e = np.linspace(-0.1, 0.1, 10)
    with pytest.raises(InputError, match="10 values for 9"):
        fit_consequents(joint1, {"e": e[:9]}, np.zeros(10))
    with pytest.raises(InputError, match="NaN or inf"):
        fit_consequents(joint1, {"e": e}, np.full(10, np.nan))
    with pytest.raises(InputError, match="unknown output 'v'"):
        fit_consequents(joint1, {"e": e}, {"v": np.zeros(10)})
    with pytest.raises(InputError, match="no term 'XX'"):
        fit_consequents(joint1, {"e": e}, np.zeros(10), bounds={"XX": (0, 1)})
    with pytest.raises(InputError, match="ridge"):
        fit_consequents(joint1, {"e": e}, np.zeros(10), ridge=-1)
    out = joint1.outputs[0]
    fuzzy = dataclasses.replace(
        out,
        defuzzifier="cog",
        terms=tuple(
            Term(t.name, Triangle(v - 0.1, v, v + 0.1))
            for t, v in zip(out.terms, _values(joint1), strict=True)
        ),
    )
    with pytest.raises(DefinitionError, match="singleton/constant terms"):
        fit_consequents(dataclasses.replace(joint1, outputs=(fuzzy,)), {"e": e}, np.zeros(10))
