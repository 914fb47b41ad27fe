"""Quick start: load the report's joint-1 friction compensator, evaluate it, compile it, and
write a controller built in code to FCL and MATLAB .fis.

Run: ``python examples/flc_quickstart.py`` (from anywhere).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from fuzzyarm.fuzzy import (
    Controller,
    InputVariable,
    LeftShoulder,
    OutputVariable,
    RightShoulder,
    RuleBlock,
    Singleton,
    Term,
    Triangle,
    dumps_fcl,
    load,
    save,
)
from fuzzyarm.fuzzy.rules import parse_rule
from fuzzyarm.infra import shipped

# 1. A controller file (a shipped one: `fuzzyarm flc examples` lists them): input e [rad]
#    (joint position error), output u in [-1, 1].
joint1 = load(shipped.controller("joint1_error_only"))
u = joint1.evaluate({"e": 0.001})["u"]
print(f"u(e = 0.001 rad) = {u:.5f}  ->  tau_F = 4500 u = {4500 * u:.2f}")

# 2. Batch evaluation: arrays in, arrays out (any shape, broadcast).
e = np.array([-0.05, 0.0, 0.001, 0.01, 0.2])
print("u(e) =", np.round(joint1.evaluate({"e": e})["u"], 5))

# 3. Compilation: this controller is exactly a piecewise-linear interpolation.
fast = joint1.compile()
print(f"compiled: {fast.kind}, max error {fast.max_error:.1e}, {fast.memory_bytes} bytes")

# 4. A controller built in code (the appendix speed example plus a made-up throttle output),
#    written to FCL (text shown) and to MATLAB .fis.
speed = InputVariable(
    "speed",
    (0.0, 120.0),
    (
        Term("slow", LeftShoulder(40, 55)),
        Term("medium", Triangle(40, 55, 75)),
        Term("fast", RightShoulder(55, 75)),
    ),
)
throttle = OutputVariable(
    "throttle",
    (0.0, 1.0),
    (Term("open", Singleton(1.0)), Term("half", Singleton(0.5)), Term("closed", Singleton(0.0))),
)
rules = tuple(
    parse_rule(text)
    for text in (
        "IF speed IS slow THEN throttle IS open",
        "IF speed IS medium THEN throttle IS half",
        "IF speed IS fast THEN throttle IS closed",
    )
)
cruise = Controller("cruise", (speed,), (throttle,), (RuleBlock("rules", rules),))
print(dumps_fcl(cruise))
with tempfile.TemporaryDirectory() as tmp:
    path = save(cruise, Path(tmp) / "cruise.fis")
    again = load(path)
    print(f"{path.name}: throttle(70 mph) = {again.evaluate({'speed': 70.0})['throttle']:.3f}")
