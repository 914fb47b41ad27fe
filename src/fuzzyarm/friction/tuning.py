"""Automatic tuning: the same procedure and evaluation budget for every controller.

The report tuned each controller by hand "for best performance". Here each controller's
parameters (``TUNABLE``) are tuned per joint on the nominal plant and the 5-s experiment (both
directions) by one seeded procedure: ``sobol`` scrambled-Sobol samples of the (log-scaled)
search box, then Nelder–Mead from the best sample until the budget of ``budget`` plant
evaluations is spent. Every controller gets exactly the same budget.

Cost of one evaluation (both directions averaged), in degrees:
    rms(e) over the last 2 s  +  0.05·∫|e| dt [deg·s]  +  0.05·max|e|
i.e. mainly steady-state accuracy (the report's criterion), with dynamic and maximum error as
tie-breakers.

Feasibility (one rule for every controller, :func:`feasible`): the report's controllers were
tuned by engineers on the light, flexible SM², who would not accept a setting that

- hunts: a limit cycle at rest (:func:`fuzzyarm.friction.experiment.hunting`: stick–slip
  events beyond the presliding range, alternating, or a smooth oscillation, after the
  motion), or
- chatters: torque ripple (:func:`fuzzyarm.friction.experiment.torque_ripple`, the rms of
  the torque content above ≈ 2 Hz over the worst 1-s window) above ``MAX_RIPPLE`` = 5 % of
  the joint's peak torque — a sixth of the breakaway torque, pumped into the booms' 3-Hz
  mode and above, which an engineer sees and hears as the arm buzzing, or
- is too stiff at rest: the small-signal stiffness the stopped joint sees
  (:func:`rest_stiffness`, the slope of the control law across ±1 encoder count: PD/PID
  kp + τ0/ε, or τ0/count when the band ε is narrower than a count; the fuzzy schemes kp + the
  slope of their FLC output at e = 0) above :func:`stiffness_limit` = J·(2π·1.5 Hz)², the
  stiffness of a 1.5-Hz loop on the joint's inertia J — half the booms' 3-Hz first mode.
  The same limit caps the linear kp of the search box, so no controller can put its rest
  loop on the flexible mode through a steep compensation band that kp alone may not have.

An infeasible setting costs ``INFEASIBLE`` (1000, far above any feasible cost) plus its
violation, so the search leaves it but still knows which way is better.

The default budget is 48 evaluations (32 Sobol points, then 16 Nelder–Mead evaluations).
Regenerate the committed gains with ``python -m fuzzyarm.friction.tuning``.

Parallel runs (:mod:`fuzzyarm.infra.executor`): the (controller, joint) tunings are independent,
each seeded by its joint alone, so they run on any executor and give bit-for-bit the gains
of the in-process run (``jobs=1``); results come in task order, not finishing order.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from fuzzyarm.friction.controllers import CONTROLLERS, TUNABLE, ControllerConfig
from fuzzyarm.friction.experiment import DIRECTIONS, peak_speeds, run_joint
from fuzzyarm.friction.params import LIMITS, PARAM_SETS, ParamSet, param_set
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.executor import Executor, executor_of
from fuzzyarm.plants.gains import JOINTS, TUNED_PATH, servo_config
from fuzzyarm.plants.joint import JointPlant

#: bandwidth [Hz] that bounds kp and the rest stiffness (PROPOSED: half the 3-Hz first mode)
BANDWIDTH_HZ = 1.5


@dataclass(frozen=True)
class TuningSetup:
    """Tuning procedure: evaluations per (controller, joint), Sobol share, seed, bandwidth [Hz],
    motion duration and run end (``hold``, for the hunting check) [s]."""

    budget: int = 48
    sobol: int = 32
    seed: int = 1995
    bandwidth_hz: float = BANDWIDTH_HZ
    duration: float = 5.0
    hold: float = 15.0


def search_space(name: str, joint: int, plant: JointPlant,
                 bandwidth_hz: float = BANDWIDTH_HZ) -> list[tuple[str, float, float]]:
    """(parameter, low, high) in physical units; every range is searched log-uniformly."""
    inertia = plant.joint_inertia(joint)
    w = 2 * math.pi * bandwidth_hz
    peak = float(plant.peak_torque[joint])
    c_v = ControllerConfig(name).c_v
    box = {
        "kp": (0.02 * inertia * w**2, inertia * w**2),          # N·m/rad
        "kd": (0.05 * inertia * w, 2.0 * inertia * w),          # N·m·s/rad
        "ki": (0.002 * inertia * w**3, 0.5 * inertia * w**3),    # N·m/(rad·s)
        "tau0": (0.005 * peak, 0.6 * peak),                     # N·m
        "eps": (1e-4, 0.02),                                    # rad
        "k_scale": (0.02, 4.0),                                 # × K_j
        "kv": (0.01 * peak / c_v, 1.0 * peak / c_v),            # N·m·s/rad
    }
    return [(p, *box[p]) for p in TUNABLE[name]]


#: feasibility limit on the torque ripple, fraction of the joint's peak torque
MAX_RIPPLE = 0.05
#: cost added to an infeasible setting (dominates every feasible cost)
INFEASIBLE = 1000.0


def rest_stiffness(config: ControllerConfig, plant: JointPlant, joint: int) -> float:
    """Small-signal stiffness of a controller at rest [N·m/rad]: (τ(+δ) − τ(−δ))/2δ with
    v = v_ref = a_ref = 0 and a fresh state, δ one encoder count of ``plant`` (the smallest
    error the stopped loop can see)."""
    from fuzzyarm.friction.controllers import JointController

    delta = 2 * math.pi / plant.encoder_counts
    ctl = JointController(config)
    dt = 1.0 / plant.control_rate
    torques = []
    for e in (delta, -delta):
        ctl.reset()
        torques.append(ctl.step(e, 0.0, 0.0, 0.0, dt))
    return (torques[0] - torques[1]) / (2 * delta)


def stiffness_limit(plant: JointPlant, joint: int, bandwidth_hz: float = BANDWIDTH_HZ) -> float:
    """The feasible rest stiffness of joint ``joint`` [N·m/rad]: J·(2π·bandwidth)², J the
    joint's inertia with payload [kg·m²]."""
    return plant.joint_inertia(joint) * (2 * math.pi * bandwidth_hz) ** 2


