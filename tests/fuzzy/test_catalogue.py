"""The term catalogue: every spelling of every kind reads back what it writes, and the readers
and writers of the three formats take their names from it."""

from __future__ import annotations

import pytest

from fuzzyarm.fuzzy import fcl, fis, fll
from fuzzyarm.fuzzy import membership as m
from fuzzyarm.fuzzy.catalogue import FORMATS, KINDS, build, parameters, spelling, spellings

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
    assert fis._MATLAB == spellings("fis")
