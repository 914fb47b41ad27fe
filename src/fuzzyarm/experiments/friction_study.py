"""The friction study: the report's Tables 2–6 and text claims against the simulation.

Every controller is tuned by the same procedure and budget on the nominal 5-s experiment
(:mod:`fuzzyarm.friction.tuning`), then run in both directions and both durations on the
nominal joint plant, and on a seeded ±30 % friction/payload sweep. The report's values are
stored here as data (SPEC §3.6, with a data-integrity check); each claim gets a verdict from
a stated criterion. The simulation is reported as it is: where it disagrees with the report,
the verdict says so and the ``detail`` says why.

The simulations are independent runs; the functions that make many of them take ``jobs``
(worker processes, or an open :class:`fuzzyarm.infra.executor.Executor`; 1 = in this process,
the default) and return the same rows, in the same order, whatever its value.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fuzzyarm.friction.controllers import CONTROLLERS
from fuzzyarm.friction.experiment import DIRECTIONS

if TYPE_CHECKING:
    from fuzzyarm.friction.controllers import ControllerConfig
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.infra.executor import Executor

# ------------------------------------------------------------------ the report's data (deg)

#: Tables 3/4 (Table 2 is the "fuzzy" row of Table 3): controller → joint → (N1→N2, N2→N1, avg)
REPORT_TABLES: dict[float, dict[str, dict[int, tuple[float, float, float]]]] = {
    5.0: {
        "pd": {1: (7.283, 4.574, 5.929), 2: (0.515, 0.077, 0.296), 3: (0.887, 0.332, 0.609)},
        "pid": {1: (0.120, 1.339, 0.730), 2: (0.046, 0.539, 0.293), 3: (0.314, 0.051, 0.183)},
        "fuzzy-e": {1: (0.034, 0.033, 0.034), 2: (0.076, 0.102, 0.089),
                    3: (0.217, 0.117, 0.167)},
    },
    10.0: {
        "pd": {1: (7.632, 5.268, 6.446), 2: (1.784, 1.615, 1.699), 3: (3.345, 3.021, 3.183)},
        "pid": {1: (0.496, 1.886, 1.191), 2: (0.501, 0.603, 0.552), 3: (3.264, 2.290, 2.777)},
        "fuzzy-e": {1: (0.014, 0.060, 0.037), 2: (0.289, 0.800, 0.545),
                    3: (1.348, 0.485, 0.917)},
    },
}
#: Tables 5/6: (numerator, denominator) → ratio of averages [%] for joints 1, 2, 3
REPORT_RATIOS: dict[float, dict[tuple[str, str], tuple[float, float, float]]] = {
    5.0: {("pid", "pd"): (12.31, 98.99, 30.05), ("fuzzy-e", "pd"): (0.57, 30.07, 27.42),
          ("fuzzy-e", "pid"): (4.66, 30.37, 91.26)},
    10.0: {("pid", "pd"): (18.48, 32.49, 87.24), ("fuzzy-e", "pd"): (0.57, 32.08, 28.81),
           ("fuzzy-e", "pid"): (3.11, 98.73, 33.02)},
}
#: the text's joint-1, 5-s percentages: (scheme, baseline) → {metric: change [%]}
REPORT_CHANGES: dict[tuple[str, str], dict[str, float]] = {
    ("fuzzy-evd", "fuzzy-e"): {"dynamic_error": -30.0, "max_error_deg": -40.0,
                               "steady_state_error_deg": 735.0},
    ("fuzzy-tune", "fuzzy-e"): {"dynamic_error": -21.0, "max_error_deg": -23.0,
                                "steady_state_error_deg": 410.0},
    ("fuzzy-tune", "pid"): {"dynamic_error": -55.0},
}
REPORT_VALUES = {"fuzzy-evd": 0.285, "fuzzy-tune": 0.17}  # joint-1 steady state [deg]
LIMIT_DEG = 0.5
#: cells SPEC §3.6 flags as averaged from unrounded data (kept as reported): table, ctl, joint
KNOWN_ROUNDING = {(10.0, "pd", 1): "6.446 vs computed 6.450 (report averaged unrounded data)"}
LABELS = {"pd": "PD", "pid": "PID", "fuzzy-e": "Fuzzy error-only (FFC)",
          "fuzzy-evd": "Fuzzy e + v_ref", "fuzzy-ev": "Fuzzy e + v", "fuzzy-ee": "Fuzzy e + ė",
          "fuzzy-tune": "Fuzzy-tuning PD", "pd-vref": "PD, τ0·sgn(v_ref)",
          "pid-vref": "PID, τ0·sgn(v_ref)", "fuzzy-e-fit": "Fuzzy e, fitted consequents"}


#: why a claim may not reproduce: (regex on the claim, what it depends on); read by the
#: reproduction report (:mod:`fuzzyarm.experiments.reproduce`)
CLAIM_REASONS = (
    (r"< PID < PD|FFC/PD|FFC/PID", "Unmeasured plant parameters: the ordering holds at few "
     "of the map's sets; the report's PD is ~8× softer at rest than the tuned one, and the "
     "simulated PID's integral walks out of the stick band."),
    (r"under 0\.5°", "The error of a stopped joint is bounded by its stick band, which depends "
     "on the unmeasured encoder resolution and servo rate (see the map)."),
    (r"vs fuzzy-e|vs pid|better than e \+ v_ref|more consistent|less robust|not promising",
     "A second-order difference between controllers, smaller than its change across the "
     "map's unmeasured plant parameters (see the map)."),
    (r"harder to tune|changes strongly", "Depends on the feasibility rule and the plant set "
     "(docs/friction.md, the feasibility rule)."),
    (r"hunts", "Beyond the report: hunting over the hold depends on the friction model "
     "(stick-slip hunts more than LuGre)."),
    (r".", "Depends on the unmeasured plant parameters (encoder, servo rate, sensor, friction "
     "model; see the map)."),
)


def label(name: str) -> str:
    """Short display name of a controller (without the "(FFC)" tag)."""
    return LABELS.get(name, name).split(" (")[0]


def integrity_check(tol_deg: float = 0.001, tol_pct: float = 0.01) -> list[str]:
    """SPEC §7 item 3: recompute averages and ratios of the stored report tables.

    Returns a list of problems (empty when consistent). Averages: |mean − avg| ≤ tol_deg plus
    half a unit of the last digit, except the cells of :data:`KNOWN_ROUNDING`; ratios:
    |100·num/den − ratio| ≤ tol_pct plus the rounding of the three-decimal averages.
    """
    problems = []
    for duration, table in REPORT_TABLES.items():
        for name, joints in table.items():
            for joint, (a, b, avg) in joints.items():
                if (duration, name, joint) in KNOWN_ROUNDING:
                    continue
                if abs((a + b) / 2 - avg) > tol_deg + 0.0005:
                    problems.append(f"{duration:g}-s {name} J{joint}: ({a}+{b})/2 != {avg}")
        for (num, den), ratios in REPORT_RATIOS[duration].items():
            for joint, ratio in zip((1, 2, 3), ratios, strict=True):
                n, d = table[num][joint][2], table[den][joint][2]
                rounding = 100 * 0.0005 * (1 / d + n / d**2)
                if abs(100 * n / d - ratio) > tol_pct + rounding:
                    problems.append(f"{duration:g}-s {num}/{den} J{joint}: "
                                    f"{100 * n / d:.2f} % != {ratio} %")
    return problems


# ------------------------------------------------------------------ simulation

def select(rows: list[dict], **match) -> list[dict]:
    """The rows whose fields equal every ``match`` item, e.g. controller="pd", duration=5.0."""
    return [r for r in rows if all(r[k] == v for k, v in match.items())]


def evaluate(name: str, tuned: dict, plant: JointPlant | None = None,
             durations: Sequence[float] = (5.0, 10.0),
             keep_log: bool = False, hold: float = 15.0) -> list[dict]:
    """Rows (controller, duration, joint, direction, metrics, rest stiffness) of a tuned
    controller (see :func:`fuzzyarm.friction.tuning.with_stiffness`); runs end at ``hold``
    [s] (the steady state is read at 15 s whatever the hold)."""
    from fuzzyarm.friction.experiment import run_experiment
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import tuned_configs, with_stiffness

    plant = JointPlant() if plant is None else plant
    configs = tuned_configs(name, tuned=tuned, nominal=plant)
    rows = []
    for duration in durations:
        for row in run_experiment(plant, configs, duration, keep_log, hold):
            j = row["joint"] - 1
            rows.extend(with_stiffness([{"controller": name, **row}], configs[j], plant, j))
    return rows


def table(rows: list[dict], controller: str, duration: float,
          metric: str = "steady_state_error_deg") -> dict[int, tuple[float, float, float]]:
    """joint → (N1→N2, N2→N1, average) of one metric, the layout of Tables 2–4."""
    out = {}
    for joint in (1, 2, 3):
        vals = [select(rows, controller=controller, duration=duration, joint=joint,
                       direction=d)[0][metric] for d in DIRECTIONS]
        out[joint] = (vals[0], vals[1], float(np.mean(vals)))
    return out


def robustness(tuned: dict, controllers: Sequence[str], samples: int = 12, seed: int = 30,
               spread: float = 0.3, jobs: int | Executor | None = 1,
               plant: JointPlant | None = None) -> list[dict]:
    """Seeded sweep: friction scale and payload each uniform in ±``spread`` of the nominal
    ``plant`` (default: the default plant).

    Returns rows (controller, sample, friction_scale, payload [kg], joint, direction,
    metrics) on the 5-s experiment with the controllers left as tuned.
    """
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import executor

    nominal = JointPlant() if plant is None else plant
    rng = np.random.default_rng(seed)
    draws = rng.uniform(1 - spread, 1 + spread, size=(samples, 2))
    plants = [nominal.with_(friction_scale=float(fs), payload=float(nominal.payload * ps))
              for fs, ps in draws]
    cases = [(k, name) for k in range(samples) for name in controllers]
    with executor(jobs) as ex:
        runs = ex.map(evaluate, [(name, tuned, plants[k], (5.0,)) for k, name in cases])
    return [{**row, "sample": k, "friction_scale": plants[k].friction_scale,
             "payload": plants[k].payload} for (k, _), rows in zip(cases, runs, strict=True)
            for row in rows]


def tunability(tuned: dict, names: Sequence[str] = CONTROLLERS) -> list[dict]:
    """How forgiving each controller's parameters are: over the tuner's Sobol samples (random
    settings in the common search box), the median cost (infeasible settings count with
    their penalty), the share within 2× the best and the share that is feasible."""
    from fuzzyarm.friction.tuning import INFEASIBLE

    rows = []
    for name in names:
        for j, entry in enumerate(tuned["controllers"][name]):
            costs = np.asarray(entry["sobol_costs"])
            rows.append({"controller": name, "joint": j + 1, "best_cost": entry["cost"],
                         "median_random_cost": float(np.median(costs)),
                         "good_share": float(np.mean(costs <= 2 * entry["cost"])),
                         "feasible_share": float(np.mean(costs < INFEASIBLE))})
    return rows


def sensitivity(tuned: dict, names: Sequence[str] = CONTROLLERS, joint: int = 0,
                rel: float = 0.1, jobs: int | Executor | None = 1,
                plant: JointPlant | None = None) -> list[dict]:
    """What a ±``rel`` change of each tuned parameter does (joint 1, 5-s experiment): the
    report's "performance changes significantly for small parameter changes".

    Per controller: the accuracy cost of the tuned setting, the worst performance ratio over
    the feasible changes, how many changes make the setting infeasible, and the share of
    changes that are significant (infeasible, or more than 1.5× the accuracy cost).
    """
    from fuzzyarm.friction.tuning import executor

    with executor(jobs) as ex:
        return ex.map(_sensitivity_of, [(name, tuned, joint, rel, plant) for name in names])


def _sensitivity_of(name: str, tuned: dict, joint: int, rel: float,
                    plant: JointPlant | None = None) -> dict:
    """One controller's row of :func:`sensitivity`."""
    from dataclasses import replace

    from fuzzyarm.friction.experiment import run_joint
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import feasible, performance, tuned_configs, with_stiffness

    plant = JointPlant() if plant is None else plant
    peak = float(plant.peak_torque[joint])
    config = tuned_configs(name, tuned=tuned, nominal=plant)[joint]

    def runs(c):
        return with_stiffness([run_joint(plant, joint, c, d, 5.0) for d in DIRECTIONS], c,
                              plant, joint)

    base = performance(runs(config))
    worst, worst_param, infeasible, significant, changes = 1.0, "", 0, 0, 0
    for param, v in config.gains.items():
        for f in (1 - rel, 1 + rel):
            rows = runs(replace(config, gains={**config.gains, param: v * f}))
            changes += 1
            if not feasible(rows, peak):
                infeasible += 1
                significant += 1
                continue
            ratio = performance(rows) / base
            significant += ratio > 1.5
            if ratio > worst:
                worst, worst_param = ratio, f"{param} ×{f:g}"
    return {"controller": name, "joint": joint + 1, "cost": base,
            "worst_ratio": worst, "worst_change": worst_param,
            "infeasible_changes": infeasible, "changes": changes,
            "significant_share": significant / changes}


