"""Small helpers shared by the command modules (argument parsing)."""

from __future__ import annotations

import math

from fuzzyarm.errors import InputError


def parse_vector(text: str, name: str = "value") -> list[float]:
    """Parse ``"1.5,-2,3"`` into floats; a clear error names the option on failure."""
    try:
        values = [float(part) for part in text.replace(" ", "").split(",") if part != ""]
    except ValueError:
        raise InputError(f"--{name}: expected comma-separated numbers, got {text!r}") from None
    if not values:
        raise InputError(f"--{name}: expected at least one number, got {text!r}")
    if not all(math.isfinite(v) for v in values):
        raise InputError(f"--{name}: values must be finite, got {text!r}")
    return values
