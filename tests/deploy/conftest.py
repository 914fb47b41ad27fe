"""Fixtures of the C export tests: the system C compiler, the controllers (shipped and small
ones built here) and their exports, compiled and verified once per test run."""

from __future__ import annotations

import math
import os
import shutil
from functools import cache

import pytest

from fuzzyarm.fuzzy import (
    And,
    Controller,
    Gaussian,
    InputVariable,
    Is,
    OutputVariable,
    Rule,
    RuleBlock,
    Singleton,
    Term,
    load,
)
from fuzzyarm.infra import shipped


@pytest.fixture(scope="session")
def cc() -> str:
    """The system C compiler. Skips without one, unless FUZZYARM_C_TESTS=1 (set by .ci/run),
    where it fails."""
    path = shutil.which("cc")
    if path is None:
        if os.environ.get("FUZZYARM_C_TESTS") == "1":
            pytest.fail("C export tests required but there is no `cc` (apt-get install gcc)")
        pytest.skip("no C compiler `cc` on PATH")
    return path


def partition(name: str, peaks, lo: float = -1.0, hi: float = 1.0) -> InputVariable:
    """A shoulder–triangles–shoulder input over [lo, hi] with terms T0, T1, …"""
    return InputVariable.partition(name, (lo, hi), peaks, [f"T{i}" for i in range(len(peaks))])


def nan_default_controller() -> Controller:
    """1 input, rules for T0 and T2 only: no rule fires around T1's peak (default NaN)."""
    x = partition("x", (-1.0, -0.5, 0.0, 0.5, 1.0))
    u = OutputVariable("u", (-2.0, 2.0), [Term("A", Singleton(-2.0)), Term("B", Singleton(2.0))],
                       default=math.nan)
    rules = [Rule(Is("x", "T0"), (("u", "A"),)), Rule(Is("x", "T2"), (("u", "B"),))]
    return Controller("gappy", [x], [u], [RuleBlock("r", rules)])


def gaussian_controller() -> Controller:
    """2 inputs with Gaussian terms: not an exact table (lookup, measured error)."""
    terms = [Term(f"G{i}", Gaussian(m, 0.4)) for i, m in enumerate((-1.0, 0.0, 1.0))]
    ins = [InputVariable(n, (-1.0, 1.0), tuple(terms)) for n in ("p", "q")]
    u = OutputVariable("u", (-1.0, 1.0), [Term(f"W{k}", Singleton(v))
                                          for k, v in enumerate((-1.0, -0.2, 0.3, 1.0))])
    rules = [Rule(And(Is("p", f"G{i}"), Is("q", f"G{j}")), (("u", f"W{(i + 2 * j) % 4}"),))
             for i in range(3) for j in range(3)]
    return Controller("smooth", ins, [u], [RuleBlock("r", rules)])


def three_input_controller() -> Controller:
    """3 inputs, product AND, complete table: exact multilinear in 3-D."""
    ins = [partition("a", (-1.0, 0.0, 1.0)), partition("b", (-1.0, 0.2, 1.0), -2.0, 2.0),
           partition("c", (-1.0, 1.0))]
    u = OutputVariable("u", (-3.0, 3.0), [Term(f"W{k}", Singleton(k - 2.0)) for k in range(5)])
    rules = [Rule(And(Is("a", f"T{i}"), Is("b", f"T{j}"), Is("c", f"T{k}")),
                  (("u", f"W{min(i + j + k, 4)}"),))
             for i in range(3) for j in range(3) for k in range(2)]
    return Controller("cube", ins, [u], [RuleBlock("r", rules, and_op="prod")])


BUILT = {"gappy": nan_default_controller, "smooth": gaussian_controller,
         "cube": three_input_controller}
"""Small controllers built here, by name: a NaN default, a lookup table, three inputs."""


@cache
def _controller(name: str) -> Controller:
    return BUILT[name]() if name in BUILT else load(shipped.controller(name))


@cache
def _exported(name: str, target: str, bits: int | None):
    from fuzzyarm.deploy import export_controller, verify

    export = export_controller(_controller(name), target, bits=bits or 16, resolution=41)
    return export, verify(export, 400)


@pytest.fixture(scope="session")
def controller():
    """``controller(name)``: a shipped controller or one of :data:`BUILT` (cached)."""
    return _controller


@pytest.fixture(scope="session")
def exported(cc):
    """``exported(name, target, bits)`` → (Export, Verification), compiled once per run."""
    return _exported