def fit_from_log(tuned: dict, out_dir: Path,
                 plant: JointPlant | None = None) -> tuple[dict, Path]:
    """Fit the error-only FLC's singletons from logged plant data ("obtained directly from
    experiments"), one file per joint.

    The tuned fuzzy-e controller runs the nominal 5-s experiment; from the logged encoder
    signals the torque the joint needed beyond inertia is estimated, τ̂ = τ − J_nom·q̈_meas
    (friction plus GC residual), and the singleton values are least-squares fitted so that
    K_j·FLC(e) ≈ τ̂ (fuzzyarm.fuzzy.fit_consequents, values bounded to [−1, 1]).
    Returns the tuning entry for "fuzzy-e-fit" (same gains, fitted FCL per joint) and the folder.
    """
    from fuzzyarm.friction.controllers import FCL_FILES
    from fuzzyarm.friction.experiment import reference, run_joint
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import tuned_configs
    from fuzzyarm.fuzzy import fit_consequents, load
    from fuzzyarm.fuzzy.io import save

    plant = JointPlant() if plant is None else plant
    configs = tuned_configs("fuzzy-e", tuned=tuned, nominal=plant)
    base = load(FCL_FILES["fuzzy-e"])
    folder = Path(out_dir) / "fitted"
    folder.mkdir(parents=True, exist_ok=True)
    entries = []
    for j, config in enumerate(configs):
        e_all, target = [], []
        for d in DIRECTIONS:
            row = run_joint(plant, j, config, d, 5.0, keep_log=True)
            tau, e, t = row["tau"], row["e"], row["t"]
            ref = reference(d, 5.0, plant.control_rate)
            q_meas = ref.q[:, j] - e
            acc = np.gradient(np.gradient(_smooth(q_meas), t), t)
            e_all.append(e)
            target.append((tau - config.inertia * _smooth(acc)) / config.k_fuzzy)
        fitted = fit_consequents(base, {"e": np.concatenate(e_all)},
                                 np.clip(np.concatenate(target), -1, 1), bounds=(-1.0, 1.0))
        path = folder / f"joint{j + 1}_error_only_fitted.fcl"
        save(fitted, path)
        entry = dict(tuned["controllers"]["fuzzy-e"][j])
        entries.append({**entry, "controller": "fuzzy-e", "config": {"fcl": str(path)}})
    return {"controllers": {"fuzzy-e-fit": entries}}, folder


