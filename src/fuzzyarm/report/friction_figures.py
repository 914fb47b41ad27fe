"""Figures of the friction study (like the report's lost Figures 11 and 12).

Plain data in, a PNG/SVG/PDF out (Agg backend); no physics here.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

_NAMES = {"pd": "PD", "pid": "PID", "fuzzy-e": "Fuzzy error-only", "fuzzy-evd": "Fuzzy e+v_ref",
          "fuzzy-tune": "Fuzzy-tuning PD"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_steady_state(rows: list[dict], report: dict, path: str | os.PathLike,
                      duration: float = 5.0) -> Path:
    """Figure-11-like bars: steady-state error [deg] per joint (log scale), simulated (solid)
    beside the report's value (hatched), for PD, PID and fuzzy error-only.

    rows: study rows (controller, duration, joint, direction, steady_state_error_deg);
    report: {duration: {controller: {joint: (n1n2, n2n1, avg)}}}.
    """
    plt = _pyplot()
    controllers = ("pd", "pid", "fuzzy-e")
    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    width = 0.13
    for i, c in enumerate(controllers):
        sim = [np.mean([r["steady_state_error_deg"] for r in rows if r["controller"] == c
                        and r["duration"] == duration and r["joint"] == j]) for j in (1, 2, 3)]
        rep = [report[duration][c][j][2] for j in (1, 2, 3)]
        x = np.arange(3) + (2 * i - 2.5) * width
        bars = ax.bar(x, sim, width, label=f"{_NAMES[c]} (simulated)", color=f"C{i}")
        ax.bar(x + width, rep, width, label=f"{_NAMES[c]} (report)", color=f"C{i}",
               alpha=0.35, hatch="//", edgecolor=bars[0].get_facecolor())
    ax.axhline(0.5, color="k", lw=0.8, ls="--", label="report's 0.5° limit")
    ax.set_yscale("log")
    ax.set_xticks(np.arange(3), ["joint 1", "joint 2", "joint 3"])
    ax.set_ylabel("steady-state error at 15 s [deg]")
    ax.set_title(f"Steady-state error, {duration:g}-s node-to-node motion (mean of both ways)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return _save(fig, path, plt)


def plot_error_histories(logs: dict[str, list[dict]], path: str | os.PathLike, joint: int = 1,
                         direction: str = "N1->N2") -> Path:
    """Figure-12-like: joint position error [deg] against time [s] for several controllers.

    logs: controller → rows with arrays t [s], e [rad] (``keep_log=True`` study rows).
    """
    plt = _pyplot()
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    for i, (c, rows) in enumerate(logs.items()):
        row = next(r for r in rows if r["joint"] == joint and r["direction"] == direction)
        e = np.degrees(row["e"])
        ax.plot(row["t"], e, color=f"C{i}", lw=1.0, label=_NAMES.get(c, c))
        zoom.plot(row["t"], e, color=f"C{i}", lw=1.0)
    ax.set_ylabel("error [deg]")
    ax.set_title(f"Joint {joint} position error, {direction.replace('->', '→')}, 5-s motion")
    ax.legend(fontsize=8)
    zoom.set_ylim(-0.1, 0.1)
    zoom.axhline(0, color="k", lw=0.5)
    zoom.set_ylabel("error [deg], zoom")
    zoom.set_xlabel("time [s]")
    fig.tight_layout()
    return _save(fig, path, plt)


def _save(fig, path, plt) -> Path:
    """Write the figure atomically (.png/.svg/.pdf by extension) and release it."""
    from fuzzyarm.files import save_figure

    try:
        return save_figure(fig, path, dpi=120)
    finally:
        plt.close(fig)


def plot_run(rows: list[dict], path: str | os.PathLike, title: str = "") -> Path:
    """Errors [deg] of joints 1–3 against time [s], one panel per direction."""
    plt = _pyplot()
    directions = list(dict.fromkeys(r["direction"] for r in rows))
    fig, axes = plt.subplots(len(directions), 1, figsize=(7.5, 2.6 * len(directions)),
                             sharex=True, squeeze=False)
    for ax, d in zip(axes[:, 0], directions, strict=True):
        for r in rows:
            if r["direction"] == d:
                ax.plot(r["t"], np.degrees(r["e"]), lw=1.0, label=f"joint {r['joint']}")
        ax.set_ylabel("error [deg]")
        ax.set_title(f"{title} {d.replace('->', '→')}".strip(), fontsize=9)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    return _save(fig, path, plt)
