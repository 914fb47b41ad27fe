"""The fuzzylite/MATLAB term catalogue against its formulas, the operators' algebraic laws, and
the catalogue of names (fuzzy.catalogue): every spelling of every kind reads back what it
writes, and the FCL, FLL and FIS readers take their names from it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzyarm.fuzzy import (
    Arc,
    Concave,
    Cosine,
    GaussianProduct,
    PiShape,
    Ramp,
    SemiEllipse,
    SigmoidDifference,
    SigmoidProduct,
    Spike,
    SShape,
    ZShape,
    fcl,
    fis_terms,
    fll,
)  # fmt: skip
from fuzzyarm.fuzzy import membership as m
from fuzzyarm.fuzzy.catalogue import FORMATS, KINDS, build, parameters, spelling, spellings
from fuzzyarm.fuzzy.norms import HEDGES, SNORMS, TNORMS


def test_matlab_documented_examples():
    x = np.array([1.0, 4.0, 5.5, 7.0, 10.0])
    # smf(x, [1 8]) / zmf: 0 at 1, ½ at the midpoint 4.5, 1 at 8
    np.testing.assert_allclose(SShape(1, 8)(np.array([1.0, 4.5, 8.0])), [0, 0.5, 1])
    np.testing.assert_allclose(SShape(1, 8)(x) + ZShape(1, 8)(x), 1.0)
    np.testing.assert_allclose(SShape(1, 8)(4.0), 2 * (3 / 7) ** 2)
    # pimf(x, [1 4 5 10]): 1 on [4, 5], ½ at 2.5 and 7.5
    np.testing.assert_allclose(PiShape(1, 4, 5, 10)(np.array([2.5, 4.5, 7.5])), [0.5, 1, 0.5])
    # dsigmf(x, [5 2 5 7]), psigmf(x, [2 3 -5 8])
    s = lambda v, a, c: 1 / (1 + np.exp(-a * (v - c)))  # noqa: E731
    np.testing.assert_allclose(SigmoidDifference(2, 5, 5, 7)(x), np.abs(s(x, 5, 2) - s(x, 5, 7)))
    np.testing.assert_allclose(SigmoidProduct(3, 2, -5, 8)(x), s(x, 2, 3) * s(x, -5, 8))
    # gauss2mf(x, [2 4 1 8]): 1 between the means
    g = GaussianProduct(4, 2, 8, 1)
    np.testing.assert_allclose(g(np.array([4.0, 6.0, 8.0, 2.0, 9.0])),
                               [1, 1, 1, np.exp(-0.5), np.exp(-0.5)])  # fmt: skip


def test_fuzzylite_shapes_at_breakpoints_and_between():
    assert Cosine(0.5, 1)(0.5) == 1 and Cosine(0.5, 1)(0.25) == pytest.approx(0.5)
    assert Cosine(0.5, 1)(1.2) == 0
    assert Spike(0.5, 1)(0.5) == 1 and Spike(0.5, 1)(0.6) == pytest.approx(np.exp(-1))
    assert SemiEllipse(0, 2)(1) == 1 and SemiEllipse(0, 2)(0) == 0
    assert SemiEllipse(0, 2)(0.5) == pytest.approx(np.sqrt(0.75))
    assert Arc(0, 1)(1) == 1 and Arc(0, 1)(0) == 0 and Arc(0, 1)(2) == 1
    assert Concave(0.4, 0.6)(0.4) == pytest.approx(0.5) and Concave(0.4, 0.6)(0.7) == 1
    assert Ramp(1, 0)(0.25) == 0.75 and Ramp(0, 1)(2) == 1


@pytest.mark.parametrize(
    "mf", [Ramp(0.2, 0.9), Ramp(0.9, 0.2), SShape(0, 1), ZShape(0, 1), Concave(0.4, 0.6),
           Arc(0, 1), Arc(1, 0)],
)  # fmt: skip
def test_monotonic_inverse(mf):
    y = np.array([0.1, 0.3, 0.5, 0.8])
    np.testing.assert_allclose(mf(mf.inverse(y)), y, atol=1e-12)


unit = st.floats(0, 1)


@settings(deadline=None)  # numpy's first calls can be slow on a loaded machine
@given(unit, unit, unit)
def test_tnorm_laws(a, b, c):
    for name, t in TNORMS.items():
        assert t(a, b) == pytest.approx(t(b, a)), name
        assert t(a, 1.0) == pytest.approx(a), name
        assert -1e-12 <= t(a, b) <= min(a, b) + 1e-12, name
        if a <= c:
            assert t(a, b) <= t(c, b) + 1e-12, name


@settings(deadline=None)
@given(unit, unit, unit)
def test_snorm_laws(a, b, c):
    for name, s in SNORMS.items():
        assert s(a, b) == pytest.approx(s(b, a)), name
        assert s(a, 0.0) == pytest.approx(a), name
        assert s(a, b) >= max(a, b) - 1e-12, name
        if name != "sum":
            assert s(a, b) <= 1 + 1e-12, name


@given(unit)
def test_hedges_stay_in_the_unit_interval(x):
    for name, h in HEDGES.items():
        assert -1e-12 <= float(h(np.float64(x))) <= 1 + 1e-12, name


# one valid term of each kind, its parameters distinct so that a reordering would show
SAMPLES = [
    m.Triangle(1, 2, 4), m.Trapezoid(1, 2, 3, 5), m.Rectangle(1, 3), m.Gaussian(2, 0.5),
    m.GaussianProduct(1, 0.5, 3, 0.25), m.Bell(2, 3, 4), m.Sigmoid(5, 2), m.Ramp(3, 1),
    m.SigmoidDifference(1, 5, 7, 3), m.SigmoidProduct(1, 5, -7, 3), m.SShape(1, 3),
    m.ZShape(1, 3), m.PiShape(1, 2, 3, 4), m.Cosine(2, 3), m.Spike(2, 3), m.Concave(2, 3),
    m.Arc(1, 3), m.SemiEllipse(1, 3), m.Binary(1, 3), m.Constant(2.5), m.Singleton(1.5),
    m.Linear((1, 2), 3), m.PiecewiseLinear([(0, 0), (1, 1), (2, 0.5)]),
]  # fmt: skip


def test_every_kind_has_a_sample_and_its_canonical_fields():
    assert {type(mf) for mf in SAMPLES} == set(KINDS)
    assert KINDS[m.Bell].fields == ("a", "b", "c")
    assert KINDS[m.Bell].name == "Bell"


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("mf", SAMPLES, ids=lambda mf: type(mf).__name__)
def test_each_spelling_reads_back_what_it_writes(fmt, mf):
    for shape in KINDS[type(mf)].spelled[fmt]:
        values = parameters(shape, mf)
        assert shape.arity in (None, len(values))
        assert build(shape, values) == mf


def test_reorderings_follow_each_format():
    assert parameters(spelling("fis", m.Gaussian(2, 0.5)), m.Gaussian(2, 0.5)) == [0.5, 2]
    assert parameters(spelling("fll", m.Bell(2, 3, 4)), m.Bell(2, 3, 4)) == [4, 2, 3]
    assert parameters(spelling("fcl", m.Bell(2, 3, 4)), m.Bell(2, 3, 4)) == [2, 3, 4]
    ramp = spellings("fis")["linzmf"]
    assert build(ramp, [1, 3]) == m.Ramp(3, 1)


def test_the_readers_use_the_catalogue():
    assert fcl._SHAPES == spellings("fcl", str.upper)
    assert fll._TERMS == spellings("fll")
    assert fis_terms.NAMES == spellings("fis")