def _smooth(x: np.ndarray, width: int = 11) -> np.ndarray:
    kernel = np.ones(width) / width
    return np.convolve(np.pad(x, width // 2, mode="edge"), kernel, mode="valid")


# ------------------------------------------------------------------ comparison and claims

def _change(new: float, old: float) -> float:
    """Relative change [%] of ``new`` against ``old``."""
    return 100.0 * (new - old) / old if old else float("inf")


def averages(rows: list[dict], controller: str, duration: float = 5.0, joint: int = 1) -> dict:
    """Mean over both directions of every metric of one controller/duration/joint (hunting:
    any), as :func:`fuzzyarm.friction.experiment.average_directions` computes it."""
    from fuzzyarm.friction.experiment import average_directions

    return average_directions(select(rows, controller=controller, duration=duration,
                                     joint=joint))[0]


def sweep_stats(sweep: list[dict], controller: str, joint: int = 1) -> dict:
    """Steady-state error over the robustness sweep (per sample averaged over directions)."""
    per_sample = {}
    for r in sweep:
        if r["controller"] == controller and r["joint"] == joint:
            per_sample.setdefault(r["sample"], []).append(r["steady_state_error_deg"])
    values = np.array([np.mean(v) for v in per_sample.values()])
    return {"median": float(np.median(values)), "max": float(values.max()),
            "std": float(values.std()), "under_limit": float(np.mean(values < LIMIT_DEG))}


def claims(rows: list[dict], sweep: list[dict], integrity: list[str],
           tunable: list[dict] | None = None, sensitive: list[dict] | None = None,
           plant: JointPlant | None = None) -> list[dict]:
    """Verdict per claim of the report (and a few beyond it), each with its criterion;
    ``plant``: the nominal plant the rows ran on (its encoder count sets significance)."""
    from fuzzyarm.friction.plant import JointPlant

    out = []
    plant = JointPlant() if plant is None else plant
    count = float(np.degrees(2 * np.pi / plant.encoder_counts))

    def add(claim, ok, detail, compared=()):
        if compared and max(compared) - min(compared) < 5 * count:
            detail += f" (spread below 5 encoder counts = {5 * count:.4f}°: not significant)"
        out.append({"claim": claim, "reproduced": bool(ok), "detail": detail})

    add("Report Tables 2–6 are internally consistent (averages, ratios)", not integrity,
        "all averages and ratios recomputed; known: " + "; ".join(KNOWN_ROUNDING.values())
        if not integrity else "; ".join(integrity))
    for duration in (5.0, 10.0):
        ss = {c: table(rows, c, duration)[1][2] for c in ("pd", "pid", "fuzzy-e")}
        add(f"Joint 1, {duration:g} s: fuzzy error-only < PID < PD (steady-state error)",
            ss["fuzzy-e"] < ss["pid"] < ss["pd"],
            f"simulated FFC {ss['fuzzy-e']:.3f}°, PID {ss['pid']:.3f}°, PD {ss['pd']:.3f}° "
            f"(report {REPORT_TABLES[duration]['fuzzy-e'][1][2]}°, "
            f"{REPORT_TABLES[duration]['pid'][1][2]}°, {REPORT_TABLES[duration]['pd'][1][2]}°)",
            tuple(ss.values()))
    for duration in (5.0, 10.0):
        r = simulated_ratios(rows, duration)[("fuzzy-e", "pd")]
        rep = REPORT_RATIOS[duration][("fuzzy-e", "pd")]
        add(f"{duration:g} s: FFC/PD joint 1 ≈ {rep[0]} % (criterion: ≤ 3× that)",
            r[0] <= 3 * rep[0], f"simulated {r[0]:.2f} %")
        add(f"{duration:g} s: FFC/PD joints 2–3 ≈ 30 % (criterion: both ≤ 50 %)",
            r[1] <= 50 and r[2] <= 50, f"simulated {r[1]:.1f} %, {r[2]:.1f} % "
            f"(report {rep[1]} %, {rep[2]} %)")
        rp = simulated_ratios(rows, duration)[("fuzzy-e", "pid")]
        add(f"{duration:g} s: FFC/PID below 100 % on every joint", max(rp) < 100,
            "simulated " + ", ".join(f"J{j + 1} {v:.1f} %" for j, v in enumerate(rp)))
    limit = {c: averages(rows, c)["steady_state_error_deg"]
             for c in ("fuzzy-e", "fuzzy-evd", "fuzzy-tune")}
    add("Joint 1, 5 s: fuzzy error-only, e + v_ref and fuzzy-tuning PD under 0.5°",
        max(limit.values()) < LIMIT_DEG,
        ", ".join(f"{c} {v:.3f}°" for c, v in limit.items()))
    base = {c: averages(rows, c) for c in CONTROLLERS}
    for (scheme, ref), changes in REPORT_CHANGES.items():
        sim = {m: _change(base[scheme][m], base[ref][m]) for m in changes}
        ok = all(np.sign(sim[m]) == np.sign(v) for m, v in changes.items())
        add(f"Joint 1, 5 s: {scheme} vs {ref}: " + ", ".join(
            f"{_METRIC[m]} {v:+.0f} %" for m, v in changes.items()) + " (criterion: signs)",
            ok, "simulated " + ", ".join(f"{_METRIC[m]} {sim[m]:+.0f} %" for m in changes))
    add("Joint 1, 5 s: fuzzy-tuning PD steady state better than e + v_ref (0.17° vs 0.285°)",
        base["fuzzy-tune"]["steady_state_error_deg"] < base["fuzzy-evd"]["steady_state_error_deg"],
        f"simulated {base['fuzzy-tune']['steady_state_error_deg']:.3f}° vs "
        f"{base['fuzzy-evd']['steady_state_error_deg']:.3f}°",
        (base["fuzzy-tune"]["steady_state_error_deg"],
         base["fuzzy-evd"]["steady_state_error_deg"]))
    ev, evd = sweep_stats(sweep, "fuzzy-ev"), sweep_stats(sweep, "fuzzy-evd")
    add("Measured velocity is less robust than reference velocity (criterion: worst joint-1 "
        "steady state over the ±30 % sweep)", ev["max"] > evd["max"],
        f"worst e + v {ev['max']:.3f}°, e + v_ref {evd['max']:.3f}°", (ev["max"], evd["max"]))
    add("Error + velocity error is not promising (criterion: joint-1 steady state worse than "
        "error-only)", base["fuzzy-ee"]["steady_state_error_deg"]
        > base["fuzzy-e"]["steady_state_error_deg"],
        f"e + ė {base['fuzzy-ee']['steady_state_error_deg']:.3f}° vs error-only "
        f"{base['fuzzy-e']['steady_state_error_deg']:.3f}°",
        (base["fuzzy-ee"]["steady_state_error_deg"], base["fuzzy-e"]["steady_state_error_deg"]))
    tune = sweep_stats(sweep, "fuzzy-tune")
    add("Fuzzy-tuning PD steady state more consistent than e + v_ref (std over the sweep)",
        tune["std"] < evd["std"], f"std {tune['std']:.4f}° vs {evd['std']:.4f}°",
        (tune["std"], evd["std"]))
    ffc = table(rows, "fuzzy-e", 5.0)
    add("FFC: joint 1 has the smallest steady-state error of joints 1–3 (5 s)",
        ffc[1][2] < min(ffc[2][2], ffc[3][2]),
        ", ".join(f"J{j} {ffc[j][2]:.3f}°" for j in (1, 2, 3)), (ffc[1][2], ffc[2][2], ffc[3][2]))
    diffs = [abs(t[0] - t[1]) / max(t[2], 1e-9) for c in ("pd", "pid", "fuzzy-e")
             for t in table(rows, c, 5.0).values()]
    add("N1→N2 and N2→N1 differ (residual gravity; criterion: mean |difference| > 10 % of avg)",
        float(np.mean(diffs)) > 0.10, f"mean relative difference {100 * np.mean(diffs):.0f} %")
    if tunable:
        med = {r["controller"]: r["median_random_cost"] for r in tunable if r["joint"] == 1}
        ok = {r["controller"]: r.get("feasible_share", 1.0) for r in tunable if r["joint"] == 1}
        add("Constant compensation is harder to tune than fuzzy error-only (criterion: median "
            "cost of random settings in the common box, joint 1, PD and PID above fuzzy-e)",
            med["pd"] > med["fuzzy-e"] and med["pid"] > med["fuzzy-e"],
            f"median random-setting cost PD {med['pd']:.3f}, PID {med['pid']:.3f}, "
            f"fuzzy-e {med['fuzzy-e']:.3f} (degree-equivalent; feasible share PD "
            f"{100 * ok['pd']:.0f} %, PID {100 * ok['pid']:.0f} %, fuzzy-e "
            f"{100 * ok['fuzzy-e']:.0f} %)")
    if sensitive:
        worst = {r["controller"]: r for r in sensitive}
        add("Performance of the constant compensation changes strongly for small parameter "
            "changes (criterion: share of single ±10 % changes that make it infeasible or "
            "> 1.5× worse, joint 1, PD above fuzzy-e)",
            worst["pd"]["significant_share"] > worst["fuzzy-e"]["significant_share"],
            "; ".join(f"{c} {100 * worst[c]['significant_share']:.0f} % "
                      f"({worst[c]['infeasible_changes']} of {worst[c]['changes']} infeasible, "
                      f"worst feasible ×{worst[c]['worst_ratio']:.2f})"
                      for c in ("pd", "pid", "fuzzy-e")))
    hunting = select(rows, controller="pid", hunting=True)
    add("Beyond the report: PID + constant compensation hunts with stiction", bool(hunting),
        f"{len(hunting)} of 12 PID runs show a limit cycle" if hunting
        else "no limit cycle detected in the 12 PID runs")
    if any(r["controller"] == "fuzzy-e-fit" for r in rows):
        fit = averages(rows, "fuzzy-e-fit")["steady_state_error_deg"]
        add("Beyond the report: consequents fitted from logged data match Table 1 (joint 1 "
            "steady state within ×2, and feasible)",
            fit <= 2 * base["fuzzy-e"]["steady_state_error_deg"]
            and _feasible(rows, "fuzzy-e-fit", 5.0),
            f"fitted {fit:.3f}° vs Table 1 {base['fuzzy-e']['steady_state_error_deg']:.3f}°, "
            f"{'feasible' if _feasible(rows, 'fuzzy-e-fit', 5.0) else 'infeasible'}",
            (fit, base["fuzzy-e"]["steady_state_error_deg"]))
    return out


_METRIC = {"dynamic_error": "dynamic", "max_error_deg": "max", "steady_state_error_deg": "ss"}


def simulated_ratios(rows: list[dict], duration: float) -> dict:
    """Tables 5/6 from the simulation: (num, den) → ratios of averages [%] for joints 1–3."""
    out = {}
    for num, den in REPORT_RATIOS[duration]:
        a, b = table(rows, num, duration), table(rows, den, duration)
        out[(num, den)] = tuple(100 * a[j][2] / b[j][2] if b[j][2] else float("inf")
                                for j in (1, 2, 3))
    return out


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


def _feasible(rows: list[dict], controller: str, duration: float) -> bool:
    """The tuner's feasibility rule on every joint of one controller's runs."""
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import feasible

    peak = JointPlant().peak_torque
    return all(feasible(select(rows, controller=controller, duration=duration, joint=j),
                        peak[j - 1]) for j in (1, 2, 3))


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
                         "yes" if _feasible(rows, c, duration) else "**no**", sw])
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


