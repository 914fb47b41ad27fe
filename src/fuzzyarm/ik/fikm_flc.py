"""The two fuzzy controllers of the FIKM, built with the engine from the SPEC parameters.

- ``element_controller`` — the element mapping FM(c̃, dx̃) → dθ [rad] of SPEC §4.3: inputs
  ``c`` (Jacobian element / l_max, Figure 18) and ``dx`` (displacement / l_max, Figure 19, the
  reconstructed factor-2 partition with scale ``s``), output ``dtheta`` with the centroid-ratio
  singletons, and the 45 rules of Table 8 (product AND, sum accumulation, weighted average).
- ``amplification_controller`` — ρ(ẽ, n_flags) of SPEC §4.6.3: inputs ``error`` (last-move
  error / l_max) and ``oscillation`` (set flags, 0 … length), output ``rho`` with the singletons
  ONE, B, M, S, VS, VVS and the 2×3 rules of Table 9.

The shipped ``fikm_element.fcl`` and ``amplification.fcl`` (:mod:`fuzzyarm.infra.shipped`) hold the
same controllers with the default parameters; these builders exist for non-default
parameters (s, breakpoints).
``compiled_tables`` caches the compiled (grids, table) arrays the numba cycle interpolates.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from fuzzyarm.fuzzy.conditions import And, Is
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.membership import LeftShoulder, Rectangle, RightShoulder, Singleton, Triangle
from fuzzyarm.fuzzy.model import InputVariable, OutputVariable, Rule, RuleBlock, Term
from fuzzyarm.infra.errors import InputError

C_TERMS = ("NM", "NS", "ZE", "PS", "PM")
DX_TERMS = ("NB", "NM", "NS", "NVS", "ZE", "PVS", "PS", "PM", "PB")
#: Table 8 (SPEC §4.3.3): rows c terms, columns dx terms; the NS row is the legible one.
TABLE_8 = {
    "NM": ("PB", "PM", "PS", "PVS", "ZE", "NVS", "NS", "NM", "NB"),
    "NS": ("PVB", "PB", "PM", "PS", "ZE", "NS", "NM", "NB", "NVB"),
    "ZE": ("ZE",) * 9,
    "PS": ("NVB", "NB", "NM", "NS", "ZE", "PS", "PM", "PB", "PVB"),
    "PM": ("NB", "NM", "NS", "NVS", "ZE", "PVS", "PS", "PM", "PB"),
}
#: Table 9 (SPEC §4.6.3): oscillation row × error column → ρ singleton name.
TABLE_9 = {"OFF": ("ONE", "B", "M"), "ON": ("VS", "S", "VVS")}
RHO_SINGLETONS = {"ONE": 1.0, "B": 2.6, "M": 0.8, "S": 0.4, "VS": 0.1, "VVS": 0.03}


def output_singletons(s: float = 0.005, c_small: float = 0.3, c_medium: float = 0.8,
                      ratio: float = 2.0) -> dict:
    """dθ singleton values [rad] from the centroid-ratio design rule (SPEC §4.3.3).

    With dx centroids d_k = s·ratio^(k−1) (the reconstruction: ratio 2) and c centroids
    ``c_small``, ``c_medium``:
    VS = d1/c_m, S = mean(d2/c_m, d1/c_s), M = mean(d3/c_m, d2/c_s), B = mean(d4/c_m, d3/c_s),
    VB = d4/c_s; negative values mirror them.
    """
    d = [s * ratio**k for k in range(4)]
    mags = {
        "VS": d[0] / c_medium,
        "S": 0.5 * (d[1] / c_medium + d[0] / c_small),
        "M": 0.5 * (d[2] / c_medium + d[1] / c_small),
        "B": 0.5 * (d[3] / c_medium + d[2] / c_small),
        "VB": d[3] / c_small,
    }
    out = {"ZE": 0.0}
    for name, value in mags.items():
        out["P" + name] = value
        out["N" + name] = -value
    return out


def element_controller(s: float = 0.005, c_small: float = 0.3, c_medium: float = 0.8,
                       ratio: float = 2.0) -> Controller:
    """The FIKM element mapping FM (SPEC §4.3) for dx scale ``s``, partition ``ratio`` (the
    geometric spacing of the dx centres, reconstructed as 2) and c centroids (normalised)."""
    if not (np.isfinite(s) and s > 0 and 0 < c_small < c_medium and np.isfinite(c_medium)):
        raise InputError(
            f"FIKM element mapping: need s > 0 and 0 < c_small < c_medium, got s={s}, "
            f"c_small={c_small}, c_medium={c_medium}"
        )
    if not (np.isfinite(ratio) and ratio > 1.0):
        raise InputError(f"FIKM element mapping: need a dx partition ratio > 1, got {ratio}")
    cm, cs = c_medium, c_small
    c_var = InputVariable(
        "c",
        (-2.0 * cm - 1.0, 2.0 * cm + 1.0),
        (
            Term("NM", LeftShoulder(-cm, -cs)),
            Term("NS", Triangle(-cm, -cs, 0.0)),
            Term("ZE", Triangle(-cs, 0.0, cs)),
            Term("PS", Triangle(0.0, cs, cm)),
            Term("PM", RightShoulder(cs, cm)),
        ),
    )
    d1, d2, d3, d4 = (s * ratio**k for k in range(4))
    dx_var = InputVariable(
        "dx",
        (-4.0 * d4, 4.0 * d4),
        (
            Term("NB", LeftShoulder(-d4, -d3)),
            Term("NM", Triangle(-d4, -d3, -d2)),
            Term("NS", Triangle(-d3, -d2, -d1)),
            Term("NVS", Triangle(-d2, -d1, 0.0)),
            Term("ZE", Triangle(-d1, 0.0, d1)),
            Term("PVS", Triangle(0.0, d1, d2)),
            Term("PS", Triangle(d1, d2, d3)),
            Term("PM", Triangle(d2, d3, d4)),
            Term("PB", RightShoulder(d3, d4)),
        ),
    )
    values = output_singletons(s, cs, cm, ratio)
    vb = values["PVB"]
    out = OutputVariable(
        "dtheta",
        (-1.5 * vb, 1.5 * vb),
        tuple(Term(name, Singleton(v)) for name, v in values.items()),
        defuzzifier="wa",
    )
    rules = tuple(
        Rule(And(Is("c", ct), Is("dx", dt)), (("dtheta", TABLE_8[ct][k]),))
        for ct in C_TERMS
        for k, dt in enumerate(DX_TERMS)
    )
    block = RuleBlock("table8", rules, and_op="prod", activation="prod", accumulation="sum")
    return Controller("fikm_element", (c_var, dx_var), (out,), (block,))


def amplification_controller(
    error_breakpoints: tuple[float, float, float] = (0.0025, 0.0125, 0.05),
    singletons: dict | None = None,
    threshold: int = 4,
    length: int = 10,
    ramp: bool = False,
    on_row: tuple[str, str, str] = TABLE_9["ON"],
) -> Controller:
    """ρ(error / l_max, n_flags) of SPEC §4.6.3 (Table 9).

    ``error_breakpoints`` (e1, e2, e3): S = 1 below e1 → 0 at e2; M triangle (e1, e2, e3);
    B 0 at e2 → 1 above e3. Oscillation: crisp OFF for n < ``threshold``, ON for n ≥ threshold,
    or with ``ramp`` a linear change over threshold−1 … threshold+1. ``on_row``: Table 9's
    ON row (singleton names for error S, M, B; reconstructed as VS, S, VVS, the alternative
    reading VS, VS, VVS); the OFF row ONE, B, M is legible.
    """
    e1, e2, e3 = (float(v) for v in error_breakpoints)
    if not (0 <= e1 < e2 < e3 and np.isfinite(e3)):
        raise InputError(f"FIKM amplification: need 0 <= e1 < e2 < e3, got {error_breakpoints}")
    if not 1 <= threshold <= length:
        raise InputError(f"FIKM amplification: need 1 <= threshold <= {length}, got {threshold}")
    values = dict(RHO_SINGLETONS if singletons is None else singletons)
    missing = sorted(set(RHO_SINGLETONS) - set(values))
    if missing:
        raise InputError(f"FIKM amplification: missing ρ singletons {missing}")
    on_row = tuple(str(v) for v in on_row)
    if len(on_row) != 3 or not set(on_row) <= set(RHO_SINGLETONS):
        raise InputError(f"FIKM amplification: Table 9's ON row needs 3 singleton names "
                         f"({', '.join(RHO_SINGLETONS)}), got {on_row!r}")
    table = {"OFF": TABLE_9["OFF"], "ON": on_row}
    err = InputVariable(
        "error",
        (0.0, 2.0 * e3),
        (
            Term("S", LeftShoulder(e1, e2)),
            Term("M", Triangle(e1, e2, e3)),
            Term("B", RightShoulder(e2, e3)),
        ),
    )
    if ramp:
        osc_terms = (
            Term("OFF", LeftShoulder(threshold - 1.0, threshold + 1.0)),
            Term("ON", RightShoulder(threshold - 1.0, threshold + 1.0)),
        )
    else:
        osc_terms = (
            Term("OFF", Rectangle(0.0, threshold - 0.5)),
            Term("ON", Rectangle(threshold - 0.5, float(length))),
        )
    osc = InputVariable("oscillation", (0.0, float(length)), osc_terms)
    top = max(values.values())
    rho = OutputVariable(
        "rho",
        (0.0, 1.5 * top),
        tuple(Term(name, Singleton(float(values[name]))) for name in RHO_SINGLETONS),
        defuzzifier="wa",
        default=1.0,
    )
    rules = tuple(
        Rule(And(Is("oscillation", o), Is("error", e)), (("rho", table[o][k]),))
        for o in ("OFF", "ON")
        for k, e in enumerate(("S", "M", "B"))
    )
    block = RuleBlock("table9", rules, and_op="prod", activation="prod", accumulation="sum")
    return Controller("amplification", (err, osc), (rho,), (block,))


def element_tables(ctl: Controller) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Compiled (c grid, dx grid, dθ table (len(c), len(dx))) of an element controller."""
    for name in ("c", "dx"):
        if name not in ctl.input_names:
            raise InputError(f"element mapping {ctl.name!r} needs inputs 'c' and 'dx'")
    if len(ctl.output_names) != 1:
        raise InputError(f"element mapping {ctl.name!r} must have one output (dθ)")
    compiled = ctl.compile()
    ic, idx = ctl.input_names.index("c"), ctl.input_names.index("dx")
    table = np.asarray(compiled.tables[ctl.output_names[0]], dtype=float)
    if ctl.input_names.index("c") != 0:
        table = table.T
    return (
        np.ascontiguousarray(compiled.grids[ic], dtype=float),
        np.ascontiguousarray(compiled.grids[idx], dtype=float),
        np.ascontiguousarray(table),
    )


