"""Checks of parameter values, each written once, with one message format.

Every failed check raises :class:`~fuzzyarm.infra.errors.InputError` naming the parameter in
backquotes (the project's convention, :mod:`fuzzyarm.infra.errors`) after its owner:
``number(-1.0, "rate", owner="bird", above=0)`` → ``bird: `rate` must be > 0, got -1.0``.
A dataclass declares the range of a field next to it with :func:`bounded` and
checks all of them with :func:`check_fields`::

    @dataclass(frozen=True)
    class Config:
        rate: float = bounded(20.0, above=0.0, unit="Hz")

        def __post_init__(self):
            check_fields(self, "config")
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from fuzzyarm.infra.errors import InputError

_REALS = (int, float, np.integer, np.floating)


def _fail(owner: str | None, name: str, rule: str, value: Any) -> InputError:
    prefix = f"{owner}: " if owner else ""
    return InputError(f"{prefix}`{name}` must be {rule}, got {value!r}")


@dataclass(frozen=True)
class Bounds:
    """A range of real numbers (None: unbounded on that side); ``integer``: whole numbers only;
    ``unit`` is named in the message."""

    above: float | None = None
    at_least: float | None = None
    below: float | None = None
    at_most: float | None = None
    integer: bool = False
    unit: str = ""

    def text(self) -> str:
        """The rule as the message states it: ``> 0``, ``in [0, 1)``, ``an integer in …``."""
        low = (f"({self.above:g}" if self.above is not None
               else f"[{self.at_least:g}" if self.at_least is not None else None)
        high = (f"{self.below:g})" if self.below is not None
                else f"{self.at_most:g}]" if self.at_most is not None else None)
        if low and high:
            rule = f"in {low}, {high}"
        elif low:
            rule = f"{'>' if low[0] == '(' else '>='} {low[1:]}"
        elif high:
            rule = f"{'<' if high[-1] == ')' else '<='} {high[:-1]}"
        else:
            rule = "finite"
        if self.integer:
            rule = "an integer" + ("" if rule == "finite" else f" {rule}")
        return f"{rule} {self.unit}" if self.unit else rule

    def holds(self, x: float) -> bool:
        return ((self.above is None or x > self.above)
                and (self.at_least is None or x >= self.at_least)
                and (self.below is None or x < self.below)
                and (self.at_most is None or x <= self.at_most))


def number(value: Any, name: str, owner: str | None = None, *, above: float | None = None,
           at_least: float | None = None, below: float | None = None,
           at_most: float | None = None, integer: bool = False, unit: str = "") -> float:
    """``value`` as a float (an int with ``integer``) if it is a finite real number within the
    bounds (``above``/``below`` exclusive, ``at_least``/``at_most`` inclusive); else InputError
    naming ``name`` (and ``owner``). Booleans are not numbers."""
    return _checked(value, name, owner, Bounds(above, at_least, below, at_most, integer, unit))


def _checked(value: Any, name: str, owner: str | None, bounds: Bounds) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _REALS):
        raise _fail(owner, name, "an integer" if bounds.integer else "a number", value)
    if bounds.integer and not isinstance(value, (int, np.integer)):
        raise _fail(owner, name, bounds.text(), value)
    if not (math.isfinite(value) and bounds.holds(value)):
        raise _fail(owner, name, bounds.text(), value)
    return int(value) if bounds.integer else float(value)


def one_of(value: Any, name: str, choices: Iterable, owner: str | None = None) -> Any:
    """``value`` if it is one of ``choices``; else InputError listing them."""
    choices = tuple(choices)
    if value not in choices:
        prefix = f"{owner}: " if owner else ""
        raise InputError(f"{prefix}`{name}` {value!r}; valid: {', '.join(map(str, choices))}")
    return value


def bounded(default: float, *, above: float | None = None, at_least: float | None = None,
            below: float | None = None, at_most: float | None = None, integer: bool = False,
            unit: str = ""):
    """A dataclass field with default ``default`` whose value :func:`check_fields` checks
    against these bounds (as :func:`number`)."""
    return field(default=default,
                 metadata={"bounds": Bounds(above, at_least, below, at_most, integer, unit)})


def check_fields(obj: Any, owner: str | None = None) -> None:
    """Check every :func:`bounded` field of the dataclass instance ``obj`` (declaration order);
    InputError names the first field out of its range."""
    for f in fields(obj):
        bounds = f.metadata.get("bounds")
        if bounds is not None:
            _checked(getattr(obj, f.name), f.name, owner, bounds)