# ------------------------------------------------------------------ one command

STUDY_NAMES = (*CONTROLLERS, "pd-vref", "pid-vref", "fuzzy-e-fit")


def run_set(out_dir: str | os.PathLike, quick: bool = False, progress: bool = True,
            jobs: int | Executor | None = None, hold: float = 15.0,
            plant: JointPlant | None = None, label: str = "the default set",
            tuned: dict | None = None) -> dict:
    """Tune, evaluate, sweep, compare on one parameter set; write CSV/JSON/Markdown/PNG into
    ``out_dir``.

    quick: tuning budget 16 (8 Sobol) instead of 48 (32 Sobol) evaluations and a 4-sample
    sweep instead of 12. jobs: worker processes (None: one per CPU; 1: all in this process)
    or an open :class:`~fuzzyarm.infra.executor.Executor`; the results do not depend on it.
    hold [s]: end of every run, the tuner's too (15 s, the report's protocol; longer holds let
    slow hunting show and rule it out; the errors are still read up to 15 s). plant: the
    set's nominal plant (default: the default :class:`~fuzzyarm.friction.plant.JointPlant`),
    named ``label`` in the outputs. tuned: gains to use instead of tuning (the stored
    ``tuned.json`` format; its setup is kept in the outputs).
    Returns {"claims": [...], "tables": {...}, "files": [...], "seconds": ...}.
    """
    import time

    from tqdm import tqdm

    from fuzzyarm.friction.experiment import checked_hold
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import VARIANTS, TuningSetup, executor, tune_all
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.report.friction_figures import plot_error_histories, plot_steady_state

    start = time.perf_counter()
    hold = checked_hold(hold)
    plant = JointPlant() if plant is None else plant
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    setup = TuningSetup(budget=16, sobol=8, hold=hold) if quick else TuningSetup(hold=hold)
    names = (*CONTROLLERS, *VARIANTS)
    bar = tqdm(total=len(names) * 3 + 3, desc=f"friction study ({label})", unit="step",
               disable=not progress)
    with executor(jobs) as workers:
        if tuned is None:
            tuned = tune_all(names, plant=plant, setup=setup,
                             progress=lambda name, j: bar.update(1), jobs=workers)
        else:
            tuned = {**tuned, "controllers": dict(tuned["controllers"])}
            setup = TuningSetup(**tuned["setup"])
            bar.update(len(names) * 3)
        fitted, _ = fit_from_log(tuned, out, plant)
        tuned["controllers"].update(fitted["controllers"])
        atomic_write(out / "tuned.json", dumps_json(tuned, indent=1))
        rows = [r for runs in workers.map(evaluate, [(n, tuned, plant, (5.0, 10.0), False, hold)
                                                     for n in STUDY_NAMES])
                for r in runs]
        bar.update(1)
        sweep = robustness(tuned, CONTROLLERS, samples=4 if quick else 12, jobs=workers,
                           plant=plant)
        bar.update(1)
        logged = ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-tune")
        logs = dict(zip(logged, workers.map(evaluate, [(c, tuned, plant, (5.0,), True, hold)
                                                       for c in logged]), strict=True))
        sensitive = sensitivity(tuned, jobs=workers, plant=plant)
        ablated = ablation(tuned, jobs=workers, plant=plant)
        held = long_hold(tuned, jobs=workers, plant=plant, hold=max(hold, LONG_HOLD))
    integrity = integrity_check()
    tunable = tunability(tuned)
    verdicts = claims(rows, sweep, integrity, tunable, sensitive, plant)
    files = [out / "tuned.json"]
    files.append(atomic_write(out / "runs.json", dumps_json(rows)))
    files.append(atomic_write(out / "sweep.json", dumps_json(sweep)))
    files.append(atomic_write(out / "tunability.json",
                              dumps_json({"random_settings": tunable, "sensitivity": sensitive})))
    files.append(atomic_write(out / "runs.csv", _csv(rows)))
    files.append(atomic_write(out / "ablation.json", dumps_json(ablated)))
    files.append(atomic_write(out / "long_hold.json", dumps_json(held)))
    files.append(plot_steady_state(rows, REPORT_TABLES, out / "friction_steady_state.png"))
    files.append(plot_error_histories(logs, out / "friction_errors.png"))
    notes = discussion(rows, tuned, ablated, plant, held)
    tables = {"table3": format_table(rows, 5.0), "table4": format_table(rows, 10.0),
              "table5": format_ratios(rows, 5.0), "table6": format_ratios(rows, 10.0),
              "all": format_all(rows, sweep), "tuning": format_tuning(tunable, sensitive),
              "ablation": format_ablation(ablated)}
    summary = {"set": label, "plant": plant_summary(plant), "hold": hold,
               "claims": verdicts, "tables": tables, "discussion": notes,
               "files": [str(f) for f in files],
               "quick": quick, "tuning": setup.__dict__, "executor": workers.kind,
               "jobs": workers.workers,
               "seconds": round(time.perf_counter() - start, 2)}
    atomic_write(out / "summary.json", dumps_json(summary, indent=1))
    atomic_write(out / "friction_study.md", _markdown(summary))
    bar.update(1)
    bar.close()
    return summary


