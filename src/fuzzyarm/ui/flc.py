"""The FLC part's logic, without a browser: load, inspect, evaluate, edit, save, compile.

Everything goes through the engine's public names (:mod:`fuzzyarm.fuzzy`): the readers and
writers, ``Controller.evaluate`` (what ``fuzzyarm flc eval`` prints), the plan's rule
strengths, ``parse_rule`` and ``Controller.compile`` (summarised as ``fuzzyarm flc compile
--json`` does). An edit builds a new, validated controller; a rejected edit leaves the old one.
"""

from __future__ import annotations

import dataclasses
import io
import math
from dataclasses import dataclass

import numpy as np

from fuzzyarm.fuzzy import (
    Controller,
    Function,
    Linear,
    MembershipFunction,
    PiecewiseLinear,
    Singleton,
    dumps_fcl,
    dumps_fis,
    dumps_fll,
    load,
    loads_fcl,
    loads_fis,
    loads_fll,
    parse_rule,
)
from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.infra.shipped import CONTROLLERS, controller
from fuzzyarm.ui.files import MAX_TEXT_UPLOAD, check_upload, text_of

FORMATS = {".fcl": (loads_fcl, dumps_fcl), ".fis": (loads_fis, dumps_fis),
           ".fll": (loads_fll, dumps_fll)}
"""Controller file types: extension → (reader, writer)."""
SHIPPED = tuple(CONTROLLERS)
"""The shipped controllers' names."""


def load_shipped(name: str) -> Controller:
    """A shipped controller by name (``fuzzyarm flc examples``)."""
    return load(controller(name))


def load_upload(name: str, content: bytes) -> Controller:
    """A controller from an uploaded FCL, FIS or FLL file, parsed in memory (size-checked;
    the readers' own nesting limits apply)."""
    suffix = check_upload(name, content, tuple(FORMATS), MAX_TEXT_UPLOAD)
    return FORMATS[suffix][0](text_of(name, content), file=name)


def dumps(ctl: Controller, suffix: str) -> str:
    """The controller as the text of a ``suffix`` file (``DefinitionError`` if that format
    cannot express it)."""
    if suffix not in FORMATS:
        raise InputError(f"save a controller as {', '.join(FORMATS)}, not {suffix!r}")
    return FORMATS[suffix][1](ctl)


# ---- inspection ---------------------------------------------------------------------------
def axis(var, points: int = 401) -> np.ndarray:
    """Points across a variable's range, with every singleton value and piecewise-linear
    corner included (so spikes and corners are drawn where they are)."""
    lo, hi = var.range
    extra = []
    for t in var.terms:
        if isinstance(t.mf, Singleton):
            extra.append(t.mf.value)
        elif isinstance(t.mf, MembershipFunction) and t.mf.piecewise_linear:
            extra.extend(x for x, _ in t.mf.points())
    x = np.concatenate([np.linspace(lo, hi, points), np.asarray(extra, dtype=float)])
    return np.unique(x[(x >= lo) & (x <= hi)]) if hi > lo else np.array([lo])


