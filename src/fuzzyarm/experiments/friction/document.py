"""The friction study's documents: Tables 2–6 in the report's layout (simulated value, the
report's in brackets), the tunability and ablation tables, the data-backed discussion of
where and why the simulation departs from the report, and ``friction_study.md``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fuzzyarm.experiments.friction.data import LABELS, REPORT_RATIOS, REPORT_TABLES, label
from fuzzyarm.experiments.friction.runs import (
    LONG_HOLD,
    averages,
    feasible_everywhere,
    select,
    simulated_ratios,
    stick_band,
    sweep_stats,
    table,
)
from fuzzyarm.friction.controllers import CONTROLLERS
from fuzzyarm.friction.experiment import DIRECTIONS

if TYPE_CHECKING:
    from fuzzyarm.experiments.results import StudyResult
    from fuzzyarm.plants.joint import JointPlant


def markdown_table(head: list[str], body: list[list[str]]) -> str:
    """A Markdown table: header cells, a rule, then one line per row of cells."""
    return "\n".join(" | ".join(cells) for cells in [head, ["---"] * len(head), *body])


def format_table(rows: list[dict], duration: float = 5.0,
                 controllers: Sequence[str] = ("pd", "pid", "fuzzy-e")) -> str:
    """Table 3 (5 s) / Table 4 (10 s) layout, simulated value with the report's in brackets."""
    head = ["Controller"] + [f"J{j} {d}" for j in (1, 2, 3) for d in (*DIRECTIONS, "avg")]
    body = []
    for c in controllers:
        sim = table(rows, c, duration)
        rep = REPORT_TABLES[duration].get(c)
        body.append([LABELS.get(c, c)] + [
            f"{sim[j][k]:.3f}" + ("" if rep is None else f" ({rep[j][k]:.3f})")
            for j in (1, 2, 3) for k in range(3)])
    return markdown_table(head, body)


def format_ratios(rows: list[dict], duration: float) -> str:
    """Table 5/6 layout: simulated ratio [%] with the report's in brackets."""
    sim = simulated_ratios(rows, duration)
    body = [[f"{label(num)} / {LABELS[den]}"]
            + [f"{v:.2f} % ({r} %)" for v, r in zip(sim[(num, den)], rep, strict=True)]
            for (num, den), rep in REPORT_RATIOS[duration].items()]
    return markdown_table(["Compared", "Joint 1", "Joint 2", "Joint 3"], body)


def format_all(rows: list[dict], sweep: list[dict]) -> str:
    """Every controller's joint-1..3 averages (5 s and 10 s) and the sweep statistics."""
    head = ["Controller", "dur [s]", "ss J1/J2/J3 [deg]", "∫|e| J1 [deg·s]", "max J1 [deg]",
            "hunting", "ripple J1 [N·m]", "feasible", "sweep J1 median/max [deg]"]
    body = []
    names = list(dict.fromkeys(r["controller"] for r in rows))
    for c in names:
        for duration in (5.0, 10.0):
            t = table(rows, c, duration)
            a = averages(rows, c, duration)
            hunt = any(r["hunting"] for r in select(rows, controller=c, duration=duration))
            sw = ""
            if duration == 5.0 and any(r["controller"] == c for r in sweep):
                s = sweep_stats(sweep, c)
                sw = f"{s['median']:.3f} / {s['max']:.3f}"
            body.append([LABELS.get(c, c), f"{duration:g}",
                         f"{t[1][2]:.3f} / {t[2][2]:.3f} / {t[3][2]:.3f}",
                         f"{a['dynamic_error']:.3f}", f"{a['max_error_deg']:.3f}",
                         "yes" if hunt else "no", f"{a['torque_ripple']:.2f}",
                         "yes" if feasible_everywhere(rows, c, duration) else "**no**", sw])
    return markdown_table(head, body)