def with_stiffness(rows: list[dict], config: ControllerConfig, plant: JointPlant, joint: int,
                   bandwidth_hz: float = BANDWIDTH_HZ) -> list[dict]:
    """The runs of ``config`` on ``joint`` with its ``rest_stiffness`` [N·m/rad] and
    ``stiffness_ratio`` (to :func:`stiffness_limit`) added, as :func:`violation` reads them."""
    k = rest_stiffness(config, plant, joint)
    ratio = k / stiffness_limit(plant, joint, bandwidth_hz)
    return [{**r, "rest_stiffness": k, "stiffness_ratio": ratio} for r in rows]


def violation(rows: list[dict], peak: float, limits: Sequence[str] = LIMITS,
              scales: tuple[float, float] = (1.0, 1.0)) -> float:
    """How far a set of runs breaks the feasibility rule (0 = feasible): per run, the
    relative ripple excess over ``MAX_RIPPLE``·peak [N·m], plus 1 for hunting, plus the
    relative excess of the rest stiffness over its limit (rows' ``stiffness_ratio``, see
    :func:`with_stiffness`; rows without it are not judged on stiffness), averaged.
    ``limits``: the limits judged (default all three; a parameter set may drop some);
    ``scales``: (ripple, stiffness) limits × these factors (``math.inf``: no limit; the
    friction map's axes)."""
    hunt, ripple, stiff = (name in limits for name in LIMITS)
    ripple_limit = MAX_RIPPLE * peak * scales[0]
    return float(np.mean([(max(0.0, r["torque_ripple"] / ripple_limit - 1.0)
                           if ripple else 0.0)
                          + (1.0 if hunt and r["hunting"] else 0.0)
                          + (max(0.0, r.get("stiffness_ratio", 0.0) / scales[1] - 1.0)
                             if stiff else 0.0)
                          for r in rows]))


