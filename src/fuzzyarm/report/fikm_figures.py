"""Figures of the FIKM study in the style of the report's Figures 25–47 (PNG or SVG).

Every function takes plain study data (rows, saved ``SimResult`` files, series dicts), draws
one figure and returns the list of written paths. Lengths in inches, time in seconds.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from fuzzyarm.infra.files import save_figure
from fuzzyarm.kinematics import preset
from fuzzyarm.report.sim_plots import PathLike, draw_errors, draw_path, new_figure
from fuzzyarm.sim import SimResult

SCHEME_COLORS = {1: "tab:red", 2: "tab:orange", 3: "tab:blue"}


def plot_run(result: SimResult, path: PathLike, title: str = "") -> Path:
    """Reference vs actual tip path with the arm at t = 0 and t_set, the reach circle and the
    run's errors (Figures 25, 27, …)."""
    fig = new_figure(5.2, 5.0)
    ax = fig.add_subplot()
    robot = preset(result.robot_name)
    draw_path(ax, result, robot, instants=2)
    phi = np.linspace(0, 2 * np.pi, 200)
    ax.plot(robot.reach * np.cos(phi), robot.reach * np.sin(phi), ":", color="0.7", lw=0.8)
    m = result.metrics()
    ax.text(0.02, 0.02, f"max {m['max_error']:.3f} in\nintegral {m['integral_error']:.3f} in·s\n"
            f"final {m['final_error']:.1e} in", transform=ax.transAxes, fontsize=8, va="bottom")
    ax.set_title(title or f"{result.robot_name}: {result.method}", fontsize=10)
    return save_figure(fig, path)


def plot_run_errors(result: SimResult, path: PathLike, title: str = "") -> Path:
    """x and y tracking errors over time (Figures 26, 28, …)."""
    fig = new_figure(6.0, 3.2)
    ax = fig.add_subplot()
    draw_errors(ax, result)
    ax.set_title(title or f"{result.robot_name}: {result.method}", fontsize=10)
    return save_figure(fig, path)


def example_figures(run_files: Iterable[PathLike], out_dir: PathLike) -> list[Path]:
    """Path and error figures for each saved run (``<stem>_path.png``, ``<stem>_errors.png``)."""
    out = []
    for f in run_files:
        result = SimResult.load(f)
        stem = Path(f).stem
        out.append(plot_run(result, Path(out_dir) / f"fikm_{stem}_path.png", stem))
        out.append(plot_run_errors(result, Path(out_dir) / f"fikm_{stem}_errors.png", stem))
    return out


def scheme_tables(rows: list[dict], path: PathLike) -> list[Path]:
    """Tables 10/11 as grouped bars: max and integral error per trajectory and scheme."""
    robots = list(dict.fromkeys(r["robot"] for r in rows))
    fig = new_figure(5.5 * len(robots), 6.0)
    axes = fig.subplots(2, len(robots), squeeze=False)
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
    return [save_figure(fig, path)]


def frequency_figure(rows: list[dict], path: PathLike) -> list[Path]:
    """Tables 12/13: errors versus f_c for scheme 2 (filter off) and 3 (on)."""
    fig = new_figure(10, 6.5)
    axes = fig.subplots(2, 2, squeeze=False)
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
    return [save_figure(fig, path)]