def format_tuning(tunable: list[dict], sensitive: list[dict]) -> str:
    """Per controller: median cost of random settings (joints 1–3) and the ±10 % sensitivity."""
    head = ["Controller", "median random cost J1/J2/J3", "best J1/J2/J3", "feasible J1",
            "share ≤ 2×best J1", "significant ±10 % changes J1"]
    worst = {r["controller"]: r for r in sensitive}
    body = []
    for c in dict.fromkeys(r["controller"] for r in tunable):
        mine = sorted(select(tunable, controller=c), key=lambda r: r["joint"])
        s = worst.get(c)
        body.append([LABELS.get(c, c),
                     " / ".join(f"{r['median_random_cost']:.3f}" for r in mine),
                     " / ".join(f"{r['best_cost']:.4f}" for r in mine),
                     f"{100 * mine[0]['feasible_share']:.0f} %",
                     f"{100 * mine[0]['good_share']:.0f} %",
                     (f"{100 * s['significant_share']:.0f} % ({s['infeasible_changes']}/"
                      f"{s['changes']} infeasible; worst feasible ×{s['worst_ratio']:.2f}"
                      f"{' ' + s['worst_change'] if s['worst_change'] else ''})" if s else "")])
    return markdown_table(head, body)


def side_by_side(runs: dict[str, StudyResult]) -> str:
    """Markdown: every claim's verdict at each set (matched by id), the set named in the
    header."""
    names = list(runs)
    head = ["claim", *(f"{n} set" for n in names)]
    verdicts = {n: {c.base_id: c.reproduced for c in runs[n].claims} for n in names}
    body = [[c.statement, *("yes" if verdicts[n][c.base_id] else "**no**" for n in names)]
            for c in runs[names[0]].claims]
    totals = ", ".join(f"{sum(c.reproduced for c in runs[n].claims)}/"
                       f"{len(runs[n].claims)} at {runs[n].config['set']}" for n in names)
    parts = ["## Claims at each parameter set", "", f"Reproduced: {totals}.", "",
             markdown_table(head, body), ""]
    for other in (runs[n] for n in names[1:]):
        parts += [f"### Table 3 at {other.config['set']}", "", other.tables["table3"], "",
                  f"### Table 4 at {other.config['set']}", "", other.tables["table4"], "",
                  f"Full study at that set: `{Path(other.files[0]).parent}/friction_study.md`.",
                  ""]
    return "\n".join(parts)


def _limit_cell(r: dict) -> str:
    """ss [deg] / ripple [N·m] / rest stiffness as a multiple of its limit, broken limits
    in bold."""
    broken = r["broken"]
    ripple = f"{r['ripple']:.2f}" + (" **R**" if "ripple" in broken else "")
    stiff = (f"×{r['rest_stiffness'] / r['stiffness_limit']:.2f}"
             + (" **S**" if "stiffness" in broken else ""))
    return (f"{r['steady_state_error_deg']:.3f} / {ripple} / {stiff}"
            + (" **H**" if "hunting" in broken else ""))


def format_limits(limits: list[dict]) -> str:
    """Per controller and joint (5 s): the errors beside the ripple and the rest stiffness,
    each against its limit, and which limits are broken (rows of
    :func:`~fuzzyarm.experiments.friction.runs.limit_rows`)."""
    head = ["Controller", "joint", "ss [deg]", "∫|e| [deg·s]", "max [deg]",
            "ripple / limit [N·m]", "rest stiffness / limit [N·m/rad]", "hunting",
            "limits broken"]
    body = [[LABELS.get(r["controller"], r["controller"]), str(r["joint"]),
             f"{r['steady_state_error_deg']:.3f}", f"{r['dynamic_error']:.3f}",
             f"{r['max_error_deg']:.3f}", f"{r['ripple']:.2f} / {r['ripple_limit']:.2f}",
             f"{r['rest_stiffness']:.0f} / {r['stiffness_limit']:.0f}",
             "yes" if r["hunting"] else "no",
             ", ".join(f"**{b}**" for b in r["broken"]) or "none"] for r in limits]
    return markdown_table(head, body)


