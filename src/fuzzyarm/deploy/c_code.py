"""C99 source of an export table: ``NAME.h`` and ``NAME.c``, floating or fixed point.

Both forms have the same shape: ``const`` grids and tables (row-major, input 0 slowest), no
dynamic allocation and no mutable globals; ``NAME_evaluate(in_<input>..., out_<output>*...)``
takes the inputs and writes the outputs in declaration order. Each input is clamped to its
range (a binary search finds its cell), the 2^n corner values of the cell are reduced one
input at a time, last input first — the engine's own ``interp1``/``interp2`` arithmetic, so the
floating form reproduces the compiled engine to rounding. Floating form: a NaN input gives NaN
outputs; ``NAN`` nodes (no rule fired, NaN default) give NaN. Fixed form: see
:mod:`fuzzyarm.deploy.fixed` (integers only; ``NAME_NO_RULE`` stands for NaN).
"""

from __future__ import annotations

import textwrap

import numpy as np

from fuzzyarm.deploy.fixed import FixedTable
from fuzzyarm.deploy.table import ExportTable

_WIDTH = 96


def comment(lines: list[str]) -> str:
    body = []
    for line in lines:
        body.extend(textwrap.wrap(line, _WIDTH - 3, subsequent_indent="  ") or [""])
    return "/*\n" + "".join(f" * {b}".rstrip() + "\n" for b in body) + " */\n"


def _array(ctype: str, name: str, values, fmt) -> str:
    items = [fmt(v) for v in np.ravel(values)]
    rows, row = [], "    "
    for item in items:
        if len(row) + len(item) + 2 > _WIDTH:
            rows.append(row.rstrip())
            row = "    "
        row += item + ", "
    rows.append(row.rstrip().rstrip(","))
    return f"static const {ctype} {name}[{len(items)}] = {{\n" + "\n".join(rows) + "\n};\n"


def _real(v: float) -> str:
    return "NAN" if np.isnan(v) else repr(float(v))


def describe(table: ExportTable, fixed: FixedTable | None = None) -> list[str]:
    """The header comment's lines: what was exported, the strategy and its error."""
    ctl = table.controller
    lines = [
        f"Controller {ctl.name!r}, exported by fuzzyarm "
        f"({'fixed point, ' + str(fixed.bits) + '-bit Q-formats' if fixed else 'C99 double'}).",
        "",
        "Inputs (clamped to their ranges), in call order:",
    ]
    for i, (name, (lo, hi)) in enumerate(zip(table.inputs, table.ranges, strict=True)):
        q = f"; raw = value * 2^{fixed.in_frac[i]}" if fixed else ""
        size = len(table.grids[i])
        lines.append(f"  {name} in [{float(lo)!r}, {float(hi)!r}], {size} grid points{q}")
    lines.append("Outputs, in call order:")
    for k, name in enumerate(table.outputs):
        var = ctl.variable(name)
        q = f"; raw = value * 2^{fixed.out_frac[k]}" if fixed else ""
        lines.append(f"  {name} (no rule fired: {var.default!r}){q}")
    lines.append("")
    if table.exact:
        lines.append("Strategy: table, exact. The engine compiles this controller to multilinear "
                     "interpolation on the grid of its breakpoints with no error (continuous "
                     "piecewise-linear terms, product/one-literal rules, singleton weighted "
                     "average); the table reproduces it to rounding.")
    else:
        errors = ", ".join(f"{k} {v:.3g}" for k, v in table.table_error.items())
        sizes = " x ".join(str(len(g)) for g in table.grids)
        lines.append(f"Strategy: table, lookup ({sizes} grid points, resolution "
                     f"{table.resolution}). Not exact because {table.reason}. Measured error "
                     f"against the engine: {errors} (largest over seeded random points and cell "
                     "centres; measured, not proven).")
    if any(np.isnan(t).any() for t in table.tables):
        lines.append("No rule fires at some grid nodes: a point in a cell that touches one "
                     "may give the no-rule value (NaN) where the engine still has a value.")
    if fixed:
        lines.append(f"Fixed point: {fixed.bits}-bit words, weights with {fixed.weight_bits} "
                     "fraction bits, integer arithmetic only. Bound on |this - engine| per "
                     "output, in output units (proven: input quantisation + table rounding + "
                     "interpolation rounding; derivation in fuzzyarm.deploy.fixed"
                     f"{'' if table.exact else '; plus the measured lookup error'}):")
        for name in table.outputs:
            lines.append(f"  {name}: {fixed.bound[name]:.6g}")
    return lines