def jdn_figure(series: list[dict], path: PathLike) -> list[Path]:
    """Error / JDN ratio over time for each random trajectory (Figures 44–46, ×10⁻³)."""
    fig = new_figure(6.5, 2.4 * len(series))
    axes = fig.subplots(len(series), 1, squeeze=False)
    for ax, s in zip(axes[:, 0], series, strict=True):
        ax.plot(s["t"], np.asarray(s["ratio"]) * 1e3, lw=1)
        ax.set_ylabel("error/JDN ×10⁻³")
        ax.set_title(f"random trajectory {s['trajectory']}", fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    return [save_figure(fig, path)]


def baseline_figure(rows: list[dict], path: PathLike) -> list[Path]:
    """FIKM vs baselines: integral error and peak joint speed per trajectory and method."""
    methods = list(dict.fromkeys(r["method"] for r in rows))
    cases = list(dict.fromkeys((r["robot"], r["trajectory"]) for r in rows))
    fig = new_figure(max(8, 0.55 * len(cases) * len(methods) / 2), 6.5)
    axes = fig.subplots(2, 1)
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
    return [save_figure(fig, path)]


def paired_figure(pairs: list[tuple[dict, dict]], labels: tuple[str, str], title: str,
                  path: PathLike) -> list[Path]:
    """Max and integral error of the same runs under two settings, B against A (log-log, with
    the line B = A): 2-link vs 3-link parity, default vs per-link compensation."""
    fig = new_figure(9.0, 4.2)
    for ax, key, unit in zip(fig.subplots(1, 2), ("max_error", "integral_error"), ("in", "in·s"),
                             strict=True):
        a = np.array([p[0][key] for p in pairs])
        b = np.array([p[1][key] for p in pairs])
        ax.loglog(a, b, "o", ms=5, color="tab:blue")
        for (ra, _), x, y in zip(pairs, a, b, strict=True):
            ax.annotate(f"#{ra['trajectory']}", (x, y), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
        span = [min(a.min(), b.min()) / 1.5, max(a.max(), b.max()) * 1.5]
        ax.plot(span, span, ":", color="0.5", lw=1)
        ax.set_xlabel(f"{labels[0]}: {key.replace('_', ' ')} [{unit}]")
        ax.set_ylabel(f"{labels[1]} [{unit}]")
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(title, fontsize=10)
    return [save_figure(fig, path)]


def steady_state_figure(rows: list[dict], path: PathLike, tol: float) -> list[Path]:
    """Scheme-3 final error at t_end (log, acceptance ``tol`` [in] marked) and settling time
    after t_set per benchmark (Figure 47's question: does every run converge?)."""
    fig = new_figure(9.0, 4.0)
    ax_err, ax_t = fig.subplots(1, 2)
    labels = [f"{'2L' if r['robot'] == 'planar2' else '3L'}#{r['trajectory']}" for r in rows]
    x = np.arange(len(rows))
    ax_err.bar(x, [max(r["final_error"], 1e-16) for r in rows], color="tab:blue")
    ax_err.axhline(tol, color="tab:red", ls="--", lw=1, label=f"{tol:g} in")
    ax_err.set_yscale("log")
    ax_err.set_ylabel("final error at t_end [in]")
    ax_err.legend(fontsize=8)
    settle = [np.nan if r["settling_time"] is None else r["settling_time"] for r in rows]
    ax_t.bar(x, settle, color="tab:green")
    ax_t.set_ylabel("settling time after t_set [s]")
    for ax in (ax_err, ax_t):
        ax.set_xticks(x, labels, fontsize=7, rotation=60)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("FIKM scheme 3, 40 Hz: steady state", fontsize=10)
    return [save_figure(fig, path)]


def spatial_figure(rows: list[dict], path: PathLike) -> list[Path]:
    """SM² 7-DOF: max and final position error per 6-D target, method and rate (log)."""
    def run(r):
        return ("dls" if r["scheme"] is None else f"fikm s{r['scheme']}", r["rate"])

    fig = new_figure(10.0, 4.2)
    runs = list(dict.fromkeys(run(r) for r in rows))
    targets = sorted({r["target"] for r in rows})
    by_key = {(run(r), r["target"]): r for r in rows}
    width = 0.8 / len(runs)
    for ax, key in zip(fig.subplots(1, 2), ("max_error", "final_error"), strict=True):
        for k, (label, rate) in enumerate(runs):
            vals = [max(by_key[((label, rate), t)][key], 1e-16) for t in targets]
            ax.bar(np.arange(len(targets)) + (k - (len(runs) - 1) / 2) * width, vals, width,
                   label=f"{label} @ {rate:g} Hz")
        ax.set_xticks(range(len(targets)), [f"target {t}" for t in targets])
        ax.set_yscale("log")
        ax.set_ylabel(f"{key.replace('_', ' ')} [in]")
        ax.grid(alpha=0.3, axis="y")
    fig.axes[0].legend(fontsize=6, ncol=2)
    fig.suptitle("SM² 7-DOF, 6-D targets (SPEC §6.4)", fontsize=10)
    return [save_figure(fig, path)]


def _short(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def recovery_figure(result: dict, path: PathLike) -> list[Path]:
    """The parameter recovery: each claim's margin under the SPEC and the fitted set (bars;
    > 0 = the claim holds; fitting and checking halves shaded), and the sensitivity of each
    margin to each one-value move from the fitted set (heat map)."""
    claims = result["claims"]
    sens = result["sensitivity"]
    fig = new_figure(11.0, 4.2 + 0.25 * len(sens))
    top, bottom = fig.subplots(2, 1, height_ratios=(1.0, 0.25 * max(len(sens), 1) + 0.6))
    x = np.arange(len(claims))
    clip = 1.0
    for offset, key, label, colour in ((-0.2, "spec_margin", "SPEC", "#888888"),
                                       (0.2, "fitted_margin", "fitted (report-fit)", "#1f77b4")):
        top.bar(x + offset, [max(-clip, min(clip, c[key])) for c in claims], 0.4,
                color=colour, label=label)
    for k, c in enumerate(claims):
        if c["half"] == "check":
            top.axvspan(k - 0.5, k + 0.5, color="#f2e6c9", zorder=-1)
    top.axhline(0.0, color="black", lw=0.8)
    top.set_xticks(x, [f"C{k + 1}" for k in x])
    top.set_ylabel("margin (clipped to ±1)")
    top.set_title("Claim margins (> 0: holds); shaded: checking half, not fitted", fontsize=10)
    top.legend(fontsize=8)
    if sens:
        delta = np.array([s["delta"] for s in sens])
        limit = max(float(np.nanmax(np.abs(delta))), 1e-9)
        image = bottom.imshow(delta, cmap="RdBu", vmin=-limit, vmax=limit, aspect="auto")
        for i, s in enumerate(sens):
            for k in s["flips"]:
                bottom.text(k - 1, i, "✱", ha="center", va="center", fontsize=9)
        bottom.set_xticks(x, [f"C{k + 1}" for k in x])
        bottom.set_yticks(range(len(sens)), [f"{s['parameter']} = {_short(s['value'])}"
                                              for s in sens], fontsize=7)
        bottom.set_title("Sensitivity: margin change when one value moves from the fitted set "
                         "(✱: the verdict flips)", fontsize=10)
        fig.colorbar(image, ax=bottom, label="Δ margin")
    else:
        bottom.set_axis_off()
    return [save_figure(fig, path)]
