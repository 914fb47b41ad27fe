"""The fuzzy logic controller (FLC) engine: membership functions, rules, inference, compilation.

Every public name of the submodules is available here. The numba kernels (``interp1``,
``interp2``, and their batch forms) are loaded on first access, so importing the package does
not import numba.
"""

from typing import Any

from fuzzyarm.fuzzy.compile import CompiledController, exactness
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.defuzzify import term_centroid
from fuzzyarm.fuzzy.fcl import dumps_fcl, loads_fcl
from fuzzyarm.fuzzy.fis import dumps_fis, loads_fis
from fuzzyarm.fuzzy.fit import design_matrix, fit_consequents
from fuzzyarm.fuzzy.fll import dumps_fll, loads_fll
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.general import GeneralPlan
from fuzzyarm.fuzzy.io import load, save
from fuzzyarm.fuzzy.membership import (
    Arc,
    Bell,
    Binary,
    Concave,
    Constant,
    Cosine,
    Gaussian,
    GaussianProduct,
    LeftShoulder,
    Linear,
    MembershipFunction,
    PiecewiseLinear,
    PiShape,
    Ramp,
    Rectangle,
    RightShoulder,
    SemiEllipse,
    Sigmoid,
    SigmoidDifference,
    SigmoidProduct,
    Singleton,
    Spike,
    SShape,
    Trapezoid,
    Triangle,
    ZShape,
)
from fuzzyarm.fuzzy.model import (
    ACCUMULATIONS,
    ACTIVATIONS,
    AND_OPS,
    DEFUZZIFIERS,
    OR_OPS,
    And,
    InputVariable,
    Is,
    Not,
    Or,
    OutputVariable,
    Rule,
    RuleActivation,
    RuleBlock,
    Term,
    named,
)
from fuzzyarm.fuzzy.norms import HEDGES, SNORMS, TNORMS, hedge, snorm, tnorm
from fuzzyarm.fuzzy.plot import plot_memberships, plot_surface
from fuzzyarm.fuzzy.rules import parse_rule, rule_table

_KERNELS = ("interp1", "interp1_batch", "interp2", "interp2_batch", "interpn_batch")

__all__ = [
    "ACCUMULATIONS",
    "ACTIVATIONS",
    "AND_OPS",
    "DEFUZZIFIERS",
    "HEDGES",
    "OR_OPS",
    "SNORMS",
    "TNORMS",
    "And",
    "Arc",
    "Bell",
    "Binary",
    "CompiledController",
    "Concave",
    "Constant",
    "Controller",
    "Cosine",
    "Function",
    "Gaussian",
    "GaussianProduct",
    "GeneralPlan",
    "InputVariable",
    "Is",
    "LeftShoulder",
    "Linear",
    "MembershipFunction",
    "Not",
    "Or",
    "OutputVariable",
    "PiShape",
    "PiecewiseLinear",
    "Ramp",
    "Rectangle",
    "RightShoulder",
    "Rule",
    "RuleActivation",
    "RuleBlock",
    "SShape",
    "SemiEllipse",
    "Sigmoid",
    "SigmoidDifference",
    "SigmoidProduct",
    "Singleton",
    "Spike",
    "Term",
    "Trapezoid",
    "Triangle",
    "ZShape",
    "design_matrix",
    "dumps_fcl",
    "dumps_fis",
    "dumps_fll",
    "exactness",
    "fit_consequents",
    "hedge",
    "interp1",
    "interp1_batch",
    "interp2",
    "interp2_batch",
    "interpn_batch",
    "load",
    "loads_fcl",
    "loads_fis",
    "loads_fll",
    "named",
    "parse_rule",
    "plot_memberships",
    "plot_surface",
    "rule_table",
    "save",
    "snorm",
    "term_centroid",
    "tnorm",
]


def __getattr__(name: str) -> Any:
    """The numba kernels, imported (and numba with them) on first use."""
    if name in _KERNELS:
        from fuzzyarm.fuzzy import kernels

        return getattr(kernels, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
