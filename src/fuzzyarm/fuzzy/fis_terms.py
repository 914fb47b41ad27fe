"""The ``.fis`` words shared by its reader and writer: the method names and the membership
functions (by the term catalogue's ``fis`` names), read as MATLAB evaluates them.

MATLAB accepts, and evaluates, parameters the engine's kinds refuse; :func:`read_term` gives
the term that evaluates the same: a zero-width ``trimf [a a a]`` (or ``trapmf [a a a a]``) is
1 at exactly ``a`` and 0 elsewhere (a ``Singleton``), a negative Gaussian width is its absolute
value (``gaussmf``, ``gauss2mf``: only σ² enters), an ``smf``/``zmf`` of no width (a ≥ b) a
step at (a + b)/2 and a ``pimf`` with such a side the ``Product`` of its two sides, and a
``gbellmf`` with b < 0 the complement of the bell with |b| (its formula is exactly that). A
``trapmf [a a c d]`` stays a trapezoid, 0 before ``a``: MATLAB evaluates inputs outside their
range as given, where a shoulder would hold 1. fuzzylite's
own names (``rampmf``, ``rectmf``, ``cosinemf``, ``spikemf``, ``concavemf``, ``binarymf``,
``discretemf`` and ``function`` with a formula) are read; :func:`fis_spec` (the writer's)
keeps to MATLAB's names.
"""

from __future__ import annotations

from fuzzyarm.fuzzy.catalogue import build, mf_from_points, parameters, spelling, spellings
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import (
    Bell,
    Complement,
    Constant,
    LeftShoulder,
    PiecewiseLinear,
    Product,
    Ramp,
    Rectangle,
    RightShoulder,
    Singleton,
    SShape,
    ZShape,
)
from fuzzyarm.infra.errors import DefinitionError

__all__ = [
    "AGG",
    "AND",
    "CRISP",
    "IMP",
    "MAMDANI_DEFUZZ",
    "MATLAB_METHODS",
    "NAMES",
    "OR",
    "SUGENO_DEFUZZ",
    "fis_spec",
    "read_term",
]

#: .fis method name → engine name (MATLAB's first, then fuzzylite's FIS names)
AND = {
    "min": "min",
    "prod": "prod",
    "bounded_difference": "bdif",
    "drastic_product": "drastic_prod",
    "einstein_product": "einstein_prod",
    "hamacher_product": "hamacher_prod",
    "nilpotent_minimum": "nilpotent_min",
}
OR = {
    "max": "max",
    "probor": "probor",
    "bounded_sum": "bsum",
    "drastic_sum": "drastic_sum",
    "einstein_sum": "einstein_sum",
    "hamacher_sum": "hamacher_sum",
    "nilpotent_maximum": "nilpotent_max",
    "normalized_sum": "normalized_sum",
    "sum": "sum",
}
IMP = AND
AGG = OR
MAMDANI_DEFUZZ = {
    "centroid": "cog",
    "bisector": "bisector",
    "mom": "mom",
    "som": "som",
    "lom": "lom",
}
SUGENO_DEFUZZ = {"wtaver": "wa", "wtsum": "ws"}
#: the methods MATLAB itself has (the writer writes no others)
MATLAB_METHODS = ("min", "prod", "max", "probor", "sum")

NAMES = spellings("fis")  # MATLAB's names, then fuzzylite's (see the term catalogue)
CRISP = ("constant", "linear", "function")  # the Sugeno (TSK) consequents


