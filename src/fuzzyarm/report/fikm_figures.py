"""Figures of the FIKM study in the style of the report's Figures 25–47 (PNG, Agg backend).

Every function takes plain study data (rows, saved ``SimResult`` files, series dicts), draws
one figure and returns the list of written paths. Lengths in inches, time in seconds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

SCHEME_COLORS = {1: "tab:red", 2: "tab:orange", 3: "tab:blue"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    from fuzzyarm.cli._util import atomic_write

    buf = __import__("io").BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    _plt().close(fig)
    return atomic_write(path, buf.getvalue())


def plot_run(result, path, title: str = "") -> Path:
    """Reference vs actual tip path with the arm drawn at start and end (Figures 25, 27, …)."""
    from fuzzyarm.kinematics import preset

    plt = _plt()
    robot = preset(result.robot_name)
    fig, ax = plt.subplots(figsize=(5.2, 5.0))
    ax.plot(result.x_ref[:, 0], result.x_ref[:, 1], "k--", lw=1, label="reference")
    ax.plot(result.x[:, 0], result.x[:, 1], color="tab:blue", lw=1.4, label="actual")
    for q, style in ((result.q[0], "0.6"), (result.q[-1], "0.25")):
        joints = robot.joint_positions(q)
        ax.plot(joints[:, 0], joints[:, 1], "-o", color=style, ms=3, lw=2)
    reach = float(np.sum(robot.dh[:, 2])) if robot.dh is not None else None
    if reach:
        phi = np.linspace(0, 2 * np.pi, 200)
        ax.plot(reach * np.cos(phi), reach * np.sin(phi), ":", color="0.7", lw=0.8)
    m = result.metrics()
    ax.set_title(title or f"{result.robot_name}: {result.method}", fontsize=10)
    ax.text(0.02, 0.02, f"max {m['max_error']:.3f} in\nintegral {m['integral_error']:.3f} in·s\n"
            f"final {m['final_error']:.1e} in", transform=ax.transAxes, fontsize=8, va="bottom")
    ax.set_xlabel("x [in]")
    ax.set_ylabel("y [in]")
    ax.set_aspect("equal")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    return _save(fig, Path(path))


def plot_run_errors(result, path, title: str = "") -> Path:
    """x and y tracking errors over time (Figures 26, 28, …)."""
    plt = _plt()
    err = result.error
    fig, ax = plt.subplots(figsize=(6.0, 3.2))
    for k, label in enumerate(("x error", "y error")[: err.shape[1]]):
        ax.plot(result.t, err[:, k], lw=1.2, label=label)
    t_set = float(result.config.get("t_set", 5.0))
    ax.axvline(t_set, color="0.5", ls=":", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("error [in]")
    ax.set_title(title or f"{result.robot_name}: {result.method}", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, Path(path))


def example_figures(run_files, out_dir) -> list[Path]:
    """Path and error figures for each saved run (``<stem>_path.png``, ``<stem>_errors.png``)."""
    from fuzzyarm.sim import SimResult

    out = []
    for f in run_files:
        result = SimResult.load(f)
        stem = Path(f).stem
        out.append(plot_run(result, Path(out_dir) / f"fikm_{stem}_path.png", stem))
        out.append(plot_run_errors(result, Path(out_dir) / f"fikm_{stem}_errors.png", stem))
    return out


def scheme_tables(rows: list[dict], path) -> list[Path]:
    """Tables 10/11 as grouped bars: max and integral error per trajectory and scheme."""
    plt = _plt()
    robots = list(dict.fromkeys(r["robot"] for r in rows))
    fig, axes = plt.subplots(2, len(robots), figsize=(5.5 * len(robots), 6.0), squeeze=False)
    for col, robot in enumerate(robots):
        sub = [r for r in rows if r["robot"] == robot]
        trajs = sorted({r["trajectory"] for r in sub})
        for row, key in enumerate(("max_error", "integral_error")):
            ax = axes[row, col]
            for s in (1, 2, 3):
                vals = [next(r[key] for r in sub if r["trajectory"] == t and r["scheme"] == s)
                        for t in trajs]
                ax.bar(np.arange(len(trajs)) + (s - 2) * 0.27, vals, 0.27,
                       color=SCHEME_COLORS[s], label=f"scheme {s}")
            ax.set_xticks(range(len(trajs)), [f"#{t}" for t in trajs])
            ax.set_yscale("log")
            ax.set_ylabel("max error [in]" if row == 0 else "integral error [in·s]")
            ax.set_title(f"{robot}: {'Table 10' if row == 0 else 'Table 11'}", fontsize=10)
            ax.grid(alpha=0.3, axis="y")
        axes[0, col].legend(fontsize=8)
    return [_save(fig, Path(path))]


def frequency_figure(rows: list[dict], path) -> list[Path]:
    """Tables 12/13: errors versus f_c for scheme 2 (filter off) and 3 (on)."""
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), squeeze=False)
    for col, scheme in enumerate((2, 3)):
        for row, key in enumerate(("max_error", "integral_error")):
            ax = axes[row, col]
            groups = {}
            for r in rows:
                if r["scheme"] == scheme:
                    groups.setdefault((r["robot"], r["trajectory"]), []).append(r)
            for (robot, traj), rs in sorted(groups.items()):
                rs = sorted(rs, key=lambda r: r["rate"])
                ax.plot([r["rate"] for r in rs], [r[key] for r in rs], marker="o",
                        ls="-" if robot == "planar2" else "--", lw=1, ms=3,
                        label=f"{robot} #{traj}")
            ax.set_yscale("log")
            ax.set_xlabel("f_c [Hz]")
            ax.set_ylabel("max error [in]" if row == 0 else "integral error [in·s]")
            ax.set_title(f"scheme {scheme} (dx filter {'on' if scheme == 3 else 'off'})",
                         fontsize=10)
            ax.grid(alpha=0.3)
    axes[0, 1].legend(fontsize=6, ncol=2)
    return [_save(fig, Path(path))]


def jdn_figure(series: list[dict], path) -> list[Path]:
    """Error / JDN ratio over time for each random trajectory (Figures 44–46, ×10⁻³)."""
    plt = _plt()
    fig, axes = plt.subplots(len(series), 1, figsize=(6.5, 2.4 * len(series)), squeeze=False)
    for ax, s in zip(axes[:, 0], series, strict=True):
        ax.plot(s["t"], np.asarray(s["ratio"]) * 1e3, lw=1)
        ax.set_ylabel("error/JDN ×10⁻³")
        ax.set_title(f"random trajectory {s['trajectory']}", fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    return [_save(fig, Path(path))]


def baseline_figure(rows: list[dict], path) -> list[Path]:
    """FIKM vs baselines: integral error and peak joint speed per trajectory and method."""
    plt = _plt()
    methods = list(dict.fromkeys(r["method"] for r in rows))
    cases = list(dict.fromkeys((r["robot"], r["trajectory"]) for r in rows))
    fig, axes = plt.subplots(2, 1, figsize=(max(8, 0.55 * len(cases) * len(methods) / 2), 6.5))
    width = 0.8 / len(methods)
    for ax, key, label in ((axes[0], "integral_error", "integral error [in·s]"),
                           (axes[1], "peak_joint_speed", "peak joint speed [rad/s]")):
        for k, method in enumerate(methods):
            vals = [next((r[key] for r in rows if (r["robot"], r["trajectory"]) == c
                          and r["method"] == method), np.nan) for c in cases]
            ax.bar(np.arange(len(cases)) + (k - (len(methods) - 1) / 2) * width, vals, width,
                   label=method)
        ax.set_xticks(range(len(cases)), [f"{'2L' if r == 'planar2' else '3L'}#{t}"
                                          for r, t in cases], fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=8, ncol=len(methods))
    axes[0].set_title("FIKM (scheme 3) vs baselines, 40 Hz (#9 = unreachable target)",
                      fontsize=10)
    return [_save(fig, Path(path))]