SETS = ("default", "most consistent")


def run_all(out_dir: str | os.PathLike, quick: bool = False, progress: bool = True,
            jobs: int | Executor | None = None, hold: float = 15.0,
            map_path: str | os.PathLike | None = None,
            consistent: bool | None = None) -> dict:
    """The whole friction study: :func:`run_set` at the default parameter set into
    ``out_dir``, the map of unmeasured parameters (:mod:`fuzzyarm.experiments.friction_map`,
    read from ``map_path`` or the committed map, not recomputed) into ``out_dir/map``, and —
    if ``consistent`` (default: unless ``quick``) — :func:`run_set` again at the map's most
    consistent set into ``out_dir/consistent``. Every claim names the set it was judged on.
    ``quick`` (with the report's 15-s hold) uses the stored tuning of the default set
    (``tuned.json``, made by the full tuner) instead of re-tuning.

    Writes ``out_dir/friction_study.md`` and ``summary.json`` covering all three; returns
    {"claims", "tables", "discussion", "sets", "map", "files", "seconds", ...}.
    """
    import time

    from fuzzyarm.experiments import friction_map as fmap
    from fuzzyarm.friction.tuning import executor, load_tuned
    from fuzzyarm.infra.files import atomic_write, dumps_json

    start = time.perf_counter()
    consistent = not quick if consistent is None else consistent
    if quick and jobs is None and not consistent:
        jobs = 1  # starting workers costs more than the quick study's few runs
    out = Path(out_dir)
    mapped = fmap.write_report(fmap.load_map(map_path), out / "map")
    best = mapped["best"]["set"]
    runs = {}
    with executor(jobs) as workers:
        runs["default"] = run_set(out, quick, progress, workers, hold,
                                  fmap.plant_of(fmap.DEFAULT_SET),
                                  f"the default set ({fmap.describe(fmap.DEFAULT_SET)})",
                                  tuned=load_tuned() if quick and hold == 15.0 else None)
        if consistent:
            runs["most consistent"] = run_set(
                out / "consistent", quick, progress, workers, hold, fmap.plant_of(best),
                f"the most consistent set ({fmap.describe(best)})")
    verdicts = [{**c, "claim": f"{c['claim']} [{name} set]"}
                for name, result in runs.items() for c in result["claims"]]
    summary = {**runs["default"], "claims": verdicts,
               "sets": {"default": fmap.DEFAULT_SET, "most consistent": best},
               "map": {k: v for k, v in mapped.items() if k not in ("verdicts", "markdown")},
               "by_set": {name: {"claims": r["claims"], "tables": r["tables"],
                                 "discussion": r["discussion"], "plant": r["plant"],
                                 "out_dir": str(out if name == "default" else out / "consistent")}
                          for name, r in runs.items()},
               "files": [*runs["default"]["files"], *mapped["files"],
                         *(runs["most consistent"]["files"] if consistent else [])],
               "sections": [mapped["markdown"], _side_by_side(runs)],
               "seconds": round(time.perf_counter() - start, 2)}
    atomic_write(out / "summary.json", dumps_json(summary, indent=1))
    text = _markdown(runs["default"]) + "\n" + mapped["markdown"] + "\n" + _side_by_side(runs)
    atomic_write(out / "friction_study.md", text)
    return summary


