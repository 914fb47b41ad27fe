"""Figures of one simulation run: path with the arm, errors vs time, joints vs time.

Each function takes a ``SimResult`` (fresh or loaded from disk) and writes a PNG or SVG
(by extension) atomically. The arm is drawn when its ``Robot`` is given or the result's
robot is a preset. Lengths in inches, angles in radians, time in seconds.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fuzzyarm.infra.files import save_figure
from fuzzyarm.sim.result import SimResult

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from fuzzyarm.kinematics import Robot

PathLike = str | os.PathLike

AXIS_NAMES = "xyz"


def new_figure(width: float, height: float) -> Figure:
    """A matplotlib ``Figure`` of ``width`` × ``height`` inches (object API: no pyplot state,
    no screen needed)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _robot_for(result: SimResult, robot: Robot | None) -> Robot | None:
    if robot is not None:
        return robot
    from fuzzyarm.kinematics import PRESETS, preset

    return preset(result.robot_name) if result.robot_name in PRESETS else None


def _is_3d(result: SimResult) -> bool:
    return len(result.position_rows) == 3


def _path_axes(fig, result: SimResult, *grid):
    return fig.add_subplot(*grid, projection="3d" if _is_3d(result) else None)


def draw_path(ax: Axes, result: SimResult, robot: Robot | None = None,
              instants: int = 5) -> None:
    """Reference (dashed) and actual path (2-D, or 3-D axes for 3 position rows); the arm at
    ``instants`` evenly spaced times in [0, t_set]."""
    rows = list(result.position_rows)
    robot = _robot_for(result, robot)
    t_set = float(result.config.get("t_set", result.t[-1]))
    if robot is not None:
        cart = [robot.cartesian[r] for r in rows]
        picks = np.unique(np.searchsorted(result.t, np.linspace(0, t_set, instants) - 1e-9))
        picks = picks[picks < len(result.t)]
        for i, k in enumerate(picks):
            pts = robot.joint_positions(result.q[k])[:, cart]
            shade = 0.75 - 0.55 * i / max(len(picks) - 1, 1)
            ax.plot(*pts.T, "-o", color=str(shade), lw=1.5, ms=3, zorder=1,
                    label="arm" if i == 0 else None)
            if len(rows) == 2:
                ax.annotate(f"{result.t[k]:.2f} s", pts[-1], fontsize=7, color="0.3",
                            xytext=(4, -10), textcoords="offset points")
    labels = [AXIS_NAMES[robot.cartesian[r]] if robot is not None else f"x{r}" for r in rows]
    ax.plot(*result.x[:, rows].T, color="tab:red", lw=2.0, alpha=0.8, label="actual", zorder=2)
    ax.plot(*result.x_ref[:, rows].T, "--", color="tab:blue", lw=1.2, label="reference",
            zorder=3)
    ax.plot(*result.x_ref[0, rows, None], "o", color="tab:green", ms=5, label="start", zorder=4)
    ax.plot(*result.x_ref[-1, rows, None], "*", color="tab:purple", ms=10, label="target",
            zorder=4)
    ax.set_xlabel(f"{labels[0]} [in]")
    ax.set_ylabel(f"{labels[1]} [in]")
    if len(rows) == 3:
        ax.set_zlabel(f"{labels[2]} [in]")
        ax.set_box_aspect(np.ptp(np.vstack([result.x[:, rows], [[0, 0, 0]]]), axis=0) + 1.0,
                          zoom=0.8)
    else:
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    ax.set_title(f"{result.robot_name} / {result.method}: path")
    ax.legend(fontsize=7, loc="best")


def draw_errors(ax: Axes, result: SimResult) -> None:
    """Per-axis position error x_ref − x and its magnitude vs time; t_set marked."""
    err = result.error
    for i, r in enumerate(result.position_rows):
        ax.plot(result.t, err[:, i], lw=1.1, label=f"e_{AXIS_NAMES[r] if r < 3 else r}")
    ax.plot(result.t, np.linalg.norm(err, axis=1), color="k", lw=0.8, alpha=0.6, label="|e|")
    ax.axvline(result.config.get("t_set", result.t[-1]), color="0.5", ls=":", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("error [in]")
    ax.set_title(f"tracking error ({result.status})")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)


def draw_joints(ax: Axes, result: SimResult) -> None:
    """Joint angles [rad] vs time."""
    for j in range(result.q.shape[1]):
        ax.plot(result.t, result.q[:, j], lw=1.1, label=f"θ{j + 1}")
    ax.axvline(result.config.get("t_set", result.t[-1]), color="0.5", ls=":", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("joint angle [rad]")
    ax.set_title("joints")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)


def plot_path(result: SimResult, path: PathLike, robot: Robot | None = None,
              instants: int = 5) -> Path:
    """Desired vs actual path with the arm at a few instants."""
    fig = new_figure(5.5, 5.0)
    draw_path(_path_axes(fig, result), result, robot, instants)
    return save_figure(fig, path)


def plot_errors(result: SimResult, path: PathLike) -> Path:
    """Position errors vs time."""
    fig = new_figure(6.0, 3.5)
    draw_errors(fig.add_subplot(), result)
    return save_figure(fig, path)


def plot_joints(result: SimResult, path: PathLike) -> Path:
    """Joint angles vs time."""
    fig = new_figure(6.0, 3.5)
    draw_joints(fig.add_subplot(), result)
    return save_figure(fig, path)


def plot_result(result: SimResult, path: PathLike, robot: Robot | None = None) -> Path:
    """Path, errors and joints side by side in one figure."""
    fig = new_figure(15.0, 4.6)
    draw_path(_path_axes(fig, result, 1, 3, 1), result, robot)
    draw_errors(fig.add_subplot(1, 3, 2), result)
    draw_joints(fig.add_subplot(1, 3, 3), result)
    return save_figure(fig, path)
