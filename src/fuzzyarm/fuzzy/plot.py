"""Figures of a controller: membership functions and the control surface (PNG/SVG/PDF).

matplotlib is imported inside the functions (with the "Agg" backend), so importing this module
is cheap. Files are written atomically; the format follows the file extension.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import Constant, Linear, Singleton
from fuzzyarm.fuzzy.model import WEIGHTED
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.files import save_figure

__all__ = ["plot_memberships", "plot_surface"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _axis_points(var, n: int = 801) -> np.ndarray:
    lo, hi = var.range
    pts = [np.linspace(lo, hi, n)]
    for t in var.terms:
        if getattr(t.mf, "piecewise_linear", False):
            pts.append([p[0] for p in t.mf.points() if lo <= p[0] <= hi])
    return np.unique(np.concatenate(pts))


def plot_memberships(ctl: Controller, path: str | os.PathLike) -> Path:
    """One panel per variable (inputs, then outputs) with a curve or stem per term (TSK
    ``Linear``/``Function`` consequents, functions of the inputs, are named, not drawn)."""
    plt = _pyplot()
    variables = ctl.inputs + ctl.outputs
    fig, axes = plt.subplots(len(variables), 1, figsize=(7, 2.2 * len(variables)), squeeze=False)
    for ax, var in zip(axes[:, 0], variables, strict=True):
        x = _axis_points(var)
        weighted = var in ctl.outputs and var.defuzzifier in WEIGHTED
        functions = []  # TSK consequents: functions of the inputs, no curve over this axis
        for k, t in enumerate(var.terms):
            color = f"C{k % 10}"
            if isinstance(t.mf, Singleton | Constant):
                ax.vlines(t.mf.value, 0, 1, color=color, lw=2)
                ax.plot([t.mf.value], [1], "o", color=color)
                ax.annotate(t.name, (t.mf.value, 1.02), ha="center", fontsize=8)
            elif isinstance(t.mf, Linear) or (weighted and isinstance(t.mf, Function)):
                functions.append(t.name)
            else:
                ax.plot(x, t.mf(x), color=color, label=t.name)
        if functions:
            ax.text(
                0.99, 0.9, "functions of the inputs (not drawn): " + ", ".join(functions),
                transform=ax.transAxes, fontsize=7, ha="right", va="top",
            )  # fmt: skip
        kind = "input" if var in ctl.inputs else f"output, {var.defuzzifier}"
        ax.set_title(f"{var.name} ({kind})", fontsize=10)
        ax.set_xlim(*var.range)
        ax.set_ylim(-0.03, 1.12)
        ax.set_ylabel("degree")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(
                fontsize=7,
                ncol=min(len(var.terms), 9),
                loc="upper center",
                bbox_to_anchor=(0.5, -0.18),
                frameon=False,
            )
    fig.suptitle(f"{ctl.name}: membership functions", fontsize=11)
    fig.tight_layout()
    try:
        return save_figure(fig, path, bbox_inches="tight")
    finally:
        plt.close(fig)


def plot_surface(
    ctl: Controller, path: str | os.PathLike, output: str | None = None, points: int = 201
) -> Path:
    """Control curve (one input) or heat map with contours (first two inputs; others held at
    their range centre) of ``output`` (default: the first output), ``points`` per axis."""
    plt = _pyplot()
    output = output or ctl.output_names[0]
    if output not in ctl.output_names:
        raise InputError(f"unknown output {output!r} (outputs: {', '.join(ctl.output_names)})")
    fixed = {v.name: 0.5 * (v.range[0] + v.range[1]) for v in ctl.inputs[2:]}
    if len(ctl.inputs) == 1:
        var = ctl.inputs[0]
        x = _axis_points(var, points * 4)
        u = ctl.evaluate({var.name: x})[output]
        fig, ax = plt.subplots(figsize=(6, 3.6))
        ax.plot(x, u, lw=2)
        ax.set_xlabel(var.name)
        ax.set_ylabel(output)
        ax.grid(alpha=0.3)
    else:
        v0, v1 = ctl.inputs[:2]
        x0 = np.linspace(*v0.range, points)
        x1 = np.linspace(*v1.range, points)
        g0, g1 = np.meshgrid(x0, x1, indexing="ij")
        u = ctl.evaluate({v0.name: g0, v1.name: g1, **fixed})[output]
        fig, ax = plt.subplots(figsize=(6, 4.6))
        mesh = ax.pcolormesh(x1, x0, u, shading="auto", cmap="RdBu_r")
        ax.contour(x1, x0, u, levels=12, colors="k", linewidths=0.5, alpha=0.6)
        fig.colorbar(mesh, ax=ax, label=output)
        ax.set_xlabel(v1.name)
        ax.set_ylabel(v0.name)
    held = ", ".join(f"{k} = {v:g}" for k, v in fixed.items())
    ax.set_title(f"{ctl.name}: {output}" + (f" ({held})" if held else ""), fontsize=10)
    fig.tight_layout()
    try:
        return save_figure(fig, path, bbox_inches="tight")
    finally:
        plt.close(fig)
