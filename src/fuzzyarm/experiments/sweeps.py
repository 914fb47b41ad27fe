"""Sweeps: many independent simulations on the executor layer, into resumable tidy tables.

- :class:`FikmSweep`: N seeded random feasible trajectories (straight lines with a velocity
  profile and 3-point ellipses inside the workspace) × IK methods; one row per trajectory and
  method (trajectory parameters, max/integral/final error [in, in·s], settling time [s],
  status, peak joint speed [rad/s]).
- :class:`FrictionSweep`: a grid over plant parameters × controllers, tuned once (the
  committed gains) or retuned at every grid point with the study's tuner; one row per grid
  point and controller (steady-state, dynamic and max error per joint and direction [deg,
  deg·s], hunting flags, torque ripple [N·m], feasibility by the tuner's rule, the gains).

:func:`run_sweep` runs the tasks on any executor, records a task that raises as a row with
its parameters, ``status = "error"`` and the message, appends rows to ``DIR/parts`` in
atomic chunks as tasks finish and, with ``resume``, skips the tasks already saved. The
finished table is ``DIR/results.parquet`` (``.csv`` without pyarrow). Every task is a pure
function of its parameters and the sweep's seed, so any executor gives the same table.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import FuzzyarmError, InputError
from fuzzyarm.infra.executor import Executor, TaskError
from fuzzyarm.infra.tables import ChunkedTable

CHUNK_ROWS = 200
"""Rows per saved part (also saved every ``CHUNK_SECONDS``)."""
CHUNK_SECONDS = 5.0


def run_sweep(tasks: Sequence[tuple], fn: Callable, shared, executor: Executor, out_dir,
              describe: Callable[[tuple], dict], resume: bool = False, progress: bool = True,
              desc: str = "sweep") -> dict:
    """Run ``fn(shared, *task)`` for every task (the first element of a task is its key, a
    string) and save the row it returns; a task that raises becomes the row
    ``describe(task)`` with its error.

    Returns {"rows": every row sorted by task key, "table": path, "errors": rows that
    failed, "skipped": tasks already saved (``resume``)}.
    """
    from tqdm import tqdm

    out = Path(out_dir)
    table = ChunkedTable(out / "parts")
    if not resume:
        table.clear()
    done_keys = table.keys("task") if resume else set()
    todo = [t for t in tasks if t[0] not in done_keys]
    buffer: list[dict] = []
    last_save = [time.monotonic()]
    bar = tqdm(total=len(tasks), initial=len(tasks) - len(todo), desc=desc, unit="task",
               disable=not progress)

    def finished(index: int, result) -> None:
        task = todo[index]
        if isinstance(result, TaskError):
            buffer.append({"task": task[0], **describe(task), "status": "error",
                           "error": result.error})
        else:
            buffer.append(result)
        bar.update(1)
        if len(buffer) >= CHUNK_ROWS or time.monotonic() - last_save[0] > CHUNK_SECONDS:
            table.append(buffer)
            buffer.clear()
            last_save[0] = time.monotonic()

    try:
        with executor:
            executor.map(fn, todo, shared=shared, done=finished, errors="record")
    finally:  # an interrupted sweep keeps every finished row
        table.append(buffer)
        bar.close()
    path, rows = table.finish(out / "results", key="task")
    return {"rows": rows, "table": path, "skipped": len(tasks) - len(todo),
            "errors": [r for r in rows if r.get("status") == "error"]}


# ---- FIKM: random trajectories --------------------------------------------------------------
@dataclass(frozen=True)
class FikmSweep:
    """A FIKM sweep: ``robot`` preset, ``trajectories`` seeded random trajectories (``seed``;
    a ``three_point`` share of them 3-point ellipses), ``methods`` ("fikm:3", "dls", …),
    controller ``rate`` [Hz], ``t_set``/``t_end`` [s]; ``fikm_params``: FIKM parameters
    (``FIKMConfig`` names, e.g. a parameter set of :mod:`fuzzyarm.ik.params`) of the FIKM
    methods, as sorted (name, value) pairs."""

    robot: str = "planar3"
    trajectories: int = 100
    methods: tuple[str, ...] = ("fikm:3",)
    rate: float = 40.0
    t_set: float = 5.0
    t_end: float = 7.0
    seed: int = 0
    three_point: float = 1.0 / 3.0
    fikm_params: tuple = ()

    def __post_init__(self) -> None:
        from fuzzyarm.ik import SOLVERS

        if not (isinstance(self.trajectories, int) and 1 <= self.trajectories <= 10_000_000):
            raise InputError(f"`trajectories` must be a whole number >= 1, got "
                             f"{self.trajectories!r}")
        for spec in self.methods:
            method, _, scheme = spec.partition(":")
            if method not in SOLVERS:
                raise InputError(f"unknown IK method {method!r}; valid: {', '.join(SOLVERS)}")
            if scheme and (method != "fikm" or scheme not in ("0", "1", "2", "3")):
                raise InputError(f"method {spec!r}: a scheme (:0 … :3) belongs to fikm only")
        if not (math.isfinite(self.rate) and 0 < self.rate <= 10_000):
            raise InputError(f"`rate` must be in (0, 10000] Hz, got {self.rate!r}")
        if not (0 < self.t_set <= self.t_end and math.isfinite(self.t_end)):
            raise InputError("need 0 < `t_set` <= `t_end`")

    def tasks(self) -> list[tuple]:
        return [(f"{k:07d}:{m}", k, m) for k in range(self.trajectories) for m in self.methods]

    @staticmethod
    def describe(task: tuple) -> dict:
        return {"trajectory": task[1], "method": task[2]}


def random_trajectory(robot, rng: np.random.Generator, three_point: bool, t_set: float,
                      spread: float = 1.0) -> dict:
    """A feasible random trajectory: start, via (3-point) and goal poses are the kinematics
    of random configurations within ±``spread`` rad of home, away from singularities
    (condition number < 30), and the whole reference path (sampled at 50 points) lies inside
    the reach. Returns q0, start, via (or None), goal and the ``reference``."""
    from fuzzyarm.sim import ellipse3, linear_profile
    from fuzzyarm.teleop.safety import condition_number, joint_limits
    from fuzzyarm.teleop.workspace import max_reach

    lo, hi = joint_limits(robot)
    reach = max_reach(robot)
    rows = list(robot.position_rows)

    def configuration():
        for _ in range(100):
            q = np.clip(robot.q_home + rng.uniform(-spread, spread, robot.n), lo, hi)
            if condition_number(robot.jacobian(q), robot) < 30.0:
                return q
        return robot.q_home.copy()

    min_move = 0.0254 if robot.unit == "m" else 1.0  # 1 in, in the robot's unit
    for _ in range(100):
        q0, qv, qg = configuration(), configuration(), configuration()
        start, via, goal = robot.fk(q0), robot.fk(qv), robot.fk(qg)
        if robot.rotation:  # the goal's rotation vector nearest the start's: a short turn
            from fuzzyarm.kinematics.rotations import unwrap

            rot = list(robot.rotation_rows)
            goal[rot] = unwrap(goal[rot], start[rot])
        if np.linalg.norm(goal[rows] - start[rows]) < min_move:
            continue
        try:
            reference = (ellipse3(start, via[rows], goal, t_set, position_rows=robot.position_rows)
                         if three_point else linear_profile(start, goal, t_set))
        except FuzzyarmError:  # e.g. a degenerate ellipse through nearly collinear points
            continue
        path = np.asarray(reference(np.linspace(0.0, t_set, 50)))[:, rows]
        if np.all(np.linalg.norm(path - robot.base_position, axis=1) < reach):
            return {"q0": q0, "start": start, "via": via if three_point else None,
                    "goal": goal, "reference": reference}
    raise InputError(f"robot {robot.name!r}: found no feasible random trajectory")


def fikm_task(spec: FikmSweep, key: str, k: int, method: str) -> dict:
    """One trajectory with one method: the sweep's row."""
    from fuzzyarm.ik import make_solver
    from fuzzyarm.kinematics import preset
    from fuzzyarm.sim import simulate

    robot = preset(spec.robot)
    rng = np.random.default_rng((spec.seed, k))
    three_point = bool(rng.random() < spec.three_point)
    traj = random_trajectory(robot, rng, three_point, spec.t_set)
    name, _, scheme = method.partition(":")
    options = dict(spec.fikm_params) if name == "fikm" else {}
    solver = make_solver(name, robot, **options, **({"scheme": int(scheme)} if scheme else {}))
    result = simulate(robot, solver, traj["reference"], traj["q0"], rate=spec.rate,
                      t_set=spec.t_set, t_end=spec.t_end)
    m = result.metrics()
    pos = list(robot.position_rows)
    row = {"task": key, "trajectory": k, "kind": "ellipse3" if three_point else "linear",
           "method": method, "robot": spec.robot, "rate": spec.rate,
           "distance": float(np.linalg.norm(traj["goal"][pos] - traj["start"][pos]))}
    row |= {f"q0_{j + 1}": float(v) for j, v in enumerate(traj["q0"])}
    for label, x in (("start", traj["start"]), ("via", traj["via"]), ("goal", traj["goal"])):
        row |= {f"{label}_{i + 1}": None if x is None else float(x[i]) for i in range(robot.m)}
    row |= {"max_error": m["max_error"], "integral_error": m["integral_error"],
            "final_error": m["final_error"], "settling_time": m["settling_time"],
            "status": m["status"],
            "peak_joint_speed": float(np.abs(result.dq).max() * spec.rate)}
    return row


