"""The friction study's simulations at one parameter set: every tuned controller in both
directions and durations, the seeded robustness sweep, tunability and ±10 % sensitivity,
fitted consequents, the plant-fidelity ablation and the long hold; and the summaries of
their rows (tables, averages, ratios, feasibility, stick band).

The simulations are independent runs; the functions that make many of them take ``jobs``
(worker processes, or an open :class:`fuzzyarm.infra.executor.Executor`; 1 = in this process,
the default) and return the same rows, in the same order, whatever its value.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fuzzyarm.experiments.friction.data import LIMIT_DEG, REPORT_RATIOS
from fuzzyarm.friction.controllers import CONTROLLERS
from fuzzyarm.friction.experiment import DIRECTIONS

if TYPE_CHECKING:
    from fuzzyarm.friction.controllers import ControllerConfig
    from fuzzyarm.infra.executor import Executor
    from fuzzyarm.plants.joint import JointPlant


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
    from fuzzyarm.friction.tuning import with_stiffness
    from fuzzyarm.plants.gains import tuned_configs
    from fuzzyarm.plants.joint import JointPlant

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
    from fuzzyarm.friction.tuning import executor
    from fuzzyarm.plants.joint import JointPlant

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
                plant: JointPlant | None = None, params: str = "default") -> list[dict]:
    """What a ±``rel`` change of each tuned parameter does (joint 1, 5-s experiment): the
    report's "performance changes significantly for small parameter changes".

    Per controller: the accuracy cost of the tuned setting, the worst performance ratio over
    the feasible changes, how many changes make the setting infeasible, and the share of
    changes that are significant (infeasible, or more than 1.5× the accuracy cost).
    Feasible: by the limits the parameter set ``params`` enforces for the controller.
    """
    from fuzzyarm.friction.tuning import executor

    with executor(jobs) as ex:
        return ex.map(_sensitivity_of, [(name, tuned, joint, rel, plant, params)
                                        for name in names])


def _sensitivity_of(name: str, tuned: dict, joint: int, rel: float,
                    plant: JointPlant | None = None, params: str = "default") -> dict:
    """One controller's row of :func:`sensitivity`."""
    from dataclasses import replace

    from fuzzyarm.friction.experiment import run_joint
    from fuzzyarm.friction.params import param_set
    from fuzzyarm.friction.tuning import feasible, performance, with_stiffness
    from fuzzyarm.plants.gains import tuned_configs
    from fuzzyarm.plants.joint import JointPlant

    plant = JointPlant() if plant is None else plant
    peak = float(plant.peak_torque[joint])
    limits = param_set(params).limits_of(name)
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
            if not feasible(rows, peak, limits):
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
    from fuzzyarm.fuzzy import fit_consequents, load
    from fuzzyarm.fuzzy.io import save
    from fuzzyarm.plants.gains import tuned_configs
    from fuzzyarm.plants.joint import JointPlant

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


def simulated_ratios(rows: list[dict], duration: float) -> dict:
    """Tables 5/6 from the simulation: (num, den) → ratios of averages [%] for joints 1–3."""
    out = {}
    for num, den in REPORT_RATIOS[duration]:
        a, b = table(rows, num, duration), table(rows, den, duration)
        out[(num, den)] = tuple(100 * a[j][2] / b[j][2] if b[j][2] else float("inf")
                                for j in (1, 2, 3))
    return out


def feasible_everywhere(rows: list[dict], controller: str, duration: float,
                        limits: Sequence[str] | None = None) -> bool:
    """The tuner's feasibility rule on every joint of one controller's runs (``limits``:
    the limits judged, default all)."""
    from fuzzyarm.friction.params import LIMITS
    from fuzzyarm.friction.tuning import feasible
    from fuzzyarm.plants.joint import JointPlant

    peak = JointPlant().peak_torque
    return all(feasible(select(rows, controller=controller, duration=duration, joint=j),
                        peak[j - 1], LIMITS if limits is None else limits) for j in (1, 2, 3))


STUDY_NAMES = (*CONTROLLERS, "pd-vref", "pid-vref", "fuzzy-e-fit", "fuzzy-e-alt")
#: shipped FLC of the error-only scheme with the alternative output set (SPEC §3.3.1)
ALT_FCL = "joint1_error_only_alt"


def alternative_outputs(tuned: dict) -> dict:
    """The tuning entries of "fuzzy-e-alt": fuzzy error-only with its tuned gains and the
    alternative singletons ±0.5/±0.75/±1 (:data:`ALT_FCL`, SPEC §3.3.1 "or between 0.5 and
    1 for some experiments") on every joint, so the two output sets differ in nothing else."""
    return {"controllers": {"fuzzy-e-alt": [
        {**entry, "controller": "fuzzy-e", "config": {**entry.get("config", {}), "fcl": ALT_FCL}}
        for entry in tuned["controllers"]["fuzzy-e"]]}}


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
    from fuzzyarm.friction.tuning import executor
    from fuzzyarm.plants.joint import JointPlant

    nominal = JointPlant() if plant is None else plant  # no variant changes the peak torques
    cases = [(label, name) for label in ABLATION for name in names]
    with executor(jobs) as ex:
        runs = ex.map(evaluate, [(name, tuned, nominal.with_(**ABLATION[label]), (5.0,))
                                      for label, name in cases])
    return [{"controller": name, "plant": label, "feasible": feasible_everywhere(rows, name, 5.0),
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
    from fuzzyarm.friction.tuning import executor
    from fuzzyarm.plants.joint import JointPlant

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


def limit_rows(rows: list[dict], plant: JointPlant | None = None,
               duration: float = 5.0) -> list[dict]:
    """Per controller and joint at ``duration``: the errors (averages of both directions,
    degrees; ∫|e| in deg·s) beside each feasibility limit, judged whether or not the set's
    tuner enforced it (:func:`fuzzyarm.friction.tuning.limit_report`): worst ripple and its
    limit [N·m], rest stiffness and its limit [N·m/rad], hunting, and the limits broken."""
    from fuzzyarm.friction.tuning import limit_report
    from fuzzyarm.plants.joint import JointPlant

    peak = (JointPlant() if plant is None else plant).peak_torque
    out = []
    for c in dict.fromkeys(r["controller"] for r in rows):
        for j in (1, 2, 3):
            mine = select(rows, controller=c, duration=duration, joint=j)
            if not mine:
                continue
            a = averages(rows, c, duration, j)
            out.append({"controller": c, "joint": j,
                        **{k: a[k] for k in ("steady_state_error_deg", "dynamic_error",
                                             "max_error_deg")},
                        **limit_report(mine, float(peak[j - 1]))})
    return out