def amplification_tables(ctl: Controller, length: int) -> tuple[np.ndarray, ...]:
    """(error grid, flag-count grid 0…length, ρ table) sampled from the compiled controller.

    The flag count is an integer, so ρ is tabulated at n = 0, 1, …, length exactly (a crisp
    OFF/ON step between integers needs no interpolation) and at the compiled error grid.
    """
    for name in ("error", "oscillation"):
        if name not in ctl.input_names:
            raise InputError(f"amplification {ctl.name!r} needs inputs 'error' and 'oscillation'")
    compiled = ctl.compile()
    e_grid = np.ascontiguousarray(compiled.grids[ctl.input_names.index("error")], dtype=float)
    n_grid = np.arange(length + 1, dtype=float)
    out = compiled.evaluate({"error": e_grid[:, None], "oscillation": n_grid[None, :]})
    table = np.asarray(out[ctl.output_names[0]], dtype=float)
    return e_grid, n_grid, np.ascontiguousarray(table)


@lru_cache(maxsize=32)
def default_tables(s: float, c_small: float, c_medium: float, error_breakpoints: tuple,
                   singletons: tuple, threshold: int, length: int, ramp: bool,
                   ratio: float = 2.0, on_row: tuple = TABLE_9["ON"]):
    """Cached compiled tables of the programmatic controllers for one parameter set."""
    element = element_tables(element_controller(s, c_small, c_medium, ratio))
    amp = amplification_tables(
        amplification_controller(error_breakpoints, dict(singletons), threshold, length, ramp,
                                 on_row),
        length,
    )
    return element, amp
