"""The table an export writes: a compiled controller's grids and node values, C-named.

Every export is a table (strategy ``"table"``): the exact multilinear interpolation when the
engine compiles the controller exactly (``CompiledController.kind == "multilinear"``, error 0),
else its lookup table at the chosen resolution, whose error against the interpreter is
*measured* per output (seeded random points and cell centres, not proven; :func:`lookup_error`).
A table may be NaN in a cell that touches a node where no rule fires (NaN default), also where
the interpreter still has a value: those points are not counted as errors. Direct rule
evaluation in C is not generated.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from fuzzyarm.infra.errors import DefinitionError, InputError

_C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto "
    "if inline int long register restrict return short signed sizeof static struct switch "
    "typedef union unsigned void volatile while _Bool _Complex _Imaginary".split()
)
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def c_name(text: str) -> str:
    """``text`` as a C identifier fragment: other characters become ``_``."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return name if name and not name[0].isdigit() else f"v{name}"


RESERVED = "FA"
"""Prefix of the generated code's own names (``FA_ONE``, ``fa_locate``…): no export name."""


def check_name(name: str) -> str:
    """A user-given export name: a C identifier that is no keyword (InputError otherwise)."""
    if not _IDENT.match(name) or name in _C_KEYWORDS:
        raise InputError(f"`name` {name!r}: must be a C identifier (letters, digits, _), "
                         "not starting with a digit, not a C keyword")
    if name.upper() == RESERVED:
        raise InputError(f"`name` {name!r}: reserved for the generated code's own names")
    return name


def default_name(controller_name: str) -> str:
    """The export name of a controller: its name as a C identifier (never the reserved one)."""
    name = c_name(controller_name)
    return f"{name}_flc" if name.upper() == RESERVED else name


def _unique(names: list[str]) -> list[str]:
    """C fragments of ``names`` made distinct also when upper-cased (macros)."""
    out: list[str] = []
    seen: set[str] = set()
    for i, n in enumerate(names):
        base = c_name(n)
        cand = base if base.upper() not in seen else f"{base}_{i}"
        seen.add(cand.upper())
        out.append(cand)
    return out


@dataclass(frozen=True, eq=False)
class ExportTable:
    """What the C code holds: per input its ``grid`` and ``range``, per output its node table.

    ``tables[k]`` has shape ``tuple(len(g) for g in grids)`` (input 0 slowest), NaN where no
    rule fires and the default is NaN. ``table_error``: per output, the error of the table
    against the interpreter (0 when exact, else the measured maximum, output units);
    ``exact``: the multilinear path applied; ``reason``: why not.
    """


    controller: object
    compiled: object
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    c_inputs: tuple[str, ...]
    c_outputs: tuple[str, ...]
    grids: tuple[np.ndarray, ...]
    ranges: tuple[tuple[float, float], ...]
    out_ranges: tuple[tuple[float, float], ...]
    tables: tuple[np.ndarray, ...]
    exact: bool
    reason: str
    resolution: int
    table_error: dict[str, float]

    @property
    def strides(self) -> tuple[int, ...]:
        """Row-major element strides of the tables, per input."""
        sizes = [len(g) for g in self.grids]
        return tuple(int(np.prod(sizes[k + 1:], dtype=np.int64)) for k in range(len(sizes)))


