"""Regenerate the shipped golden reference tables (``src/fuzzyarm/data/golden/<stem>.csv``).

Run ``python examples/make_golden.py`` after a deliberate change to a shipped controller;
``tests/fuzzy/test_examples.py`` checks the tables against the engine, against the SPEC's
published test vectors and against an independent re-computation.

Each table evaluates the controller on a grid per input: evenly spaced points over the range,
every breakpoint of every term, the midpoints between breakpoints, and the SPEC's test-vector
inputs (whole numbers 0..10 for the oscillation flag count). Columns: the inputs (controller
order), then the outputs; values are written with ``repr`` so they read back exactly.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np

from fuzzyarm.fuzzy import load
from fuzzyarm.infra.files import atomic_write

DATA = Path(__file__).resolve().parents[1] / "src" / "fuzzyarm" / "data"  # the checkout's
EVEN_POINTS = {1: 101, 2: 11}  # evenly spaced points per input, by number of inputs

# Inputs of the SPEC test vectors (§2.6, §3.3.1, §4.3.3, §4.6.3), always in the grid.
SPEC_INPUTS = {
    "speed": {"speed": [40.0, 47.5, 55.0, 70.0, 75.0, 80.0]},
    "joint1_error_only": {"e": [-0.05, 0.001, 0.0026, 0.01, 0.2]},
    "fikm_element": {"c": [-1.0, -0.3, 0.15, 0.55, 0.8], "dx": [0.005, 0.01, 0.015]},
    "amplification": {"error": [0.001, 0.0125, 0.03, 0.1], "oscillation": [0, 4, 5]},
}

# Inputs that only take whole values: the flag count of the oscillation ring buffer.
WHOLE_NUMBERS = {("amplification", "oscillation")}


def axis(var, n_inputs: int, extra=()) -> np.ndarray:
    """Grid points of one input variable (its unit), ascending, inside the range."""
    lo, hi = var.range
    breaks = sorted({x for t in var.terms for x, _ in t.mf.points() if lo <= x <= hi})
    mids = [0.5 * (a + b) for a, b in itertools.pairwise([lo, *breaks, hi])]
    points = np.concatenate(
        [np.linspace(lo, hi, EVEN_POINTS[min(n_inputs, 2)]), breaks, mids, list(extra)]
    )
    return np.unique(np.round(points, 12))


def table(stem: str) -> str:
    """The golden CSV text of the shipped ``<stem>.fcl``."""
    ctl = load(DATA / "controllers" / f"{stem}.fcl")
    extra = SPEC_INPUTS.get(stem, {})
    axes = [
        np.arange(v.range[0], v.range[1] + 1.0)
        if (stem, v.name) in WHOLE_NUMBERS
        else axis(v, len(ctl.inputs), extra.get(v.name, ()))
        for v in ctl.inputs
    ]
    grid = np.meshgrid(*axes, indexing="ij")
    inputs = {v.name: g.ravel() for v, g in zip(ctl.inputs, grid, strict=True)}
    outputs = ctl.evaluate(inputs)
    names = ctl.input_names + ctl.output_names
    columns = {**inputs, **outputs}
    rows = [",".join(names)]
    rows += [",".join(repr(float(columns[n][i])) for n in names) for i in range(grid[0].size)]
    return "\n".join(rows) + "\n"


def main() -> int:
    for stem in SPEC_INPUTS:
        path = atomic_write(DATA / "golden" / f"{stem}.csv", table(stem))
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