def _side_by_side(runs: dict[str, dict]) -> str:
    """Markdown: every claim's verdict at each set, the set named in the header."""
    names = list(runs)
    head = ["claim", *(f"{n} set" for n in names)]
    first = runs[names[0]]["claims"]
    body = []
    for i, c in enumerate(first):
        body.append([c["claim"], *("yes" if runs[n]["claims"][i]["reproduced"] else "**no**"
                                   for n in names)])
    totals = ", ".join(f"{sum(c['reproduced'] for c in runs[n]['claims'])}/"
                       f"{len(runs[n]['claims'])} at {runs[n]['set']}" for n in names)
    parts = ["## Claims at each parameter set", "", f"Reproduced: {totals}.", "",
             markdown_table(head, body), ""]
    if len(names) > 1:
        other = runs[names[1]]
        parts += [f"### Table 3 at {other['set']}", "", other["tables"]["table3"], "",
                  f"### Table 4 at {other['set']}", "", other["tables"]["table4"], "",
                  f"Full study at that set: `{Path(other['files'][0]).parent}/friction_study.md`.",
                  ""]
    return "\n".join(parts)


def plant_summary(plant: JointPlant) -> dict:
    """The unmeasured parameters of a plant (those the map varies), JSON-ready."""
    return {"encoder_counts": int(plant.encoder_counts), "control_rate": float(plant.control_rate),
            "sensor": plant.sensor, "friction_model": plant.friction.params.model,
            "physics_rate": float(plant.physics_rate)}