def warm_up_fikm(spec: FikmSweep) -> None:
    """Compile (or load) the kernels of every method once here, so workers find the cache."""
    for method in spec.methods:
        fikm_task(FikmSweep(spec.robot, 1, (method,), spec.rate, 2.0, 2.0, spec.seed), "", 0,
                  method)


# ---- friction: plant-parameter grids ----------------------------------------------------------
PLANT_PARAMS = {
    "friction_scale": "every friction level × this factor",
    "payload": "payload [kg]",
    "encoder_counts": "encoder counts per revolution",
    "encoder_bits": "encoder resolution as 2^bits counts per revolution",
    "control_rate": "servo rate [Hz] (physics at a multiple ≥ 5 kHz)",
    "friction_model": "friction model (coulomb, stribeck, karnopp, lugre, stick-slip)",
    "sensor": "encoder location: motor (drive side) or link (after the compliance)",
    "delay_cycles": "computation/actuation delay [control cycles]",
    "encoder_noise": "encoder jitter [counts rms]",
    "flex_frequency": "joint/boom first mode [Hz]",
}
"""Grid parameters of a friction sweep (any other numeric JointPlant field works too)."""
POLICY_PARAMS = {
    "ripple_limit": "the tuner's torque-ripple limit × this factor (none: no ripple limit)",
    "stiffness_limit": "the tuner's rest-stiffness limit × this factor (none: hunting check "
                       "alone)",
    "compensation": "PD/PID constant compensation: band (τ0·sgn(e), band ε) or reference "
                    "(τ0·sgn(v_ref))",
}
"""Grid parameters of a retuned friction sweep that change the tuner or the controllers, not
the plant (values: factors of today's limits, ``math.inf`` for none; band/reference)."""
#: today's values of :data:`POLICY_PARAMS` (the study's tuner)
POLICY_TODAY = {"ripple_limit": 1.0, "stiffness_limit": 1.0, "compensation": "band"}
DIRECTION_LABELS = {"N1->N2": "n1n2", "N2->N1": "n2n1"}


