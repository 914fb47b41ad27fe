"""The report's controllers built in Python (SPEC §3.3.1, §4.3, §4.6.3), as fixtures."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from fuzzyarm.fuzzy import (
    Controller,
    InputVariable,
    LeftShoulder,
    OutputVariable,
    RightShoulder,
    RuleBlock,
    Singleton,
    Term,
    rule_table,
)

SEVEN = ("NB", "NM", "NS", "ZE", "PS", "PM", "PB")
DX_TERMS = ("NB", "NM", "NS", "NVS", "ZE", "PVS", "PS", "PM", "PB")
C_TERMS = ("NM", "NS", "ZE", "PS", "PM")


def joint1_controller(accumulation: str = "sum") -> Controller:
    """SPEC §3.3.1: hybrid error-only friction FLC of joint 1 (e in rad, u normalised)."""
    e = InputVariable.partition(
        "e", (-0.0873, 0.0873), (-0.0873, -0.0175, -0.0025, 0.0, 0.0026, 0.0175, 0.0873), SEVEN
    )
    values = (-1.0, -0.667, -0.333, 0.0, 0.333, 0.667, 1.0)
    u = OutputVariable(
        "u", (-1.0, 1.0), [Term(n, Singleton(v)) for n, v in zip(SEVEN, values, strict=True)]
    )
    block = RuleBlock(
        "table1", rule_table("e", None, "u", SEVEN, None, SEVEN), accumulation=accumulation
    )
    return Controller("joint1_error_only", [e], [u], [block])


def fikm_singletons(s: float = 0.005) -> dict[str, float]:
    d = [s * 2**k for k in range(4)]
    mag = {
        "VS": d[0] / 0.8,
        "S": (d[1] / 0.8 + d[0] / 0.3) / 2,
        "M": (d[2] / 0.8 + d[1] / 0.3) / 2,
        "B": (d[3] / 0.8 + d[2] / 0.3) / 2,
        "VB": d[3] / 0.3,
    }
    out = {"ZE": 0.0}
    for k, v in mag.items():
        out["P" + k] = v
        out["N" + k] = -v
    return out


TABLE8 = (
    ("PB", "PM", "PS", "PVS", "ZE", "NVS", "NS", "NM", "NB"),
    ("PVB", "PB", "PM", "PS", "ZE", "NS", "NM", "NB", "NVB"),
    ("ZE",) * 9,
    ("NVB", "NB", "NM", "NS", "ZE", "PS", "PM", "PB", "PVB"),
    ("NB", "NM", "NS", "NVS", "ZE", "PVS", "PS", "PM", "PB"),
)


def fikm_controller(s: float = 0.005, accumulation: str = "sum", and_op: str = "prod"):
    """SPEC §4.3: the 45-rule FIKM element mapping (c, dx normalised by l_max; dθ in rad)."""
    c = InputVariable.partition("c", (-1.0, 1.0), (-0.8, -0.3, 0.0, 0.3, 0.8), C_TERMS)
    d = [s * 2**k for k in range(4)]
    peaks = (-d[3], -d[2], -d[1], -d[0], 0.0, d[0], d[1], d[2], d[3])
    dx = InputVariable.partition("dx", (-0.1, 0.1), peaks, DX_TERMS)
    out = OutputVariable(
        "dtheta", (-0.2, 0.2), [Term(k, Singleton(v)) for k, v in fikm_singletons(s).items()]
    )
    rules = rule_table("c", "dx", "dtheta", C_TERMS, DX_TERMS, TABLE8)
    block = RuleBlock("table8", rules, and_op=and_op, accumulation=accumulation)
    return Controller("fikm_element", [c, dx], [out], [block])


def amplification_controller() -> Controller:
    """SPEC §4.6.3: error (normalised) × oscillation flags (crisp OFF/ON at 4) → ρ."""
    error = InputVariable.partition("error", (0.0, 0.2), (0.0025, 0.0125, 0.05), ("S", "M", "B"))
    osc = InputVariable(
        "oscillation",
        (0.0, 10.0),
        [Term("OFF", LeftShoulder(3.5, 3.5)), Term("ON", RightShoulder(3.5, 3.5))],
    )
    values = {"ONE": 1.0, "B": 2.6, "M": 0.8, "S": 0.4, "VS": 0.1, "VVS": 0.03}
    rho = OutputVariable("rho", (0.0, 3.0), [Term(k, Singleton(v)) for k, v in values.items()])
    rules = rule_table(
        "oscillation",
        "error",
        "rho",
        ("OFF", "ON"),
        ("S", "M", "B"),
        (("ONE", "B", "M"), ("VS", "S", "VVS")),
    )
    return Controller("amplification", [error, osc], [rho], [RuleBlock("table9", rules)])


@pytest.fixture(scope="session")
def joint1():
    return joint1_controller()


@pytest.fixture(scope="session")
def fikm():
    return fikm_controller()


@pytest.fixture(scope="session")
def amplification():
    return amplification_controller()


@pytest.fixture(scope="session")
def build():
    """The builder functions (for variants: other accumulation, AND operator, scale s)."""
    return SimpleNamespace(
        joint1=joint1_controller,
        fikm=fikm_controller,
        amplification=amplification_controller,
        fikm_singletons=fikm_singletons,
    )