def term_curves(var, points: int = 401) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(x, {term: degrees}) of a variable's membership functions; terms that are not
    membership functions (TSK constants, linear and formula consequents) are left out."""
    x = axis(var, points)
    return x, {t.name: np.asarray(t.mf(x), dtype=float) for t in var.terms
               if isinstance(t.mf, MembershipFunction)}


def rule_lines(ctl: Controller) -> list[str]:
    """Every rule as text, all blocks in order (the order of :func:`evaluate`'s degrees)."""
    return [str(rule) for rule in ctl.rules]


def centre(var) -> float:
    """The middle of a variable's range (the sliders' start)."""
    return 0.5 * (var.range[0] + var.range[1])


@dataclass(frozen=True)
class Evaluation:
    """Crisp ``outputs`` for one input point and the firing strength of every rule
    (``degrees``, in :func:`rule_lines` order; None where the engine's general path
    evaluates the controller, ``reason`` says why)."""

    outputs: dict[str, float]
    degrees: np.ndarray | None
    reason: str = ""

    def fired(self) -> list[tuple[int, float]]:
        """(rule index, degree) of the rules that fire (degree > 0), strongest first."""
        if self.degrees is None:
            return []
        order = np.argsort(-self.degrees, kind="stable")
        return [(int(k), float(self.degrees[k])) for k in order if self.degrees[k] > 0]


def evaluate(ctl: Controller, inputs: dict[str, float]) -> Evaluation:
    """The outputs at ``inputs`` {name: value} (exactly ``Controller.evaluate``, as ``flc
    eval`` runs it) and the rule strengths at the same point."""
    values = {name: float(inputs[name]) for name in ctl.input_names}
    outputs = ctl.evaluate(values)
    plan = ctl.plan()
    if plan.general_reason:
        return Evaluation(outputs, None, plan.general_reason)
    cols, _, _ = plan.prepare(values)
    return Evaluation(outputs, np.asarray(plan.strengths(cols), dtype=float)[:, 0])


def surface(ctl: Controller, x_name: str, y_name: str | None, output: str,
            held: dict[str, float], points: int = 41):
    """The output over a grid of input ``x_name`` (and ``y_name``; None: a curve), the other
    inputs held at ``held`` (their range centre when missing): (xs, ys, values (len(ys),
    len(xs))) or (xs, None, values)."""
    xv = ctl.variable(x_name)
    if output not in ctl.output_names:
        raise InputError(f"unknown output {output!r} (outputs: {', '.join(ctl.output_names)})")
    xs = np.linspace(*xv.range, 4 * points if y_name is None else points)
    others = {v.name: float(held.get(v.name, centre(v))) for v in ctl.inputs
              if v.name not in (x_name, y_name)}
    if y_name is None:
        return xs, None, np.asarray(ctl.evaluate({**others, x_name: xs})[output], float)
    if y_name == x_name:
        raise InputError("choose two different inputs for the surface")
    ys = np.linspace(*ctl.variable(y_name).range, points)
    gx, gy = np.meshgrid(xs, ys)
    values = ctl.evaluate({**others, x_name: gx, y_name: gy})[output]
    return xs, ys, np.asarray(values, dtype=float)


def surface_image(xs: np.ndarray, ys: np.ndarray, values: np.ndarray, x_label: str,
                  y_label: str, title: str, size: tuple[float, float] = (5.0, 3.8)
                  ) -> np.ndarray:
    """An RGB picture (H, W, 3) of a control surface: heat map, contours, colour bar."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=90)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(xs, ys, values, shading="auto", cmap="RdBu_r")
    if np.ptp(values) > 0:
        ax.contour(xs, ys, values, levels=10, colors="k", linewidths=0.5, alpha=0.6)
    fig.colorbar(mesh, ax=ax)
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.canvas.print_rgba(buf)
    width, height = fig.canvas.get_width_height()
    return np.frombuffer(buf.getvalue(), np.uint8).reshape(height, width, 4)[..., :3].copy()


# ---- editing ------------------------------------------------------------------------------
def term_kind(mf) -> str:
    """What a term's parameter field holds, e.g. ``Triangle (a b c)``."""
    if isinstance(mf, Function):
        return "Function (formula)"
    if isinstance(mf, PiecewiseLinear):
        return "PiecewiseLinear (x y pairs)"
    if isinstance(mf, Linear):
        return "Linear (coefficients…, constant)"
    return f"{type(mf).__name__} ({' '.join(f.name for f in dataclasses.fields(mf))})"


def term_text(mf) -> str:
    """A term's parameters as the editor shows them: numbers separated by spaces (a formula
    as its text)."""
    if isinstance(mf, Function):
        return mf.formula
    if isinstance(mf, PiecewiseLinear):
        numbers = [v for point in mf.points() for v in point]
    elif isinstance(mf, Linear):
        numbers = [*mf.coefficients, mf.constant]
    else:
        numbers = [getattr(mf, f.name) for f in dataclasses.fields(mf)]
    return " ".join(f"{float(v):.6g}" for v in numbers)


def _numbers(text: str) -> list[float]:
    try:
        values = [float(part) for part in text.replace(",", " ").split()]
    except ValueError:
        raise InputError(f"term parameters: expected numbers, got {text!r}") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise InputError(f"term parameters: expected finite numbers, got {text!r}")
    return values


def rebuilt(mf, text: str):
    """A term function of ``mf``'s type with the parameters in ``text`` (see
    :func:`term_text`); the type's own checks apply."""
    if isinstance(mf, Function):
        return Function(text.strip())
    values = _numbers(text)
    if isinstance(mf, PiecewiseLinear):
        if len(values) % 2:
            raise InputError("PiecewiseLinear: give x y pairs")
        return PiecewiseLinear(list(zip(values[::2], values[1::2], strict=True)))
    if isinstance(mf, Linear):
        if len(values) != len(mf.coefficients) + 1:
            raise InputError(f"Linear: give {len(mf.coefficients)} coefficients and a constant")
        return Linear(tuple(values[:-1]), values[-1])
    names = [f.name for f in dataclasses.fields(mf)]
    if len(values) != len(names):
        raise InputError(f"{type(mf).__name__}: give {len(names)} numbers ({' '.join(names)})")
    return type(mf)(*values)


def with_term(ctl: Controller, variable: str, term: str, text: str) -> Controller:
    """``ctl`` with the parameters of ``variable``'s ``term`` replaced (validated whole)."""
    var = ctl.variable(variable)
    var.term(term)  # an unknown term is named in the error
    new_terms = tuple(dataclasses.replace(t, mf=rebuilt(t.mf, text)) if t.name == term else t
                      for t in var.terms)
    new_var = dataclasses.replace(var, terms=new_terms)
    if variable in ctl.input_names:
        return dataclasses.replace(ctl, inputs=tuple(new_var if v.name == variable else v
                                                     for v in ctl.inputs))
    return dataclasses.replace(ctl, outputs=tuple(new_var if v.name == variable else v
                                                  for v in ctl.outputs))


def with_rule(ctl: Controller, index: int, text: str) -> Controller:
    """``ctl`` with rule ``index`` (over all blocks) replaced by ``text`` (``IF … THEN …``),
    removed when ``text`` is empty, or appended to the last block when ``index`` is the rule
    count."""
    count = len(ctl.rules)
    if not (isinstance(index, int) and 0 <= index <= count):
        raise InputError(f"rule number must be 1 … {count + 1}, got {index + 1}")
    text = text.strip()
    if not text and index == count:
        raise InputError("type the new rule (IF … THEN …)")
    rule = parse_rule(text, file="rule editor") if text else None
    blocks, k = [], 0
    for b, block in enumerate(ctl.blocks):
        rules = list(block.rules)
        here = index - k
        if 0 <= here < len(rules):
            rules[here:here + 1] = [rule] if rule is not None else []
        elif index == count and b == len(ctl.blocks) - 1:
            rules.append(rule)
        k += len(block.rules)
        blocks.append(dataclasses.replace(block, rules=tuple(rules)))
    if not ctl.blocks:
        raise DefinitionError(f"controller {ctl.name!r} has no rule block to add a rule to")
    return dataclasses.replace(ctl, blocks=tuple(blocks))


def compile_summary(ctl: Controller, resolution: int = 201) -> dict:
    """``fuzzyarm flc compile --json`` for ``ctl``: its evaluator kind and the table's
    measured max error against the interpreter."""
    from fuzzyarm.cli.flc_compile import summary

    if not (isinstance(resolution, int) and resolution >= 2):
        raise InputError(f"resolution must be at least 2, got {resolution!r}")
    return summary(ctl, ctl.compile(resolution=resolution))