def limits_note(limits: list[dict], params: str) -> str:
    """One sentence for the claims of parameter set ``params``: what it holds and which
    limits each controller breaks at 5 s (rows of
    :func:`~fuzzyarm.experiments.friction.runs.limit_rows`), with the rest stiffness as a
    multiple of its limit and the worst ripple [N·m]."""
    from fuzzyarm.friction.params import param_set

    parts = []
    for c in dict.fromkeys(r["controller"] for r in limits):
        mine = select(limits, controller=c)
        for limit in ("hunting", "ripple", "stiffness"):
            joints = [r for r in mine if limit in r["broken"]]
            if not joints:
                continue
            values = ", ".join(
                f"J{r['joint']}" + (f" ×{r['rest_stiffness'] / r['stiffness_limit']:.1f}"
                                    if limit == "stiffness" else
                                    f" {r['ripple']:.2f}/{r['ripple_limit']:.2f} N·m"
                                    if limit == "ripple" else "")
                for r in joints)
            parts.append(f"{c} {limit} ({values})")
    return (f"At the {params} set ({param_set(params).summary}), limits broken at 5 s: "
            + ("; ".join(parts) or "none") + ".")


def format_limit_costs(by_set: dict[str, list[dict]],
                       controllers: Sequence[str] = ("fuzzy-e", "fuzzy-evd", "fuzzy-ev",
                                                     "fuzzy-ee")) -> str:
    """What each limit costs: per controller and joint (5 s), "ss [deg] / ripple [N·m] /
    rest stiffness ×limit" at each parameter set (``by_set``: set name → rows of
    :func:`~fuzzyarm.experiments.friction.runs.limit_rows`); bold R, S, H: the ripple,
    stiffness or hunting limit broken."""
    names = list(by_set)
    body = []
    for c in controllers:
        for j in (1, 2, 3):
            cells = [select(by_set[n], controller=c, joint=j) for n in names]
            if all(cells):
                body.append([LABELS.get(c, c), str(j), *(_limit_cell(x[0]) for x in cells)])
    return markdown_table(["Controller", "joint", *(f"{n} set" for n in names)], body)


def format_ablation(rows: list[dict]) -> str:
    """Joint-1 steady state / ripple per controller and plant variant."""
    names = list(dict.fromkeys(r["controller"] for r in rows))
    body = []
    for variant in dict.fromkeys(r["plant"] for r in rows):
        cells = [variant]
        for n in names:
            r = select(rows, plant=variant, controller=n)[0]
            cells.append(f"{r['steady_state_error_deg']:.3f} / {r['torque_ripple']:.2f}"
                         + ("" if r["feasible"] else " (infeasible)"))
        body.append(cells)
    return markdown_table(["Plant", *(f"{LABELS.get(n, n)} ss [deg] / ripple [N·m]"
                                      for n in names)], body)


