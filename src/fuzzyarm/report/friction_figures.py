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
    from fuzzyarm.infra.files import save_figure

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


def plot_map(verdicts: list[dict], grid, path: str | os.PathLike, best: dict | None = None,
             default: dict | None = None) -> Path:
    """Heat map of the friction map: one panel per (sensor, friction model), encoder
    resolution against servo rate, colour = consistency score (decades off the report's
    Tables 3–6; darker = closer), ✓ where joint 1's ordering fuzzy < PID < PD holds at 5 s,
    ✗ where it does not, a hatch where a controller is infeasible; the most consistent set
    framed in red, the default in white.

    verdicts: :func:`fuzzyarm.experiments.friction.map.judge` rows; grid: (name, values)."""
    plt = _pyplot()
    values = dict(grid)
    bits, rates = values["encoder_bits"], values["control_rate"]
    sensors, models = values["sensor"], values["friction_model"]
    scores = [v["score"] for v in verdicts]
    lo, hi = (min(scores), max(scores)) if scores else (0.0, 1.0)
    fig, axes = plt.subplots(len(sensors), len(models), squeeze=False,
                             figsize=(3.6 * len(models) + 1.2, 2.9 * len(sensors)),
                             constrained_layout=True)
    image = None
    for r, sensor in enumerate(sensors):
        for c, model in enumerate(models):
            ax = axes[r][c]
            grid_scores = np.full((len(bits), len(rates)), np.nan)
            for v in verdicts:
                s = v["set"]
                if s["sensor"] == sensor and s["friction_model"] == model:
                    i, k = bits.index(s["encoder_bits"]), rates.index(s["control_rate"])
                    grid_scores[i, k] = v["score"]
                    ax.text(k, i, "✓" if v["order_5s"] else "✗", ha="center", va="center",
                            color="white" if v["score"] < (lo + hi) / 2 else "black",
                            fontsize=11)
                    if not v["feasible"]:
                        ax.add_patch(plt.Rectangle((k - 0.5, i - 0.5), 1, 1, fill=False,
                                                   hatch="//", lw=0))
                    for mark, colour in ((best, "red"), (default, "white")):
                        if mark and all(s[key] == mark[key] for key in mark):
                            ax.add_patch(plt.Rectangle((k - 0.46, i - 0.46), 0.92, 0.92,
                                                       fill=False, ec=colour, lw=2.2))
            image = ax.imshow(grid_scores, origin="lower", cmap="viridis", vmin=lo, vmax=hi,
                              aspect="auto")
            ax.set_xticks(range(len(rates)), [f"{x:g}" for x in rates])
            ax.set_yticks(range(len(bits)), [f"2^{b:g}" for b in bits])
            ax.set_title(f"{sensor}-side encoder, {model}", fontsize=9)
            if r == len(sensors) - 1:
                ax.set_xlabel("servo rate [Hz]")
            if c == 0:
                ax.set_ylabel("encoder counts/rev")
    if image is not None:
        fig.colorbar(image, ax=axes, label="decades off Tables 3–6 (lower = closer)",
                     shrink=0.85)
    fig.suptitle("Where the report's friction results hold (✓: fuzzy < PID < PD, joint 1, "
                 "5 s; red: most consistent, white: default)", fontsize=9)
    return _save(fig, path, plt)


def _factor(value: float) -> str:
    """A limit factor as a tick label (inf: no limit)."""
    return "none" if np.isinf(value) else f"×{value:g}"


def plot_limits(verdicts: list[dict], path: str | os.PathLike) -> Path:
    """The map's policy axes at the default plant set: one panel per compensation form
    (band τ0·sgn(e), reference τ0·sgn(v_ref)), rest-stiffness limit against ripple limit
    (factors of today's; none: only the hunting check), colour = consistency score (decades
    off Tables 3–6), the marks say where joint 1's fuzzy < PID < PD holds at 5 s and at 10 s
    (✓/✗ each), a hatch where a controller is infeasible.

    verdicts: :func:`fuzzyarm.experiments.friction.map.judge` rows at one plant set."""
    plt = _pyplot()
    forms = list(dict.fromkeys(v["set"]["compensation"] for v in verdicts))
    stiffness = sorted({v["set"]["stiffness_limit"] for v in verdicts})
    ripple = sorted({v["set"]["ripple_limit"] for v in verdicts})
    scores = [v["score"] for v in verdicts]
    lo, hi = (min(scores), max(scores)) if scores else (0.0, 1.0)
    fig, axes = plt.subplots(1, len(forms), squeeze=False,
                             figsize=(0.9 * len(stiffness) * len(forms) + 2.4,
                                      0.8 * len(ripple) + 1.6), constrained_layout=True)
    image = None
    for c, form in enumerate(forms):
        ax = axes[0][c]
        grid_scores = np.full((len(ripple), len(stiffness)), np.nan)
        for v in verdicts:
            s = v["set"]
            if s["compensation"] != form:
                continue
            i, k = ripple.index(s["ripple_limit"]), stiffness.index(s["stiffness_limit"])
            grid_scores[i, k] = v["score"]
            marks = ("✓" if v["order_5s"] else "✗") + ("✓" if v["order_10s"] else "✗")
            ax.text(k, i, marks, ha="center", va="center", fontsize=10,
                    color="white" if v["score"] < (lo + hi) / 2 else "black")
            if not v["feasible"]:
                ax.add_patch(plt.Rectangle((k - 0.5, i - 0.5), 1, 1, fill=False, hatch="//",
                                           lw=0))
        image = ax.imshow(grid_scores, origin="lower", cmap="viridis", vmin=lo, vmax=hi,
                          aspect="auto")
        ax.set_xticks(range(len(stiffness)), [_factor(x) for x in stiffness])
        ax.set_yticks(range(len(ripple)), [_factor(x) for x in ripple])
        ax.set_title(f"compensation: {form}", fontsize=9)
        ax.set_xlabel("rest-stiffness limit")
        if c == 0:
            ax.set_ylabel("ripple limit")
    if image is not None:
        fig.colorbar(image, ax=axes, label="decades off Tables 3–6", shrink=0.85)
    fig.suptitle("The limits at the default plant set (marks: fuzzy < PID < PD on joint 1 "
                 "at 5 s, at 10 s)", fontsize=9)
    return _save(fig, path, plt)