def read_term(mf_type: str, params: list[float] | str):
    """The term ``mf_type`` with ``params`` names (a formula's text for ``function``), as
    MATLAB evaluates it; ``DefinitionError`` if it defines none."""
    if mf_type == "function":
        return Function(params.strip())
    shape = NAMES.get(mf_type)
    if shape is None:
        raise DefinitionError(
            f"unsupported membership function type: a custom function, which MATLAB evaluates "
            f"with the user's {mf_type}.m, not in the file (supported: "
            f"{', '.join([*NAMES, 'function'])})"
        )
    p = list(params)
    if shape.arity is not None and len(p) != shape.arity:
        raise DefinitionError(f"{mf_type} takes {shape.arity} parameters, got {len(p)}")
    if mf_type in ("constant", "linear") and not p:
        raise DefinitionError("linear takes the input coefficients and a constant")
    if mf_type in ("trimf", "trapmf") and p[0] == p[-1] and p == sorted(p):
        return Singleton(p[0])  # zero width: 1 at exactly that x, as MATLAB's formula gives
    if mf_type in ("gaussmf", "gauss2mf"):
        p = [abs(v) if i % 2 == 0 else v for i, v in enumerate(p)]  # the σ: only σ² matters
    if mf_type in ("smf", "zmf", "pimf") and not (p[0] < p[1] and p[-2] < p[-1]):
        return _steps(mf_type, p)
    if mf_type == "gbellmf" and p[1] < 0:  # 1/(1 + |u|^(2b)) with b < 0 is 1 - bell(|b|)
        return Complement(Bell(p[0], -p[1], p[2]))
    if mf_type == "trapmf" and p[0] == p[1] and p[2] == p[3] and p[1] < p[2]:
        return Rectangle(p[1], p[2])
    return build(shape, p)


def _steps(mf_type: str, p: list[float]):
    """MATLAB's ``smf``/``zmf`` with no width (``a ≥ b``) are steps at (a + b)/2 (1 from there
    on, or up to there), and its ``pimf`` is the product of such an ``smf`` and ``zmf``."""
    rising = RightShoulder(*[(p[0] + p[1]) / 2] * 2) if p[0] >= p[1] else SShape(p[0], p[1])
    falling = LeftShoulder(*[(p[-2] + p[-1]) / 2] * 2) if p[-2] >= p[-1] else ZShape(p[-2], p[-1])
    if mf_type == "smf":
        return rising
    return falling if mf_type == "zmf" else Product(rising, falling)


def _side(mf) -> list[float] | None:
    """The two ``pimf`` numbers of one side of a product (a step is a zero-width side)."""
    if isinstance(mf, SShape | ZShape):
        return [mf.start, mf.end]
    if isinstance(mf, LeftShoulder | RightShoulder) and mf.a == mf.b:
        return [mf.a, mf.a]
    return None


def _written(mf):
    """``mf`` as one of the kinds the writer spells (a point list as its named shape)."""
    if isinstance(mf, PiecewiseLinear):
        return mf_from_points(mf.points())
    return Singleton(mf.value) if isinstance(mf, Constant) else mf


def fis_spec(var, term, point_set: bool) -> tuple[str, list[float]]:
    """The MATLAB type and parameters of ``term`` of variable ``var`` (``point_set``: an input
    or a Mamdani output, where a singleton is a zero-width triangle, not a Sugeno constant);
    ``DefinitionError`` if MATLAB has no name for it."""
    mf = _written(term.mf)
    if isinstance(mf, Product) and _side(mf.left) and _side(mf.right):
        return "pimf", [*_side(mf.left), *_side(mf.right)]
    if isinstance(mf, Complement) and isinstance(mf.base, Bell):
        return "gbellmf", [mf.base.a, -mf.base.b, mf.base.c]
    if isinstance(mf, Singleton) and point_set:
        return "trimf", [mf.value] * 3
    if isinstance(mf, Rectangle):
        return "trapmf", [mf.a, mf.a, mf.b, mf.b]
    if isinstance(mf, LeftShoulder | RightShoulder):  # exact beyond the range too
        left = isinstance(mf, LeftShoulder)
        if mf.a == mf.b:  # a step: MATLAB's zmf/smf of no width
            return ("zmf" if left else "smf"), [mf.a, mf.a]
        return ("linzmf" if left else "linsmf"), [mf.a, mf.b]
    shape = NAMES["linzmf"] if isinstance(mf, Ramp) and mf.start > mf.end else spelling("fis", mf)
    if shape is None:
        matlab = ", ".join(n for n, s in NAMES.items() if not s.read_only)
        raise DefinitionError(
            f"variable {var.name!r}, term {term.name!r}: {type(mf).__name__} has no .fis "
            f"equivalent (MATLAB has {matlab}; write it to FLL)"
        )
    return shape.name, parameters(shape, mf)
