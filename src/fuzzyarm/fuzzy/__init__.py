"""The fuzzy logic controller (FLC) engine: membership functions, rules, inference, compilation.

Every public name of the submodules is available here. The numba kernels (``interp1``,
``interp2``, and their batch forms) are loaded on first access, so importing the package does
not import numba.
"""

from typing import Any

from fuzzyarm.fuzzy import conditions, membership, model
from fuzzyarm.fuzzy.compile import CompiledController, exactness
from fuzzyarm.fuzzy.conditions import *  # noqa: F403 (re-exported whole: conditions.__all__)
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.defuzzify import term_centroid
from fuzzyarm.fuzzy.fcl import dumps_fcl, loads_fcl
from fuzzyarm.fuzzy.fis import dumps_fis, loads_fis
from fuzzyarm.fuzzy.fit import design_matrix, fit_consequents
from fuzzyarm.fuzzy.fll import dumps_fll, loads_fll
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.general import GeneralPlan
from fuzzyarm.fuzzy.io import load, save
from fuzzyarm.fuzzy.membership import *  # noqa: F403 (re-exported whole: membership.__all__)
from fuzzyarm.fuzzy.model import *  # noqa: F403 (re-exported whole: model.__all__)
from fuzzyarm.fuzzy.norms import HEDGES, SNORMS, TNORMS, hedge, snorm, tnorm
from fuzzyarm.fuzzy.plot import plot_memberships, plot_surface
from fuzzyarm.fuzzy.rules import parse_rule, rule_table

_KERNELS = ("interp1", "interp1_batch", "interp2", "interp2_batch", "interpn_batch")

__all__ = [
    "HEDGES",
    "SNORMS",
    "TNORMS",
    "CompiledController",
    "Controller",
    "Function",
    "GeneralPlan",
    "design_matrix",
    "dumps_fcl",
    "dumps_fis",
    "dumps_fll",
    "exactness",
    "fit_consequents",
    "hedge",
    "load",
    "loads_fcl",
    "loads_fis",
    "loads_fll",
    "parse_rule",
    "plot_memberships",
    "plot_surface",
    "rule_table",
    "save",
    "snorm",
    "term_centroid",
    "tnorm",
    *_KERNELS,
]
__all__ += conditions.__all__
__all__ += membership.__all__
__all__ += model.__all__


def __getattr__(name: str) -> Any:
    """The numba kernels, imported (and numba with them) on first use."""
    if name in _KERNELS:
        from fuzzyarm.fuzzy import kernels

        return getattr(kernels, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
