"""Evaluation inputs: a mapping {input name: number or array} checked and turned into floats.

Shared by the evaluation plan and the compiled controller: flat float columns (N,) in input
order for arrays, plain floats for the cheap single-point paths.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzyarm.infra.errors import InputError

__all__ = [
    "NUMBER_TYPES",
    "check_column",
    "input_columns",
    "plain_numbers",
    "scalar_inputs",
]

#: scalar types taken by the cheap single-point paths (others go through NumPy arrays)
NUMBER_TYPES = (float, int, np.float64, np.float32, np.int64, np.int32)


def input_columns(
    inputs: Mapping[str, Any], names: tuple[str, ...]
) -> tuple[list[np.ndarray], tuple[int, ...], bool]:
    """Inputs (name → number or array, in the input's unit) as flat float columns (N,) in
    ``names`` order, their broadcast shape, and whether all were scalars.

    ``InputError`` for a non-mapping, an unknown or missing name, a non-numeric value, or
    shapes that do not broadcast.
    """
    if not isinstance(inputs, Mapping):
        raise InputError(f"inputs must be a mapping of name to value, got {inputs!r}")
    for name in inputs:
        if name not in names:
            raise InputError(f"unknown input {name!r} (inputs: {', '.join(names)})")
    arrays = []
    for name in names:
        if name not in inputs:
            raise InputError(f"missing input {name!r} (inputs: {', '.join(names)})")
        try:
            arrays.append(np.asarray(inputs[name], dtype=float))
        except OverflowError:
            raise InputError(f"input {name!r} is too large for a float") from None
        except (TypeError, ValueError):
            got = _brief(inputs[name])
            raise InputError(f"input {name!r} must be numeric, got {got}") from None
    scalar = all(a.ndim == 0 for a in arrays)
    try:
        arrays = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n}: {a.shape}" for n, a in zip(names, arrays, strict=True))
        raise InputError(f"input shapes do not broadcast ({shapes})") from None
    return [a.reshape(-1) for a in arrays], arrays[0].shape, scalar


def _brief(value: Any) -> str:
    """A short description of ``value`` for a message (at most 60 characters)."""
    try:
        text = repr(value)
    except ValueError:  # an integer beyond Python's digit limit for str()
        return "a huge integer"
    return text if len(text) <= 60 else text[:57] + "..."


def check_column(name: str, x: np.ndarray, lo: float, hi: float, outside_ok: bool) -> None:
    """``InputError`` if input ``name``'s values ``x`` are not finite, or (unless
    ``outside_ok``) leave its range [lo, hi] (input unit)."""
    if not np.isfinite(x).all():
        raise InputError(f"input {name!r} is not finite ({x[~np.isfinite(x)][0]})")
    if not outside_ok and x.size and (x.min() < lo or x.max() > hi):
        bad = x[(x < lo) | (x > hi)][0]
        raise InputError(f"input {name!r} = {bad:g} is outside its range [{lo:g}, {hi:g}]")


def plain_numbers(inputs: Mapping[str, Any], names: tuple[str, ...]) -> bool:
    """True if ``inputs`` is a dict holding exactly one plain number per name."""
    return (
        type(inputs) is dict
        and len(inputs) == len(names)
        and all(type(inputs.get(n)) in NUMBER_TYPES for n in names)
    )


def scalar_inputs(
    inputs: Mapping[str, Any],
    names: tuple[str, ...],
    ranges: list[tuple[float, float]],
    clamp: bool,
    outside_ok: bool,
) -> list[float]:
    """Checked floats for a mapping of plain numbers (see :func:`plain_numbers`), in ``names``
    order; clamped to their ``ranges`` if ``clamp``, ``InputError`` outside them unless
    ``outside_ok``."""
    xs = []
    for name, (lo, hi) in zip(names, ranges, strict=True):
        try:
            x = float(inputs[name])
        except OverflowError:
            raise InputError(f"input {name!r} is too large for a float") from None
        if not math.isfinite(x):
            raise InputError(f"input {name!r} is not finite ({x})")
        if x < lo or x > hi:
            if not outside_ok:
                raise InputError(f"input {name!r} = {x:g} is outside its range [{lo:g}, {hi:g}]")
            if clamp:
                x = min(max(x, lo), hi)
        xs.append(x)
    return xs