def parse_param(text: str) -> tuple[str, tuple]:
    """``"NAME=LO:HI:N"`` (N values, evenly spaced) or ``"NAME=V1,V2,…"`` → (name, values)."""
    from fuzzyarm.plants.joint import JointPlant

    name, sep, values = text.partition("=")
    name = name.strip()
    fields = set(JointPlant.__dataclass_fields__)
    if not sep or not name:
        raise InputError(f"`param`: expected NAME=LO:HI:N or NAME=V1,V2,..., got {text!r}")
    if name in POLICY_PARAMS:
        return name, _policy_values(name, values)
    if name not in PLANT_PARAMS and name not in fields:
        raise InputError(f"`param` {name!r}: valid names: {', '.join(PLANT_PARAMS)} (or a "
                         f"JointPlant field)")
    if name in ("friction_model", "sensor"):
        from fuzzyarm.friction.models import MODELS

        valid = MODELS if name == "friction_model" else ("motor", "link")
        words = tuple(v.strip() for v in values.split(",") if v.strip())
        bad = [w for w in words if w not in valid]
        if not words or bad:
            raise InputError(f"`param` {name}: {bad[0] if bad else values!r} is not valid; "
                             f"valid: {', '.join(valid)}")
        return name, words
    try:
        if ":" in values:
            lo, hi, n = values.split(":")
            count = int(n)
            if not 1 <= count <= 1000:
                raise ValueError
            grid = tuple(float(v) for v in np.linspace(float(lo), float(hi), count))
        else:
            grid = tuple(float(v) for v in values.split(",") if v.strip())
    except ValueError:
        raise InputError(f"`param` {name}: expected LO:HI:N (N = 1 … 1000) or V1,V2,..., got "
                         f"{values!r}") from None
    if not grid or not all(math.isfinite(v) for v in grid):
        raise InputError(f"`param` {name}: values must be finite numbers, got {values!r}")
    return name, grid