def feasible(rows: list[dict], peak: float, limits: Sequence[str] = LIMITS,
             scales: tuple[float, float] = (1.0, 1.0)) -> bool:
    """True when no run hunts, no run's torque ripple exceeds ``MAX_RIPPLE``·peak and the
    rest stiffness is within its limit (only the ``limits`` named, each ripple/stiffness
    limit × ``scales``)."""
    return violation(rows, peak, limits, scales) == 0.0


def limit_report(rows: list[dict], peak: float) -> dict:
    """Each feasibility limit of a set of runs, judged whether or not a parameter set
    enforces it: ``ripple`` (worst run) [N·m] and ``ripple_limit`` = ``MAX_RIPPLE``·peak,
    ``rest_stiffness`` [N·m/rad] and ``stiffness_limit`` (rows of :func:`with_stiffness`),
    ``hunting``, and ``broken``: the names of the limits broken (of :data:`LIMITS`)."""
    ripple = max(r["torque_ripple"] for r in rows)
    out = {"ripple": ripple, "ripple_limit": MAX_RIPPLE * peak,
           "hunting": any(r["hunting"] for r in rows)}
    if all("rest_stiffness" in r for r in rows):
        out["rest_stiffness"] = rows[0]["rest_stiffness"]
        out["stiffness_limit"] = rows[0]["rest_stiffness"] / rows[0]["stiffness_ratio"]
    out["broken"] = [name for name in LIMITS if violation(rows, peak, (name,)) > 0.0]
    return out


def performance(rows: list[dict]) -> float:
    """The cost's accuracy part (degrees): rms(e, last 2 s) + 0.05·∫|e| + 0.05·max|e|."""
    return float(np.mean([r["steady_rms_deg"] + 0.05 * r["dynamic_error"]
                          + 0.05 * r["max_error_deg"] for r in rows]))


def cost(rows: list[dict], peak: float, limits: Sequence[str] = LIMITS,
         scales: tuple[float, float] = (1.0, 1.0)) -> float:
    """Tuning cost of a set of runs (degrees; see the module docstring); peak torque [N·m].
    Infeasible settings (by the ``limits`` enforced, × ``scales``) cost ``INFEASIBLE`` +
    100·violation more."""
    perf = performance(rows)
    bad = violation(rows, peak, limits, scales)
    return perf if bad == 0.0 else perf + INFEASIBLE + 100.0 * bad