def _signature(name: str, table: ExportTable, in_type: str, out_type: str) -> str:
    args = [f"{in_type} in_{n}" for n in table.c_inputs]
    args += [f"{out_type} *out_{n}" for n in table.c_outputs]
    return f"void {name}_evaluate({', '.join(args)})"


_BODY = """\
/* Cell index of x (clamped to [g[0], g[n-1]]) and its {what} *w in [0, {one}]. */
static long fa_locate(const {val} *g, long n, {val} x, {wt} *w)
{{
    long lo = 0, hi = n - 1;
    if (x <= g[0]) {{
        *w = 0;
        return 0;
    }}
    if (x >= g[n - 1]) {{
        *w = {one};
        return n - 2;
    }}
    while (hi - lo > 1) {{
        long mid = (lo + hi) / 2;
        if (g[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }}
{weight}    return lo;
}}
{lerp_fn}
/* Multilinear interpolation of one table in the cell k with {what}s w. */
static {val} fa_interp(const {val} *tab, const long *k, const {wt} *w)
{{
    {val} v[FA_CORNERS];
    int c, d;
    for (c = 0; c < FA_CORNERS; ++c) {{
        long off = 0;
        for (d = 0; d < FA_INPUTS; ++d)
            off += (k[d] + ((c >> d) & 1)) * fa_stride[d];
        v[c] = tab[off];
{no_rule}    }}
    for (d = FA_INPUTS - 1; d >= 0; --d) {{
        int half = 1 << d;
        for (c = 0; c < half; ++c)
            v[c] = {lerp};
    }}
    return v[0];
}}
"""

_FLOAT_BODY = _BODY.format(
    what="fraction", one="1.0", val="double", wt="double", lerp_fn="",
    weight="    *w = (x - g[lo]) / (g[lo + 1] - g[lo]);\n", no_rule="",
    lerp="v[c] + (v[c + half] - v[c]) * w[d]")

_FIXED_BODY = _BODY.format(
    what="weight", one="FA_ONE", val="FA_RAW", wt="FA_WIDE",
    weight="    {\n        FA_WIDE den = (FA_WIDE)g[lo + 1] - g[lo];\n"
           "        *w = (((FA_WIDE)x - g[lo]) * FA_ONE + den / 2) / den; /* to nearest */\n"
           "    }\n",
    lerp_fn="""
/* a + (b - a) * w / FA_ONE rounded to nearest; stays between a and b. */
static FA_RAW fa_lerp(FA_RAW a, FA_RAW b, FA_WIDE w)
{
    FA_WIDE p = ((FA_WIDE)b - a) * w;
    FA_WIDE r = p >= 0 ? (p + FA_HALF) >> FA_W : -((-p + FA_HALF) >> FA_W);
    return (FA_RAW)(a + r);
}
""",
    no_rule="        if (v[c] == FA_NO_RULE)\n            return FA_NO_RULE;\n",
    lerp="fa_lerp(v[c], v[c + half], w[d])")


def _common_defs(table: ExportTable) -> str:
    n = len(table.grids)
    return (f"#define FA_INPUTS {n}\n#define FA_CORNERS {2 ** n}\n"
            + _array("long", "fa_stride", table.strides, str))


def float_source(table: ExportTable, name: str) -> tuple[str, str]:
    """(``NAME.h``, ``NAME.c``) of the floating-point (double) form."""
    sig = _signature(name, table, "double", "double")
    guard = f"{name.upper()}_H"
    header = (comment(describe(table)) + f"#ifndef {guard}\n#define {guard}\n\n"
              f"#define {name.upper()}_INPUTS {len(table.inputs)}\n"
              f"#define {name.upper()}_OUTPUTS {len(table.outputs)}\n\n"
              f"{sig};\n\n#endif\n")
    parts = [f'/* {name}.c: see {name}.h. Generated by fuzzyarm; do not edit. */\n'
             f'#include "{name}.h"\n\n#include <math.h>\n\n', _common_defs(table)]
    for ci, g in zip(table.c_inputs, table.grids, strict=True):
        parts.append(_array("double", f"fa_grid_{ci}", g, _real))
    for co, t in zip(table.c_outputs, table.tables, strict=True):
        parts.append(_array("double", f"fa_table_{co}", t, _real))
    parts.append("\n" + _FLOAT_BODY + "\n" + sig + "\n{\n")
    n = len(table.inputs)
    parts.append(f"    long k[{n}];\n    double w[{n}];\n")
    nan_test = " || ".join(f"in_{c} != in_{c}" for c in table.c_inputs)
    parts.append(f"    if ({nan_test}) {{ /* NaN input */\n")
    parts.extend(f"        *out_{c} = NAN;\n" for c in table.c_outputs)
    parts.append("        return;\n    }\n")
    for d, (ci, g) in enumerate(zip(table.c_inputs, table.grids, strict=True)):
        parts.append(f"    k[{d}] = fa_locate(fa_grid_{ci}, {len(g)}, in_{ci}, &w[{d}]);\n")
    parts.extend(f"    *out_{c} = fa_interp(fa_table_{c}, k, w);\n" for c in table.c_outputs)
    parts.append("}\n")
    return header, "".join(parts)