def discussion(rows: list[dict], tuned: dict, ablated: list[dict] | None = None,
               plant: JointPlant | None = None, held: list[dict] | None = None) -> list[str]:
    """Data-backed explanations of where and why the simulation departs from the report.
    Every number is computed from ``rows``/``tuned``/``ablated``; nothing is asserted."""
    from fuzzyarm.friction.tuning import (
        INFEASIBLE,
        MAX_RIPPLE,
        rest_stiffness,
        stiffness_limit,
    )
    from fuzzyarm.plants.gains import tuned_configs
    from fuzzyarm.plants.joint import JointPlant

    plant = JointPlant() if plant is None else plant
    peak = float(plant.peak_torque[0])
    count = float(np.degrees(2 * np.pi / plant.encoder_counts))
    ss = {c: averages(rows, c)["steady_state_error_deg"] for c in ("pd", "pid", "fuzzy-e")}
    rep = {c: REPORT_TABLES[5.0][c][1][2] for c in ss}
    lines = []
    # 1. what the feasibility rule did
    shares = {c: float(np.mean(np.asarray(tuned["controllers"][c][0]["sobol_costs"])
                               < INFEASIBLE)) for c in CONTROLLERS}
    bad = [c for c in CONTROLLERS if not all(e.get("feasible", True)
                                              for e in tuned["controllers"][c])]
    lines.append("Feasibility rule (no hunting, torque ripple ≤ "
                 f"{100 * MAX_RIPPLE:.0f} % of peak, rest stiffness ≤ J·(2π·1.5 Hz)² on every "
                 "joint): share of random settings "
                 "that pass on joint 1 — " + ", ".join(f"{label(c)} "
                                                       f"{100 * v:.0f} %"
                                                       for c, v in shares.items())
                 + (f"; no feasible setting found for {', '.join(bad)}." if bad else
                    "; every tuned setting is feasible."))
    # 2. the constant compensation as tuned now
    pd = tuned["controllers"]["pd"][0]["gains"]
    ripple = {c: averages(rows, c)["torque_ripple"] for c in ss}
    lines.append(f"PD's tuned constant compensation on joint 1: τ0 = {pd['tau0']:.1f} N·m "
                 f"({100 * pd['tau0'] / peak:.0f} % of peak; static friction is 30 %), band "
                 f"ε = {np.degrees(pd['eps']):.3f}°, kp = {pd['kp']:.0f} N·m/rad; torque "
                 f"ripple {ripple['pd']:.2f} N·m against the {MAX_RIPPLE * peak:.2f} N·m limit "
                 f"(PID {ripple['pid']:.2f}, fuzzy error-only {ripple['fuzzy-e']:.2f}).")
    # 3. why the steady-state errors are what they are: the stick band at rest
    bands = {c: stick_band(tuned_configs(c, tuned=tuned, nominal=plant)[0], plant)
             for c in ("pd", "fuzzy-e")}
    lines.append("At rest a stopped joint stays stopped while the commanded torque is below "
                 "breakaway: the stick band (error at which the tuned law reaches the nominal "
                 "breakaway torque; an upper bound for a stopped joint) is " + ", ".join(
                     f"{label(c)} {np.degrees(b):.3f}°"
                     for c, b in bands.items()) + " on joint 1; simulated steady-state "
                 "errors " + ", ".join(f"{label(c)} {v:.3f}°"
                                       for c, v in ss.items())
                 + " (PID's integral walks out of any band, given time).")
    fr = plant.friction
    breakaway = fr.params.fs[0] * (1 + fr.variation.payload_gain[0] * plant.payload)
    needed = breakaway / np.radians(rep["pd"])
    limit = stiffness_limit(plant, 0)
    stiff = {c: rest_stiffness(tuned_configs(c, tuned=tuned, nominal=plant)[0], plant, 0)
            for c in ("pd", "pid", "fuzzy-e")}
    lines.append(f"The report's PD error {rep['pd']}° means a stick band at least that wide: "
                 f"a static stiffness at rest of at most {breakaway:.1f} N·m / {rep['pd']}° = "
                 f"{needed:.0f} N·m/rad. Every controller's rest stiffness is capped at "
                 f"{limit:.0f} N·m/rad on joint 1 (a 1.5-Hz loop on the joint's inertia); as "
                 "tuned: " + ", ".join(f"{label(c)} {k:.0f} N·m/rad" for c, k in stiff.items())
                 + f" — the PD is {stiff['pd'] / needed:.1f}× the report's implied stiffness.")
    slow = [c for c in dict.fromkeys(r["controller"] for r in rows)
            if select(rows, controller=c, duration=10.0) and not feasible_everywhere(rows, c, 10.0)]
    if slow:
        lines.append("Tuned on the 5-s motion, these break the feasibility rule in the 10-s "
                     "motion (slower, more stick–slip): "
                     + ", ".join(label(c) for c in slow)
                     + " (the report, too, developed its settings on the 5-s motion).")
    # 4. what the plant effects change (controllers left as tuned)
    if ablated:
        def cell(variant, c):
            r = select(ablated, plant=variant, controller=c)[0]
            return f"{r['steady_state_error_deg']:.3f}° / {r['torque_ripple']:.2f} N·m"

        rigid = "rigid, no delay, no noise"
        lines.append("Plant effects (tuned controllers unchanged), joint 1 steady state / "
                     "ripple: " + "; ".join(
                         f"{label(c)} {cell('full plant', c)} on the full "
                         f"plant, {cell(rigid, c)} on a rigid, prompt, noise-free one"
                         for c in ss) + ".")
    # 5. hunting that the report's 15-s window cannot see
    if held:
        parts = []
        for c in dict.fromkeys(r["controller"] for r in held):
            for m in dict.fromkeys(r["friction_model"] for r in held):
                mine = [r for r in held if r["controller"] == c and r["friction_model"] == m]
                hunting = sorted({r["joint"] for r in mine if r["hunting"]})
                periods = [r["hunting_period_s"] for r in mine
                           if r["hunting"] and np.isfinite(r["hunting_period_s"])]
                if not hunting:
                    parts.append(f"{label(c)} with {m} friction: no hunting")
                    continue
                span = ("" if not periods else f" (period {min(periods):.0f} s)"
                        if round(min(periods)) == round(max(periods))
                        else f" (periods {min(periods):.0f}–{max(periods):.0f} s)")
                parts.append(f"{label(c)} with {m} friction: hunts on joint(s) "
                             f"{', '.join(map(str, hunting))}{span}")
        lines.append(f"Over a {LONG_HOLD:g}-s hold (slip events after the motion; the "
                     "controllers as tuned): " + "; ".join(parts) + ".")
    # 6. resolution caveat, only when it applies
    spread = max(ss.values()) - min(ss.values())
    if spread < 5 * count:
        lines.append(f"Joint-1 steady-state errors differ by less than 5 encoder counts "
                     f"({5 * count:.4f}°): the Tables 5–6 ratios then compare "
                     "quantisation-level numbers.")
    unstable = [j + 1 for j, entry in enumerate(tuned["controllers"]["pid"])
                if entry["gains"]["kd"] * entry["gains"]["kp"]
                < plant.joint_inertia(j) * entry["gains"]["ki"]]  # Routh: J·s³+kd·s²+kp·s+ki
    if unstable:
        lines.append(f"The tuned PID of joint(s) {', '.join(map(str, unstable))} is unstable "
                     "as a linear loop (kd·kp < J·ki): friction and the constant compensation "
                     "hold it (a fragile optimum, though it passes the hunting test).")
    return lines


