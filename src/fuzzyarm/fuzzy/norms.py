"""Fuzzy operators: t-norms (AND, implication), s-norms (OR, aggregation) and hedges.

Every operator works elementwise on degrees in [0, 1] (floats or ndarrays). The names are the
ones used in ``RuleBlock`` (``and_op``, ``or_op``, ``activation``, ``accumulation``):

==================  ===========================================  ==============================
t-norm              a ⊗ b                                        fuzzylite / FCL
==================  ===========================================  ==============================
``min``             min(a, b)                                    Minimum / MIN
``prod``            a b                                          AlgebraicProduct / PROD
``bdif``            max(0, a + b − 1)                            BoundedDifference / BDIF
``drastic_prod``    min(a, b) if max(a, b) = 1, else 0           DrasticProduct
``einstein_prod``   a b / (2 − (a + b − a b))                    EinsteinProduct
``hamacher_prod``   a b / (a + b − a b) (0 when a + b = 0)       HamacherProduct
``nilpotent_min``   min(a, b) if a + b > 1, else 0               NilpotentMinimum
==================  ===========================================  ==============================

==================  ===========================================  ==============================
s-norm              a ⊕ b                                        fuzzylite / FCL / MATLAB
==================  ===========================================  ==============================
``max``             max(a, b)                                    Maximum / MAX / max
``probor``          a + b − a b                                  AlgebraicSum / ASUM / probor
``bsum``            min(1, a + b)                                BoundedSum / BSUM
``drastic_sum``     max(a, b) if min(a, b) = 0, else 1           DrasticSum
``einstein_sum``    (a + b) / (1 + a b)                          EinsteinSum
``hamacher_sum``    (a + b − 2ab) / (1 − ab) (1 when ab = 1)     HamacherSum
``nilpotent_max``   max(a, b) if a + b < 1, else 1               NilpotentMaximum
``normalized_sum``  (a + b) / max(1, a + b)                      NormalizedSum
``sum``             a + b (not bounded by 1)                     UnboundedSum / sum
==================  ===========================================  ==============================

``nsum`` (FCL NSUM) is not a binary operator: it divides the summed set by its largest value
(see :mod:`fuzzyarm.fuzzy.fast`).

Hedges modify a degree before it enters a rule: ``not`` 1 − x, ``very`` x², ``somewhat`` √x,
``extremely`` 2x² below ½ and 1 − 2(1 − x)² above, ``seldom`` √(x/2) below ½ and
1 − √((1 − x)/2) above, ``any`` 1 (whatever the value).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["HEDGES", "SNORMS", "TNORMS", "hedge", "snorm", "tnorm"]


def _hamacher_prod(a, b):
    s = a + b
    return np.where(s != 0.0, a * b / np.where(s - a * b != 0.0, s - a * b, 1.0), 0.0)


def _hamacher_sum(a, b):
    p = a * b
    return np.where(p != 1.0, (a + b - 2.0 * p) / np.where(p != 1.0, 1.0 - p, 1.0), 1.0)


TNORMS: dict[str, Callable] = {
    "min": np.minimum,
    "prod": lambda a, b: a * b,
    "bdif": lambda a, b: np.maximum(0.0, a + b - 1.0),
    "drastic_prod": lambda a, b: np.where(np.maximum(a, b) == 1.0, np.minimum(a, b), 0.0),
    "einstein_prod": lambda a, b: a * b / (2.0 - (a + b - a * b)),
    "hamacher_prod": _hamacher_prod,
    "nilpotent_min": lambda a, b: np.where(a + b > 1.0, np.minimum(a, b), 0.0),
}

SNORMS: dict[str, Callable] = {
    "max": np.maximum,
    "probor": lambda a, b: a + b - a * b,
    "bsum": lambda a, b: np.minimum(1.0, a + b),
    "drastic_sum": lambda a, b: np.where(np.minimum(a, b) == 0.0, np.maximum(a, b), 1.0),
    "einstein_sum": lambda a, b: (a + b) / (1.0 + a * b),
    "hamacher_sum": _hamacher_sum,
    "nilpotent_max": lambda a, b: np.where(a + b < 1.0, np.maximum(a, b), 1.0),
    "normalized_sum": lambda a, b: (a + b) / np.maximum(1.0, a + b),
    "sum": lambda a, b: a + b,
}


def _extremely(x):
    return np.where(x <= 0.5, 2.0 * x * x, 1.0 - 2.0 * (1.0 - x) ** 2)


def _seldom(x):
    return np.where(
        x <= 0.5, np.sqrt(np.maximum(x, 0.0) / 2.0), 1.0 - np.sqrt(np.maximum(1.0 - x, 0.0) / 2.0)
    )


HEDGES: dict[str, Callable] = {
    "not": lambda x: 1.0 - x,
    "very": lambda x: x * x,
    "somewhat": lambda x: np.sqrt(x),
    "extremely": _extremely,
    "seldom": _seldom,
    "any": lambda x: np.ones_like(x),
}


def tnorm(name: str) -> Callable:
    """The t-norm called ``name`` (a key of ``TNORMS``)."""
    return TNORMS[name]


def snorm(name: str) -> Callable:
    """The s-norm called ``name`` (a key of ``SNORMS``)."""
    return SNORMS[name]


def hedge(name: str) -> Callable:
    """The hedge called ``name`` (a key of ``HEDGES``)."""
    return HEDGES[name]