def fixed_types(bits: int) -> tuple[str, str]:
    """(storage, intermediate) C integer types of a word length."""
    return {8: ("int8_t", "int32_t"), 16: ("int16_t", "int32_t"),
            32: ("int32_t", "int64_t")}[bits]


def fixed_source(fixed: FixedTable, name: str) -> tuple[str, str]:
    """(``NAME.h``, ``NAME.c``) of the fixed-point form (integers only)."""
    table = fixed.table
    raw, wide = fixed_types(fixed.bits)
    up = name.upper()
    sig = _signature(name, table, raw, raw)
    guard = f"{up}_H"
    macros = [f"#define {up}_BITS {fixed.bits}",
              f"#define {up}_NO_RULE INT{fixed.bits}_MIN /* output code: no rule fired (NaN) */"]
    for ci, f, g in zip(table.c_inputs, fixed.in_frac, fixed.grids, strict=True):
        macros.append(f"#define {up}_IN_{ci.upper()}_FRAC_BITS ({f}) /* raw = value * 2^F */")
        macros.append(f"#define {up}_IN_{ci.upper()}_MIN ({int(g[0])}) /* clamp limits, raw */")
        macros.append(f"#define {up}_IN_{ci.upper()}_MAX ({int(g[-1])})")
    for co, f in zip(table.c_outputs, fixed.out_frac, strict=True):
        macros.append(f"#define {up}_OUT_{co.upper()}_FRAC_BITS ({f})")
    header = (comment(describe(table, fixed)) + f"#ifndef {guard}\n#define {guard}\n\n"
              "#include <stdint.h>\n\n"
              f"#define {up}_INPUTS {len(table.inputs)}\n"
              f"#define {up}_OUTPUTS {len(table.outputs)}\n" + "\n".join(macros)
              + f"\n\n{sig};\n\n#endif\n")
    w = fixed.weight_bits
    parts = [f'/* {name}.c: see {name}.h. Generated by fuzzyarm; do not edit. */\n'
             f'#include "{name}.h"\n\n',
             f"typedef {raw} FA_RAW;\ntypedef {wide} FA_WIDE;\n"
             f"#define FA_W {w}\n#define FA_ONE ((FA_WIDE)1 << FA_W)\n"
             f"#define FA_HALF ((FA_WIDE)1 << (FA_W - 1))\n#define FA_NO_RULE {up}_NO_RULE\n",
             _common_defs(table)]

    def lit(v) -> str:
        return "FA_NO_RULE" if v == fixed.no_rule else str(int(v))

    for ci, g in zip(table.c_inputs, fixed.grids, strict=True):
        parts.append(_array("FA_RAW", f"fa_grid_{ci}", g, lit))
    for co, t in zip(table.c_outputs, fixed.tables, strict=True):
        parts.append(_array("FA_RAW", f"fa_table_{co}", t, lit))
    parts.append("\n" + _FIXED_BODY + "\n" + sig + "\n{\n")
    n = len(table.inputs)
    parts.append(f"    long k[{n}];\n    FA_WIDE w[{n}];\n")
    for d, (ci, g) in enumerate(zip(table.c_inputs, fixed.grids, strict=True)):
        parts.append(f"    k[{d}] = fa_locate(fa_grid_{ci}, {len(g)}, in_{ci}, &w[{d}]);\n")
    parts.extend(f"    *out_{c} = fa_interp(fa_table_{c}, k, w);\n" for c in table.c_outputs)
    parts.append("}\n")
    return header, "".join(parts)
