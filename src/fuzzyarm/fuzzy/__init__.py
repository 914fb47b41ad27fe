"""The fuzzy logic controller (FLC) engine: membership functions, rules, inference, compilation."""

from fuzzyarm.fuzzy.compile import CompiledController
from fuzzyarm.fuzzy.fcl import dumps_fcl, loads_fcl
from fuzzyarm.fuzzy.fis import dumps_fis, loads_fis
from fuzzyarm.fuzzy.fit import fit_consequents
from fuzzyarm.fuzzy.io import load, save
from fuzzyarm.fuzzy.membership import (
    Bell,
    Constant,
    Gaussian,
    LeftShoulder,
    Linear,
    MembershipFunction,
    PiecewiseLinear,
    Rectangle,
    RightShoulder,
    Sigmoid,
    Singleton,
    Trapezoid,
    Triangle,
)
from fuzzyarm.fuzzy.model import (
    And,
    Controller,
    InputVariable,
    Is,
    Not,
    Or,
    OutputVariable,
    Rule,
    RuleBlock,
    Term,
    named,
)
from fuzzyarm.fuzzy.plot import plot_memberships, plot_surface
from fuzzyarm.fuzzy.rules import parse_rule, rule_table

__all__ = [
    "And",
    "Bell",
    "CompiledController",
    "Constant",
    "Controller",
    "Gaussian",
    "InputVariable",
    "Is",
    "LeftShoulder",
    "Linear",
    "MembershipFunction",
    "Not",
    "Or",
    "OutputVariable",
    "PiecewiseLinear",
    "Rectangle",
    "RightShoulder",
    "Rule",
    "RuleBlock",
    "Sigmoid",
    "Singleton",
    "Term",
    "Trapezoid",
    "Triangle",
    "dumps_fcl",
    "dumps_fis",
    "fit_consequents",
    "load",
    "loads_fcl",
    "loads_fis",
    "named",
    "parse_rule",
    "plot_memberships",
    "plot_surface",
    "rule_table",
    "save",
]