def tune_joint(name: str, joint: int, plant: JointPlant | None = None,
               setup: TuningSetup = TuningSetup(), params: str | ParamSet = "default",
               scales: tuple[float, float] = (1.0, 1.0), **config_changes) -> dict:
    """Tune one controller on one joint; returns gains, cost, the evaluation count and the
    costs of the Sobol samples (``sobol_costs``: how forgiving the parameters are).

    ``params``: the parameter set (:mod:`fuzzyarm.friction.params`): the gains it holds
    stay at their values (never searched), only its enforced limits enter the cost, and a
    set that would move a LEGIBLE value it does not list is refused. ``scales``: the
    (ripple, stiffness) limits × these factors (``math.inf``: none; the friction map's axes).
    ``config_changes`` are fixed ControllerConfig fields (e.g. compensation="reference")."""
    from scipy.optimize import minimize
    from scipy.stats import qmc

    plant = JointPlant() if plant is None else plant
    params = param_set(params)
    held = params.held_gains(name)
    searched = params.searched(name)
    limits = params.limits_of(name)
    space = [s for s in search_space(name, joint, plant, setup.bandwidth_hz)
             if s[0] in searched]
    lo = np.log([s[1] for s in space])
    hi = np.log([s[2] for s in space])
    v_max = peak_speeds(setup.duration)
    evaluations: list[float] = []

    def gains_of(u):
        x = np.exp(lo + np.clip(u, 0.0, 1.0) * (hi - lo))
        found = {p: float(v) for (p, _, _), v in zip(space, x, strict=True)}
        if not held:
            return found
        return {p: float(held[p]) if p in held else found[p] for p in TUNABLE[name]}

    def objective(u):
        if len(evaluations) >= setup.budget:
            return 1e9  # budget spent: refuse further evaluations
        config = replace(servo_config(name, joint, plant, gains_of(u), v_max), **config_changes)
        rows = with_stiffness([run_joint(plant, joint, config, d, setup.duration,
                                         hold=setup.hold)
                               for d in DIRECTIONS], config, plant, joint, setup.bandwidth_hz)
        value = cost(rows, float(plant.peak_torque[joint]), limits, scales)
        evaluations.append(value)
        return value

    sampler = qmc.Sobol(d=len(space), scramble=True, seed=setup.seed + 101 * joint)
    samples = sampler.random(setup.sobol)
    values = [objective(u) for u in samples]
    best = samples[int(np.argmin(values))]
    remaining = setup.budget - len(evaluations)
    if remaining > 0:
        result = minimize(objective, best, method="Nelder-Mead",
                          options={"maxfev": remaining, "xatol": 1e-3, "fatol": 1e-5,
                                   "initial_simplex": _simplex(best, 0.1)})
        if result.fun < min(values):
            best = np.clip(result.x, 0.0, 1.0)
    best_cost = float(min(evaluations))
    return {"gains": gains_of(best), "cost": best_cost, "feasible": best_cost < INFEASIBLE,
            "evaluations": len(evaluations), "sobol_costs": [float(v) for v in values]}


def _simplex(center: np.ndarray, size: float) -> np.ndarray:
    """Initial Nelder–Mead simplex around ``center`` in the unit cube (steps toward the middle)."""
    points = [center]
    for i in range(len(center)):
        p = center.copy()
        p[i] += size if p[i] < 0.5 else -size
        points.append(p)
    return np.array(points)


#: extra study variants: name → (controller, fixed config fields)
VARIANTS = {"pd-vref": ("pd", {"compensation": "reference"}),
            "pid-vref": ("pid", {"compensation": "reference"})}


def _tune_entry(name: str, joint: int, plant: JointPlant, setup: TuningSetup,
                params: str = "default", scales: tuple[float, float] = (1.0, 1.0)) -> dict:
    """One stored tuning entry: controller (or variant) ``name`` on joint ``joint`` (0-based)
    under the parameter set ``params`` (limits × ``scales``, :func:`tune_joint`)."""
    base, changes = VARIANTS.get(name, (name, {}))
    return {"controller": base, "config": changes,
            **tune_joint(base, joint, plant, setup, params, scales, **changes)}