def stick_band(config: ControllerConfig, plant: JointPlant, joint: int = 0) -> float:
    """Smallest error [rad] at which a controller at rest (v = v_ref = 0, fresh state, so
    no integral) commands the joint's nominal breakaway torque Fs·(1 + payload gain·payload)
    [N·m]: inside this band a stopped joint stays stopped. NaN if it never does (≤ 0.2 rad)."""
    from fuzzyarm.friction.controllers import JointController

    fr = plant.friction
    var = fr.variation.as_array()[joint]
    breakaway = fr.params.fs[joint] * plant.friction_scale * (1 + var[2] * plant.payload)
    ctl = JointController(config)
    for e in np.geomspace(1e-6, 0.2, 400):
        ctl.reset()
        if abs(ctl.step(float(e), 0.0, 0.0, 0.0, 1.0 / plant.control_rate)) >= breakaway:
            return float(e)
    return float("nan")


#: plant variants of the fidelity ablation: label → JointPlant changes
ABLATION = {"full plant": {}, "rigid joint": {"flexible": False},
            "no delay": {"delay_cycles": 0}, "no encoder noise": {"encoder_noise": 0.0},
            "rigid, no delay, no noise": {"flexible": False, "delay_cycles": 0,
                                          "encoder_noise": 0.0}}


