"""Figures of teleoperation sessions in the layout of the report's Figures 50–53 (PNG or SVG).

:func:`session_figure` draws one log: the tip's Cartesian position against the operator's
target per axis, the joint angles, the tracking error with the watchdog holds shaded, and a
histogram of the cycle compute time. The study figures compare runs (smoothness near the
stretched-out pose, tip vibration at full stretch, smoothness against the loop rate). Lengths
in inches, angles in radians, time in seconds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fuzzyarm.infra.files import save_figure
from fuzzyarm.report.sim_plots import PathLike, new_figure
from fuzzyarm.teleop.log import SessionLog


def _title(log: SessionLog) -> str:
    m = log.meta
    method = m.get("method", "?") + (f" scheme {m['scheme']}" if m.get("scheme") else "")
    arm = m.get("arm", "?") + (f" ({m['servo']} servos)" if m.get("servo") else "")
    return f"{m.get('robot', '?')} / {method} / {arm} at {m.get('rate', 0):g} Hz"


def _shade_holds(ax, t: np.ndarray, hold: np.ndarray) -> None:
    edges = np.flatnonzero(np.diff(np.concatenate([[0], hold.astype(int), [0]])))
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        ax.axvspan(t[start], t[min(stop, len(t) - 1)], color="0.85", lw=0)


def session_figure(log: SessionLog, path: PathLike, title: str | None = None) -> Path:
    """The Figures 50–53 layout for one session log (see the module docstring)."""
    targets = log.columns_like("target_")
    axes_names = [c[len("target_"):] for c in targets]
    positions = [a for a in axes_names if a in ("x", "y", "z", "X", "Y")]
    t = log.column("t")
    rows = len(positions) + 1
    fig = new_figure(10.0, 2.0 * rows + 0.6)
    grid = fig.add_gridspec(rows, 2)
    hold = log.column("watchdog") > 0
    for i, axis in enumerate(positions):
        ax = fig.add_subplot(grid[i, 0])
        _shade_holds(ax, t, hold)
        ax.plot(t, log.column(f"target_{axis}"), color="tab:orange", lw=1.0, label="target")
        ax.plot(t, log.column(f"tip_{axis}"), color="tab:blue", lw=1.0, label="robot tip")
        ax.set_ylabel(f"{axis} [in]")
        if i == 0:
            ax.legend(fontsize=7, loc="best")
    ax = fig.add_subplot(grid[len(positions), 0])
    _shade_holds(ax, t, hold)
    ax.plot(t, log.column("error"), color="tab:red", lw=1.0)
    ax.set_ylabel("error [in]")
    ax.set_xlabel("t [s]")
    joints = fig.add_subplot(grid[: max(rows - 1, 1), 1])
    for name in [c for c in log.columns if c[0] == "q" and c[1:].isdigit()]:
        joints.plot(t, log.column(name), lw=1.0, label=f"θ{name[1:]}")
    joints.set_ylabel("commanded joint angle [rad]")
    joints.legend(fontsize=7, ncol=2, loc="best")
    hist = fig.add_subplot(grid[rows - 1, 1])
    compute = log.column("compute_us")
    hist.hist(compute[np.isfinite(compute)], bins=50, color="tab:gray")
    hist.set_xlabel("compute per cycle [µs]")
    hist.set_ylabel("cycles")
    summary = log.summary()
    fig.suptitle(f"{title or _title(log)} — rms error {summary['rms_error'] or 0:.3f} in, "
                 f"compute p99 {summary['compute_us_p99'] or 0:.0f} µs", fontsize=10)
    return save_figure(fig, path)


def smoothness_figure(traces: dict[str, tuple[np.ndarray, np.ndarray]], limit: float,
                      path: PathLike, title: str) -> Path:
    """Largest commanded joint speed |θ̇| [rad/s] over time for several solvers on one
    stream (``traces``: label → (t, speed)), with the speed limit."""
    fig = new_figure(7.0, 3.2)
    ax = fig.add_subplot()
    for label, (t, speed) in traces.items():
        ax.plot(t, speed, lw=1.0, label=label)
    ax.axhline(limit, color="0.5", ls=":", lw=1.0, label="speed limit")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("max |joint speed| [rad/s]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def vibration_figure(traces: dict[str, tuple[np.ndarray, np.ndarray]], path: PathLike,
                     title: str) -> Path:
    """Boom deflection at the tip [in] (true tip − kinematic tip) over time per reach."""
    fig = new_figure(7.0, 3.2)
    ax = fig.add_subplot()
    for label, (t, deflection) in traces.items():
        ax.plot(t, deflection, lw=0.8, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tip deflection [in]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def _rate_axis(ax, rates) -> None:
    """A logarithmic loop-rate axis labelled at the rates themselves."""
    from matplotlib.ticker import NullLocator

    ax.set_xscale("log")
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticks(rates, [f"{r:g}" for r in rates])
    ax.set_xlabel("loop rate [Hz]")


def rate_figure(rows: list[dict], path: PathLike) -> Path:
    """Tip roughness (rms acceleration) and rms tracking error against the loop rate."""
    fig = new_figure(8.0, 3.2)
    rough, error = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for variant in dict.fromkeys(r["variant"] for r in rows):
        sub = sorted((r for r in rows if r["variant"] == variant), key=lambda r: r["rate"])
        rates = [r["rate"] for r in sub]
        rough.plot(rates, [r["tip_accel_rms"] for r in sub], "o-", label=variant)
        error.plot(rates, [r["rms_error"] for r in sub], "o-", label=variant)
    rates = sorted({r["rate"] for r in rows})
    for ax, label in ((rough, "tip rms acceleration [in/s²]"), (error, "rms error [in]")):
        _rate_axis(ax, rates)
        ax.set_ylabel(label)
    rough.legend(fontsize=7)
    fig.suptitle("Dynamic arm: smoothness and tracking against the loop rate (§6.5)",
                 fontsize=10)
    return save_figure(fig, path)


def sustained_rate_figure(rows: list[dict], path: PathLike) -> Path:
    """Missed deadlines and compute p99 per loop rate in real time, with the report's rates."""
    fig = new_figure(7.0, 3.2)
    ax = fig.add_subplot()
    rates = [r["rate"] for r in rows]
    ax.plot(rates, [r["compute_us_p99"] for r in rows], "o-", label="compute p99 [µs]")
    ax.plot(rates, [1e6 / r["rate"] for r in rows], "k:", label="period [µs]")
    for r in rows:
        if r["missed_deadlines"]:
            ax.annotate(f"{r['missed_deadlines']} missed", (r["rate"], r["compute_us_p99"]),
                        fontsize=7)
    for report in (15.0, 30.0):
        ax.axvline(report, color="tab:red", lw=0.8, ls="--")
    _rate_axis(ax, sorted({*rates, 15.0, 30.0}))
    ax.set_yscale("log")
    ax.set_xlabel("loop rate [Hz] (dashed: the report's 15 and 30 Hz)")
    ax.set_ylabel("µs")
    ax.legend(fontsize=8)
    ax.set_title("Real-time loop on this machine (7-DOF FIKM, kinematic arm)", fontsize=10)
    return save_figure(fig, path)
