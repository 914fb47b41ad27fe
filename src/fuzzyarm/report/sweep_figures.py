"""Summary figures of sweeps: error distributions per IK method, heat maps over plant grids."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fuzzyarm.infra.files import save_figure
from fuzzyarm.report.sim_plots import PathLike, new_figure


def _finite(values) -> np.ndarray:
    arr = np.array([np.nan if v is None else v for v in values], dtype=float)
    return arr[np.isfinite(arr)]


def fikm_distributions(rows: list[dict], path: PathLike, title: str = "") -> Path:
    """Histograms (log bins) of the max and integral error per method, with status counts."""
    fig = new_figure(9.0, 3.4)
    axes = fig.subplots(1, 2)
    methods = list(dict.fromkeys(r["method"] for r in rows if r.get("status") != "error"))
    for ax, key, unit in ((axes[0], "max_error", "in"), (axes[1], "integral_error", "in·s")):
        values = {m: _finite(r[key] for r in rows if r.get("method") == m) for m in methods}
        positive = np.concatenate([v[v > 0] for v in values.values()] or [np.ones(1)])
        lo, hi = max(positive.min(), 1e-12), max(positive.max(), positive.min() * 10)
        bins = np.geomspace(lo, hi, 40)
        for m in methods:
            ok = sum(r.get("status") == "ok" for r in rows if r.get("method") == m)
            ax.hist(np.clip(values[m], lo, hi), bins=bins, histtype="step", lw=1.4,
                    label=f"{m} ({ok}/{len(values[m])} ok)")
        ax.set_xscale("log")
        ax.set_xlabel(f"{key.replace('_', ' ')} [{unit}]")
        ax.set_ylabel("trajectories")
    axes[0].legend(fontsize=7)
    fig.suptitle(title or "FIKM sweep: error distributions per method", fontsize=10)
    return save_figure(fig, path)


def friction_heatmaps(rows: list[dict], params: list[str], path: PathLike,
                      metric: str = "ss_deg_j1", label: str = "joint-1 steady state [deg]"
                      ) -> Path:
    """``metric`` per controller over the first two grid parameters (a heat map; the mean over
    any further parameters), a line over one, bars without any."""
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    good = [r for r in rows if r.get("status") == "ok"]
    fig = new_figure(3.6 * max(len(controllers), 1), 3.4)
    axes = np.atleast_1d(fig.subplots(1, max(len(controllers), 1)))
    for ax, name in zip(axes, controllers, strict=False):
        mine = [r for r in good if r["controller"] == name]
        if len(params) >= 2:
            xs = sorted({r[params[0]] for r in mine}, key=str)
            ys = sorted({r[params[1]] for r in mine}, key=str)
            grid = np.full((len(ys), len(xs)), np.nan)
            for i, y in enumerate(ys):
                for j, x in enumerate(xs):
                    cell = _finite(r[metric] for r in mine
                                   if r[params[0]] == x and r[params[1]] == y)
                    if len(cell):
                        grid[i, j] = cell.mean()
            positive = grid[np.isfinite(grid) & (grid > 0)]
            if len(positive):
                from matplotlib.colors import LogNorm

                image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                                  norm=LogNorm(positive.min(), max(positive.max(),
                                                                   positive.min() * 1.01)))
                fig.colorbar(image, ax=ax, label=label)
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if np.isfinite(grid[i, j]):
                        ax.text(j, i, f"{grid[i, j]:.2g}", ha="center", va="center",
                                fontsize=6, color="white")
            ax.set_xticks(range(len(xs)), [f"{x:g}" if isinstance(x, float) else str(x)
                                           for x in xs], fontsize=7)
            ax.set_yticks(range(len(ys)), [f"{y:g}" if isinstance(y, float) else str(y)
                                           for y in ys], fontsize=7)
            ax.set_xlabel(params[0])
            ax.set_ylabel(params[1])
        elif len(params) == 1:
            xs = sorted({r[params[0]] for r in mine}, key=str)
            ys = [np.mean(_finite(r[metric] for r in mine if r[params[0]] == x)) for x in xs]
            ax.plot(range(len(xs)), ys, "o-")
            ax.set_xticks(range(len(xs)), [f"{x:g}" if isinstance(x, float) else str(x)
                                           for x in xs], fontsize=7)
            ax.set_yscale("log")
            ax.set_xlabel(params[0])
            ax.set_ylabel(label)
        else:
            ax.bar([0], [np.mean(_finite(r[metric] for r in mine))])
            ax.set_ylabel(label)
        ax.set_title(name, fontsize=9)
    fig.suptitle(f"Friction sweep: {label}", fontsize=10)
    return save_figure(fig, path)