def export_table(controller, resolution: int = 201, lookup: bool = False) -> ExportTable:
    """Compile ``controller`` (``resolution``: lookup points per input) into an ExportTable;
    ``lookup``: sample a plain lookup table (``resolution`` uniform points per input, no
    breakpoints: the report's §6.5 proposal, with its measured error) also where the exact
    table applies."""
    if not isinstance(resolution, int) or isinstance(resolution, bool) or resolution < 2:
        raise InputError(f"`resolution` must be an integer of at least 2, got {resolution!r}")
    if not controller.inputs or not controller.outputs:
        raise DefinitionError(f"controller {controller.name!r}: needs at least one input and "
                              "one output to be exported")
    compiled = controller.compile(resolution=resolution)
    if lookup and compiled.kind == "multilinear":
        compiled = _sampled(controller, resolution)
    grids = tuple(np.asarray(g, dtype=float) for g in compiled.grids)
    if any(len(g) < 2 for g in grids):
        raise DefinitionError(f"controller {controller.name!r}: every input needs a range "
                              "with lo < hi to be exported")
    exact = compiled.kind == "multilinear"
    reason = compiled.reason
    outputs = tuple(controller.output_names)
    return ExportTable(
        controller=controller,
        compiled=compiled,
        inputs=tuple(controller.input_names),
        outputs=outputs,
        c_inputs=tuple(_unique(list(controller.input_names))),
        c_outputs=tuple(_unique(list(controller.output_names))),
        grids=grids,
        ranges=tuple(tuple(v.range) for v in controller.inputs),
        out_ranges=tuple(tuple(v.range) for v in controller.outputs),
        tables=tuple(np.asarray(compiled.tables[o], dtype=float)
                     for o in controller.output_names),
        exact=exact,
        reason=reason,
        resolution=resolution,
        table_error=dict.fromkeys(outputs, 0.0) if exact else lookup_error(controller, compiled),
    )


def _sampled(controller, resolution: int):
    """A lookup CompiledController: the interpreter sampled on ``resolution`` uniform points
    per input (no breakpoints, so not exact)."""
    from fuzzyarm.fuzzy import CompiledController

    grids = tuple(np.linspace(*v.range, resolution) for v in controller.inputs)
    mesh = np.meshgrid(*grids, indexing="ij")
    out = controller.evaluate({n: m.reshape(-1) for n, m in
                               zip(controller.input_names, mesh, strict=True)})
    shape = tuple(len(g) for g in grids)
    tables = {o: np.ascontiguousarray(np.asarray(out[o], dtype=float).reshape(shape))
              for o in controller.output_names}
    memory = sum(g.nbytes for g in grids) + sum(t.nbytes for t in tables.values())
    return CompiledController(controller, "lookup", grids, tables, memory_bytes=memory,
                              reason="a uniform lookup table was asked for")


def lookup_error(controller, compiled, n: int = 20000, seed: int = 0) -> dict[str, float]:
    """Per output: the largest |interpreter − table| (output units) over ``n`` seeded random
    points, the centres of ``n`` random cells, and every grid node of each input ± 1e-6 of its
    cells (the other inputs random, four times) — next to a jump of the controller, where a
    table errs the most. Points where the table is NaN (its cell touches a no-rule node) are
    skipped; a NaN interpreter value against a finite table value counts as infinite."""
    rng = np.random.default_rng(seed)
    ranges = [v.range for v in controller.inputs]
    blocks = [np.column_stack([rng.uniform(lo, hi, n) for lo, hi in ranges]),
              np.column_stack([rng.choice(g[:-1] + 0.5 * np.diff(g), n)
                               for g in compiled.grids])]
    for axis, g in enumerate(compiled.grids):
        gap = 1e-6 * np.diff(g)
        for near in (g[1:] - gap, g[:-1] + gap):
            for _ in range(4):
                pts = np.column_stack([rng.uniform(lo, hi, len(near)) for lo, hi in ranges])
                pts[:, axis] = near
                blocks.append(pts)
    points = np.concatenate(blocks)
    cols = {name: points[:, i] for i, name in enumerate(controller.input_names)}
    ref, got = controller.evaluate(cols), compiled.evaluate(cols)
    error = {}
    for name in controller.output_names:
        a, b = np.asarray(ref[name], dtype=float), np.asarray(got[name], dtype=float)
        if np.any(np.isnan(a) & ~np.isnan(b)):
            error[name] = math.inf
            continue
        both = ~np.isnan(a) & ~np.isnan(b)
        error[name] = float(np.max(np.abs(a[both] - b[both]), initial=0.0))
    return error