def tune_all(controllers: Sequence[str] = (*CONTROLLERS, *VARIANTS),
             plant: JointPlant | None = None, setup: TuningSetup = TuningSetup(),
             progress: Callable[[str, int], None] | None = None,
             jobs: int | Executor | None = 1, params: str | ParamSet = "default",
             reuse: dict | None = None, scales: tuple[float, float] = (1.0, 1.0)) -> dict:
    """Tune every controller (and variant) on joints 1–3: the data stored in ``tuned.json``.

    ``jobs``: worker processes (None: one per CPU; 1: in this process) or an open
    :class:`~fuzzyarm.infra.executor.Executor`; the result does not depend on it.
    ``progress(name, joint)`` is called as each (controller, joint) tuning finishes, in
    finishing order. ``params``: the parameter set (:mod:`fuzzyarm.friction.params`); a
    set other than ``default`` is named in the result (``"params"``). ``reuse``: a default-
    set tuning with the same plant and setup whose entries are copied for the controllers
    that ``params`` tunes exactly as the default set does (the same numbers, not re-run).
    ``scales``: the (ripple, stiffness) limits × these factors (the friction map's axes;
    not with ``reuse``)."""
    from fuzzyarm.friction.params import DEFAULT

    plant = JointPlant() if plant is None else plant
    params = param_set(params)
    for name in controllers:
        params.check(VARIANTS.get(name, (name,))[0])
    copied = {} if reuse is None else {
        name: reuse["controllers"][name] for name in controllers
        if name in reuse["controllers"]
        and params.same_tuning_as(DEFAULT, VARIANTS.get(name, (name,))[0])}
    if copied and reuse["setup"] != setup.__dict__:
        raise InputError("reuse: the tuning to copy was made with another setup "
                         f"({reuse['setup']} vs {setup.__dict__})")
    if reuse is not None and tuple(scales) != (1.0, 1.0):
        raise InputError("reuse: the copied tunings were made with today's limits")
    tasks = [(name, j, plant, setup, params.name, tuple(scales)) for name in controllers
             if name not in copied for j in JOINTS]
    if params.name not in PARAM_SETS:
        raise InputError(f"parameter set {params.name!r} is not registered in PARAM_SETS "
                         "(worker processes look sets up by name)")
    with executor(jobs) as ex:
        entries = ex.map(_tune_entry, tasks, done=None if progress is None
                         else lambda i, _: progress(*tasks[i][:2]))
    it = iter(entries)
    out = {"setup": setup.__dict__,
           "controllers": {name: copied[name] if name in copied else [next(it) for _ in JOINTS]
                           for name in controllers}}
    if params.name != "default":
        out["params"] = params.name
    return out


def executor(jobs: int | Executor | None) -> Executor:
    """The executor of a ``jobs`` argument (:func:`fuzzyarm.infra.executor.executor_of`), with the
    closed-loop kernels compiled here first when tasks will run in other processes."""
    ex = executor_of(jobs)
    if ex.kind != "serial":
        warm_up()
    return ex


_WARM = False


def warm_up() -> None:
    """Compile (or load from numba's disk cache) the closed-loop kernels once, in this
    process, so worker processes started afterwards find a complete cache."""
    global _WARM
    if _WARM:
        return
    _WARM = True
    plant = JointPlant()
    for name in CONTROLLERS:
        gains = {p: lo for p, lo, _ in search_space(name, 0, plant)}
        run_joint(plant, 0, servo_config(name, 0, plant, gains), DIRECTIONS[0], 5.0)


def main(argv: Sequence[str] | None = None) -> None:
    """Regenerate the committed tuning of a parameter set (``python -m
    fuzzyarm.friction.tuning [--params report] [--only NAME ...]``): ``tuned.json`` for
    ``default``, ``tuned_report.json`` for ``report`` (whose controllers tuned as in the
    default set are copied from ``tuned.json``). ``--only``: tune just these controllers (or
    variants) with the file's own setup and merge them into the committed file, every other
    entry left as it is."""
    import argparse

    from fuzzyarm.infra.files import atomic_write
    from fuzzyarm.plants.gains import load_tuned

    parser = argparse.ArgumentParser(prog="python -m fuzzyarm.friction.tuning")
    parser.add_argument("--params", default="default", choices=tuple(PARAM_SETS))
    parser.add_argument("--only", action="append", default=None,
                        choices=(*CONTROLLERS, *VARIANTS), metavar="NAME",
                        help="tune only this controller (repeatable) and merge it in")
    args = parser.parse_args(argv)
    params = param_set(args.params)
    reuse = None if params.name == "default" else load_tuned(TUNED_PATH)

    def progress(name: str, j: int) -> None:
        print(f"tuned {name} joint {j + 1}", flush=True)

    if args.only:
        data = load_tuned(params.tuned)
        new = tune_all(tuple(args.only), setup=TuningSetup(**data["setup"]), progress=progress,
                       jobs=None, params=params, reuse=reuse)
        data["controllers"].update(new["controllers"])
    else:
        data = tune_all(progress=progress, jobs=None, params=params, reuse=reuse)
    atomic_write(params.tuned, json.dumps(data, indent=1) + "\n")
    print(f"wrote {params.tuned}")


if __name__ == "__main__":
    main()