def _policy_values(name: str, values: str) -> tuple:
    """Values of a :data:`POLICY_PARAMS` axis: band/reference, or positive factors and
    ``none`` (→ ``math.inf``)."""
    words = tuple(v.strip() for v in values.split(",") if v.strip())
    if name == "compensation":
        bad = [w for w in words if w not in ("band", "reference")]
        if not words or bad:
            raise InputError(f"`param` compensation: {bad[0] if bad else values!r} is not "
                             "valid; valid: band, reference")
        return words
    try:
        out = tuple(math.inf if w == "none" else float(w) for w in words)
    except ValueError:
        out = ()
    if not out or not all(v > 0 for v in out):
        raise InputError(f"`param` {name}: expected factors > 0 or none, got {values!r}")
    return out


def split_point(point: dict) -> tuple[dict, dict]:
    """A grid point as (plant parameters, :data:`POLICY_PARAMS` with today's values filled)."""
    plant = {k: v for k, v in point.items() if k not in POLICY_PARAMS}
    return plant, {**POLICY_TODAY, **{k: v for k, v in point.items() if k in POLICY_PARAMS}}


def plant_at(point: dict):
    """The nominal joint plant with a grid point's parameters."""
    from dataclasses import replace

    from fuzzyarm.friction.models import sm2_friction
    from fuzzyarm.plants.joint import JointPlant

    plant = JointPlant()
    changes = {}
    for name, value in point.items():
        if name == "friction_model":
            changes["friction"] = replace(plant.friction, params=sm2_friction(value))
        elif name == "encoder_bits":
            changes["encoder_counts"] = round(2 ** value)
        elif name == "sensor":
            changes["sensor"] = str(value)
        elif name in ("encoder_counts", "delay_cycles"):
            changes[name] = round(value)
        elif name == "control_rate":
            changes["control_rate"] = float(value)
            changes["physics_rate"] = float(value) * math.ceil(5000.0 / float(value))
        else:
            changes[name] = float(value)
    try:
        return plant.with_(**changes)
    except (TypeError, ValueError) as exc:
        raise InputError(f"plant at {point}: {exc}") from None


@dataclass(frozen=True)
class FrictionSweep:
    """A friction sweep: ``controllers`` × the grid of ``params`` ((name, values) pairs);
    ``retune`` with the study's tuner and ``budget`` evaluations per joint (Sobol 2/3), or the
    committed gains; the standard experiment of ``duration`` s, and with the same gains of
    each ``extra_durations`` s (columns with a ``_{d}s`` suffix, e.g. ``ss_deg_j1_10s``)."""

    controllers: tuple[str, ...] = ("pd", "pid", "fuzzy-e")
    params: tuple[tuple[str, tuple], ...] = ()
    retune: bool = False
    duration: float = 5.0
    budget: int = 48
    tuned: dict | None = field(default=None, compare=False, repr=False)
    extra_durations: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        from fuzzyarm.friction.controllers import CONTROLLERS

        bad = [c for c in self.controllers if c not in CONTROLLERS]
        if not self.controllers or bad:
            raise InputError(f"`controllers` {bad[0] if bad else ''!r}: valid: "
                             f"{', '.join(CONTROLLERS)}")
        for name, d in (("duration", self.duration),
                        *(("extra_durations", d) for d in self.extra_durations)):
            if d not in (5.0, 10.0):
                raise InputError(f"`{name}` must be 5 or 10 s (the report's experiments), "
                                 f"got {d!r}")
        if not (isinstance(self.budget, int) and 3 <= self.budget <= 10_000):
            raise InputError(f"`budget` must be a whole number >= 3, got {self.budget!r}")
        names = [n for n, _ in self.params]
        if len(set(names)) != len(names):
            raise InputError("`params`: each parameter once")

    def points(self) -> list[dict]:
        names = [n for n, _ in self.params]
        return [dict(zip(names, combo, strict=True))
                for combo in itertools.product(*(v for _, v in self.params))] or [{}]

    def tasks(self) -> list[tuple]:
        return [(f"{g:05d}:{c}", g, c) for g in range(len(self.points()))
                for c in self.controllers]

    def describe(self, task: tuple) -> dict:
        return {"point": task[1], **self.points()[task[1]], "controller": task[2]}