def ablation(tuned: dict, names: Sequence[str] = ("pd", "pid", "fuzzy-e"),
             jobs: int | Executor | None = 1, plant: JointPlant | None = None) -> list[dict]:
    """The tuned controllers (left as tuned) on the plant with each fidelity effect removed:
    rows (controller, plant, joint-1 5-s averages, feasible on every joint)."""
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import executor

    nominal = JointPlant() if plant is None else plant  # no variant changes the peak torques
    cases = [(label, name) for label in ABLATION for name in names]
    with executor(jobs) as ex:
        runs = ex.map(evaluate, [(name, tuned, nominal.with_(**ABLATION[label]), (5.0,))
                                      for label, name in cases])
    return [{"controller": name, "plant": label, "feasible": _feasible(rows, name, 5.0),
             **averages(rows, name)} for (label, name), rows in zip(cases, runs, strict=True)]


LONG_HOLD = 60.0


def long_hold(tuned: dict, names: Sequence[str] = ("pd", "pid", "fuzzy-e"),
              jobs: int | Executor | None = 1, plant: JointPlant | None = None,
              hold: float = LONG_HOLD) -> list[dict]:
    """The hunting check over a ``hold``-s run [s] with the controllers as tuned, on the
    set's plant and, when it is not already, with exact stick–slip friction: rows
    (controller, friction_model, joint, direction, hunting, hunting_period_s, slips)."""
    from dataclasses import replace

    from fuzzyarm.friction.models import sm2_friction
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import executor

    nominal = JointPlant() if plant is None else plant
    models = dict.fromkeys((nominal.friction.params.model, "stick-slip"))
    plants = {m: nominal.with_(friction=replace(nominal.friction, params=sm2_friction(m)))
              for m in models}
    cases = [(m, name) for m in models for name in names]
    with executor(jobs) as ex:
        runs = ex.map(evaluate, [(name, tuned, plants[m], (5.0,), False, hold)
                                 for m, name in cases])
    keys = ("joint", "direction", "hunting", "hunting_period_s", "slips")
    return [{"controller": name, "friction_model": m, **{k: r[k] for k in keys}}
            for (m, name), rows in zip(cases, runs, strict=True) for r in rows]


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
    from fuzzyarm.friction.plant import JointPlant
    from fuzzyarm.friction.tuning import (
        INFEASIBLE,
        MAX_RIPPLE,
        rest_stiffness,
        stiffness_limit,
        tuned_configs,
    )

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
            if select(rows, controller=c, duration=10.0) and not _feasible(rows, c, 10.0)]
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


def _markdown(summary: dict) -> str:
    t = summary["tables"]
    p = summary.get("plant", {})
    parts = [f"# Friction study at {summary.get('set', 'the default set')} "
             "(simulated, report value in brackets)", "",
             f"Plant: {p.get('encoder_counts')} counts/rev encoder on the {p.get('sensor')} "
             f"side, {p.get('control_rate', 0):g} Hz servo, {p.get('friction_model')} friction; "
             f"runs held {summary.get('hold', 15.0):g} s (steady state read at 15 s).", "",
             "## Table 3 — steady-state error [deg], 5 s", "", t["table3"], "",
             "## Table 4 — steady-state error [deg], 10 s", "", t["table4"], "",
             "## Table 5 — ratios of averages, 5 s", "", t["table5"], "",
             "## Table 6 — ratios of averages, 10 s", "", t["table6"], "",
             "## Every controller (averages over both directions)", "", t["all"], "",
             "## Tunability (random settings in the common search box; ±10 % changes)", "",
             t["tuning"], "",
             "## Plant fidelity ablation (joint 1, 5 s, controllers as tuned)", "",
             t["ablation"], "",
             "## Why the simulation differs from the report", "",
             *(f"- {line}" for line in summary["discussion"]), "",
             "## Claims", "", "| claim | reproduced | detail |", "|---|---|---|"]
    for c in summary["claims"]:
        parts.append(f"| {c['claim']} | {'yes' if c['reproduced'] else '**no**'} | "
                     f"{c['detail']} |")
    return "\n".join(parts) + "\n"


def _csv(rows: list[dict]) -> str:
    keys = [k for k in rows[0] if not isinstance(rows[0][k], np.ndarray)]
    lines = [",".join(keys)]
    for r in rows:
        lines.append(",".join(str(r[k]) for k in keys))
    return "\n".join(lines) + "\n"
