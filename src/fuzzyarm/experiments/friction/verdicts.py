"""The friction study's verdicts: one :class:`~fuzzyarm.experiments.results.Claim` per claim of
the report (and a few beyond it), each with its criterion, from the rows of one parameter set.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from fuzzyarm.experiments.friction.data import (
    KNOWN_ROUNDING,
    LIMIT_DEG,
    REPORT_CHANGES,
    REPORT_RATIOS,
    REPORT_TABLES,
)
from fuzzyarm.experiments.friction.runs import (
    averages,
    feasible_everywhere,
    select,
    simulated_ratios,
    sweep_stats,
    table,
)
from fuzzyarm.experiments.results import Claim
from fuzzyarm.friction.controllers import CONTROLLERS

if TYPE_CHECKING:
    from fuzzyarm.plants.joint import JointPlant

_ORDERING = ("Unmeasured plant parameters: the ordering holds at few of the map's sets; the "
             "report's PD is ~8× softer at rest than the tuned one, and the simulated PID's "
             "integral walks out of the stick band.")
_SECOND_ORDER = ("A second-order difference between controllers, smaller than its change "
                 "across the map's unmeasured plant parameters (see the map).")
_FEASIBILITY = ("Depends on the feasibility rule and the plant set (docs/friction.md, the "
                "feasibility rule).")
#: what a claim depends on (why it may not reproduce), by the topic of its id
DEPENDS_ON = {
    "ordering": _ORDERING, "ffc_pd": _ORDERING, "ffc_pid": _ORDERING,
    "under_limit": "The error of a stopped joint is bounded by its stick band, which depends "
                   "on the unmeasured encoder resolution and servo rate (see the map).",
    "change": _SECOND_ORDER, "tune_better_than_evd": _SECOND_ORDER,
    "robustness": _SECOND_ORDER, "ee_not_promising": _SECOND_ORDER,
    "tune_more_consistent": _SECOND_ORDER, "fuzzy_pid_weaker": _SECOND_ORDER,
    "tunability": _FEASIBILITY, "sensitivity": _FEASIBILITY,
    "pid_hunts": "Beyond the report: hunting over the hold depends on the friction model "
                 "(stick-slip hunts more than LuGre).",
}
PLANT = ("Depends on the unmeasured plant parameters (encoder, servo rate, sensor, friction "
         "model; see the map).")


def depends_on(claim_id: str) -> str:
    """What the claim ``friction.<topic>…`` depends on."""
    return DEPENDS_ON.get(claim_id.split(".")[1].split("@")[0], PLANT)


def _change(new: float, old: float) -> float:
    """Relative change [%] of ``new`` against ``old``."""
    return 100.0 * (new - old) / old if old else float("inf")


def claims(rows: list[dict], sweep: list[dict], integrity: list[str],
           tunable: list[dict] | None = None, sensitive: list[dict] | None = None,
           plant: JointPlant | None = None, params: str = "default") -> list[Claim]:
    """Verdict per claim of the report (and a few beyond it), each with its criterion;
    ``plant``: the nominal plant the rows ran on (its encoder count sets significance);
    ``params``: the parameter set, whose enforced limits judge "feasible".
    Ids ``friction.<topic>…`` without a parameter set (:meth:`Claim.at` adds it)."""
    from fuzzyarm.plants.joint import JointPlant

    out = []
    plant = JointPlant() if plant is None else plant
    count = float(np.degrees(2 * np.pi / plant.encoder_counts))

    def add(topic, claim, ok, detail, compared=()):
        if compared and max(compared) - min(compared) < 5 * count:
            detail += f" (spread below 5 encoder counts = {5 * count:.4f}°: not significant)"
        claim_id = f"friction.{topic}"
        out.append(Claim(claim_id, claim, detail, bool(ok), depends_on(claim_id)))

    add("integrity",
        "Report Tables 2–6 are internally consistent (averages, ratios)", not integrity,
        "all averages and ratios recomputed; known: " + "; ".join(KNOWN_ROUNDING.values())
        if not integrity else "; ".join(integrity))
    for duration in (5.0, 10.0):
        ss = {c: table(rows, c, duration)[1][2] for c in ("pd", "pid", "fuzzy-e")}
        add(f"ordering.j1.{duration:g}s",
            f"Joint 1, {duration:g} s: fuzzy error-only < PID < PD (steady-state error)",
            ss["fuzzy-e"] < ss["pid"] < ss["pd"],
            f"simulated FFC {ss['fuzzy-e']:.3f}°, PID {ss['pid']:.3f}°, PD {ss['pd']:.3f}° "
            f"(report {REPORT_TABLES[duration]['fuzzy-e'][1][2]}°, "
            f"{REPORT_TABLES[duration]['pid'][1][2]}°, {REPORT_TABLES[duration]['pd'][1][2]}°)",
            tuple(ss.values()))
    for duration in (5.0, 10.0):
        r = simulated_ratios(rows, duration)[("fuzzy-e", "pd")]
        rep = REPORT_RATIOS[duration][("fuzzy-e", "pd")]
        add(f"ffc_pd.j1.{duration:g}s",
            f"{duration:g} s: FFC/PD joint 1 ≈ {rep[0]} % (criterion: ≤ 3× that)",
            r[0] <= 3 * rep[0], f"simulated {r[0]:.2f} %")
        add(f"ffc_pd.j23.{duration:g}s",
            f"{duration:g} s: FFC/PD joints 2–3 ≈ 30 % (criterion: both ≤ 50 %)",
            r[1] <= 50 and r[2] <= 50, f"simulated {r[1]:.1f} %, {r[2]:.1f} % "
            f"(report {rep[1]} %, {rep[2]} %)")
        rp = simulated_ratios(rows, duration)[("fuzzy-e", "pid")]
        add(f"ffc_pid.{duration:g}s",
            f"{duration:g} s: FFC/PID below 100 % on every joint", max(rp) < 100,
            "simulated " + ", ".join(f"J{j + 1} {v:.1f} %" for j, v in enumerate(rp)))
    limit = {c: averages(rows, c)["steady_state_error_deg"]
             for c in ("fuzzy-e", "fuzzy-evd", "fuzzy-tune")}
    add("under_limit.j1.5s",
        "Joint 1, 5 s: fuzzy error-only, e + v_ref and fuzzy-tuning PD under 0.5°",
        max(limit.values()) < LIMIT_DEG,
        ", ".join(f"{c} {v:.3f}°" for c, v in limit.items()))
    present = {r["controller"] for r in rows}
    base = {c: averages(rows, c) for c in CONTROLLERS if c in present}
    for (scheme, ref), changes in REPORT_CHANGES.items():
        sim = {m: _change(base[scheme][m], base[ref][m]) for m in changes}
        ok = all(np.sign(sim[m]) == np.sign(v) for m, v in changes.items())
        add(f"change.{scheme}_vs_{ref}.j1.5s",
            f"Joint 1, 5 s: {scheme} vs {ref}: " + ", ".join(
            f"{_METRIC[m]} {v:+.0f} %" for m, v in changes.items()) + " (criterion: signs)",
            ok, "simulated " + ", ".join(f"{_METRIC[m]} {sim[m]:+.0f} %" for m in changes))
    add("tune_better_than_evd.j1.5s",
        "Joint 1, 5 s: fuzzy-tuning PD steady state better than e + v_ref (0.17° vs 0.285°)",
        base["fuzzy-tune"]["steady_state_error_deg"] < base["fuzzy-evd"]["steady_state_error_deg"],
        f"simulated {base['fuzzy-tune']['steady_state_error_deg']:.3f}° vs "
        f"{base['fuzzy-evd']['steady_state_error_deg']:.3f}°",
        (base["fuzzy-tune"]["steady_state_error_deg"],
         base["fuzzy-evd"]["steady_state_error_deg"]))
    ev, evd = sweep_stats(sweep, "fuzzy-ev"), sweep_stats(sweep, "fuzzy-evd")
    add("robustness.measured_velocity",
        "Measured velocity is less robust than reference velocity (criterion: worst joint-1 "
        "steady state over the ±30 % sweep)", ev["max"] > evd["max"],
        f"worst e + v {ev['max']:.3f}°, e + v_ref {evd['max']:.3f}°", (ev["max"], evd["max"]))
    add("ee_not_promising",
        "Error + velocity error is not promising (criterion: joint-1 steady state worse than "
        "error-only)", base["fuzzy-ee"]["steady_state_error_deg"]
        > base["fuzzy-e"]["steady_state_error_deg"],
        f"e + ė {base['fuzzy-ee']['steady_state_error_deg']:.3f}° vs error-only "
        f"{base['fuzzy-e']['steady_state_error_deg']:.3f}°",
        (base["fuzzy-ee"]["steady_state_error_deg"], base["fuzzy-e"]["steady_state_error_deg"]))
    tune = sweep_stats(sweep, "fuzzy-tune")
    add("tune_more_consistent",
        "Fuzzy-tuning PD steady state more consistent than e + v_ref (std over the sweep)",
        tune["std"] < evd["std"], f"std {tune['std']:.4f}° vs {evd['std']:.4f}°",
        (tune["std"], evd["std"]))
    if "fuzzy-pid" in base:
        fp, fe = base["fuzzy-pid"], base["fuzzy-e"]
        add("fuzzy_pid_weaker.j1.5s",
            "Joint 1, 5 s: the FLC added to PID instead of PD performs weaker, especially in "
            "steady state (criterion: fuzzy + PID steady-state error above fuzzy error-only's)",
            fp["steady_state_error_deg"] > fe["steady_state_error_deg"],
            f"fuzzy + PID ss {fp['steady_state_error_deg']:.3f}°, ∫|e| "
            f"{fp['dynamic_error']:.3f} deg·s, max {fp['max_error_deg']:.3f}°; fuzzy + PD ss "
            f"{fe['steady_state_error_deg']:.3f}°, ∫|e| {fe['dynamic_error']:.3f} deg·s, max "
            f"{fe['max_error_deg']:.3f}°",
            (fp["steady_state_error_deg"], fe["steady_state_error_deg"]))
    ffc = table(rows, "fuzzy-e", 5.0)
    add("ffc.j1_smallest.5s",
        "FFC: joint 1 has the smallest steady-state error of joints 1–3 (5 s)",
        ffc[1][2] < min(ffc[2][2], ffc[3][2]),
        ", ".join(f"J{j} {ffc[j][2]:.3f}°" for j in (1, 2, 3)), (ffc[1][2], ffc[2][2], ffc[3][2]))
    diffs = [abs(t[0] - t[1]) / max(t[2], 1e-9) for c in ("pd", "pid", "fuzzy-e")
             for t in table(rows, c, 5.0).values()]
    add("directions_differ",
        "N1→N2 and N2→N1 differ (residual gravity; criterion: mean |difference| > 10 % of avg)",
        float(np.mean(diffs)) > 0.10, f"mean relative difference {100 * np.mean(diffs):.0f} %")
    if tunable:
        med = {r["controller"]: r["median_random_cost"] for r in tunable if r["joint"] == 1}
        ok = {r["controller"]: r.get("feasible_share", 1.0) for r in tunable if r["joint"] == 1}
        add("tunability.constant_harder",
            "Constant compensation is harder to tune than fuzzy error-only (criterion: median "
            "cost of random settings in the common box, joint 1, PD and PID above fuzzy-e)",
            med["pd"] > med["fuzzy-e"] and med["pid"] > med["fuzzy-e"],
            f"median random-setting cost PD {med['pd']:.3f}, PID {med['pid']:.3f}, "
            f"fuzzy-e {med['fuzzy-e']:.3f} (degree-equivalent; feasible share PD "
            f"{100 * ok['pd']:.0f} %, PID {100 * ok['pid']:.0f} %, fuzzy-e "
            f"{100 * ok['fuzzy-e']:.0f} %)")
    if sensitive:
        worst = {r["controller"]: r for r in sensitive}
        add("sensitivity.constant_strong",
            "Performance of the constant compensation changes strongly for small parameter "
            "changes (criterion: share of single ±10 % changes that make it infeasible or "
            "> 1.5× worse, joint 1, PD above fuzzy-e)",
            worst["pd"]["significant_share"] > worst["fuzzy-e"]["significant_share"],
            "; ".join(f"{c} {100 * worst[c]['significant_share']:.0f} % "
                      f"({worst[c]['infeasible_changes']} of {worst[c]['changes']} infeasible, "
                      f"worst feasible ×{worst[c]['worst_ratio']:.2f})"
                      for c in ("pd", "pid", "fuzzy-e")))
    hunting = select(rows, controller="pid", hunting=True)
    add("pid_hunts",
        "Beyond the report: PID + constant compensation hunts with stiction", bool(hunting),
        f"{len(hunting)} of 12 PID runs show a limit cycle" if hunting
        else "no limit cycle detected in the 12 PID runs")
    if any(r["controller"] == "fuzzy-e-fit" for r in rows):
        from fuzzyarm.friction.params import param_set

        fit = averages(rows, "fuzzy-e-fit")["steady_state_error_deg"]
        ok = feasible_everywhere(rows, "fuzzy-e-fit", 5.0, param_set(params).limits_of("fuzzy-e"))
        add("fit_consequents",
            "Beyond the report: consequents fitted from logged data match Table 1 (joint 1 "
            "steady state within ×2, and feasible)",
            fit <= 2 * base["fuzzy-e"]["steady_state_error_deg"] and ok,
            f"fitted {fit:.3f}° vs Table 1 {base['fuzzy-e']['steady_state_error_deg']:.3f}°, "
            f"{'feasible' if ok else 'infeasible'}",
            (fit, base["fuzzy-e"]["steady_state_error_deg"]))
    return out


_METRIC = {"dynamic_error": "dynamic", "max_error_deg": "max", "steady_state_error_deg": "ss"}
