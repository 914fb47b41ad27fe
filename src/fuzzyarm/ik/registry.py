"""Build IK solvers by name: ``make_solver("dls", robot, damping=0.5)``.

Entries are ``"module:Class"`` strings imported on first use, so optional or heavy solvers
(the FIKM) cost nothing until asked for.
"""

from __future__ import annotations

import importlib
import inspect
from typing import TYPE_CHECKING, Any

from fuzzyarm.ik.base import IKSolver
from fuzzyarm.infra.errors import InputError

if TYPE_CHECKING:
    from fuzzyarm.kinematics import Robot

SOLVERS: dict[str, str] = {
    "pinv": "fuzzyarm.ik.baselines:PseudoInverse",
    "dls": "fuzzyarm.ik.baselines:DampedLeastSquares",
    "dls-adaptive": "fuzzyarm.ik.baselines:AdaptiveDampedLeastSquares",
    "sdls": "fuzzyarm.ik.baselines:SelectivelyDampedLeastSquares",
    "transpose": "fuzzyarm.ik.baselines:JacobianTranspose",
    "fikm": "fuzzyarm.ik.fikm:FIKM",
    "analytic": "fuzzyarm.ik.analytic:AnalyticTwoLink",
}
"""Method name → ``"module:Class"``; every class is called as ``Class(robot, **options)``."""


def solver_class(method: str) -> type:
    """The solver class registered under ``method`` (imported lazily)."""
    if method not in SOLVERS:
        raise InputError(f"unknown IK method {method!r}; valid: {', '.join(SOLVERS)}")
    module_name, _, class_name = SOLVERS[method].partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:  # module absent, or one of its dependencies
        raise InputError(f"IK method {method!r} is not available: cannot import {module_name} "
                         f"({exc})") from None
    return getattr(module, class_name)


def solver_options(method: str) -> tuple[str, ...] | None:
    """Keyword options accepted by ``method`` (None when the class takes arbitrary ones)."""
    params = list(inspect.signature(solver_class(method)).parameters.values())[1:]
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        return None
    return tuple(p.name for p in params if p.kind is not inspect.Parameter.VAR_POSITIONAL)


def make_solver(method: str, robot: Robot, **options: Any) -> IKSolver:
    """A new solver for ``robot``; unknown methods or options raise InputError naming the valid
    ones."""
    cls = solver_class(method)
    valid = solver_options(method)
    if valid is not None:
        unknown = sorted(set(options) - set(valid))
        if unknown:
            raise InputError(f"IK method {method!r}: unknown option(s) {unknown}; valid: "
                             f"{', '.join(valid) or '(none)'}")
    return cls(robot, **options)


def parse_option(text: str) -> tuple[str, object]:
    """``"damping=0.5"`` → ("damping", 0.5); values become int, float or bool when possible,
    and comma lists a tuple (``"error_breakpoints=0.002,0.01,0.05"``)."""
    key, sep, value = text.partition("=")
    key = key.strip().replace("-", "_")
    if not sep or not key.isidentifier():
        raise InputError(f"`option`: expected KEY=VALUE, got {text!r}")
    if "," in value:
        return key, tuple(_scalar(part) for part in value.split(",") if part.strip())
    return key, _scalar(value)


def _scalar(text: str) -> object:
    """One option value: bool words, int, float, else the stripped string."""
    value = text.strip()
    lowered = value.lower()
    if lowered in ("true", "yes", "on"):
        return True
    if lowered in ("false", "no", "off"):
        return False
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    return value