def friction_task(spec: FrictionSweep, key: str, g: int, controller: str) -> dict:
    """One grid point with one controller: the sweep's row."""
    import json

    from fuzzyarm.friction.experiment import run_experiment
    from fuzzyarm.friction.tuning import (
        TuningSetup,
        feasible,
        tune_all,
        with_stiffness,
    )
    from fuzzyarm.plants.gains import load_tuned, tuned_configs

    point = spec.points()[g]
    plant_point, policy = split_point(point)
    plant = plant_at(plant_point)
    scales = (float(policy["ripple_limit"]), float(policy["stiffness_limit"]))
    if spec.retune:
        setup = TuningSetup(budget=spec.budget, sobol=max(2, 2 * spec.budget // 3),
                            duration=spec.duration)
        name = (f"{controller}-vref" if policy["compensation"] == "reference"
                and controller in ("pd", "pid") else controller)
        tuned = tune_all((name,), plant=plant, setup=setup, jobs=1, scales=scales)
        configs = tuned_configs(name, tuned=tuned, nominal=plant)
    elif policy != POLICY_TODAY:
        raise InputError(f"friction sweep: {', '.join(POLICY_PARAMS)} need retune=True")
    else:
        tuned = spec.tuned or load_tuned()
        configs = tuned_configs(controller, tuned=tuned)
    out = {"task": key, "point": g, **point, "controller": controller,
           "retuned": spec.retune, "duration": spec.duration, "status": "ok"}
    for duration in (spec.duration, *spec.extra_durations):
        suffix = "" if duration == spec.duration else f"_{duration:g}s"
        rows = run_experiment(plant, configs, duration)
        rows = [r for j, c in enumerate(configs)
                for r in with_stiffness([r for r in rows if r["joint"] == j + 1], c, plant, j)]
        for r in rows:
            tag = f"j{r['joint']}_{DIRECTION_LABELS[r['direction']]}{suffix}"
            out |= {f"ss_deg_{tag}": r["steady_state_error_deg"],
                    f"dynamic_deg_s_{tag}": r["dynamic_error"],
                    f"max_deg_{tag}": r["max_error_deg"],
                    f"hunting_{tag}": r["hunting"], f"ripple_{tag}": r["torque_ripple"]}
        for j in (1, 2, 3):
            mine = [r for r in rows if r["joint"] == j]
            out[f"ss_deg_j{j}{suffix}"] = float(np.mean([r["steady_state_error_deg"]
                                                         for r in mine]))
            out[f"feasible_j{j}{suffix}"] = feasible(mine, float(plant.peak_torque[j - 1]),
                                                     scales=scales)
            if not suffix:
                out[f"stiffness_ratio_j{j}"] = mine[0]["stiffness_ratio"]
        out[f"hunting{suffix}"] = any(r["hunting"] for r in rows)
        out[f"torque_ripple_max{suffix}"] = max(r["torque_ripple"] for r in rows)
        out[f"feasible{suffix}"] = all(out[f"feasible_j{j}{suffix}"] for j in (1, 2, 3))
    out["gains"] = json.dumps([dict(c.gains) for c in configs], sort_keys=True)
    return out
