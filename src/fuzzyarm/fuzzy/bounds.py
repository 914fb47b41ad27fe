"""Up-front refusal of definitions whose evaluation would overflow a float.

Both evaluators run these checks when their plan is built, so a controller whose sums or term
spans cannot be held in a float is a ``DefinitionError`` at load time, not a NaN at run time.
"""

from __future__ import annotations

import itertools
import math

from fuzzyarm.fuzzy.membership import Constant, Linear, MembershipFunction, Singleton
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["MAGNITUDE_LIMIT", "check_output", "check_spans"]

#: largest magnitude an output's weighted sums may reach (a margin below the float maximum)
MAGNITUDE_LIMIT = 1e300


def check_spans(var) -> None:
    """``DefinitionError`` if two neighbouring corner points of a term are further apart than
    a float can hold (their difference overflows, and so would every degree between them)."""
    for t in var.terms:
        if isinstance(t.mf, MembershipFunction) and t.mf.piecewise_linear:
            xs = [p[0] for p in t.mf.points()]
            if any(not math.isfinite(b - a) for a, b in itertools.pairwise(xs)):
                raise DefinitionError(
                    f"variable {var.name!r}, term {t.name!r}: neighbouring points are further "
                    "apart than a float can hold"
                )


def _value_bound(mf, input_ranges) -> float:
    """Largest |value| an output term contributes (singleton, TSK value or centroid)."""
    if isinstance(mf, Singleton | Constant):
        return abs(mf.value)
    if isinstance(mf, Linear):
        reach = [max(abs(lo), abs(hi)) for lo, hi in input_ranges]
        return sum(abs(c) * r for c, r in zip(mf.coefficients, reach, strict=True)) + abs(
            mf.constant
        )
    return 0.0  # a fuzzy set: its centroid lies in the range, bounded by check_output


def check_output(var, per_term: list[int], input_ranges) -> None:
    """Reject up front an output whose sums can overflow a float (``DefinitionError``).

    ``per_term``: how many rules conclude each term; ``input_ranges``: (lo, hi) per input.
    Bound: Σ_t (rules concluding t) × |value of t| for weighted averages; (rules) × width ×
    (reach + width) for the integrating defuzzifiers and for term centroids.
    """
    lo, hi = var.range
    width, reach = hi - lo, max(abs(lo), abs(hi))
    rules = max(1, sum(per_term))
    point_masses = all(isinstance(t.mf, Singleton | Constant | Linear) for t in var.terms)
    bound = sum(
        max(1, n) * _value_bound(t.mf, input_ranges)
        for t, n in zip(var.terms, per_term, strict=True)
    )
    if not point_masses:
        bound = max(bound, rules * width * (reach + width))
    if not bound <= MAGNITUDE_LIMIT:  # NaN and inf included
        raise DefinitionError(
            f"output {var.name!r}: its range and term values are too large: sums over its "
            f"{rules} rule(s) reach {bound:.3g}, beyond {MAGNITUDE_LIMIT:g} (floats overflow); "
            "rescale the output"
        )
    check_spans(var)