def markdown(result: StudyResult) -> str:
    """``friction_study.md`` of one parameter set: the tables, the discussion, the claims."""
    t, config = result.tables, result.config
    p = config.get("plant", {})
    parts = [f"# Friction study at {config.get('set', 'the default set')} "
             "(simulated, report value in brackets)", "",
             f"Plant: {p.get('encoder_counts')} counts/rev encoder on the {p.get('sensor')} "
             f"side, {p.get('control_rate', 0):g} Hz servo, {p.get('friction_model')} friction; "
             f"runs held {config.get('hold', 15.0):g} s (steady state read at 15 s).", "",
             "## Table 3 — steady-state error [deg], 5 s", "", t["table3"], "",
             "## Table 4 — steady-state error [deg], 10 s", "", t["table4"], "",
             "## Table 5 — ratios of averages, 5 s", "", t["table5"], "",
             "## Table 6 — ratios of averages, 10 s", "", t["table6"], "",
             "## Every controller (averages over both directions)", "", t["all"], "",
             *(["## Errors beside the feasibility limits (5 s; every limit judged, enforced "
                "by the tuner or not)", "", t["limits"], ""] if "limits" in t else []),
             "## Tunability (random settings in the common search box; ±10 % changes)", "",
             t["tuning"], "",
             "## Plant fidelity ablation (joint 1, 5 s, controllers as tuned)", "",
             t["ablation"], "",
             "## Why the simulation differs from the report", "",
             *(f"- {line}" for line in result.data["discussion"]), "",
             "## Claims", "", "| claim | reproduced | detail |", "|---|---|---|"]
    for c in result.claims:
        parts.append(f"| {c.statement} | {'yes' if c.reproduced else '**no**'} | "
                     f"{c.measured} |")
    return "\n".join(parts) + "\n"


def csv_text(rows: list[dict]) -> str:
    keys = [k for k in rows[0] if not isinstance(rows[0][k], np.ndarray)]
    lines = [",".join(keys)]
    for r in rows:
        lines.append(",".join(str(r[k]) for k in keys))
    return "\n".join(lines) + "\n"
